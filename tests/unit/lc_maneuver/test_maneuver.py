"""lc_maneuver core (thesis ch. 3): events E1-E13 table, totality and safety properties,
sides, advice hysteresis."""
import math

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from lc_common.params import build
from lc_maneuver.advice import ERROR, OK, WARN, AdviceFilter
from lc_common.road import RoadParams
from lc_maneuver.fsm import Car, Decision, ManeuverCore, ManeuverParams, Situation, State
from lc_maneuver.indicators import tiv_s, ttc_possibility, tiv_possibility, ttc_s

P = build(ManeuverParams, {})
CORE = ManeuverCore(P)
A = Car(40.0, 18.0, y_m=1.85, id=1)
L = 4.8


def sit(xb, vb, vE=20.0, vdes=25.0, side=1, a=A):
    b = Car(xb, vb, y_m=5.55 if side > 0 else -1.85, id=2)
    pair = (b, None) if xb >= 0 else (None, b)
    return Situation(0.0, 1.85, vE, vdes, a, left=pair if side > 0 else (None, None),
                     right=pair if side < 0 else (None, None))


# event -> (situation, expected state); initial conditions satisfy the event's inequality
EVENTS = {
    "E1": (sit(30, 28), State.S1_NORMAL_LC),                 # va < vdes < vb, b ahead
    "E2": (sit(1, 28), State.S2_WAIT),                       # ... b alongside
    "E3": (sit(-25, 26.5, vE=23.0), State.S3_ACCEL_LEAD_B),  # ... b behind, TTC > 1, TIV > 0.5, vb - vdes < vT
    "E4": (sit(-8, 28), State.S2_WAIT),                      # ... otherwise (behind, too close)
    "E5": (sit(30, 22), State.S4_ACCEL_FOLLOW_B),            # va < vE < vb < vdes, b ahead
    "E6": (sit(1, 22), State.S2_WAIT),                       # ... alongside
    "E7": (sit(-40, 21), State.S5_ACCEL_LEAD_B_VDES),        # ... behind with TTC, TIV
    "E8": (sit(-6, 23), State.S2_WAIT),                      # ... otherwise
    "E9": (sit(30, 15), State.S2_WAIT),                      # vb < va < vdes, b ahead
    "E10": (sit(-30, 15), State.S1_NORMAL_LC),               # ... b behind
    "E11": (sit(40, 19, vE=22), State.S6_DECEL_FOLLOW_B),    # va < vb < vE < vdes, b ahead
    "E12": (sit(1, 19, vE=22), State.S2_WAIT),               # ... alongside
    "E13": (sit(-30, 19, vE=22), State.S7_ACCEL_LEAD_B_DSTAR),  # ... behind
}


def end_gaps(s: Situation, d: Decision, b: Car):
    """Independent of the core: gaps at the start and after T (constant speeds, ego on the plan)."""
    half = 0.5 * (L + b.length_m)
    rel0 = b.x_m - s.x_m
    rel1 = (b.x_m + b.v_mps * d.T) - (s.x_m + d.d)
    out = []
    for rel, v_ego in ((rel0, s.v_mps), (rel1, d.v_ef)):
        if rel > 0:
            gap = rel - half
            out.append((gap, ttc_s(gap, v_ego, b.v_mps), tiv_s(gap, v_ego)))
        else:
            gap = -rel - half
            out.append((gap, ttc_s(gap, b.v_mps, v_ego), tiv_s(gap, b.v_mps)))
    return out


