"""Traffic motion: piecewise-linear speed profiles, constant accelerations and cut-ins, exact."""
import numpy as np
import pytest

from lc_sim.scenario import VehicleSpec
from lc_sim.traffic import Traffic, lateral, motion


def test_profile_positions_are_the_integral_of_speed():
    spec = VehicleSpec(1, 0, 30.0, 28.0, speed_profile=((0.0, 28.0), (12.0, 28.0), (24.0, 15.0)))
    t = np.array([0.0, 6.0, 12.0, 18.0, 24.0, 30.0])
    x, v, a = motion(spec, t)
    # hand integration: 28*12 = 336; ramp 12->24 average 21.5 -> 258; then 15 m/s
    ramp_half = 28 * 6 - 0.5 * (13 / 12) * 36  # 6 s into the ramp
    np.testing.assert_allclose(x - 30.0, [0, 168, 336, 336 + ramp_half, 336 + 258, 336 + 258 + 90])
    np.testing.assert_allclose(v, [28, 28, 28, 21.5, 15, 15])
    np.testing.assert_allclose(a, [0, 0, -13 / 12, -13 / 12, 0, 0])


def test_profile_without_zero_knot_starts_from_v_mps():
    spec = VehicleSpec(1, 0, 0.0, 10.0, speed_profile=((10.0, 20.0),))
    x, v, _ = motion(spec, np.array([5.0, 10.0]))
    np.testing.assert_allclose(v, [15.0, 20.0])
    np.testing.assert_allclose(x, [62.5, 150.0])


def test_constant_deceleration_stops_and_stays():
    spec = VehicleSpec(1, 0, 0.0, 20.0, accel_mps2=-4.0)
    x, v, a = motion(spec, np.array([2.5, 5.0, 9.0]))
    np.testing.assert_allclose(v, [10.0, 0.0, 0.0])
    np.testing.assert_allclose(x, [37.5, 50.0, 50.0])
    np.testing.assert_allclose(a, [-4.0, 0.0, 0.0])


def test_a_cut_in_follows_the_minimum_jerk_profile():
    """Lane 1 -> 0 from t = 2 s over 4 s: y from 5.55 to 1.85, peak lateral speed
    1.875 dy / T at mid-change, zero lateral speed at both ends; vy the derivative of y."""
    spec = VehicleSpec(1, 1, 50.0, 20.0, to_lane=0, lane_change_at_s=2.0, lane_change_s=4.0)
    t = np.linspace(0.0, 8.0, 8001)
    y, vy = lateral(spec, t, 3.7)
    assert y[t <= 2.0] == pytest.approx(5.55) and y[t >= 6.0] == pytest.approx(1.85)
    assert vy[np.argmin(np.abs(t - 4.0))] == pytest.approx(1.875 * -3.7 / 4.0)
    assert abs(vy[t <= 2.0]).max() == 0.0 and abs(vy[t >= 6.0]).max() < 1e-12
    np.testing.assert_allclose(np.gradient(y, t)[1:-1], vy[1:-1], atol=1e-5)


def test_traffic_lane_is_the_lane_under_the_centre_at_each_step():
    spec = VehicleSpec(1, 1, 50.0, 20.0, to_lane=0, lane_change_at_s=2.0, lane_change_s=4.0)
    tr = Traffic((spec,), 0.01, 800, 3.7)
    k_cross = int(np.argmax(tr.y[:, 0] < 3.7))
    assert 3.9 < k_cross * 0.01 < 4.1                          # the line is crossed at mid-change
    assert (tr.lane[:k_cross, 0] == 1).all() and (tr.lane[k_cross:, 0] == 0).all()
