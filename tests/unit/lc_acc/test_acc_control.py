"""ACC controllers and arbiter against closed forms, in closed loop with the plant."""
import math

import numpy as np
import pytest

from lc_acc.controllers import accel_to_force, ctg_accel, jerk_limit_mps3, string_gain
from lc_acc.core import AccCore, AccInput, AccParams, select_lead
from lc_acc.fsm import AccState
from lc_common.cloud import dtype_of
from lc_common.contract import SENSING_FIELDS
from lc_common.params import build
from lc_common.road import RoadParams
from lc_common.vehicle import VehicleParams
from lc_sim.models import V, X, rk4_step

VEH = VehicleParams()
DT = 0.05


def objects(*rows):
    """rows: (id, x, y, vx)."""
    a = np.zeros(len(rows), dtype=dtype_of(SENSING_FIELDS))
    for i, (vid, x, y, vx) in enumerate(rows):
        a[i] = (vid, x, y, vx, 0.0, 4.8, 1.8)
    return a


def test_ctg_spacing_error_decays_exponentially():
    """eq. 2.2.7 with a = u: delta' = -lambda delta, so delta(t) = delta0 exp(-lambda t)."""
    h, lam, v_lead, dt = 1.5, 0.4, 20.0, 1e-3
    gap, v = 35.0, 22.0          # delta0 = 1.5*22 - 35 = -2
    delta0 = h * v - gap
    for k in range(1, 10001):
        a = ctg_accel(gap, v, v_lead, h, lam)
        gap += (v_lead - v) * dt - 0.5 * a * dt * dt
        v += a * dt
        if k % 2500 == 0:
            assert h * v - gap == pytest.approx(delta0 * math.exp(-lam * k * dt), abs=2e-3)


def closed_loop_cruise(v0, v_set, plant, seconds=40.0):
    core = AccCore(build(AccParams, {}), VEH, DT)
    s = np.array([0, 1.85, 0, v0, 0, 0], dtype=float)
    vs, acc = [], []
    for _ in range(int(seconds / DT)):
        out = core.update(AccInput(0.0, s[X], 1.85, s[V], v_set, objects()))
        for _ in range(5):
            s = rk4_step(plant, "point_mass", s, out.force_n, 0.0, 0.01)
        vs.append(s[V])
        acc.append(out.a_des_mps2)
    return np.array(vs), np.array(acc)


def test_cruise_reaches_set_speed_without_overshoot():
    vs, acc = closed_loop_cruise(10.0, 25.0, VEH)
    assert vs.max() <= 25.0 + 1e-6          # no overshoot at all (thesis 2.2.2)
    assert vs[-1] == pytest.approx(25.0, abs=1e-3)
    assert acc.max() <= 2.0 + 1e-9
    jerk = np.diff(acc) / DT
    assert np.all(np.abs(jerk) <= 5.0 + 1e-9)


def test_cruise_integral_removes_model_mismatch():
    """The plant's damping and transmission differ from what the ACC assumes: no steady-state error."""
    plant = VehicleParams(damping_n_s_per_m=80.0, transmission_c=0.9)
    vs, _ = closed_loop_cruise(20.0, 25.0, plant, seconds=60.0)
    assert vs[-1] == pytest.approx(25.0, abs=0.01)
    assert vs.max() <= 25.2                 # the thesis_ch2 acceptance bound


def test_follow_settles_at_the_time_gap():
    """Approach, then follow a 20 m/s lead: gap within 1 m of h*v, speed within V_tol."""
    p = build(AccParams, {})
    core = AccCore(p, VEH, DT)
    s = np.array([0, 1.85, 0, 25.0, 0, 0], dtype=float)
    x_lead, states = 70.0, []
    for k in range(int(60 / DT)):
        out = core.update(AccInput(k * DT, s[X], 1.85, s[V], 25.0, objects((1, x_lead, 1.85, 20.0))))
        states.append(out.state)
        for _ in range(5):
            s = rk4_step(VEH, "point_mass", s, out.force_n, 0.0, 0.01)
        x_lead += 20.0 * DT
        gap = x_lead - 2.4 - (s[X] + 2.4)
        assert gap > 0
    assert [st for i, st in enumerate(states) if i == 0 or states[i - 1] != st] == \
        [AccState.APPROACH, AccState.FOLLOW]
    assert abs(gap - 1.5 * s[V]) < 1.0 and abs(s[V] - 20.0) < p.v_tol_mps


