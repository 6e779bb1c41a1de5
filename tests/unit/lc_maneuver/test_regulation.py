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
        dec = REG.decide(sit, held_side=1)        # advised now: without D53's entry margin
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


# -- D52: the checks predict the ego as the driver and lc_mpc move it ------------------------------------------------
D52_REQ = Request(20.57, 18.05, 3.82, 73.8, W, y0_m=1.85)


def _plan_speed(t):
    from lc_maneuver.regulation import ego_lon
    return ego_lon(D52_REQ, 0.0, np.asarray(t, dtype=float))[1]


def test_d52_the_predicted_reference_is_the_plan_delayed_and_waiting_at_five_per_cent():
    """Closed forms of ego_driven: steering at once at the plan's pace is the plan; begun 1 s late, the reference
    runs the plan to tau_lo (5 % of the quintic, s(tau/T) = 0.05), holds v(tau_lo) for the second of waiting (D30)
    and then is the plan 1 s late; a driver at 0.8x follows v(0.8 (t - 1)) (D35), one at 1.25x runs at
    1.25 v(1.25 (t - 1)) (section 5.2's look-up); past 95 % the clock again, v_f after T."""
    from scipy.optimize import brentq
    from lc_maneuver.regulation import ego_driven
    T = D52_REQ.T_s
    q = lambda u: 10 * u ** 3 - 15 * u ** 4 + 6 * u ** 5
    tau_lo, tau_hi = (T * brentq(lambda u, f=f: q(u) - f, 0.0, 1.0) for f in (0.05, 0.95))
    t = np.arange(0.0, 8.0, 0.05)
    assert ego_driven(D52_REQ, 0.0, t, 0.0, 1.0) == pytest.approx(_plan_speed(t), abs=1e-3)
    v = ego_driven(D52_REQ, 0.0, t, 1.0, 1.0)
    wait = (t > tau_lo + 0.01) & (t < tau_lo + 0.99)
    assert wait.sum() > 15 and v[wait] == pytest.approx(_plan_speed([tau_lo])[0], abs=1e-3)
    late = t > tau_lo + 1.01
    assert v[late] == pytest.approx(_plan_speed(t[late] - 1.0), abs=1e-3)
    for pace in (0.8, 1.25):
        v = ego_driven(D52_REQ, 0.0, t, 1.0, pace)
        follow = (t > 1.0 + tau_lo / pace + 0.01) & (t < 1.0 + tau_hi / pace - 0.01)
        assert follow.sum() > 20
        assert v[follow] == pytest.approx(max(pace, 1.0) * _plan_speed(pace * (t[follow] - 1.0)), abs=1e-3)
        after = t > 1.0 + tau_hi / pace + (T - tau_hi) + 0.01
        assert v[after] == pytest.approx(D52_REQ.vf_mps, abs=1e-9)


@pytest.mark.parametrize("delay,pace", [(0.0, 1.0), (1.0, 1.0), (1.0, 0.8), (0.0, 1.25), (1.0, 1.25)])
def test_d52_the_predicted_reference_is_lc_mpcs_plan_clock(delay, pace):
    """ego_driven against lc_mpc's own PlanClock (pace_min 1, as shipped), fed the driver's lateral position of
    the quintic begun ``delay`` late at ``pace``, every 50 ms tick: the distance the reference moved and the
    integral of ego_driven's speed agree within 0.3 m over the change (the table's interpolation, the clock's
    ticks)."""
    from lc_maneuver.regulation import ego_driven
    from lc_mpc.core import PlanClock, Reference
    from lc_planner.polynomials import lateral
    T = D52_REQ.T_s
    tt = np.linspace(0.0, T, 201)
    ref = Reference.from_arrays(tt, _x_plan(tt), lateral(1.85, W, T, tt, order=0)[0], D52_REQ.vf_mps)
    clock = PlanClock(ref, pace_min=1.0)
    ticks = np.arange(0.0, T / pace + delay + 1.0, 0.05)
    x_ref = np.array([clock.x_ref(clock.tau(float(tk), float(lateral(1.85, W, T, np.array([pace * (tk - delay)]),
                                                                     order=0)[0][0]))) for tk in ticks])
    v = ego_driven(D52_REQ, 0.0, ticks, delay, pace)
    x_model = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * 0.05)])
    err = (x_ref - x_ref[0]) - x_model
    if delay == 0.0 and pace > 1.0:
        # a driver reaching 5 % before the clock reaches tau_lo: the look-up steps the reference forward in one
        # tick (x(tau_lo) - x(t_lo), about 3 m here), which the speeds leave out (the MPC does not jump)
        k = int(np.argmax(np.abs(np.diff(err)) > 1.0))
        assert 2.0 < err[k + 1] - err[k] < 4.0
        err[k + 1:] -= err[k + 1] - err[k]
    assert np.max(np.abs(err)) < 0.3


