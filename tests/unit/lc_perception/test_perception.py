"""lc_perception core: Kalman filters (thesis 4.2.1), association, track management,
lanes and roles, prediction with covariance."""
import numpy as np
import pytest

from lc_common.cloud import dtype_of
from lc_common.contract import SENSING_FIELDS
from lc_common.params import build
from lc_perception import kalman as kf
from lc_common.contract import Role
from lc_common.road import RoadParams
from lc_perception.tracker import Tracker, TrackerParams, assign_roles

DT = 0.05
SENS = dtype_of(SENSING_FIELDS)


def dets(rows):
    a = np.zeros(len(rows), dtype=SENS)
    for i, (x, y, vx, vy) in enumerate(rows):
        a[i] = (1000 + i, x, y, vx, vy, 4.8, 1.8)
    return a


def test_covariance_propagation_is_A_P_At_not_At_P_A():
    """D13: eq. 4.2.4 prints A^T P A; the covariance of A X is A P A^T (Monte Carlo)."""
    rng = np.random.default_rng(1)
    A = kf.transition(kf.CV, 0.5)
    P = np.diag([4.0, 1.0, 0.25, 0.09])
    samples = rng.multivariate_normal(np.zeros(4), P, size=200_000) @ A.T
    emp = np.cov(samples.T)
    _, P_ours = kf.predict(np.zeros((1, 4)), P[None], A, np.zeros((4, 4)))
    np.testing.assert_allclose(P_ours[0], emp, rtol=0.02, atol=0.01)
    assert np.abs(A.T @ P @ A - emp).max() > 0.3   # the printed form is measurably wrong


@pytest.mark.parametrize("model, accel", [("cv", 0.0), ("ca", 0.0), ("ca", -2.0)])
def test_filter_converges_and_is_consistent(model, accel):
    """Error shrinks below the sensor noise and the NEES matches its chi-square mean (4 dof)."""
    p = build(TrackerParams, {"motion_model": model, "q_long": 0.5 if model == "ca" else 0.2})
    rng = np.random.default_rng(7)
    runs, nees, errs = 40, [], []
    for _ in range(runs):
        tr = Tracker(p)
        x0, v0 = 50.0, 25.0
        for k in range(200):
            t = k * DT
            x = x0 + v0 * t + 0.5 * accel * t * t
            v = v0 + accel * t
            z = [x + 0.3 * rng.standard_normal(), 5.55 + 0.3 * rng.standard_normal(),
                 v + 0.2 * rng.standard_normal(), 0.2 * rng.standard_normal()]
            tr.step(int(round(t * 1e9)), dets([z]))
        m = tr.m
        e = np.array([x - tr.x[0, m.ix], v - tr.x[0, m.ivx], 5.55 - tr.x[0, m.iy], 0.0 - tr.x[0, m.ivy]])
        idx = [m.ix, m.ivx, m.iy, m.ivy]
        nees.append(e @ np.linalg.inv(tr.P[0][np.ix_(idx, idx)]) @ e)
        errs.append(e)
    errs = np.array(errs)
    assert np.sqrt(np.mean(errs[:, 0] ** 2)) < 0.3 and np.sqrt(np.mean(errs[:, 1] ** 2)) < 0.2
    # 40 runs of a 4-dof chi-square: the mean lies in [2.9, 5.2] with 99 % probability
    assert 2.5 < np.mean(nees) < 5.5, np.mean(nees)


def test_covariance_grows_during_dropout_and_shrinks_after():
    tr = Tracker(build(TrackerParams, {}))
    var = []
    for k in range(120):
        z = dets([(50 + 25 * k * DT, 1.85, 25.0, 0.0)]) if not 40 <= k < 44 else dets([])
        tr.step(int(round(k * DT * 1e9)), z)
        var.append(tr.P[0, tr.m.ix, tr.m.ix])
    assert len(tr.ids) == 1                       # 4 misses < n_delete: the track survived
    assert var[39] < var[40] < var[41] < var[42] < var[43]
    assert var[50] < var[43]


def test_tracks_are_deleted_after_n_misses_and_tentatives_at_once():
    tr = Tracker(build(TrackerParams, {"n_confirm": 3, "n_delete": 5}))
    for k in range(10):
        tr.step(int(k * 5e7), dets([(50 + 1.25 * k, 1.85, 25.0, 0.0)]))
    tr.step(int(10 * 5e7), dets([(500.0, 5.55, 20.0, 0.0)]))   # a clutter point, no target
    assert len(tr.ids) == 2 and tr.confirmed().sum() == 1
    tr.step(int(11 * 5e7), dets([]))
    assert len(tr.ids) == 1                                     # the tentative one is gone
    for k in range(12, 16):
        tr.step(int(k * 5e7), dets([]))
    assert len(tr.ids) == 0                                     # 5 consecutive misses


