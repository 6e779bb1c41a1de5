"""The stages of AccCore.update's pipeline, each alone against closed forms (docs/acc.md): leads, the FSM stage,
the MPC gate, the fallback law, the governor (D39), the time-gap floor (D40), degraded input and the limiter."""
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from lc_acc.arbiter import Degraded, Governor, MpcGate, fallback_law, time_gap_floor
from lc_acc.controllers import accel_to_force, ctg_accel
from lc_acc.core import AccParams
from lc_acc.fsm import AccState, AccTransitions
from lc_acc.leads import Lead, Passing, passes, path_lead, path_leads
from lc_acc.limiter import limit_accel
from lc_common.cloud import dtype_of
from lc_common.contract import SENSING_FIELDS
from lc_common.lanechange import LaneChangeWatch
from lc_common.road import RoadParams
from lc_common.vehicle import VehicleParams

P, VEH, ROAD, DT = AccParams(), VehicleParams(), RoadParams(), 0.05
W = ROAD.lane_width_m


def rows(*objs):
    """(id, x, y, vx[, vy])"""
    a = np.zeros(len(objs), dtype=dtype_of(SENSING_FIELDS))
    for i, o in enumerate(objs):
        vid, x, y, vx, *vy = o
        a[i] = (vid, x, y, vx, vy[0] if vy else 0.0, 4.8, 1.8)
    return a


def test_leads_the_ego_lane_the_other_lane_while_straddling_and_a_cut_in_seen_coming():
    objs = rows((1, 60.0, 0.5 * W, 20.0), (2, 40.0, 1.5 * W, 20.0))
    lead = path_lead(objs, 0.0, 0.5 * W, 0, VEH.length_m, VEH.width_m, ROAD, P.cut_in_horizon_s, P.cut_in_overlap_m)
    assert lead.id == 1 and lead.gap_m == pytest.approx(60.0 - 4.8 / 2 - VEH.length_m / 2)
    # straddling the line (centre 0.2 m right of it): the nearer vehicle ahead in the other lane is the lead (D34)
    lead = path_lead(objs, 0.0, W - 0.2, 0, VEH.length_m, VEH.width_m, ROAD, P.cut_in_horizon_s, P.cut_in_overlap_m)
    assert lead.id == 2
    # a car in the next lane moving over at 1 m/s, its side 0.5 m from the line: 0.5 m of it in the ego lane in 1 s
    objs = rows((1, 60.0, 0.5 * W, 20.0), (3, 30.0, W + 0.9 + 0.5, 20.0, -1.0))
    lead = path_lead(objs, 0.0, 0.5 * W, 0, VEH.length_m, VEH.width_m, ROAD, P.cut_in_horizon_s, P.cut_in_overlap_m)
    assert lead.id == 3
    assert path_lead(objs, 0.0, 0.5 * W, 0, VEH.length_m, VEH.width_m, ROAD, 0.0, P.cut_in_overlap_m).id == 1