def test_string_stability_hinf_norm():
    """eq. 2.2.8: ||delta_i / delta_{i-1}||_inf <= 1 for the shipped gains, and the check can fail."""
    p = build(AccParams, {})
    w = np.logspace(-3, 2, 2000)
    for h in p.time_gap_options_s:
        gains = [string_gain(x, h, p.ctg_lambda, tau_s=DT) for x in w]
        assert max(gains) <= 1.0 + 1e-9
    # a slow actuator with a short time gap is string unstable (needs h >= 2 tau roughly)
    assert max(string_gain(x, 0.8, 2.0, tau_s=0.6) for x in w) > 1.0


def test_platoon_of_eight_does_not_amplify_spacing_errors():
    """A lead brakes 25 -> 15 m/s and recovers; the spacing-error peak shrinks down the string."""
    from lc_sim.platoon import simulate_platoon
    r = simulate_platoon(n=8, h_s=1.5)
    peaks = np.abs(r["delta"]).max(axis=0)
    assert peaks[0] > 0.01                                 # the disturbance is measurable (ZOH, jerk limit)
    assert np.all(np.diff(peaks) <= 1e-6), peaks           # and never amplified
    assert r["gap"].min() > 10.0                           # nobody comes close


def test_no_object_data_never_accelerates():
    core = AccCore(build(AccParams, {}), VEH, DT)
    for _ in range(20):
        out = core.update(AccInput(0.0, 0.0, 1.85, 20.0, 25.0, None))
        assert out.a_des_mps2 <= 0.0 and out.source == "degraded"


def test_lane_change_forwards_fresh_mpc_and_falls_back_when_stale():
    core = AccCore(build(AccParams, {}), VEH, DT)
    obj = objects((1, 40.0, 1.85, 20.0))
    core.update(AccInput(0.0, 0.0, 1.85, 20.0, 25.0, obj))
    out = core.update(AccInput(0.05, 1.0, 1.85, 20.0, 25.0, obj, left=True, mpc_force_n=800.0, mpc_age_s=0.0))
    assert out.state is AccState.LANE_CHANGE and out.event == "E4"
    assert out.source == "mpc" and out.force_n == 800.0
    out = core.update(AccInput(0.10, 2.0, 2.5, 20.0, 25.0, obj, left=True, mpc_force_n=800.0, mpc_age_s=0.2))
    assert out.source == "fallback" and out.warnings
    # the fallback follows the lead of the current lane: never more than its CTG command
    assert out.a_des_mps2 <= ctg_accel(40.0 - 2.4 - (2.0 + 2.4), 20.0, 20.0, 1.5, 0.4) + 1e-9
    out = core.update(AccInput(0.15, 3.0, 5.5, 20.0, 25.0, obj, left=True))
    assert out.event == "E14" and out.state is AccState.CRUISE


def test_indicator_towards_a_missing_lane_is_ignored():
    core = AccCore(build(AccParams, {}), VEH, DT, RoadParams(lanes=2))
    out = core.update(AccInput(0.0, 0.0, 1.85, 20.0, 25.0, objects(), right=True))
    assert out.state is AccState.CRUISE and "does not exist" in out.warnings[0]


