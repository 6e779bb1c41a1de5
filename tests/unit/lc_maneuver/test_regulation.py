"""lc_maneuver's regulation profile (issue 29): an advice only where UN R79's S_rear and R171's bounds hold at
the predicted marking crossing; the thesis profile unchanged (docs/regulation.md)."""
import numpy as np
import pytest

from lc_common.params import ParamError, build
from lc_maneuver.fsm import Car, ManeuverCore, ManeuverParams, Situation, State
from lc_planner.obstacle import Obstacle, Request, plan, trajectory

THESIS = ManeuverCore(build(ManeuverParams, {}))
REG_P = build(ManeuverParams, {"profile": "regulation", "a_lat_max_mps2": 1.5, "a_dec_mps2": -2.0})
REG = ManeuverCore(REG_P)
L, W = 4.8, 3.7


def event3(x_b: float, v_b: float = 28.0) -> Situation:
    """thesis_event3's start: the ego at 25 m/s behind a at 25 m/s (set speed 26), b behind in the left lane."""
    return Situation(0.0, 1.85, 25.0, 26.0, Car(42.3, 25.0, y_m=1.85, id=1),
                     left=(None, Car(x_b, v_b, y_m=5.55, id=2)))


def hand_s_rear(v_rear: float, v_ego: float) -> float:
    dv = max(v_rear - v_ego, 0.0)
    return dv * 0.4 + dv * dv / 6.0 + v_ego * 1.0


def test_thesis_event3_is_advised_by_the_thesis_and_waits_under_r79():
    th = THESIS.decide(event3(-30.0))
    assert th.state is State.S3_ACCEL_LEAD_B and th.advised
    reg = REG.decide(event3(-30.0))
    assert reg.state is State.S2_WAIT and reg.event == "E3"
    assert "R79" in reg.reason and "S_rear" in reg.reason


def test_under_regulation_an_advised_change_keeps_s_rear_at_the_crossing_by_hand():
    """b moved back metre by metre: the first advised change keeps S_rear to b (constant speed, the tracker's
    estimate without acceleration or variance) at both the side's and the centre's crossing of the plan
    lc_planner drives; every closer one was refused for R79 (or, close to the limit, for RSS's distance)."""
    refused = []
    for x_b in np.arange(-30.0, -160.0, -1.0):
        dec = REG.decide(event3(float(x_b)))
        if dec.advised:
            break
        refused.append(dec.reason)
    else:
        pytest.fail("no change advised with b up to 160 m behind")
    assert refused and all("R79" in r or "RSS" in r for r in refused) and "R79" in refused[0]
    req = Request(25.0, dec.v_ef, dec.T, dec.d, W, y0_m=1.85, a_acc_mps2=REG_P.a_acc_mps2,
                  a_dec_mps2=REG_P.a_dec_mps2, n_samples=101)
    pl = plan(req, Obstacle(float(x_b), 28.0, 5.55))
    tr = trajectory(req, pl.a6, np.linspace(0.0, dec.T, 4001))
    for level in (W / 2 - 0.9, W / 2):        # the side (width 1.8) and the centre reach the line
        k = int(np.argmax(np.abs(tr.y[0] - 1.85) >= level))
        gap = tr.x[0][k] - (x_b + 28.0 * tr.t[k]) - L
        assert gap >= hand_s_rear(28.0, tr.x[1][k]) - 0.05
    assert abs(tr.y[2]).max() <= 1.5 + 1e-9      # R171 6.2.3 on the plan


def test_the_regulation_profile_refuses_the_thesiss_bounds():
    with pytest.raises(ParamError, match="a_lat_max_mps2"):
        build(ManeuverParams, {"profile": "regulation"})                       # 0.2 g > 1.5 m/s^2
    with pytest.raises(ParamError, match="a_dec_mps2"):
        build(ManeuverParams, {"profile": "regulation", "a_lat_max_mps2": 1.5})  # 0.3 g > 2 m/s^2
    with pytest.raises(ParamError, match="profile"):
        build(ManeuverParams, {"profile": "r79"})


def test_during_a_change_a_rear_vehicle_inside_s_rear_is_a_reason_to_go_back():
    """b, planned with, now 20.2 m behind and 3 m/s faster: TTC 6.7 s keeps the thesis's change going (D41);
    R79's S_rear of 27.7 m turns it into an abort.  The same b 40 m behind is no reason."""
    close = event3(-25.0)
    assert THESIS.abort_check(close, 1, frozenset({2})) is None
    ab = REG.abort_check(close, 1, frozenset({2}))
    assert ab is not None and "S_rear 27.7" in ab.reason
    assert REG.abort_check(event3(-50.0), 1, frozenset({2})) is None
    # a slower rear vehicle inside v t_G is falling back: no abort for it
    assert REG.abort_check(event3(-25.0, v_b=24.0), 1, frozenset({2})) is None


