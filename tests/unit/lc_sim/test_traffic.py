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


def _acc_world(following: bool):
    from lc_common.vehicle import VehicleParams
    from lc_sim import scenario as scn
    from lc_sim.world import World
    doc = {"name": "t", "duration_s": 30.0, "road": {"lanes": 2, "lane_width_m": 3.7},
           "ego": {"lane": 1, "x_m": 0.0, "v_mps": 25.0, "set_speed_mps": 25.0},
           "vehicles": [{"lane": 0, "x_m": 100.0, "v_mps": 20.0},
                        {"lane": 0, "x_m": 40.0, "v_mps": 25.0,
                         "acc": {"time_gap_s": 1.5, "set_speed_mps": 25.0, "following": following}}]}
    return World(scn.parse(doc, "t.yaml"), VehicleParams(), "point_mass", 0)


def test_an_acc_driven_vehicle_settles_at_its_time_gap_behind_a_slower_one():
    """Vehicle 2 (ACC, h = 1.5 s) closes on vehicle 1 at 20 m/s: after 30 s its gap is
    h v = 30 m (eq. 2.2.4) and its speed the lead's; it never accelerates beyond the ISO bound."""
    w = _acc_world(False)
    while not w.done:
        w.step(0.0)
    tr = w.traffic
    gap = tr.x[-1, 0] - tr.x[-1, 1] - 4.8
    assert abs(tr.v[-1, 1] - 20.0) < 0.05 and abs(gap - 1.5 * tr.v[-1, 1]) < 0.3
    assert tr.a[:, 1].max() <= 2.0 + 1e-6 and tr.a[:, 1].min() >= -3.5 - 1e-6
    assert w.collision is None


def test_an_acc_driven_vehicle_starts_in_follow_only_when_told():
    from lc_acc.fsm import AccState
    assert _acc_world(True).traffic.cores[1].fsm.state is AccState.FOLLOW
    assert _acc_world(False).traffic.cores[1].fsm.state is AccState.CRUISE


def test_an_acc_vehicle_cannot_also_have_a_constant_acceleration():
    from lc_sim import scenario as scn
    doc = {"name": "t", "duration_s": 3.0, "road": {"lanes": 2, "lane_width_m": 3.7},
           "ego": {"lane": 1, "x_m": 0.0, "v_mps": 25.0, "set_speed_mps": 25.0},
           "vehicles": [{"lane": 0, "x_m": 40.0, "v_mps": 25.0, "accel_mps2": 1.0,
                         "acc": {"time_gap_s": 1.5, "set_speed_mps": 25.0}}]}
    with pytest.raises(scn.ScenarioError) as e:
        scn.parse(doc, "t.yaml")
    assert e.value.key == "vehicles[0].acc"


def test_an_acc_vehicle_with_a_speed_profile_speeds_up_as_its_driver_sets_and_brakes_for_the_car_ahead():
    """accelerating_b_reactive's b (issue 30): the profile 25 -> 31 m/s over 1-4 s is its ACC's set speed.  Alone
    in its lane it reaches 31 m/s (at the ACC's own rate, at most 2 m/s^2); with a 20 m/s car 120 m ahead it
    ends following that car at its time gap (eq. 2.2.4: h v = 1.2 * 20 = 24 m) instead of running into it."""
    from lc_common.vehicle import VehicleParams
    from lc_sim import scenario as scn
    from lc_sim.world import World

    def world(ahead):
        b = {"lane": 0, "x_m": 40.0, "v_mps": 25.0, "speed_profile": [[1.0, 25.0], [4.0, 31.0]],
             "acc": {"time_gap_s": 1.2, "set_speed_mps": 25.0}}
        doc = {"name": "t", "duration_s": 40.0, "road": {"lanes": 2, "lane_width_m": 3.7},
               "ego": {"lane": 1, "x_m": 0.0, "v_mps": 25.0, "set_speed_mps": 25.0},
               "vehicles": ([{"lane": 0, "x_m": 160.0, "v_mps": 20.0}] if ahead else []) + [b]}
        w = World(scn.parse(doc, "t.yaml"), VehicleParams(), "point_mass", 0)
        while not w.done:
            w.step(0.0)
        return w
    tr = world(False).traffic
    assert abs(tr.v[-1, 0] - 31.0) < 0.1 and tr.v[100, 0] < 25.1        # still 25 m/s at 1 s: the profile's knot
    assert tr.a[:, 0].max() <= 2.0 + 1e-6
    w = world(True)
    tr = w.traffic
    gap = tr.x[-1, 0] - tr.x[-1, 1] - 4.8
    assert abs(tr.v[-1, 1] - 20.0) < 0.05 and abs(gap - 1.2 * 20.0) < 0.3 and w.collision is None