@pytest.mark.parametrize("name", list(EVENTS))
def test_each_event_gives_its_state(name):
    s, expected = EVENTS[name]
    d = CORE.decide(s)
    assert d.event == name and d.state is expected, d.reason
    if d.advised:
        b = s.left[0] or s.left[1]
        for gap, ttc, tiv in end_gaps(s, d, b):
            assert gap > 0 and ttc > P.ttc_min_s and tiv > P.tiv_min_s
        # the thesis's inequality for the state holds (eq. 3.3.3, 3.3.6-3.3.8; D23, D27)
        di = abs(b.x_m) - L
        if d.state in (State.S3_ACCEL_LEAD_B, State.S5_ACCEL_LEAD_B_VDES, State.S7_ACCEL_LEAD_B_DSTAR):
            assert d.d > b.v_mps * d.T + 0.5 * b.v_mps - di
        if d.state in (State.S4_ACCEL_FOLLOW_B, State.S6_DECEL_FOLLOW_B):
            assert d.d < b.v_mps * d.T - 0.5 * b.v_mps + di
        assert d.v_ef == pytest.approx({State.S3_ACCEL_LEAD_B: b.v_mps, State.S4_ACCEL_FOLLOW_B: b.v_mps,
                                        State.S5_ACCEL_LEAD_B_VDES: 25.0, State.S6_DECEL_FOLLOW_B: b.v_mps,
                                        State.S7_ACCEL_LEAD_B_DSTAR: 25.0, State.S1_NORMAL_LC: s.v_mps}[d.state])


def test_e3_refuses_when_b_is_too_fast_above_the_set_speed():
    d = CORE.decide(sit(-25, 25.0 + P.v_t_mps + 0.5, vE=24.0))
    assert d.state is State.S2_WAIT and d.event == "E4"


def test_module_gate_e15_and_no_need():
    assert CORE.decide(sit(30, 28, a=Car(200.0, 18.0))).state is State.S8_CRUISE   # e_i > d_max
    assert CORE.decide(sit(30, 28, a=Car(40.0, 26.0))).state is State.S8_CRUISE    # a not slower than v_des
    assert CORE.decide(sit(30, 28, a=None)).state is State.S8_CRUISE
    free = Situation(0.0, 1.85, 20.0, 25.0, A)                                      # nobody in the next lane
    d = CORE.decide(free)
    assert d.state is State.S1_NORMAL_LC and d.side == 1


def test_right_change_mirrors_the_left():
    for name in ("E1", "E3", "E5", "E7", "E11", "E13", "E2", "E4"):
        s, expected = EVENTS[name]
        b = s.left[0] or s.left[1]
        mb = Car(b.x_m, b.v_mps, y_m=1.85, id=2)
        # ego in lane 1 of a 2-lane road: only the right change exists
        ms = Situation(0.0, 5.55, s.v_mps, s.v_des_mps, Car(40.0, 18.0, y_m=5.55),
                       right=(mb, None) if b.x_m >= 0 else (None, mb))
        d = CORE.decide(ms)
        assert d.state is expected and d.side == -1, name


def test_left_is_preferred_when_both_are_open():
    three = ManeuverCore(build(ManeuverParams, {}), RoadParams(lanes=3))
    s = Situation(0.0, 5.55, 20.0, 25.0, Car(40.0, 18.0, y_m=5.55))
    assert three.decide(s).side == 1
    blocked_left = Situation(0.0, 5.55, 20.0, 25.0, Car(40.0, 18.0, y_m=5.55),
                             left=(Car(1.0, 22.0, y_m=9.25), None))
    d = three.decide(blocked_left)
    assert d.side == -1 and d.advised


def test_bad_input_gives_a_defined_state():
    assert CORE.decide(Situation(0.0, 1.85, math.nan, 25.0, A)).state is State.S2_WAIT
    assert CORE.decide(sit(math.nan, 20.0)).state is State.S2_WAIT
    assert CORE.decide(sit(30, -3.0)).reason.startswith("vehicle b")


def test_possibility_curves():
    assert ttc_possibility(0.5) == 1.0 and ttc_possibility(10.0) == 0.0 and ttc_possibility(20.0) == 0.0
    assert 0.0 < ttc_possibility(3.0) < ttc_possibility(1.4) < 1.0
    assert tiv_possibility(0.4) == 1.0 and tiv_possibility(3.0) == 0.0


speeds = st.floats(0.0, 40.0, allow_nan=False)
xs = st.floats(-150.0, 150.0, allow_nan=False)
maybe_car = st.one_of(st.none(), st.tuples(xs, speeds))