def test_d48_a_car_beside_the_path_is_passed_when_driving_on_clears_it_sooner_than_braking_behind_it():
    """D48 against its closed forms: ego 30 m/s at x = 0, y = W/2 (front 2.4 m, rear -2.4 m), braking at
    -8 m/s^2; the cars are in the next lane (centre 1.5 W: 1.9 m between the bodies) unless said."""
    how, L, Y = Passing(30.0, -8.0, 0.5 * W, VEH.width_m), VEH.length_m, 1.5 * W
    # a car 20 m/s alongside, its centre 1 m ahead: g = -3.8 m, its front 5.8 m ahead of the ego's rear;
    # drive on: 5.8 / 10 = 0.58 s; brake: -3.8 - 10 t + 4 t^2 = 0 -> t = (10 + sqrt(100 + 60.8)) / 8 = 2.83 s
    assert passes(rows((3, 1.0, Y, 20.0)), 0.0, L, how)[0]
    assert not passes(rows((3, 1.0, 0.5 * W + 1.7, 20.0)), 0.0, L, how)[0]     # bodies overlap 0.1 m: never
    # its rear 0.2 m behind the ego's front and 1 m/s slower: drive on 9.4 / 1 = 9.4 s, brake
    # (1 + sqrt(1 + 3.2)) / 8 = 0.38 s: it is braked for
    assert not passes(rows((3, 4.6, Y, 29.0)), 0.0, L, how)[0]
    # 1 m/s slower, where the two times are equal: centre x with x + 4.8 = (1 + sqrt(1 + 16 (4.8 - x))) / 8
    x_eq = brentq(lambda x: (x + 4.8) - (1.0 + math.sqrt(1.0 + 16.0 * (4.8 - x))) / 8.0, -4.8, 4.8)
    assert passes(rows((3, x_eq - 0.01, Y, 29.0)), 0.0, L, how)[0]
    assert not passes(rows((3, x_eq + 0.01, Y, 29.0)), 0.0, L, how)[0]
    # ahead: 8.33 m/s slower, g = 1.7 m (centre 6.5 m), so braking cannot stay behind (8.33^2 > 16 * 1.7);
    # t_back = (8.33 + sqrt(8.33^2 - 27.2)) / 8 = 1.85 s, t_pass = 11.3 / 8.33 = 1.357 s, and its side 3.2 - 1.8
    # = 1.4 m from the ego's: passed at 1.0 m/s lateral (1.4 s), braked for at 1.1 m/s (1.27 s)
    assert passes(rows((3, 6.5, 3.2 + 0.5 * W, 21.67, -1.0)), 0.0, L, how)[0]
    assert not passes(rows((3, 6.5, 3.2 + 0.5 * W, 21.67, -1.1)), 0.0, L, how)[0]
    # ... and one braking can stay behind (g = 10 m: 8.33^2 < 160) is a lead, whatever its lateral speed
    assert not passes(rows((3, 14.8, Y, 21.67, 0.0)), 0.0, L, how)[0]
    # as fast as the ego or faster: never passed; off: the thesis's and D43's lead
    assert not passes(rows((3, 1.0, Y, 30.0)), 0.0, L, how)[0]
    assert not passes(rows((3, 1.0, Y, 20.0)), 0.0, L, None)[0]
    # the cut-in of issue 30's class 6 (its side 0.3 m into the ego's lane, moving in, 10 m/s slower, alongside):
    # with D48 no lead, so lc_acc does not brake the ego into its path; without it, a lead at gap 0
    objs = rows((3, 1.0, W + 0.6, 20.0, -1.0))
    args = (objs, 0.0, 0.5 * W, 0, VEH.length_m, VEH.width_m, ROAD, P.cut_in_horizon_s, P.cut_in_overlap_m)
    assert path_lead(*args, how) is None
    assert path_lead(*args).gap_m == 0.0 and path_lead(*args).id == 3
    # vehicle a (lc_perception's role) beside the ego and passed: the next car ahead in the lane is the lead
    from lc_common.contract import PERCEPTION_FIELDS, Role
    objs = np.zeros(2, dtype=dtype_of(PERCEPTION_FIELDS))
    objs["id"], objs["x"], objs["y"], objs["vx"], objs["length"], objs["width"] = [3, 4], [1.0, 50.0], \
        [W + 0.6, 0.5 * W], [20.0, 25.0], 4.8, 1.8
    objs["role"] = [Role.A, Role.NONE]
    assert path_lead(*((objs,) + args[1:]), how).id == 4
    assert path_lead(*((objs,) + args[1:])).id == 3


def test_path_leads_add_the_target_lanes_lead_only_during_a_change_to_another_lane():
    objs = rows((1, 60.0, 0.5 * W, 20.0), (2, 40.0, 1.5 * W, 20.0))
    a = Lead(1, 55.0, 20.0)
    assert path_leads(objs, 0.0, 0, a, None, VEH.length_m, W) == [a]
    assert path_leads(objs, 0.0, 0, a, 0, VEH.length_m, W) == [a]
    assert [ld.id for ld in path_leads(objs, 0.0, 0, a, 1, VEH.length_m, W)] == [1, 2]
    assert path_leads(None, 0.0, 0, None, 1, VEH.length_m, W) == [None]