def _x_plan(t):
    from lc_planner.polynomials import k_terms
    return k_terms(D52_REQ.v0_mps, D52_REQ.vf_mps, D52_REQ.T_s, D52_REQ.d_m, t, order=0)[0][0]


def test_d53_a_change_is_first_advised_two_metres_beyond_the_limit_and_held_to_it():
    """D53: b moved back in 0.1 m steps behind thesis_event3's ego: the first distance at which a change is advised
    (entry) lies entry_margin_m (2 m) of gap beyond the first at which an advised change is kept (held), within
    a step; between the two, held and not held disagree, and the thesis profile has no margin at all."""
    xs = np.arange(-30.0, -160.0, -0.1)
    first = {}
    for held in (0, 1):
        first[held] = next(float(x) for x in xs if REG.decide(event3(float(x)), held_side=held).advised)
    assert first[0] - first[1] == pytest.approx(-REG_P.entry_margin_m, abs=0.11)
    mid = 0.5 * (first[0] + first[1])
    assert REG.decide(event3(mid), held_side=1).advised and not REG.decide(event3(mid)).advised
    assert "+ 2 m to advise (D53)" in REG.decide(event3(mid)).reason
    assert THESIS.decide(event3(mid)).advised == THESIS.decide(event3(mid), held_side=1).advised


def test_d52_a_driver_who_steers_faster_than_the_advised_t_is_covered():
    """D52: the ego following a at its speed, b 18 m/s behind in the left lane.  With the driver's lateral move
    taken as the advised T at 0.8-1.25x only (driver_lc_min/max_s out of the way), a T of 7.6 s is advised with b
    24.25 m back; but the driver steers their own 2.5-7.5 s, whatever T says, and one who takes 2.5 s makes the
    lateral distance unsafe sooner, when RSS still needs more than the gap.  Covering that, the first advice
    comes with b at least 2 m further back (28.5 m when written), and in between the refusal names RSS and the
    pace of a 2.5 s move against the narrow core's T (7.61 / 2.5 = 3.05x)."""
    from lc_common.params import build
    narrow = ManeuverCore(build(ManeuverParams, {"profile": "regulation", "a_lat_max_mps2": 1.5,
                                                 "a_dec_mps2": -2.0, "driver_lc_min_s": 20.0,
                                                 "driver_lc_max_s": 20.0}))

    def sit(x_b):
        return Situation(0.0, 1.85, 21.0, 27.0, Car(50.0, 21.0, y_m=1.85, id=1),
                         left=(None, Car(x_b, 18.0, y_m=5.55, id=2)))

    def first(core):
        return next((float(x), d) for x in np.arange(-10.0, -80.0, -0.25)
                    if (d := core.decide(sit(float(x)), held_side=1)).advised)
    (x_n, d_n), (x_w, _) = first(narrow), first(REG)
    assert d_n.T / 2.5 > 1.25                    # the narrow core's T is one a 2.5 s driver steers faster than 1.25x
    assert x_w <= x_n - 2.0                      # covering that driver needs b further back
    mid = 0.5 * (x_n + x_w)
    assert narrow.decide(sit(mid), held_side=1).advised
    why = REG.decide(sit(mid), held_side=1).reason
    assert "RSS: vehicle 2" in why and f"{d_n.T / 2.5:.2f}x the plan's pace" in why