def test_association_survives_two_crossing_targets_in_adjacent_lanes():
    """A faster car overtakes a slower one in the next lane; detections come shuffled
    with meaningless ids: each track must stay on its own car."""
    rng = np.random.default_rng(3)
    tr = Tracker(build(TrackerParams, {}))
    owner = {}
    for k in range(300):
        t = k * DT
        cars = [(0.0 + 30.0 * t, 1.85, 30.0), (40.0 + 22.0 * t, 5.55, 22.0)]  # cross at t = 5 s
        rows = [(x + 0.3 * rng.standard_normal(), y + 0.3 * rng.standard_normal(),
                 v + 0.2 * rng.standard_normal(), 0.2 * rng.standard_normal()) for x, y, v in cars]
        order = rng.permutation(2)
        tr.step(int(round(t * 1e9)), dets([rows[i] for i in order]))
        objs = tr.objects()
        for o in objs:
            car = 0 if abs(o["y"] - 1.85) < abs(o["y"] - 5.55) else 1
            owner.setdefault(int(o["id"]), set()).add(car)
    assert len(owner) == 2 and all(len(c) == 1 for c in owner.values())


def test_lane_assignment_has_hysteresis():
    tr = Tracker(build(TrackerParams, {"lane_hysteresis_m": 0.3}))
    lanes = []
    for k, y in enumerate([1.85] * 5 + [3.8, 3.9, 3.95, 4.1, 4.2] + [3.5, 3.3]):
        tr.step(int(k * 5e7), dets([(50.0 + k, y, 20.0, 0.0)]))
        lanes.append(int(tr.lane[0]))
    # the estimate lags the measurements a little; once past 3.7 + 0.3 m it switches to lane 1,
    # and coming back it stays in lane 1 until it is 0.3 m into lane 0
    assert lanes[:5] == [0] * 5 and lanes[-1] == 1 and 1 in lanes and lanes.index(1) >= 7


def test_roles_on_a_hand_built_scene():
    #           a        left ahead  left behind  right ahead  further ahead in ego lane  behind in ego lane
    x = np.array([40.0, 10.0, -15.0, 60.0, 90.0, -30.0, 25.0])
    lane = np.array([1, 2, 2, 0, 1, 1, 2])
    roles = assign_roles(x, lane, ego_x=0.0, ego_lane=1)
    assert roles.tolist() == [Role.A, Role.LEFT_AHEAD, Role.LEFT_BEHIND, Role.RIGHT_AHEAD, Role.NONE,
                              Role.NONE, Role.NONE]


def test_a_car_merging_from_the_lane_beyond_is_a_b_candidate():
    """D45 on three lanes (w = 3.7 m, horizon 3 s, 0.2 m/s), the ego in lane 0 at x = 0: a car in lane 2 at
    y = 8.5 m, 10 m ahead, moving right at 0.8 m/s is over the 7.4 m line in 1.4 s: it is the left lane's
    nearest ahead, in front of a lane-1 car 30 m ahead.  Drifting at 0.1 m/s (noise), moving away, or 0.5 m/s
    from its lane's centre (9.25 - 1.5 = 7.75 m > 7.4 m in 3 s) it is not; nor for vehicle a (by the centre)."""
    road = RoadParams(lanes=3)
    x = np.array([10.0, 30.0, 50.0])
    lane = np.array([2, 1, 0])
    for vy0, y0, left_ahead in ((-0.8, 8.5, 0), (-0.1, 8.5, 1), (0.8, 8.5, 1), (-0.5, 9.25, 1)):
        roles = assign_roles(x, lane, 0.0, 0, np.array([y0, 5.55, 1.85]), np.array([vy0, 0.0, 0.0]), road)
        assert roles[left_ahead] == Role.LEFT_AHEAD and roles[2] == Role.A, (vy0, y0)
        assert (roles == Role.LEFT_AHEAD).sum() == 1
    # from the right: the ego in lane 2, a lane-0 car moving left over the 3.7 m line; behind the ego too
    roles = assign_roles(np.array([-12.0]), np.array([0]), 0.0, 2, np.array([3.0]), np.array([0.4]), road)
    assert roles.tolist() == [Role.RIGHT_BEHIND]
    # two lanes: nothing lies beyond (the thesis's road), and merge_horizon_s 0 turns it off
    assert assign_roles(np.array([10.0]), np.array([1]), 0.0, 1, np.array([5.0]), np.array([-2.0]),
                        RoadParams(lanes=2)).tolist() == [Role.A]
    assert assign_roles(np.array([10.0]), np.array([2]), 0.0, 0, np.array([7.6]), np.array([-2.0]),
                        RoadParams(lanes=3, merge_horizon_s=0.0)).tolist() == [Role.NONE]


def test_prediction_with_covariance_over_the_lane_change_horizon():
    m = kf.CA
    x = np.array([20.0, 25.0, -1.0, 5.55, 0.0])
    P = np.diag([0.09, 0.04, 0.5, 0.09, 0.04])
    t, mean, cov = kf.predict_horizon(x, P, m, horizon_s=3.6, dt=0.1, q_long=0.5, q_lat=0.05)
    assert t[-1] == pytest.approx(3.6) and len(t) == 37
    # the mean is the constant-acceleration motion
    np.testing.assert_allclose(mean[:, m.ix], 20 + 25 * t - 0.5 * t * t, atol=1e-9)
    # the position standard deviation grows monotonically, and at least as fast as the
    # acceleration uncertainty alone: 0.5 * sigma_a * t^2
    sd = np.sqrt(cov[:, m.ix, m.ix])
    assert np.all(np.diff(sd) > 0)
    assert sd[-1] >= 0.5 * np.sqrt(0.5) * 3.6 ** 2