def test_transitions_e4_on_the_indicator_then_e14_once_in_the_lane_and_released_by_the_mpc():
    tr, warnings = AccTransitions(LaneChangeWatch.of(ROAD)), []
    y0 = 0.5 * W
    assert tr.update(False, False, y0, False, None, 25.0, 1.5, P, warnings) == (AccState.CRUISE, None)
    assert tr.update(True, False, y0, False, None, 25.0, 1.5, P, warnings) == (AccState.LANE_CHANGE, "E4")
    assert tr.target_lane == 1
    events = [tr.update(True, False, y, True, None, 25.0, 1.5, P, warnings)[1] for y in np.linspace(y0, 1.5 * W, 40)]
    assert "E14" not in events                     # lc_mpc still settles the ego: no E14
    assert tr.update(False, False, 1.5 * W, False, None, 25.0, 1.5, P, warnings) == (AccState.CRUISE, "E14")
    assert tr.target_lane is None


def _mpc_force(a, v=25.0):
    return accel_to_force(VEH, a, v)


def test_the_mpc_gate_forwards_fresh_commands_inside_the_envelope_only():
    gate, w = MpcGate(P, VEH, DT), []
    assert gate.accept(_mpc_force(1.0), 0.0, 25.0, False, 0.8, w) == pytest.approx(1.0) and not w
    assert gate.accept(_mpc_force(1.0), (P.mpc_timeout_periods + 1) * DT, 25.0, False, 1.0, w) is None   # stale
    assert gate.accept(_mpc_force(1.0), 0.0, 25.0, True, 1.0, w) is None and "emergency" in w[-1]
    assert gate.accept(_mpc_force(P.envelope_a_max_mps2 + 0.5), 0.0, 25.0, False, P.envelope_a_max_mps2, w) is None
    assert w[-1].startswith("/mpc/cmd refused")
    # a step beyond envelope_jerk x dt from the last accepted command is refused, a smaller one is not
    gate.accept(_mpc_force(0.0), 0.0, 25.0, False, 0.0, w)
    assert gate.accept(_mpc_force(P.envelope_jerk_mps3 * DT * 1.5), 0.0, 25.0, False, 0.0, w) is None
    assert gate.accept(_mpc_force(P.envelope_jerk_mps3 * DT * 0.5), 0.0, 25.0, False, 0.0, w) is not None


def test_the_fallback_law_is_eq_2_2_7_at_the_short_gap_against_the_nearest_and_flags_an_emergency():
    a_cruise, v, h = 1.5, 25.0, 0.8
    path = [Lead(1, 30.0, 24.0), Lead(2, 18.0, 24.5)]
    a, emergency = fallback_law(path, v, a_cruise, h, P, False)
    assert a == min(a_cruise, ctg_accel(30.0, v, 24.0, h, P.ctg_lambda), ctg_accel(18.0, v, 24.5, h, P.ctg_lambda))
    assert not emergency
    _, emergency = fallback_law([Lead(3, 5.0, 20.0)], v, a_cruise, h, P, False)     # TTC 1 s < 1.5 s
    assert emergency
    assert fallback_law([None], v, a_cruise, h, P, False) == (a_cruise, False)


def test_the_governor_starts_at_the_speed_moves_at_its_rate_and_follows_a_faster_car_behind():
    gov = Governor(P, VEH, ROAD, DT)
    v = 28.0
    # above the set speed: the cap starts at the speed (no step), then falls at governor_cap_rate_mps2
    b0 = gov.bound(None, 0.0, 0.5 * W, v, 25.0, None, 0.0)
    assert gov.cap == pytest.approx(v - P.governor_cap_rate_mps2 * DT)
    assert b0 == max(P.governor_gain_per_s * (gov.cap - v), 0.0 - P.governor_jerk_mps3 * DT)
    gov.reset()
    # a car 20 m behind at 32 m/s in the ego's lane (TTC 5 s > 4 s): no; at 10 m (TTC 2.5 s): the cap rises to it
    far = rows((9, -20.0 - VEH.length_m, 0.5 * W, 32.0))
    gov.bound(far, 0.0, 0.5 * W, v, 25.0, None, 0.0)
    assert not gov.follower_cap
    cap = gov.cap
    near = rows((9, -10.0 - VEH.length_m, 0.5 * W, 32.0))
    gov.bound(near, 0.0, 0.5 * W, v, 25.0, None, 0.0)
    assert gov.follower_cap and gov.cap == pytest.approx(cap + P.governor_cap_rate_mps2 * DT)   # rises at its rate
    gov.reset()
    gov.bound(near, 0.0, 0.5 * W, v, 25.0, None, 0.0)
    assert gov.cap == 32.0                       # a fresh cap starts at the faster follower's speed