def test_a_forged_mpc_command_is_refused_and_cannot_poison_the_limiter():
    """Issue 15: a forged /mpc/cmd of 1e7 N was forwarded as /control/cmd, and after it the jerk limiter
    started from that acceleration (the ego kept near 1e7 N in CRUISE)."""
    p = build(AccParams, {})
    core = AccCore(p, VEH, DT)
    obj = objects((1, 80.0, 1.85, 20.0))
    core.update(AccInput(0.0, 0.0, 1.85, 20.0, 25.0, obj))
    a_ok = VEH.damping_n_s_per_m * 20.0 + VEH.mass_kg * 0.1       # a legitimate command: 0.1 m/s^2
    assert core.update(AccInput(0.05, 1.0, 1.85, 20.0, 25.0, obj, left=True, mpc_force_n=a_ok,
                                mpc_age_s=0.0)).source == "mpc"
    for k, forged in enumerate((1e7, -1e7, a_ok + VEH.mass_kg * 1.0)):     # 1.0 m/s^2 in one tick: a 20 m/s^3 step
        out = core.update(AccInput(0.1 + k * DT, 2.0, 1.9, 20.0, 25.0, obj, left=True, mpc_force_n=forged,
                                   mpc_age_s=0.0))
        assert out.source == "fallback" and any(w.startswith("/mpc/cmd refused") for w in out.warnings)
        a = (out.force_n - VEH.damping_n_s_per_m * 20.0) / VEH.mass_kg
        assert p.a_min_mps2 <= a <= p.a_max_mps2
    # the change is given up (indicator off): back in the lane's own law, from an unpoisoned limiter
    out = core.update(AccInput(0.3, 3.0, 1.85, 20.0, 25.0, obj))
    assert out.state is not AccState.LANE_CHANGE
    j = jerk_limit_mps3(20.0, p.jerk_low_speed_mps3, p.jerk_high_speed_mps3) * DT
    assert abs(out.a_des_mps2) <= 0.1 + 4 * j + 1e-9


def test_emergency_braking_below_ttc_threshold():
    core = AccCore(build(AccParams, {}), VEH, DT)
    decels = []
    for k in range(40):   # a stopped car 20 m ahead at 20 m/s: TTC 1 s
        out = core.update(AccInput(k * DT, 0.0, 1.85, 20.0, 25.0, objects((1, 24.8, 1.85, 0.0))))
        decels.append(out.a_des_mps2)
    assert out.emergency and min(decels) < -3.5
    assert min(decels) >= -8.0


def test_lead_selection_on_hand_built_scenes():
    obj = objects((1, 60.0, 1.85, 20.0), (2, 30.0, 1.85, 18.0), (3, 10.0, 5.55, 25.0), (4, -20.0, 1.85, 30.0))
    lead = select_lead(obj, 0.0, 4.8, 0, 3.7)
    assert lead.id == 2 and lead.gap_m == pytest.approx(30.0 - 4.8)
    assert select_lead(obj, 0.0, 4.8, 1, 3.7).id == 3
    assert select_lead(objects((4, -20.0, 1.85, 30.0)), 0.0, 4.8, 0, 3.7) is None


def test_limits_as_pure_functions():
    assert jerk_limit_mps3(25.0, 5.0, 2.5) == 2.5 and jerk_limit_mps3(3.0, 5.0, 2.5) == 5.0
    assert jerk_limit_mps3(12.5, 5.0, 2.5) == pytest.approx(3.75)
    assert accel_to_force(VEH, 1.0, 20.0) == pytest.approx(1569.0 + 25.0 * 20.0)


def test_eq_2_2_1_as_written_overshoots_which_is_why_we_weight_the_setpoint():
    """D3: PI on the error, u = Kp e + Ki int(e), on the integrating plant v' = u has a
    closed-loop zero and overshoots a speed step; the I-P form with the same poles does not."""
    w, dt = 0.5, 0.01
    kp, ki = 2 * w, w * w

    def run(form):
        v, integ, vmax = 10.0, 0.0, 0.0
        for _ in range(int(30 / dt)):
            e = 25.0 - v
            integ += e * dt
            u = (kp * e + ki * integ) if form == "pi" else (ki * integ - kp * (v - 10.0))
            v += u * dt
            vmax = max(vmax, v)
        return vmax
    assert run("pi") > 25.0 + 0.5        # the textbook form overshoots by more than 0.5 m/s
    assert run("ip") <= 25.0 + 1e-6


@pytest.mark.parametrize("y_m, lanes", [(1.85, [0]), (5.55, [1]), (3.7, [0, 1]), (4.5, [0, 1]), (4.65, [1]),
                                        (0.5, [0]), (7.2, [1])])
