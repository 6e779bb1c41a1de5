"""The ROS-free world: collisions on true rectangles, the driver's lane change, the sensor."""
import math

import numpy as np
import pytest

from lc_common.vehicle import VehicleParams
from lc_sim import scenario as scn
from hypothesis import given, settings, strategies as st

from lc_sim.world import World, rect_corners, rects_overlap, traffic_overlap

P = VehicleParams()


def _scenario(**over):
    doc = {"name": "w", "duration_s": 30.0, "road": {"lanes": 2, "lane_width_m": 3.7},
           "ego": {"lane": 0, "x_m": 0.0, "v_mps": 20.0, "set_speed_mps": 20.0},
           "vehicles": [], "driver": {"lane_change": "never"}}
    doc.update(over)
    return scn.parse(doc, "w.yaml")


def hold_speed(w):
    return P.damping_n_s_per_m * w.s[3]


def test_rectangles_overlap_with_rotation():
    a = rect_corners(0, 0, 0, 4.0, 2.0)
    assert rects_overlap(a, rect_corners(3.9, 0, 0, 4.0, 2.0))
    assert not rects_overlap(a, rect_corners(4.1, 0, 0, 4.0, 2.0))
    # rotated 45 deg: its corner reaches 2.83 m from its centre along x
    assert not rects_overlap(a, rect_corners(4.6, 0, math.pi / 4, 2.0, 2.0))
    assert rects_overlap(a, rect_corners(3.3, 0, math.pi / 4, 2.0, 2.0))


def test_traffic_footprints_overlap_by_extent_not_by_lane():
    """Two 4.8 x 1.8 m cars over one lane's centre but 2 m apart sideways (SUMO's sublane model, mid-change) do
    not touch; 1.7 m apart sideways and 4.7 m along the road they do; end to end at exactly 4.8 m they touch."""
    L, W = np.full(2, 4.8), np.full(2, 1.8)
    assert traffic_overlap(np.array([0.0, 2.0]), np.array([5.0, 7.0]), L, W) is None
    assert traffic_overlap(np.array([0.0, 4.7]), np.array([5.0, 6.7]), L, W) == (0, 1)
    assert traffic_overlap(np.array([0.0, 4.8]), np.array([5.0, 5.0]), L, W) is None
    assert traffic_overlap(np.array([7.0, 0.0, 3.0]), np.array([1.85, 1.85, 1.85]), np.full(3, 4.8),
                           np.full(3, 1.8)) == (1, 2)            # the sorted neighbours, in the input's indices


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(st.floats(-60, 60), st.floats(0, 11.1), st.floats(3.0, 18.0), st.floats(1.5, 2.6)),
                min_size=0, max_size=12))
def test_traffic_overlap_finds_a_pair_exactly_when_some_pair_overlaps(cars):
    """Against every pair, one by one: the sorted few-offsets search misses no overlap and invents none."""
    x, y, L, W = (np.array([c[i] for c in cars], dtype=float) for i in range(4))
    pairs = {(i, j) for i in range(len(cars)) for j in range(len(cars)) if i != j
             and abs(x[i] - x[j]) < 0.5 * (L[i] + L[j]) and abs(y[i] - y[j]) < 0.5 * (W[i] + W[j])}
    hit = traffic_overlap(x, y, L, W)
    assert (hit is None) == (not pairs)
    if hit is not None:
        assert hit in pairs


def test_rear_end_collision_at_the_closed_form_time():
    """Coasting into a stopped car: contact when the bumper gap is used up."""
    sc = _scenario(vehicles=[{"lane": 0, "x_m": 44.8, "v_mps": 0.0}])
    w = World(sc, P, "point_mass", 0)
    while not w.done:
        w.step(hold_speed(w))
    assert w.collision is not None and (w.collision.a, w.collision.b) == (0, 1)
    assert w.collision.t_s == pytest.approx(40.0 / 20.0, abs=0.011)  # gap 40 m at 20 m/s


def test_no_collision_in_the_other_lane():
    sc = _scenario(vehicles=[{"lane": 1, "x_m": 44.8, "v_mps": 0.0}])
    w = World(sc, P, "bicycle", 0)
    while not w.done:
        w.step(hold_speed(w))
    assert w.collision is None and w.k == w.n_steps