def test_the_floor_is_eq_2_2_7_at_h_floor_plus_its_margin_and_says_when_a_gap_is_already_below_the_floor():
    v = 25.0
    floor, below = time_gap_floor([Lead(1, 15.0, 20.0), None], v, P)
    # 0.55 s: delta = 0.55 * 25 - 15 = -1.25 m, u = -(5 + 1.0 * -1.25) / 0.55 = -6.818 m/s^2
    assert P.floor_time_gap_s + P.floor_margin_s == pytest.approx(0.55)
    assert floor == pytest.approx(-(5.0 - 1.25) / 0.55) and not below
    floor, below = time_gap_floor([Lead(1, 13.0, 25.0)], v, P)        # 0.52 s: inside the margin, not below
    assert floor == pytest.approx(-(0.55 * 25.0 - 13.0) / 0.55) and not below
    floor, below = time_gap_floor([Lead(1, 10.0, 25.0)], v, P)        # 0.4 s < 0.5 s
    assert below
    assert time_gap_floor([Lead(1, 15.0, 20.0)], v, AccParams(floor_margin_s=0.0))[0] == \
        ctg_accel(15.0, v, 20.0, P.floor_time_gap_s, P.floor_lambda_per_s)
    off = AccParams(floor_time_gap_s=0.0)
    assert time_gap_floor([Lead(1, 10.0, 25.0)], v, off) == (math.inf, False)


def test_degraded_input_never_accelerates_holds_the_braking_then_brakes_gently_down_to_the_fraction():
    d = Degraded(P)
    assert d.accel(0.0, 25.0, 1.0, 0.5) == 0.0                          # the law asks +1: not blind
    d.clear()
    assert d.accel(10.0, 25.0, 0.0, -0.6) == -0.6                       # the braking of that moment is kept
    assert d.accel(10.0 + P.degraded_hold_s, 25.0, 0.0, -0.6) == min(-0.6, P.degraded_a_mps2)
    slow = P.degraded_speed_fraction * 25.0 - 0.1
    assert d.accel(20.0, slow, 0.0, -1.0) == 0.0                       # below the fraction: it holds


def test_the_limiter_bounds_the_command_and_its_jerk():
    j_high = P.jerk_high_speed_mps3 * DT
    assert limit_accel(5.0, 0.0, 25.0, P, DT, False, False, False) == pytest.approx(j_high)
    assert limit_accel(-9.0, -3.5, 25.0, P, DT, False, False, False) == P.a_min_mps2
    assert limit_accel(-9.0, -3.5, 25.0, P, DT, True, False, False) == pytest.approx(-3.5 - 4 * j_high)
    assert limit_accel(-9.0, -3.5, 25.0, P, DT, False, True, False) == pytest.approx(-3.5 - P.floor_jerk_mps3 * DT)
    assert limit_accel(0.1, 0.2, 25.0, P, DT, False, False, True) == 0.0   # blind: never above 0


def test_d54_braking_beyond_the_comfort_bound_is_released_as_fast_as_it_built_up_then_at_the_comfort_jerk():
    """From -8 m/s^2 with the law asking 0 at 25 m/s: at release_jerk (25 m/s^3) per tick up to -3.5, then at the
    comfort jerk (2.5 m/s^3); a law still asking -5 in an emergency is not released past it; released at 0 (before D54, and the
    traffic's default), the comfort jerk from -8 on, 1.8 s to reach -3.5 instead of 0.18 s."""
    from dataclasses import replace
    fast = replace(P, release_jerk_mps3=25.0)
    j_high = P.jerk_high_speed_mps3 * DT
    a, seq = -8.0, []
    for _ in range(int(round(0.5 / DT))):
        a = limit_accel(0.0, a, 25.0, fast, DT, False, False, False)
        seq.append(a)
    k = next(i for i, x in enumerate(seq) if x >= P.a_min_mps2 - 1e-12)     # the tick it reaches the bound
    assert seq[:k] == pytest.approx([-8.0 + 25.0 * DT * (i + 1) for i in range(k)])
    assert k == math.ceil(4.5 / (25.0 * DT)) - 1 and seq[k] == P.a_min_mps2
    assert np.diff(seq[k:]) == pytest.approx([j_high] * (len(seq) - k - 1))
    # in an emergency, not past what the law asks, and held while it asks it; outside one, toward the bound
    assert limit_accel(-5.0, -5.5, 25.0, fast, DT, True, False, False) == -5.0
    assert limit_accel(-8.0, -8.0, 25.0, fast, DT, True, False, False) == -8.0
    assert limit_accel(-5.0, -5.5, 25.0, fast, DT, False, False, False) == pytest.approx(-5.5 + 25.0 * DT)
    slow = replace(P, release_jerk_mps3=0.0)
    assert AccParams().release_jerk_mps3 == 0.0
    assert limit_accel(0.0, -8.0, 25.0, slow, DT, False, False, False) == pytest.approx(-8.0 + j_high)