def test_covered_lanes_are_the_lanes_under_the_body(y_m, lanes):
    from lc_acc.core import covered_lanes
    # 1.8 m wide on 3.7 m lanes: the body [y - 0.9, y + 0.9] crosses the line at 3.7 for y in (2.8, 4.6)
    assert list(covered_lanes(y_m, 1.8, 3.7, 2)) == lanes


def test_a_vehicle_ahead_in_a_lane_the_body_still_covers_is_the_lead():
    """D34: back from an aborted change the ego's centre is over lane 1 (y = 4.2) but its body
    covers lane 0, where vehicle a is 30 m ahead: a stays the lead, so FOLLOW does not end in
    E2 ("no lead") and a cruise towards the set speed at a.  Centred in lane 1 it is no lead."""
    core = AccCore(build(AccParams, {}), VEH, DT)
    obj = objects((1, 40.0, 1.85, 20.0))
    core.fsm.state = AccState.FOLLOW
    out = core.update(AccInput(0.0, 0.0, 4.2, 20.0, 30.0, obj))
    assert out.lead is not None and out.lead.id == 1 and out.state is AccState.FOLLOW
    out = core.update(AccInput(0.05, 1.0, 5.55, 20.0, 30.0, obj))
    assert out.lead is None and out.event == "E2"


# -- a plant that is not the model (issue 17 item 2) ----------------------------------------------
def _mismatched(km, kb, observer_s, case, seconds):
    """AccCore on a point mass with km x the modelled mass and kb x the modelled drag, 10 ms substeps.
    ``case`` "cruise": 20 -> 30 m/s set speed, then 15 m/s at 20 s; "follow": a 20 m/s lead 40 m ahead.
    Returns the acceleration the ego showed per tick, its speed, and the final time gap."""
    from lc_common.contract import SENSING_DTYPE
    core = AccCore(build(AccParams, {"resistance_observer_s": observer_s}), VEH, DT)
    m_t, b_t = km * VEH.mass_kg, kb * VEH.damping_n_s_per_m
    x, v, xl = 0.0, 20.0, 40.0
    shown, speeds = [], []
    for k in range(int(seconds / DT)):
        t = k * DT
        rows = np.zeros(1 if case == "follow" else 0, dtype=SENSING_DTYPE)
        if case == "follow":
            rows[0] = (1, xl, 1.85, 20.0, 0.0, 4.8, 1.8)
        out = core.update(AccInput(t, x, 1.85, v, 30.0 if case == "follow" or t < 20 else 15.0, rows))
        shown.append((out.force_n - b_t * v) / m_t)
        speeds.append(v)
        for _ in range(5):
            a = (out.force_n - b_t * v) / m_t
            x, v, xl = x + v * 0.01, v + a * 0.01, xl + 20.0 * 0.01
    return np.array(shown), np.array(speeds), (xl - x - 4.8) / v


PLANTS = [(km, kb) for km in (0.8, 1.0, 1.2) for kb in (0.0, 1.0, 2.0)]


@pytest.mark.parametrize("km, kb", PLANTS)
def test_on_a_mismatched_plant_the_ego_shows_the_bounds_and_the_time_gap(km, kb):
    """With the resistance observer (run_stack turns it on): on plants with 0, 1x and 2x the modelled drag and
    +-20 % mass the acceleration the ego shows stays in [-3.5, 2.0] m/s^2, the jerk within the ISO 15622 bound
    (times m_model/m_true for a lighter car: the force it is given accelerates it more), and the following
    gap is the selected 1.5 s (the observer is the integral action: without it 1.44 s on 0 drag, 1.56 s on 2x)."""
    from lc_acc.controllers import jerk_limit_mps3
    for case, seconds in (("cruise", 40.0), ("follow", 60.0)):
        a, v, gap = _mismatched(km, kb, 0.3, case, seconds)
        assert -3.5 - 1e-3 <= a.min() and a.max() <= 2.0 + 1e-3, (case, a.min(), a.max())
        jerk = np.abs(np.diff(a)) / DT
        bound = np.array([jerk_limit_mps3(s, 5.0, 2.5) for s in v[1:]]) * max(1.0, 1.0 / km)
        assert np.all(jerk <= bound * 1.02 + 0.02), (case, (jerk - bound).max())
        if case == "follow":
            assert gap == pytest.approx(1.5, abs=2e-3)