def _bounds(v_e, v_des, a=None, T=4.0, v_ef=None, delay=0.0, pace=1.0):
    from types import SimpleNamespace
    from lc_maneuver.regulation import ego_bounds
    s = Situation(0.0, 1.85, v_e, v_des, a)
    v_ef = v_e if v_ef is None else v_ef
    req = Request(v_e, v_ef, T, 0.5 * (v_e + v_ef) * T, W, y0_m=1.85)
    t = np.arange(0.0, 8.0, 0.05)
    return t, ego_bounds(REG, s, SimpleNamespace(v_ef=v_ef), req, 0.0, t, delay, pace)


def test_d52_the_ego_is_bounded_by_its_governor_and_the_plans_deceleration():
    """D52, closed forms: an ego at 29.3 m/s with v_des 26.9 on a plan that keeps 29.3 (v_Ef = v0): lc_mpc's
    governor holds it to v_ref = max(v_des, v_Ef) = 29.3 here, but with v_Ef = v_des it comes down on the slow side
    at the plan's 2 m/s^2 to 26.9 and stays at 29.3 on the fast side; positions are the speeds' integral."""
    t, (slow, fast) = _bounds(29.3, 26.9)
    assert slow[1] == pytest.approx(29.3) and fast[1] == pytest.approx(29.3)       # v_ref = v_Ef = v0: the plan
    t, (slow, fast) = _bounds(29.3, 26.9, v_ef=26.9)
    x_s, v_s = slow
    assert np.all(v_s <= np.maximum(26.9, 29.3 - 2.0 * t) + 1e-9)
    assert v_s[t > 1.2] == pytest.approx(26.9)                                     # at its set speed by 1.2 s
    assert fast[1].max() <= 29.3 + 1e-9 and fast[1][5] == pytest.approx(29.3, abs=0.05)
    assert x_s[-1] == pytest.approx(np.trapezoid(v_s, t), rel=1e-9)
    assert np.all(fast[0] >= x_s - 1e-9)


def test_d52_closing_on_a_the_slow_side_may_brake_toward_as_speed_until_the_centre_crosses():
    """D52: the ego at 24.8 m/s closing on a at 14.5 (v_des 22.4): on the slow side it brakes at the plan's
    2 m/s^2 toward a's speed until its centre crosses the line (T/2 after the steering begins), then holds; not
    closing on a (a as fast as the ego) it is only the governor's."""
    a = Car(58.0, 14.5, y_m=1.85, id=1)
    t, (slow, _) = _bounds(24.8, 22.4, a=a, v_ef=22.4, T=4.0, delay=1.0)
    v = slow[1]
    k_c = int(np.searchsorted(t, 1.0 + 2.0))                       # the centre crosses 3.0 s after the check
    assert np.all(v[:k_c] <= 24.8 - 2.0 * t[:k_c] + 1e-9)           # never faster than that braking
    below = (t > 1.25) & (t < 3.0)                                   # where it is under the plan's 22.4-24.8
    assert v[below] == pytest.approx(24.8 - 2.0 * t[below], abs=1e-9)
    assert v[k_c + 1:] == pytest.approx(v[k_c], abs=0.11)
    assert v[k_c] == pytest.approx(24.8 - 2.0 * 3.0, abs=0.11)
    t, (slow, _) = _bounds(24.8, 22.4, a=Car(58.0, 24.8, y_m=1.85, id=1), v_ef=22.4, T=4.0, delay=1.0)
    assert slow[1][-1] == pytest.approx(22.4)