@pytest.mark.parametrize("model", ["point_mass", "bicycle"])
def test_driver_lane_change_settles_in_the_target_lane(model):
    sc = _scenario(driver={"lane_change": "at_time", "at_s": 1.0, "direction": "left", "duration_s": 5.0})
    w = World(sc, P, model, 0)
    ys, left = [], []
    while not w.done:
        w.step(hold_speed(w))
        ys.append(w.s[1])
        left.append(w.drv.left)
    ys = np.array(ys)
    target = sc.lane_center_m(1)
    assert abs(ys[-1] - target) < 0.02
    assert ys.max() - target < 0.2          # no real overshoot at the nominal pace
    assert any(left) and not left[-1]       # indicator on during the change, off after


def test_driver_who_aborts_half_way_returns_to_the_original_lane():
    """abort_at_progress 0.5: the reference reaches half the lateral distance (1.85 m), the
    driver gives up - indicator off at once - and settles back in lane 0; no change counted,
    no second attempt.  The car coasts on past the turning point of the reference (its
    lateral speed is highest at mid-change) but never gets near the target lane's centre."""
    sc = _scenario(driver={"lane_change": "at_time", "at_s": 1.0, "direction": "left", "duration_s": 5.0,
                           "abort_at_progress": 0.5})
    w = World(sc, P, "bicycle", 0)
    ys, left = [], []
    while not w.done:
        w.step(hold_speed(w))
        ys.append(w.s[1])
        left.append(w.drv.left)
    ys, left = np.array(ys), np.array(left)
    k_max = int(np.argmax(ys))
    assert 1.85 + 1.2 < ys.max() < sc.lane_center_m(1) - 1.0   # well into the change, far from its end
    assert abs(ys[-1] - sc.lane_center_m(0)) < 0.02
    assert left.any() and not left[k_max:].any()             # indicator off from the turning point on
    assert w.driver.changes == 0 and w.driver.lane == 0


def test_steer_gain_is_the_drivers_pace():
    """Over-steer (1.2) reaches mid-lane earlier than nominal, under-steer (0.8) later."""
    def t_mid(gain):
        sc = _scenario(driver={"lane_change": "at_time", "at_s": 0.0, "direction": "left", "duration_s": 5.0,
                               "steer_gain": gain, "signal_s": 0.0})
        w = World(sc, P, "bicycle", 0)
        while w.s[1] < 3.7 and not w.done:
            w.step(hold_speed(w))
        return w.t
    t_over, t_nom, t_under = t_mid(1.2), t_mid(1.0), t_mid(0.8)
    assert t_over < t_nom < t_under
    assert t_nom == pytest.approx(2.5, abs=0.4)  # the min-jerk reference crosses mid-lane at T/2


def test_sensor_noise_dropout_range_and_seed():
    veh = [{"lane": 0, "x_m": 30.0 * (i + 1), "v_mps": 20.0} for i in range(8)]
    sc = _scenario(vehicles=veh)
    sens = scn.SensorSpec(noise_pos_m=0.5, noise_vel_mps=0.2, dropout_p=0.3, range_m=150.0)
    w1, w2 = World(sc, P, "bicycle", 42), World(sc, P, "bicycle", 42)
    n_seen, errs = 0, []
    for _ in range(400):
        d1, d2 = w1.detections(sens), w2.detections(sens)
        np.testing.assert_array_equal(d1, d2)           # same seed, same draws
        assert np.all(d1["x"] - w1.s[0] < 150.0 + 3.0)  # range limit (plus noise)
        n_seen += d1.size
        truth = {int(i): x for i, x in zip(w1.traffic.ids, w1.traffic.x[0])}
        errs += [r["x"] - truth[int(r["id"])] for r in d1]
    in_range = 5  # vehicles at 30..150 m
    assert n_seen / (400 * in_range) == pytest.approx(0.7, abs=0.05)
    assert np.std(errs) == pytest.approx(0.5, rel=0.1)
    assert World(sc, P, "bicycle", 43).detections(sens).tobytes() != World(sc, P, "bicycle", 42).detections(sens).tobytes()