def _approach(gap_m: float, v: float, v_lead: float, advised: bool, bound: bool = True, seconds: float = 4.0):
    """AccCore closing on a lead of constant speed (the ego's speed follows the command exactly): the commands and
    the least time gap.  ``advised``: a change is advised all along (the advice's v_Ef reaches lc_acc)."""
    from dataclasses import replace
    from lc_acc.core import AccCore, AccInput
    core = AccCore(replace(P, advised_brake_bound=bound), VEH, DT, ROAD)
    x_lead = gap_m + VEH.length_m        # centres: the bumper gap plus half of each car
    x, out, least = 0.0, [], math.inf
    for k in range(int(seconds / DT)):
        o = core.update(AccInput(k * DT, x, 0.5 * W, v, 30.0, rows((1, x_lead, 0.5 * W, v_lead)),
                                 lc_speed_mps=v if advised else None))
        out.append(o)
        least = min(least, (x_lead - x - VEH.length_m) / v)
        x, v, x_lead = x + v * DT, v + o.a_des_mps2 * DT, x_lead + v_lead * DT
    return np.array([o.a_des_mps2 for o in out]), least, out


def test_d51_while_a_change_is_advised_the_approach_brakes_within_the_bound_where_that_keeps_the_time_gap():
    from lc_common import rules
    # random_2lane run 913 at its advice: 71.7 m, 25.6 -> 14.3 m/s; the need for 0.6 s is 1.0 m/s^2
    assert rules.brake_need_mps2(71.7, 25.6, 14.3, rules.ADVISED_TIME_GAP_S) < rules.ADVISED_BRAKE_MPS2
    a_law, _, law = _approach(71.7, 25.6, 14.3, advised=False)
    a_adv, least, _ = _approach(71.7, 25.6, 14.3, advised=True)
    assert {o.source for o in law} >= {"approach"} and min(a_law) < -2.0         # eq. 2.2.9 brakes beyond R171's 2
    assert min(a_adv) >= -rules.ADVISED_BRAKE_MPS2 - 1e-9                          # D51: 1.8 at most
    assert min(a_adv) < -rules.ADVISED_BRAKE_MPS2 + 0.05                           # ... and it is reached
    assert least >= rules.ADVISED_TIME_GAP_S                                       # the gap the bound promises
    # off (the thesis profile): the law as without the advice
    assert np.array_equal(_approach(71.7, 25.6, 14.3, advised=True, bound=False)[0], a_law)


def test_d51_the_bound_lets_the_law_brake_harder_where_the_need_is_beyond_it():
    from lc_common import rules
    # random_2lane run 648: 28.7 m at 29.6 -> 21.3 m/s needs 2.2 m/s^2 for 0.6 s: the law brakes as it would
    assert rules.brake_need_mps2(28.7, 29.6, 21.3, rules.ADVISED_TIME_GAP_S) > rules.ADVISED_BRAKE_MPS2
    a_adv = _approach(28.7, 29.6, 21.3, advised=True, seconds=1.5)[0]
    assert np.array_equal(a_adv, _approach(28.7, 29.6, 21.3, advised=False, seconds=1.5)[0])
    assert min(a_adv) < -rules.ADVISED_BRAKE_MPS2 - 0.5