def test_a_cutter_with_a_gap_rule_waits_until_the_vehicle_behind_in_the_target_lane_is_far_enough():
    """Issue 30: a cutter that moves over only when its own gap rule allows (time gap 1 s behind it, the follower
    not braking harder than 3 m/s^2).  The ego at 30 m/s in lane 0 and the cutter at 20 m/s in lane 1, its centre
    20 m ahead, due to move at 0.5 s: the ego is 15 m behind (less than 1 s), then alongside, so the cutter moves
    only once the ego is past it: |x_ego - x_cut| >= 4.8 m, at 2.48 s without drag (later with eq. 2.1.1's
    drag, the ego unpowered).  With the ego 200 m behind it goes at 0.5 s (dv^2 / 2 gap = 0.26 m/s^2); without the rule at 0.5 s."""
    from lc_common.vehicle import VehicleParams
    from lc_sim import scenario as scn
    from lc_sim.world import World

    def world(x_ego, rule=True):
        cut = {"lane": 1, "x_m": 20.0, "v_mps": 20.0, "to_lane": 0, "lane_change_at_s": 0.5}
        if rule:
            cut["gap_rule"] = {"time_gap_s": 1.0, "decel_mps2": 3.0}
        doc = {"name": "t", "duration_s": 6.0, "road": {"lanes": 2, "lane_width_m": 3.7},
               "ego": {"lane": 0, "x_m": x_ego, "v_mps": 30.0, "set_speed_mps": 30.0}, "vehicles": [cut]}
        w = World(scn.parse(doc, "t.yaml"), VehicleParams(), "point_mass", 0)
        while not w.done:
            w.step(0.0)
        return w
    import math
    from scipy.optimize import brentq
    veh = VehicleParams()
    tau = veh.mass_kg / veh.damping_n_s_per_m                  # no force: v = 30 exp(-t / tau) (eq. 2.1.1)
    t_past = brentq(lambda t: 30.0 * tau * (1 - math.exp(-t / tau)) - (20.0 + 20.0 * t) - 4.8, 0.5, 6.0)
    w = world(0.0)
    start = w.traffic.started[1]
    assert 2.48 < t_past and abs(start - t_past) <= 0.011       # the first 10 ms step once the ego is past
    k = int(round(start / 0.01))
    assert (w.traffic.y[:k, 0] == 1.5 * 3.7).all() and w.traffic.y[-1, 0] < 1.5 * 3.7   # kept its lane, then moved
    assert w.collision is None
    assert world(-200.0).traffic.started[1] == 0.5
    assert world(0.0, rule=False).traffic.started == {} and world(0.0, rule=False).traffic.y[60, 0] < 1.5 * 3.7


def test_an_acc_driven_cutter_moves_over_as_scripted_and_brakes_for_the_ego_it_merged_behind():
    """Issue 30 (cut_ins_reactive): a gap-ruled cutter with ``acc`` keeps the scripted lateral move and lets its
    ACC keep the speed.  The ego brakes at about 2 m/s^2 from 30 m/s; the cutter, 15 m behind in lane 1 at
    26 m/s, looks only behind it (nobody in lane 0), so it moves over at 2 s.  Scripted, it never brakes and
    strikes the ego from behind (the gap 10.2 + 4 t - t^2 closes near t = 6 s); ACC-driven, the same lateral path
    brakes it behind the ego, at a positive gap throughout."""
    from lc_common.vehicle import VehicleParams
    from lc_sim import scenario as scn
    from lc_sim.world import World

    veh = VehicleParams()
    force = -2.0 * veh.mass_kg / veh.transmission_c

    def world(acc):
        cut = {"lane": 1, "x_m": -15.0, "v_mps": 26.0, "to_lane": 0, "lane_change_at_s": 2.0, "lane_change_s": 3.0,
               "gap_rule": {"time_gap_s": 1.0, "decel_mps2": 3.0}}
        if acc:
            cut["acc"] = {"time_gap_s": 1.5, "set_speed_mps": 26.0}
        doc = {"name": "t", "duration_s": 10.0, "road": {"lanes": 2, "lane_width_m": 3.7},
               "ego": {"lane": 0, "x_m": 0.0, "v_mps": 30.0, "set_speed_mps": 30.0}, "vehicles": [cut]}
        w, gaps = World(scn.parse(doc, "t.yaml"), VehicleParams(), "point_mass", 0), []
        while not w.done:
            w.step(force)
            gaps.append(w.s[0] - w.traffic.x[w.k, 0] - 4.8)
        return w, np.array(gaps)
    scripted, _ = world(False)
    assert scripted.collision is not None and scripted.collision.b == 1 and 5.0 < scripted.collision.t_s < 7.0
    w, gaps = world(True)
    assert w.collision is None and gaps.min() > 1.0
    assert w.traffic.started == scripted.traffic.started == {1: 2.0}
    k = scripted.k
    np.testing.assert_array_equal(w.traffic.y[:k, 0], scripted.traffic.y[:k, 0])    # the same lateral move
    assert w.traffic.y[-1, 0] == 0.5 * 3.7                                           # in lane 0 at the end
    assert w.traffic.v[-1, 0] < w.s[3] + 2.0 and w.traffic.a[:, 0].min() < -1.5       # it braked for the ego (26 -> 9 m/s)


def test_acc_with_a_lane_change_is_accepted_and_acc_with_a_constant_acceleration_refused():
    from lc_sim import scenario as scn
    doc = {"name": "t", "duration_s": 5.0, "road": {"lanes": 2, "lane_width_m": 3.7},
           "ego": {"lane": 0, "x_m": 0.0, "v_mps": 25.0, "set_speed_mps": 25.0},
           "vehicles": [{"lane": 1, "x_m": 30.0, "v_mps": 22.0, "to_lane": 0, "acc": {"time_gap_s": 1.5,
                                                                                       "set_speed_mps": 22.0}}]}
    sc = scn.parse(doc, "t.yaml")
    assert sc.vehicles[0].to_lane == 0 and sc.vehicles[0].acc_time_gap_s == 1.5
    doc["vehicles"][0]["accel_mps2"] = -1.0
    with pytest.raises(scn.ScenarioError, match=r"vehicles\[0\]\.acc.*no accel_mps2"):
        scn.parse(doc, "t.yaml")