def test_the_lateral_bounds_of_the_quintic_are_its_closed_forms():
    from lc_maneuver.regulation import lateral_bounds
    # peak 10 sqrt(3) / 3 dy / T^2: 3.7 m in 3 s is 2.37 m/s^2, in 4 s 1.34 m/s^2 (and its jerk 60 dy / T^3 = 3.5)
    assert "lateral acceleration 2.37" in lateral_bounds(3.7, 3.0)
    assert lateral_bounds(3.7, 4.0) == ""
    # 0.25 m in 1 s: 1.44 m/s^2, a jerk peak of 15 m/s^3; its 0.5 s moving average is largest at the middle,
    # 15 * |[tau - 3 tau^2 + 2 tau^3] from 0.25 to 0.75| / 0.5 = 15 * 0.375 = 5.625 > 5
    why = lateral_bounds(0.25, 1.0)
    assert "lateral jerk" in why and float(why.split("jerk ")[1].split(" ")[0]) == pytest.approx(5.625, abs=0.05)
    # 0.2 m in 1 s: a peak of 12 m/s^3 over 5, but its average 4.5 is within the bound
    assert lateral_bounds(0.2, 1.0) == ""


def test_merging_behind_a_slower_car_inside_rsss_distance_is_refused_under_regulation():
    """S4-like: b 22 m ahead in the left lane at 21 m/s, the ego at 23 m/s, a slower a ahead.  Section 3.2's
    end gaps hold (TIV > 0.5 s), so the thesis advises; RSS (highway set) needs about 27 m behind b when the
    ego's move makes the lateral distance unsafe, so the regulation profile waits and says why."""
    from lc_common import rules
    sit = Situation(0.0, 1.85, 23.0, 30.0, Car(45.0, 18.0, y_m=1.85, id=1), left=(Car(26.8, 21.0, y_m=5.55, id=2), None))
    th = THESIS.decide(sit)
    assert th.advised
    reg = REG.decide(sit)
    assert not reg.advised and "RSS" in reg.reason
    need = rules.rss_lon_safe_m(23.0, 21.0, rules.RSS_HIGHWAY_EGO, rules.RSS_HIGHWAY_OTHER)
    assert need == pytest.approx(23 * 0.5 + 0.25 + 24.0 ** 2 / 12 - 21.0 ** 2 / 16)     # RSS's formula by hand


def test_no_change_is_advised_under_regulation_while_the_ego_brakes_beyond_r171s_two_metres_per_second_squared():
    """Issue 30's class 1 under regulation: b far behind (the change is advised at -150 m), but with the ego
    braking at 2.2 m/s^2 for a (its odometry's rate) the change would begin beyond R171 6.2.4.3's 2 m/s^2: it
    waits, saying so.  At 2.05 m/s^2 (within the 0.1 tolerance for the odometry's noise) it is advised, and the
    thesis profile does not look."""
    from dataclasses import replace
    base = event3(-150.0)
    assert REG.decide(base).advised
    dec = REG.decide(replace(base, a_mps2=-2.2))
    assert dec.state is State.S2_WAIT and "R171 6.2.4.3" in dec.reason and "2.2 m/s^2" in dec.reason
    assert REG.decide(replace(base, a_mps2=-2.05)).advised
    assert THESIS.decide(replace(base, a_mps2=-6.0)).advised


def test_d51_no_change_is_advised_under_regulation_where_staying_behind_a_would_need_more_than_r171s_braking():
    """D51: thesis_event3's geometry with b far behind (advised), but a slower and nearer: the change begins
    behind a after the driver's reaction, so if keeping 0.6 s behind a needs more than 1.8 m/s^2 (the closed form
    rules.brake_need_mps2) the regulation profile waits and says why; the thesis profile advises as before."""
    from dataclasses import replace
    from lc_common import rules
    base = event3(-150.0)
    for x_a, v_a in ((40.0, 14.0), (35.0, 15.0), (70.0, 12.0), (42.3, 25.0)):
        sit = replace(base, a=Car(x_a, v_a, y_m=1.85, id=1))
        need = rules.brake_need_mps2(x_a - L, 25.0, v_a, rules.ADVISED_TIME_GAP_S)
        dec = REG.decide(sit)
        if need > rules.ADVISED_BRAKE_MPS2:
            assert dec.state is State.S2_WAIT and "behind vehicle a needs braking" in dec.reason
            assert f"{need:.1f} m/s^2" in dec.reason
            assert THESIS.decide(sit).advised
        else:
            assert dec.advised, dec.reason
    # the cases above span both sides of the bound
    needs = [rules.brake_need_mps2(x - L, 25.0, v, 0.6) for x, v in ((40.0, 14.0), (70.0, 12.0))]
    assert needs[0] > rules.ADVISED_BRAKE_MPS2 >= needs[1]


def test_the_speed_rate_is_the_odometrys_change_over_the_last_quarter_second():
    from lc_maneuver.session import SpeedRate
    r = SpeedRate(0.25)
    assert r.update(0.0, 25.0) == 0.0                          # one sample: no rate
    rates = [r.update(0.05 * k, 25.0 - 2.0 * 0.05 * k) for k in range(1, 21)]
    assert rates == pytest.approx([-2.0] * 20)                  # a constant deceleration, from the second tick
    assert len(r.hist) == 6                                     # 0.25 s of 20 Hz ticks, both ends kept
    assert r.update(1.0 + 0.05, 30.0) == pytest.approx((30.0 - (25.0 - 2.0 * 0.8)) / 0.25)   # one jump: / 0.25 s
    assert r.update(0.5, 25.0) == 0.0                           # time went back: starts again
