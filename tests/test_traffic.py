"""Traffic motion: piecewise-linear speed profiles and constant accelerations, exact."""
import numpy as np

from lc_sim.scenario import VehicleSpec
from lc_sim.traffic import motion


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