@pytest.mark.parametrize("kb, gap_off", [(0.0, 1.44), (2.0, 1.56)])
def test_without_the_observer_a_drag_mismatch_leaves_a_time_gap_error(kb, gap_off):
    """The issue's finding (1.43-1.45 s on a plant that applies F/m), reproduced: the CTG law alone has no
    integral action against a force it does not know."""
    assert _mismatched(1.0, kb, 0.0, "follow", 60.0)[2] == pytest.approx(gap_off, abs=0.01)


def test_the_observer_keeps_a_platoon_string_stable_on_a_mismatched_plant():
    from lc_sim.platoon import simulate_platoon
    r = simulate_platoon(n=8, h_s=1.5, acc={"resistance_observer_s": 0.3},
                         plant={"damping_n_s_per_m": 50.0, "mass_kg": 1.2 * VEH.mass_kg})
    # from the lead's braking at 5 s on (before it each follower's observer converges on its own plant: 0.19 m
    # spacing error for each, not amplified either)
    peaks = np.abs(r["delta"][100:]).max(axis=0)
    assert peaks[0] > 0.1 and np.all(np.diff(peaks) <= 1e-6), peaks
    assert np.abs(r["delta"][:100]).max() < 0.25
    assert r["gap"].min() > 10.0


def _cut_in(p, state_lc, seconds=6.0, mpc_accel=0.5):
    """A car cuts in 15 m ahead of the ego (25 m/s) at 20 m/s: a 0.6 s time gap, closing at 5 m/s (TTC 3 s,
    so lc_acc's emergency TTC does not fire).  ``state_lc``: the ego is in a lane change whose lc_mpc keeps
    asking for ``mpc_accel`` (its gap constraint is soft: issue 17 item 4); else the ACC's own law drives.
    Returns per tick (time gap, acceleration applied, source)."""
    core = AccCore(p, VEH, DT, RoadParams(lanes=3))
    x, v, xl, vl = 0.0, 25.0, 15.0 + 4.8, 20.0
    if state_lc:     # already in the change (the indicator's edge a tick before, the car not yet in the lane)
        core.update(AccInput(-2 * DT, x - 2 * v * DT, 1.85, v, 30.0, objects()))
        core.update(AccInput(-DT, x - v * DT, 1.85, v, 30.0, objects(), left=True,
                             mpc_force_n=accel_to_force(VEH, mpc_accel, v), mpc_age_s=0.0))
    gaps, accs, sources = [], [], []
    for k in range(int(seconds / DT)):
        y_lead = 5.55 if state_lc else 1.85     # into the target lane / into the ego's lane
        out = core.update(AccInput(k * DT, x, 1.85 + (1.0 if state_lc else 0.0), v, 30.0,
                                   objects((7, xl, y_lead, vl)), left=state_lc,
                                   mpc_force_n=accel_to_force(VEH, mpc_accel, v) if state_lc else None,
                                   mpc_age_s=0.0))
        s = rk4_step(VEH, "point_mass", np.array([x, 0.0, 0.0, v, 0.0, 0.0]), out.force_n, 0.0, DT)
        accs.append((s[V] - v) / DT)
        x, v, xl = s[X], s[V], xl + vl * DT
        gaps.append((xl - x - 4.8) / v)
        sources.append(out.source)
    return np.array(gaps), np.array(accs), sources