def _car(t, y):
    return None if t is None else Car(t[0], t[1], y_m=y)


@settings(max_examples=600, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(vE=speeds, vdes=st.floats(5.0, 40.0),
       a=st.one_of(st.none(), st.tuples(st.floats(6.0, 120.0), speeds), st.tuples(st.floats(6.0, 60.0), st.floats(0.0, 0.95))),
       la=maybe_car, lb=maybe_car, equal=st.booleans())
def test_totality_and_safety_of_every_advice(vE, vdes, a, la, lb, equal):
    """Exactly one state for any input; and whenever a change is advised, the start and end
    gaps to every vehicle in the target lane keep TTC > 1 s and TIV > 0.5 s."""
    if equal and la is not None:
        la = (la[0], vE)                          # speeds equal to each other
    ahead = _car(la, 5.55) if la is not None and la[0] >= 0 else None
    behind = _car(lb, 5.55) if lb is not None and lb[0] < 0 else None
    if a is not None and a[1] < 1.0:              # a as a fraction of v_des: the module is active
        a = (a[0], a[1] * vdes)
    s = Situation(0.0, 1.85, vE, vdes, _car(a, 1.85), left=(ahead, behind))
    d = CORE.decide(s)
    assert isinstance(d.state, State)
    if d.advised:
        assert d.T > 0 and d.d > 0 and d.v_ef > 0
        for b in (ahead, behind):
            if b is None:
                continue
            for gap, ttc, tiv in end_gaps(s, d, b):
                assert gap > 0 and ttc > P.ttc_min_s and tiv > P.tiv_min_s, (s, d)


def test_advice_hysteresis_and_error_when_signalling_into_an_unsafe_gap():
    f = AdviceFilter(on_s=0.3, off_s=0.3)
    go = Decision(State.S1_NORMAL_LC, "E1", 1)
    wait = Decision(State.S2_WAIT, "E2", 1)
    levels = [f.update(k * 0.05, go if k % 2 == 0 and k < 20 else (go if k < 20 else wait), 0, None)
              for k in range(40)]
    assert levels[:6] == [WARN] * 6 and levels[6] == OK          # advised after 0.3 s
    assert levels[19] == OK and levels[20:26] == [OK] * 6 and levels[26] == WARN   # withdrawn after 0.3 s
    flicker = AdviceFilter(on_s=0.3, off_s=0.3)
    seq = [flicker.update(k * 0.05, go if k % 2 else wait, 0, None) for k in range(40)]
    assert set(seq) == {WARN}                                    # a flickering decision is never advised
    assert f.update(3.0, wait, 1, wait) == ERROR                 # signalling left into an unsafe gap


# -- the neighbours' predicted motion over the change (issue 18) -------------------------------------------
def test_predict_is_the_thesis_constant_speed_or_the_tracked_constant_acceleration():
    const = ManeuverCore(build(ManeuverParams, {"prediction": "constant_speed"}))
    b = Car(-30.0, 24.0, y_m=5.55, id=2, a_mps2=1.0, var_x=0.25, var_vx=0.04)
    assert const.predict(b, 4.0) == (96.0, 24.0, 0.0)                       # section 3.3: v_b T
    moved, v, sigma = CORE.predict(b, 4.0)                                   # tracked is shipped
    assert (moved, v) == pytest.approx((24.0 * 4 + 0.5 * 16, 28.0)) and sigma == pytest.approx(math.sqrt(0.89))
    braking = Car(30.0, 10.0, y_m=5.55, id=3, a_mps2=-5.0)                  # a_pred_max 4: stops after 2.5 s
    assert CORE.predict(braking, 4.0) == pytest.approx((10.0 * 2.5 - 0.5 * 4.0 * 2.5 ** 2, 0.0, 0.0))


def test_the_d_window_keeps_the_end_gaps_to_the_predicted_neighbours():
    """Eq. 3.3.2 / 3.3.5 with b's predicted motion: behind, d >= moved + k sigma - d_i + need + margin; ahead,
    d <= d_i + moved - k sigma - need - margin; with constant speed exactly the thesis's v_b T."""
    s = Situation(0.0, 1.85, 20.0, 25.0, A)
    behind = Car(-30.0, 24.0, y_m=5.55, id=2, a_mps2=1.0, var_x=0.25, var_vx=0.04)
    ahead = Car(60.0, 22.0, y_m=5.55, id=3, a_mps2=-1.0, var_x=0.25, var_vx=0.04)
    T, v_ef = 4.0, 24.0
    gap_b, gap_a = 30.0 - L, 60.0 - L
    for core in (ManeuverCore(build(ManeuverParams, {"prediction": "constant_speed"})), CORE):
        lo, hi = core._window(s, [behind, ahead], v_ef, T)
        mb, vb, sb = core.predict(behind, T)
        ma, va, sa = core.predict(ahead, T)
        mb, vb = max(mb, 24.0 * T), max(vb, 24.0)             # the worse of the prediction and constant speed
        ma, va = min(ma, 22.0 * T), min(va, 22.0)
        need_b = max(P.tiv_min_s * vb, P.ttc_min_s * max(vb - v_ef, 0.0))
        need_a = max(P.tiv_min_s * v_ef, P.ttc_min_s * max(v_ef - va, 0.0))
        assert lo == pytest.approx(mb + P.sigma_k * sb - gap_b + need_b + P.margin_m)
        assert hi == pytest.approx(gap_a + ma - P.sigma_k * sa - need_a - P.margin_m)
    const_lo, _ = ManeuverCore(build(ManeuverParams, {"prediction": "constant_speed"}))._window(s, [behind], v_ef, T)
    assert const_lo == pytest.approx(24.0 * T - gap_b + max(0.5 * 24.0, 0.0) + P.margin_m)


def test_a_neighbour_that_accelerates_behind_closes_the_window_the_constant_speed_thesis_would_open():
    """b 20 m behind in the left lane at 21 m/s (E7: lead b at v_des) is accelerating at 2 m/s^2.  At constant
    speed the thesis advises S5, and with b's real motion that change ends at a TIV of 0.33 s (< 0.5 s); tracked,
    the window closes: wait."""
    b = Car(-20.0, 21.0, y_m=5.55, id=2, a_mps2=2.0, var_x=0.01, var_vx=0.01)
    s = Situation(0.0, 1.85, 20.0, 25.0, A, left=(None, b))
    const = ManeuverCore(build(ManeuverParams, {"prediction": "constant_speed"})).decide(s)
    assert const.state is State.S5_ACCEL_LEAD_B_VDES
    moved, v_b, _ = CORE.predict(b, const.T)
    end_gap = const.d + (20.0 - L) - moved                     # eq. 3.3.2 with b's real (accelerating) motion
    assert end_gap / v_b == pytest.approx(0.33, abs=0.01)
    assert CORE.decide(s).state is State.S2_WAIT
    # at constant speed the two agree
    still = Car(-20.0, 21.0, y_m=5.55, id=2)
    assert CORE.decide(Situation(0.0, 1.85, 20.0, 25.0, A, left=(None, still))).state is State.S5_ACCEL_LEAD_B_VDES


def test_the_tracked_window_is_never_more_optimistic_than_constant_speed():
    """A follower braking at 2 m/s^2 (a SUMO driver reacting for a moment) or a leader accelerating may stop doing
    so: the tracked window takes the worse of that motion and constant speed, so it is never wider than section
    3.3's (here: the same, no covariance)."""
    s = Situation(0.0, 1.85, 20.0, 25.0, A)
    const = ManeuverCore(build(ManeuverParams, {"prediction": "constant_speed"}))
    for b in (Car(-30.0, 24.0, y_m=5.55, id=2, a_mps2=-2.0), Car(60.0, 22.0, y_m=5.55, id=3, a_mps2=2.0)):
        assert CORE._window(s, [b], 24.0, 4.0) == pytest.approx(const._window(s, [b], 24.0, 4.0))
