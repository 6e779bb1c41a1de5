"""lc_common.rules: the closed forms of UN R79 5.6.4.8.3 and R171 6.2.3-6.2.4 (../shared/standards.md)."""
import math

import numpy as np
import pytest

from lc_common import rules


def test_s_rear_is_r79s_formula_with_its_constants():
    # issue 29's thesis_event3: b 28.0 m/s, ego 25.3 m/s -> 27.6 m (dv t_B + dv^2 / 2a + v t_G)
    assert rules.s_rear_m(28.0, 25.3) == pytest.approx(2.7 * 0.4 + 2.7 ** 2 / 6.0 + 25.3)
    assert round(rules.s_rear_m(28.0, 25.3), 1) == 27.6
    # a rear vehicle that is not faster leaves the time-gap term: v_ego * 1.0 s
    assert rules.s_rear_m(20.0, 25.0) == pytest.approx(25.0)
    assert rules.s_rear_m(25.0, 25.0) == pytest.approx(25.0)
    # continuous at dv = 0 and growing with dv
    assert rules.s_rear_m(25.0 + 1e-9, 25.0) == pytest.approx(25.0)
    assert rules.s_rear_m(31.0, 25.0) > rules.s_rear_m(30.0, 25.0)


def test_the_rear_vehicles_needed_deceleration_after_its_reaction():
    # 20 m behind, 5 m/s faster: it covers dv t_B = 2 m of the gap while reacting, then needs dv^2 / (2 * 18 m)
    assert rules.rear_decel_needed_mps2(20.0, 30.0, 25.0) == pytest.approx(25.0 / 36.0)
    assert rules.rear_decel_needed_mps2(20.0, 25.0, 25.0) == 0.0       # not faster: nothing to brake for
    assert rules.rear_decel_needed_mps2(1.9, 30.0, 25.0) == math.inf   # reaches the ego while reacting
    # S_rear is the gap at which R79's 3 m/s^2 still leaves the 1 s time gap: the need there is below 3
    gap = rules.s_rear_m(30.0, 25.0)
    assert rules.rear_decel_needed_mps2(gap, 30.0, 25.0) < rules.R79_A_MPS2


def test_the_moving_average_keeps_a_ramp_and_a_constant_and_halves_at_a_step():
    t = np.arange(0.0, 4.0 + 1e-9, 0.01)
    assert np.allclose(rules.moving_average(np.full_like(t, 2.5), t), 2.5)
    ramp = rules.moving_average(3.0 * t, t)
    inner = (t > 0.3) & (t < 3.7)
    assert np.allclose(ramp[inner], 3.0 * t[inner], atol=0.016)   # a centred window of 50 samples: half a step off
    step = rules.moving_average(np.where(t >= 2.0, 1.0, 0.0), t)
    k = int(np.argmin(np.abs(t - 2.0)))
    assert step[k] == pytest.approx(0.5, abs=0.03)
    assert step[k - 30] == 0.0 and step[k + 30] == 1.0            # beyond the half window it is untouched


def test_the_annex_8_filter_passes_the_manoeuvre_and_stops_the_noise():
    t = np.arange(0.0, 20.0, 0.01)
    assert np.allclose(rules.lateral_accel_filtered(np.full_like(t, 1.2), t), 1.2, atol=1e-6)    # DC gain 1
    slow = 1.0 * np.sin(2 * np.pi * 0.05 * t)                    # a tenth of the cut-off: passes
    fast = 1.0 * np.sin(2 * np.pi * 5.0 * t)                     # ten times the cut-off: 4th order twice, < 1e-6
    mid = slice(500, 1500)
    assert np.max(np.abs(rules.lateral_accel_filtered(slow, t)[mid] - slow[mid])) < 0.01
    assert np.max(np.abs(rules.lateral_accel_filtered(fast, t)[mid])) < 1e-3
    # the jerk of a ramp of the acceleration (2 m/s^3) is 2 everywhere inside
    j = rules.lateral_jerk(2.0 * t, t)
    assert np.allclose(j[100:-100], 2.0)


def _least_time_gap(gap_m: float, v: float, v_lead: float, b: float, dt: float = 1e-4) -> float:
    """The least time gap of an ego braking at b (down to the lead's speed) behind a lead of constant speed,
    by stepping the kinematics (not the closed form)."""
    least = gap_m / v
    while v > v_lead:
        v_next = max(v - b * dt, v_lead)
        gap_m -= 0.5 * (v + v_next) * dt - v_lead * dt
        v = v_next
        least = min(least, gap_m / v)
    return least


@pytest.mark.parametrize("gap, v, v_lead", [(71.7, 25.6, 14.3), (45.0, 30.0, 22.0), (120.0, 32.0, 14.0)])
def test_the_braking_need_keeps_exactly_the_time_gap_against_a_constant_speed_lead(gap, v, v_lead):
    h = rules.ADVISED_TIME_GAP_S
    b = rules.brake_need_mps2(gap, v, v_lead, h)
    assert 0.0 < b < 10.0
    # braking at the need the least time gap touches h; a little less braking undershoots it
    assert _least_time_gap(gap, v, v_lead, b) == pytest.approx(h, abs=2e-3)
    assert _least_time_gap(gap, v, v_lead, 0.95 * b) < h - 5e-3
    assert _least_time_gap(gap, v, v_lead, 1.05 * b) > h


def test_the_braking_need_at_its_edges():
    # D51's example (random_2lane run 913 at its advice): 71.7 m, 25.6 -> 14.3 m/s: 1.0 m/s^2 keeps 0.6 s
    assert rules.brake_need_mps2(71.7, 25.6, 14.3, 0.6) == pytest.approx(1.014, abs=1e-3)
    # ... and run 648: 28.7 m at 29.6 -> 21.3 m/s needs 2.2, beyond R171's 2 m/s^2
    assert rules.brake_need_mps2(28.7, 29.6, 21.3, 0.6) == pytest.approx(2.219, abs=1e-3)
    assert rules.brake_need_mps2(10.0, 20.0, 20.0, 0.6) == 0.0              # not closing
    assert rules.brake_need_mps2(10.0, 20.0, 21.0, 0.6) == 0.0
    assert rules.brake_need_mps2(10.0, 20.0, 19.0, 0.6) == math.inf         # already within 0.6 s, closing
    # h = 0: the plain stopping-distance form dv^2 / (2 gap); small h tends to it
    assert rules.brake_need_mps2(50.0, 30.0, 20.0, 0.0) == pytest.approx(1.0)
    assert rules.brake_need_mps2(50.0, 30.0, 20.0, 1e-6) == pytest.approx(1.0, rel=1e-4)


def test_the_array_form_of_rsss_lateral_distance_is_the_scalar_one_bit_for_bit():
    """lc_maneuver's RSS check evaluates the lateral safe distance over a whole plan at once: every element, on
    both sides of the u + rho a_lat = 0 branch, is exactly the scalar formula's."""
    from lc_common import rules
    u = np.concatenate([np.linspace(-3.0, 3.0, 601), [-0.1, -0.1000000001, 0.0, 1e-12]])
    for p1, p2, u2 in ((rules.RSS_HIGHWAY_EGO, rules.RSS_HIGHWAY_OTHER, 0.0),
                       (rules.RSS_HIGHWAY_OTHER, rules.RSS_HIGHWAY_EGO, 0.7)):
        arr = rules.rss_lat_safe_array_m(u, u2, p1, p2)
        assert arr.tolist() == [rules.rss_lat_safe_m(float(x), u2, p1, p2) for x in u]