@pytest.mark.parametrize("state_lc", [True, False], ids=["mpc_in_a_change", "own_law"])
def test_the_time_gap_floor_keeps_0_5_s_where_physics_allows(state_lc):
    """Issue 17 item 4 (D40): a car entering the ego's path 0.6 s ahead, 5 m/s slower.  Without the floor the
    time gap fell below 0.5 s: lc_mpc's soft constraint (here: a command that keeps accelerating) or the
    ACC's comfort-bounded approach law, with TTC (3 s) never below the emergency 1.5 s.  With it the time gap
    stays above 0.5 s (eq. 2.2.7 at h = 0.5: delta' = -lambda delta, from delta < 0), braking beyond the
    comfort bound where needed, never beyond the emergency bound."""
    p = build(AccParams, {})
    gaps, accs, sources = _cut_in(p, state_lc)
    assert gaps.min() >= 0.5 - 0.01 and "floor" in sources
    assert accs.min() >= p.emergency_a_min_mps2 - 1e-6
    off, _, _ = _cut_in(build(AccParams, {"floor_time_gap_s": 0.0}), state_lc)
    assert off.min() < 0.45                     # what it was: the floor is what keeps it


def test_the_floor_is_eq_2_2_7_at_its_time_gap_and_binds_only_near_it():
    p = build(AccParams, {})
    core = AccCore(p, VEH, DT)
    # far (3 s) and closing at 5 m/s: eq. 2.2.7 at h = 0.5 s, lambda 1 is +116 m/s^2: the ACC's law drives
    out = core.update(AccInput(0.0, 0.0, 1.85, 25.0, 30.0, objects((1, 75.0 + 4.8, 1.85, 20.0))))
    assert out.source != "floor"
    gap, v, vl = 13.0, 25.0, 20.0                                       # 0.52 s, closing at 5 m/s
    core = AccCore(p, VEH, DT)
    out = core.update(AccInput(0.0, 0.0, 1.85, v, 30.0, objects((1, gap + 4.8, 1.85, vl))))
    expect = -(1 / 0.5) * ((v - vl) + 1.0 * (0.5 * v - gap))           # eq. 2.2.7, delta = h v - g
    assert out.source == "floor" and expect < p.a_min_mps2
    # from a = 0 the braking builds up at floor_jerk_mps3 (an emergency brake's), down to the emergency bound
    assert out.a_des_mps2 == pytest.approx(max(expect, -p.floor_jerk_mps3 * DT))
    # already below the floor (0.48 s: a driver who changed into a short gap): opened within the comfort bounds
    core = AccCore(p, VEH, DT)
    accs = [core.update(AccInput(k * DT, 0.0, 1.85, v, 30.0, objects((1, 12.0 + 4.8, 1.85, vl)))).a_des_mps2
            for k in range(40)]
    j = jerk_limit_mps3(v, p.jerk_low_speed_mps3, p.jerk_high_speed_mps3) * DT
    assert min(accs) == pytest.approx(p.a_min_mps2) and np.abs(np.diff([0.0] + accs)).max() <= j + 1e-9


def test_the_mpc_never_takes_the_ego_above_the_set_speed():
    """Issue 17 item 4 / D39 (D9 for every controller): lc_mpc asking 2 m/s^2 (a plan that overshoots v_des)
    is bounded by gain (max(v_des, v_Ef) - v): the speed approaches the cap, never above it, and the bound
    adds no jerk beyond gain * a (continuous in v)."""
    p = build(AccParams, {})
    core = AccCore(p, VEH, DT, RoadParams(lanes=3))
    v, x, vs, accs, srcs = 27.0, 0.0, [], [], []
    core.update(AccInput(0.0, x, 1.85, v, 30.0, objects()))
    for k in range(1, 200):
        out = core.update(AccInput(k * DT, x, 1.85 + min(k, 40) * 0.05, v, 30.0, objects(), left=True,
                                   mpc_force_n=accel_to_force(VEH, min(2.0, 0.2 * k), v), mpc_age_s=0.0,
                                   lc_speed_mps=29.0))
        assert out.source in ("mpc", "governor")
        srcs.append(out.source)
        s = rk4_step(VEH, "point_mass", np.array([x, 0.0, 0.0, v, 0.0, 0.0]), out.force_n, 0.0, DT)
        accs.append((s[V] - v) / DT)
        x, v = s[X], s[V]
        vs.append(v)
    assert max(vs) <= 30.0 and max(vs) > 29.9          # the set speed (v_Ef 29 below it): reached, not passed
    jerk = np.abs(np.diff(accs)) / DT                  # the MPC's own ramp: 4 m/s^3; the governor's: gain * a
    gov = np.array([s == "governor" for s in srcs])
    assert gov.sum() > 100 and jerk[gov[1:]].max() <= p.governor_gain_per_s * 2.0 + 0.05
    # E3 (D24): v_Ef above v_des is the cap while the change is advised
    core = AccCore(p, VEH, DT, RoadParams(lanes=3))
    a0 = core.update(AccInput(0.0, 0.0, 1.85, 31.9, 30.0, objects())).a_des_mps2     # above v_des: cruise brakes
    out = core.update(AccInput(DT, 1.5, 1.9, 31.9, 30.0, objects(), left=True,
                               mpc_force_n=accel_to_force(VEH, a0 + 0.4, 31.9), mpc_age_s=0.0, lc_speed_mps=32.0))
    assert a0 < 0 and a0 + 0.4 > 0.1
    assert out.source == "governor" and out.a_des_mps2 == pytest.approx(p.governor_gain_per_s * (32.0 - 31.9))


@pytest.mark.parametrize("follower, source", [(None, "governor"), ((10.0, 31.0), "mpc"), ((60.0, 31.0), "governor")],
                         ids=["none", "closing_within_4s", "far_behind"])
def test_the_governor_never_holds_the_ego_in_front_of_a_faster_follower(follower, source):
    """D39: lc_mpc keeps the ego ahead of the vehicle behind in the target lane (D33); the set-speed cap rises to
    the speed of a faster vehicle closing from behind within 4 s TTC (10 m at 3.1 m/s: 3.2 s), not to one 60 m
    back (19 s)."""
    p = build(AccParams, {})
    core = AccCore(p, VEH, DT, RoadParams(lanes=3))
    v = 27.9
    rows = [] if follower is None else [(5, -(4.8 + follower[0]), 5.55, follower[1])]
    a0 = core.update(AccInput(0.0, 0.0, 1.85, v, 28.0, objects(*rows))).a_des_mps2
    out = core.update(AccInput(DT, 1.4, 1.95, v, 28.0, objects(*rows), left=True,
                               mpc_force_n=accel_to_force(VEH, a0 + 0.4, v), mpc_age_s=0.0))
    assert out.state is AccState.LANE_CHANGE and out.source == source
    if source == "governor":
        assert out.a_des_mps2 == pytest.approx(p.governor_gain_per_s * (28.0 - v))


def test_a_cut_in_is_a_lead_once_its_body_will_be_in_the_lane_within_the_horizon():
    """D43 against the closed form: a 1.8 m wide car centred in lane 1 (y = 5.55 m, its right side 4.65 m) moving
    right at vy covers lane 0 (y < 3.7 m) by 3.7 - (5.55 + vy h - 0.9) m at the horizon h = 1 s: a lead at an
    overlap of 0.3 m or more, i.e. vy <= -1.25 m/s."""
    from lc_acc.core import select_cut_in

    def cut(vy, x=30.0, horizon=1.0):
        o = objects((7, x, 5.55, 20.0))
        o["vy"] = vy
        return select_cut_in(o, 0.0, 4.8, 0, 3.7, horizon, 0.3)
    lead = cut(-1.3)
    assert lead is not None and lead.id == 7 and lead.gap_m == pytest.approx(30.0 - 4.8)
    assert cut(-1.2) is None                       # 0.25 m at the horizon: not yet
    assert cut(0.0) is None and cut(1.5) is None   # keeping its lane, or moving away
    assert cut(-1.3, x=-10.0) is None              # behind the ego: not a lead
    assert cut(-1.3, horizon=0.0) is None          # D43 off: the thesis's lead only
    o = objects((8, 30.0, 4.3, 20.0))              # its body already 0.3 m over the line (4.3 - 0.9 = 3.4)
    assert select_cut_in(o, 0.0, 4.8, 0, 3.7, 1.0, 0.3).id == 8


def _floor_loop(margin_s: float, h0_s: float, a_lead_mps2: float, v0: float = 25.0) -> float:
    """The ego's AccCore (FOLLOW, h 1.5 s) 0.5-0.6 s behind a lead that brakes at ``a_lead_mps2`` for 1.5 s;
    both integrated at 10 ms with the command applied as the ego's acceleration.  Returns the least time gap."""
    p, veh, road, dt = AccParams(floor_margin_s=margin_s), VehicleParams(), RoadParams(), 0.05
    core = AccCore(p, veh, dt, road, AccState.FOLLOW)
    y = 0.5 * road.lane_width_m
    xe, ve, xl, vl, least = 0.0, v0, h0_s * v0 + veh.length_m, v0, math.inf
    obj = np.zeros(1, dtype=dtype_of(SENSING_FIELDS))
    for k in range(120):
        obj[0] = (1, xl, y, vl, 0.0, veh.length_m, veh.width_m)
        a = core.update(AccInput(k * dt, xe, y, ve, v0, obj)).a_des_mps2
        for _ in range(5):
            al = a_lead_mps2 if k * dt < 1.5 else 0.0
            xl, vl = xl + vl * 0.01, max(vl + al * 0.01, 0.0)
            xe, ve = xe + ve * 0.01, max(ve + a * 0.01, 0.0)
            least = min(least, (xl - xe - veh.length_m) / ve)
    return least


def test_the_floor_aims_above_the_floor_so_its_braking_build_up_never_takes_the_gap_below_it():
    """Issue 30's class 4: the floor's law at exactly 0.5 s undershot it (the sumo_traffic failures, 0.492-0.4999
    s), because its braking builds up at 25 m/s^3 while the gap closes.  Aimed 0.05 s above the floor, the gap
    stays at 0.5 s or more, however hard the lead brakes (down to the ego's emergency bound)."""
    cases = [(h0, a) for h0 in (0.51, 0.53, 0.56, 0.6) for a in (-3.0, -6.0, -8.0)]
    assert min(_floor_loop(0.05, h0, a) for h0, a in cases) >= 0.5
    assert _floor_loop(0.0, 0.51, -3.0) < 0.495                  # without the margin: under the floor


def test_d49_moving_toward_the_next_lane_its_car_ahead_is_the_floors_before_a_change_is_seen():
    """D49: the ego 0.2 m left of its lane centre, no indicator, b 10 m ahead in the left lane at 25 m/s (0.4 s at
    the ego's 25 m/s).  Moving left at 0.4 m/s (two ticks 0.02 m apart) the floor brakes for b: eq. 2.2.7 at 0.55 s
    wants -(0 + 1.0 * (0.55 * 25 - 10)) / 0.55 = -6.8 m/s^2, beyond the comfort bound, so the limiter builds it up
    at the floor's 25 m/s^3 (not kept to the comfort bound: the ego is making that gap).  At 0.2 m/s, moving right,
    or with drift_vy_mps 0, b is nobody's lead and the ego cruises on."""
    road = RoadParams()
    y0 = 0.5 * road.lane_width_m + 0.2
    b = objects((2, 10.0 + 4.8, 1.5 * road.lane_width_m, 25.0))

    def second_tick(vy, p=AccParams()):
        core = AccCore(p, VEH, DT, road)
        core.update(AccInput(0.0, 0.0, y0, 25.0, 25.0, b))
        return core.update(AccInput(DT, 25.0 * DT, y0 + vy * DT, 25.0, 25.0, b))
    out = second_tick(0.4)
    assert out.source == "floor" and out.state is AccState.CRUISE       # no change seen: still CRUISE
    assert out.a_des_mps2 == pytest.approx(-25.0 * DT, abs=1e-9)        # the floor's build-up, from 0
    for vy, p in ((0.2, AccParams()), (-0.4, AccParams()), (0.4, AccParams(drift_vy_mps=0.0))):
        out = second_tick(vy, p)
        assert out.source == "cruise" and out.a_des_mps2 >= 0.0, (vy, p.drift_vy_mps)
