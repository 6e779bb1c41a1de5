"""The per-tick sessions of the nodes, without ROS: what each node decides in one tick, on the
contract's samples.  The headless engine runs these same objects."""
from __future__ import annotations

import math

import numpy as np
import pytest

from lc_common import contract as c
from lc_common.params import build
from lc_common.road import RoadParams
from lc_common.vehicle import VehicleParams
from lc_maneuver.fsm import ManeuverParams
from lc_maneuver.session import COMMIT_TABLE, CommitEvent, CommitMachine, Commitment, ManeuverSession
from lc_planner.obstacle import Request as PlanRequest, trajectory
from lc_planner.session import PlannerParams, PlannerSession

ROAD, VEH = RoadParams(), VehicleParams()
TICK_NS = 50_000_000
W = ROAD.lane_width_m


# -- the commitment machine: state x event --------------------------------------------------
F, C, H = Commitment.FREE, Commitment.COMMITTED, Commitment.HELD_OVER
E = CommitEvent
#: every state x every event, written from the rule (module docstring of lc_maneuver.session):
#: a change the system advised is held from its start to its end; an indicator still on after the
#: end is not a new intention until it is released.
EXPECTED = {
    (F, E.STARTED): C, (F, E.ENDED_SIGNALLING): H, (F, E.ENDED): F, (F, E.INDICATOR_OFF): F, (F, E.TICK): F,
    (C, E.STARTED): C, (C, E.ENDED_SIGNALLING): H, (C, E.ENDED): F, (C, E.INDICATOR_OFF): C, (C, E.TICK): C,
    (H, E.STARTED): C, (H, E.ENDED_SIGNALLING): H, (H, E.ENDED): F, (H, E.INDICATOR_OFF): F, (H, E.TICK): H,
}


@pytest.mark.parametrize("state, event", sorted(EXPECTED, key=lambda k: (k[0].value, k[1].value)))
def test_commitment_state_x_event(state, event):
    m = CommitMachine()
    m.state = state
    assert m.update(event, 1.0) is EXPECTED[(state, event)]
    moved = EXPECTED[(state, event)] is not state
    assert m.log == ([(1.0, event.value, EXPECTED[(state, event)].value)] if moved else [])


def test_the_table_covers_every_state():
    assert set(COMMIT_TABLE) == set(Commitment) and len(EXPECTED) == len(Commitment) * len(CommitEvent)


# -- lc_maneuver's session over a driven change ---------------------------------------------
def objects(t_ns, rows):
    """/perception/objects rows (x, y, vx, role)."""
    a = np.zeros(len(rows), dtype=c.PERCEPTION_DTYPE)
    for i, (x, y, vx, role) in enumerate(rows):
        a[i] = (i + 1, x, y, vx, 0.0, 0.0, 4.8, 1.8, int(y // W), 0.1, 0.1, 0.01, 0.01, int(role))
    return c.ObjectList(t_ns, a)


def maneuver(rows_of, y_of, left_of, n):
    s = ManeuverSession(build(ManeuverParams, {}), ROAD, VEH, 0.3, 0.3)
    out = []
    for k in range(n):
        t_ns = k * TICK_NS
        y, left = y_of(k), left_of(k)
        out.append(s.step(t_ns, objects(t_ns, rows_of(k, y)), c.Odom(t_ns, 20.0 * k * 0.05, y, 0.0, 20.0),
                          c.DriverInput(t_ns, 0.0, 25.0, left, False)))
    return s, out


def test_an_advised_change_is_committed_from_its_start_and_released_held_over():
    # a slower car 40 m ahead in lane 0, lane 1 empty: a change to the left is advised
    def rows(k, y):
        role = c.Role.A if y < W else c.Role.RIGHT_AHEAD
        return [(40.0 + 18.0 * k * 0.05, 1.85, 18.0, role)]

    def y_of(k):           # the driver starts at tick 12 and is in lane 1 from tick 40
        return 1.85 if k < 12 else min(1.85 + (k - 12) * (W / 28), 5.55)

    s, out = maneuver(rows, y_of, lambda k: 12 <= k < 50, 60)
    phases = [o.request.phase for o in out]
    assert phases[11] is c.Phase.ADVISE and out[11].advice.level is c.AdviceLevel.OK and out[11].advice.side == 1
    assert phases[12] is c.Phase.START and out[12].request.side == 1
    end = next(k for k in range(13, 60) if abs(y_of(k) - 5.55) < ROAD.lc_lateral_tol_m)
    assert all(p is c.Phase.HOLD for p in phases[13:end])
    assert all(o.advice.level is c.AdviceLevel.OK and o.state is out[12].state for o in out[12:end])
    # after the end the indicator is still on (ticks end..49): held over, never ERROR, then free
    assert [e for _, e, _ in s.commit.log] == ["started", "ended_signalling", "indicator_off"]
    assert all(o.advice.level is not c.AdviceLevel.ERROR for o in out[end:50])
    assert s.commit.state is Commitment.FREE and phases[end] is c.Phase.NONE


def test_signalling_into_an_unsafe_gap_is_an_error_and_commits_nothing():
    def rows(k, y):        # a car alongside in the left lane
        return [(40.0 + 18.0 * k * 0.05, 1.85, 18.0, c.Role.A), (20.0 * k * 0.05 - 1.0, 5.55, 20.0, c.Role.LEFT_BEHIND)]
    s, out = maneuver(rows, lambda k: 1.85, lambda k: k >= 5, 20)
    assert all(o.advice.level is c.AdviceLevel.ERROR for o in out[5:])
    assert all(o.request.phase is not c.Phase.START for o in out) and s.commit.state is Commitment.FREE


def test_missing_inputs_give_a_defined_wait_and_no_plan():
    s = ManeuverSession(build(ManeuverParams, {}), ROAD, VEH, 0.3, 0.3)
    out = s.step(0, None, c.Odom(0, 0.0, 1.85, 0.0, 20.0), c.DriverInput(0, 0.0, 25.0, False, False))
    assert out.state is c.ManeuverState.S2_WAIT and "objects" in out.advice.reason
    assert out.request.phase is c.Phase.NONE and out.advice.level is c.AdviceLevel.WARN


# -- lc_planner's session ----------------------------------------------------------------
def request(t_ns, phase):
    return c.Request(t_ns, phase, 1, 25.0, 26.0, 4.0, 102.0, -1)


def test_planner_plans_holds_the_start_plan_and_refuses_a_hold_without_one():
    s = PlannerSession(build(PlannerParams, {}), ROAD, VEH)
    odom = c.Odom(0, 100.0, 1.85, 0.0, 25.0)
    assert len(s.step(0, request(0, c.Phase.NONE), odom, None).trajectory) == 0
    miss = s.step(1, request(1, c.Phase.HOLD), odom, None)
    assert len(miss.trajectory) == 0 and miss.diags[0].key == "no_plan"
    start = s.step(2, request(2, c.Phase.START), odom, None).trajectory
    assert len(start) == 51 and start.x[0] == 100.0 and start.y[0] == 1.85
    assert start.x[-1] == pytest.approx(100.0 + 102.0) and start.y[-1] == pytest.approx(1.85 + W)
    assert start.vx[0] == pytest.approx(25.0) and start.vx[-1] == pytest.approx(26.0)
    later = c.Odom(3, 180.0, 4.0, 0.0, 27.0)    # the ego has moved: the held plan does not
    held = s.step(3, request(3, c.Phase.HOLD), later, None).trajectory
    assert held.t_ns == 3 and np.array_equal(held.x, start.x) and np.array_equal(held.y, start.y)
    none = s.step(4, None, odom, None)
    assert len(none.trajectory) == 0 and none.diags[0].key == "no_plan"


# -- lc_mpc's session: the life of one change ------------------------------------------------
def plan_sample(t_ns, x0):
    req = PlanRequest(25.0, 28.0, 3.576, 101.0, W, y0_m=1.85)
    tr = trajectory(req, 0.0, np.linspace(0.0, req.T_s, 51))
    return c.Trajectory(t_ns, tr.t, x0 + tr.x[0], tr.y[0], tr.x[1], tr.y[1], tr.x[2], tr.y[2])


def mpc_session():
    from lc_mpc.core import LookupParams, MpcParams, SettleParams
    from lc_mpc.session import MpcSession
    return MpcSession(build(MpcParams, {"jerk_max_mps3": 5.0}), VEH, ROAD, LookupParams(), SettleParams())


def test_mpc_starts_bumpless_on_the_indicator_and_lets_go_on_an_abort():
    s = mpc_session()
    drv = lambda t, left: c.DriverInput(t, 0.0, 25.0, left, False)       # noqa: E731
    assert s.step(0, c.Odom(0, 0.0, 1.85, 0.0, 25.0), None, drv(0, False), c.Trajectory.empty(0)).force_n is None
    first = s.step(TICK_NS, c.Odom(TICK_NS, 1.25, 1.85, 0.0, 25.0), None, drv(TICK_NS, True),
                   plan_sample(TICK_NS, 1.25))
    # bumpless: from the force applied now (a = 0 between the two ticks: the drag b v), one move at most
    applied = VEH.damping_n_s_per_m * 25.0
    step = s.mpc.p.df_max_n          # eq. 5.2.1's move bound (with the shipped jerk bound: m * 5 m/s^3 * dT)
    assert first.force_n is not None and abs(first.force_n - applied) <= step + 1e-6
    assert first.reference.tau_s == pytest.approx(0.0, abs=0.06) and len(first.predicted_x_m) == s.p.np_steps
    t2 = 2 * TICK_NS
    assert s.step(t2, c.Odom(t2, 2.5, 2.0, 0.0, 25.0), None, drv(t2, True), plan_sample(t2, 2.5)).force_n is not None
    t3 = 3 * TICK_NS      # the indicator goes off before the lane line: the change is over
    off = s.step(t3, c.Odom(t3, 3.75, 2.0, 0.0, 25.0), None, drv(t3, False), plan_sample(t3, 3.75))
    assert off.force_n is None and s.changes[-1]["how"] == "abort" and s.track is None


def test_mpc_starting_while_the_acc_brakes_beyond_its_bound_is_feasible_from_the_state():
    """Issue 17 item 6: lc_acc braking at -3.3 m/s^2 (beyond lc_mpc's -2.94) when the change began made the QP
    infeasible (the first move could not reach a >= -2.94 within m * 5 m/s^3 * dT = 392 N): 36 failures, a
    held force for 1.8 s.  Now the first move starts from the nearest force that can."""
    s = mpc_session()
    drv = lambda t, left: c.DriverInput(t, 0.0, 25.0, left, False)       # noqa: E731
    s.step(0, c.Odom(0, 0.0, 1.85, 0.0, 25.0), None, drv(0, False), c.Trajectory.empty(0))
    v1 = 25.0 - 3.3 * 0.05                                               # measured: -3.3 m/s^2 over the tick
    first = s.step(TICK_NS, c.Odom(TICK_NS, 1.25, 1.85, 0.0, v1), None, drv(TICK_NS, True), plan_sample(TICK_NS, 1.25))
    assert s.solves == {"ok": 1, "failed": 0} and first.force_n is not None
    a_first = (first.force_n - VEH.damping_n_s_per_m * v1) / VEH.mass_kg
    assert -2.94 - 1e-9 <= a_first <= -2.94 + 5.0 * 0.05 + 1e-9


def test_a_failed_mpc_solve_gives_no_command_never_a_held_force(monkeypatch):
    """Issue 17 item 6: the fallback on a failed solve was the previous plan's next move (a held force); now
    there is no command that tick (lc_acc's law drives) and the next solve starts from the force applied."""
    from lc_mpc.core import MpcResult
    s = mpc_session()
    drv = lambda t, left: c.DriverInput(t, 0.0, 25.0, left, False)       # noqa: E731
    s.step(0, c.Odom(0, 0.0, 1.85, 0.0, 25.0), None, drv(0, False), c.Trajectory.empty(0))
    s.step(TICK_NS, c.Odom(TICK_NS, 1.25, 1.85, 0.0, 25.0), None, drv(TICK_NS, True), plan_sample(TICK_NS, 1.25))
    real = s.mpc.step
    monkeypatch.setattr(s.mpc, "step", lambda *a, **k: MpcResult(900.0, False, "infeasible", 0.0, np.zeros(50),
                                                                  np.zeros(50), np.nan, False))
    t2 = 2 * TICK_NS
    out = s.step(t2, c.Odom(t2, 2.5, 1.9, 0.0, 25.0), None, drv(t2, True), plan_sample(t2, 2.5))
    assert out.force_n is None and out.diags[0].key == "solver" and "lc_acc's law drives" in out.diags[0].message
    monkeypatch.setattr(s.mpc, "step", real)
    t3 = 3 * TICK_NS
    v3 = 25.0 + 1.0 * 0.05                                               # lc_acc's law accelerated at 1 m/s^2
    out = s.step(t3, c.Odom(t3, 3.75, 2.0, 0.0, v3), None, drv(t3, True), plan_sample(t3, 3.75))
    applied = VEH.mass_kg * 1.0 + VEH.damping_n_s_per_m * v3
    assert out.force_n is not None and abs(out.force_n - applied) <= s.mpc.p.df_max_n + 1e-6


@pytest.mark.parametrize("traj, words", [
    (lambda t: c.Trajectory.empty(t), "empty trajectory"),
    (lambda t: None, "no valid trajectory"),
])
def test_mpc_without_a_plan_for_the_change_leaves_control_to_the_acc(traj, words):
    s = mpc_session()
    s.step(0, c.Odom(0, 0.0, 1.85, 0.0, 25.0), None, c.DriverInput(0, 0.0, 25.0, False, False), None)
    out = s.step(TICK_NS, c.Odom(TICK_NS, 1.25, 1.85, 0.0, 25.0), None, c.DriverInput(TICK_NS, 0.0, 25.0, True, False),
                 traj(TICK_NS))
    assert out.force_n is None and out.diags[0].key == "bad_trajectory" and words in out.diags[0].message
    assert len(s.changes) == 1 and s.changes[0]["tracked"] is False and words in s.changes[0]["reason"]


# -- lc_acc's session ------------------------------------------------------------------------
def _acc_run(ticks, v0=20.0, lead=(150.0, 25.0), bad=lambda k: None, set_speed=25.0):
    """AccSession on a point-mass plant (eq. 2.1.1, VehicleParams): per tick ``bad(k)`` names the input that
    is refused ("odom", "objects", "driver", "degraded" = flagged predicted tracks) or None.  Returns the speed,
    the acceleration the plant applied and the diagnostics keys, per tick."""
    from lc_acc.controllers import force_to_accel
    from lc_acc.core import AccParams
    from lc_acc.session import AccSession
    s = AccSession(build(AccParams, {}), VEH, ROAD, 0.05)
    x, v, xl = 0.0, v0, lead[0]
    vs, accs, keys = [], [], []
    for k in range(ticks):
        t = k * TICK_NS
        what = bad(k)
        rows = np.zeros(1, dtype=c.SENSING_DTYPE)
        rows[0] = (1, xl, 1.85, lead[1], 0.0, 4.8, 1.8)
        objs = None if what == "objects" else c.ObjectList(t, rows, degraded=what == "degraded")
        out = s.step(t, None if what == "odom" else c.Odom(t, x, 1.85, 0.0, v), objs,
                     None if what == "driver" else c.DriverInput(t, 0.0, set_speed, False, False))
        a = force_to_accel(VEH, out.force_n, v)
        vs.append(v)
        accs.append(a)
        keys.append({d.key for d in out.diags})
        x, v, xl = x + v * 0.05, v + a * 0.05, xl + lead[1] * 0.05
    return np.array(vs), np.array(accs), keys


@pytest.mark.parametrize("what", ["objects", "degraded", "driver"])
def test_acc_never_accelerates_on_bad_data_holds_then_brakes_gently(what):
    """Issue 15 item 3: refused object data was "no vehicles" and the ego cruised up (20.0 -> 24.1 m/s).
    Policy (docs/interfaces.md): no acceleration; after degraded_hold_s = 1 s, -1 m/s^2 (jerk-limited) down to
    0.8 of the speed at the start; then hold."""
    start, stop = 40, 40 + 200                     # 2 s good data (accelerating towards 25 m/s), 10 s bad
    vs, accs, keys = _acc_run(stop + 20, bad=lambda k: what if start <= k < stop else None)
    assert accs[start - 1] > 0.3                   # the law was accelerating
    blind = accs[start:stop]
    assert blind.max() <= 1e-9                     # never accelerates, from the first bad tick
    assert np.all(np.diff(vs[start:stop + 1]) <= 1e-9)
    assert blind[:20].min() >= -0.125 - 1e-9       # the first second: holds (jerk-limited release only)
    assert blind.min() == pytest.approx(-1.0)      # then the gentle braking, not more
    # down to 0.8 v: the jerk-limited release from -1 m/s^2 (3 m/s^3 at 17 m/s) costs about 0.17 m/s more
    assert 0.8 * vs[start] - 0.25 <= vs[stop] <= 0.8 * vs[start]
    assert accs[stop - 1] == pytest.approx(0.0, abs=1e-9)        # and holds there
    assert all(("degraded" in kk) for kk in keys[start:stop])
    assert "degraded" not in keys[stop + 5]


def test_acc_without_odometry_decays_the_last_command_to_a_gentle_brake():
    """Issue 15: without odometry the last command was held for ever.  Now the acceleration steps down by the
    ISO 15622 jerk bound (2.5 m/s^3 above 20 m/s) to -1 m/s^2 on the speed dead-reckoned from the last
    odometry, until that estimate is at 0.8 of it, then returns to 0."""
    from lc_acc.controllers import accel_to_force
    from lc_acc.core import AccParams
    from lc_acc.session import AccSession
    s = AccSession(build(AccParams, {}), VEH, ROAD, 0.05)
    rows = np.zeros(1, dtype=c.SENSING_DTYPE)
    rows[0] = (1, 30.0, 1.85, 20.0, 0.0, 4.8, 1.8)        # a lead 25 m ahead, the ego at 25 m/s: braking
    out = s.step(0, c.Odom(0, 0.0, 1.85, 0.0, 25.0), c.ObjectList(0, rows), c.DriverInput(0, 0.0, 25.0, False, False))
    a, v = s.core.a_prev, 25.0
    assert a < 0
    forces, expect, accs = [], [], []
    for k in range(1, 200):
        out = s.step(k * TICK_NS, None, c.ObjectList(k * TICK_NS, rows), c.DriverInput(k * TICK_NS, 0.0, 25.0, 0, 0))
        assert {"missing:odom", "degraded:odom"} <= {d.key for d in out.diags}
        v = v + a * 0.05                                   # dead reckoning: the last acceleration
        j = 0.125 if v >= 20.0 else (5.0 + (2.5 - 5.0) * (v - 5.0) / 15.0) * 0.05
        a = min(a, max(-1.0, a - j), 0.0) if v > 20.0 else min(a + j, 0.0)
        forces.append(out.force_n)
        accs.append(a)
        expect.append(accel_to_force(VEH, a, v))
    assert forces == pytest.approx(expect, abs=1e-6)
    assert min(accs) == -1.0 and accs[-1] == 0.0 and 19.5 < v <= 20.0
    assert forces[-1] == pytest.approx(accel_to_force(VEH, 0.0, v), abs=1e-6)    # holds at ~20 m/s


def test_acc_no_command_of_lc_mpc_is_not_a_command():
    from lc_acc.core import AccParams
    from lc_acc.session import AccSession
    s = AccSession(build(AccParams, {}), VEH, ROAD, 0.05)
    rows = np.zeros(1, dtype=c.SENSING_DTYPE)
    rows[0] = (1, 60.0, 1.85, 20.0, 0.0, 4.8, 1.8)
    objs = c.ObjectList(0, rows)
    # a forwarded "no command" of lc_mpc is not a command
    out = s.step(2 * TICK_NS, c.Odom(2 * TICK_NS, 1.25, 1.85, 0.0, 25.0), objs,
                 c.DriverInput(2 * TICK_NS, 0.0, 25.0, False, False), None, c.Command(2 * TICK_NS, None))
    assert math.isfinite(out.force_n) and out.state in (c.AccState.CRUISE, c.AccState.APPROACH)


# -- lc_perception's session ---------------------------------------------------------------
def _detections(n, t_ns, x0=0.0):
    rows = np.zeros(n, dtype=c.SENSING_DTYPE)
    rows["id"] = np.arange(1, n + 1)
    rows["x"] = x0 + 20.0 + 10.0 * np.arange(n)                # 20, 30, 40, ... m ahead
    rows["y"], rows["vx"], rows["length"], rows["width"] = 1.85, 20.0, 4.8, 1.8
    return c.ObjectList(t_ns, rows)


def test_refused_detections_are_not_an_empty_road():
    """Issue 15 item 3: a refused cloud was taken for "no detections": the tracks were deleted after n_delete
    frames and lc_acc cruised up.  Now the tracks are predicted (none deleted) and the output is degraded."""
    from lc_perception.session import PerceptionSession
    from lc_perception.tracker import TrackerParams
    s = PerceptionSession(build(TrackerParams, {}), ROAD)
    for k in range(10):
        t = k * TICK_NS
        out = s.step(t, c.Odom(t, 20.0 * k * 0.05, 1.85, 0.0, 20.0), _detections(3, t, 20.0 * k * 0.05))
    assert len(out.objects) == 3 and not out.degraded
    lead_x = out.objects["x"][out.objects["role"] == c.Role.A][0]
    for k in range(10, 70):                                      # 3 s of refused clouds (n_delete = 5 frames)
        t = k * TICK_NS
        out = s.step(t, c.Odom(t, 20.0 * k * 0.05, 1.85, 0.0, 20.0), None)
        assert len(out.objects) == 3
        # coast_s = 0.1 s after the last valid list (k = 9) the prediction bridges; from k = 12 on: degraded
        assert out.degraded == (k >= 12) and ("degraded:objects" in {d.key for d in out.diags}) == (k >= 12)
    # vehicle a is still there, predicted 3 s on at its 20 m/s
    assert out.objects["x"][out.objects["role"] == c.Role.A][0] == pytest.approx(lead_x + 60.0, abs=1.0)
    for k in range(70, 74):                                      # no odometry: roles from the last position ...
        t = k * TICK_NS
        out = s.step(t, None, _detections(3, t, 20.0 * k * 0.05))
        assert out.degraded == (k >= 72) and out.objects["role"].any() == (k < 72)   # ... for 0.1 s


def test_an_overloaded_frame_tracks_the_nearest_and_reports_the_rest():
    """Issue 15 item 4: 1000 objects per frame stalled lc_perception.  The nearest max_objects are tracked."""
    from lc_perception.session import PerceptionSession
    from lc_perception.tracker import TrackerParams
    s = PerceptionSession(build(TrackerParams, {"max_objects": 8}), ROAD)
    for k in range(4):
        t = k * TICK_NS
        det = _detections(1000, t, 1.0 * k)
        det.objects["x"][:] = det.objects["x"][::-1].copy()       # the nearest are last in the cloud
        det.objects["id"][:] = np.arange(1, 1001)
        out = s.step(t, c.Odom(t, 1.0 * k, 1.85, 0.0, 20.0), det)
    assert len(out.objects) == 8
    assert sorted(np.round(out.objects["x"] - 3.0)) == [20.0 + 10 * i for i in range(8)]
    msg = [d.message for d in out.diags if d.key == "overload:objects"]
    assert msg == ["1000 detections: the nearest 8 tracked, 992 dropped"]


def test_a_new_indicator_while_the_mpc_settles_starts_a_new_change_cleanly():
    """Issue 17 item 7: the release ends at most settle.timeout_s (1 s) after the lateral end (D32), and a new
    indicator inside that window ends the old change ("new_change") and tracks the new plan from its start."""
    from lc_mpc.core import LookupParams, MpcParams, SettleParams
    from lc_mpc.session import MpcSession
    road = RoadParams(lanes=3)
    s = MpcSession(build(MpcParams, {"jerk_max_mps3": 5.0}), VEH, road, LookupParams(), SettleParams())
    assert s.settle.timeout_s == 1.0
    drv = lambda t, left: c.DriverInput(t, 0.0, 25.0, left, False)       # noqa: E731
    s.step(0, c.Odom(0, 0.0, 1.85, 0.0, 25.0), None, drv(0, False), c.Trajectory.empty(0))
    assert s.step(TICK_NS, c.Odom(TICK_NS, 1.25, 1.85, 0.0, 25.0), None, drv(TICK_NS, True),
                  plan_sample(TICK_NS, 1.25)).force_n is not None
    # the driver is in lane 1 (its centre) 1 s later, 20 m off the plan: the MPC settles, it does not let go
    t = 21 * TICK_NS
    assert s.step(t, c.Odom(t, 5.0, 5.55, 0.0, 25.0), None, drv(t, True), None).force_n is not None
    assert s.changes[0]["lateral_end_s"] == pytest.approx(1.05) and s.track is not None
    t += TICK_NS
    s.step(t, c.Odom(t, 6.25, 5.55, 0.0, 25.0), None, drv(t, False), None)            # indicator off
    t += TICK_NS                                                                       # and on again: lane 2
    second = s.step(t, c.Odom(t, 7.5, 5.55, 0.0, 25.0), None, drv(t, True), plan_sample_from(t, 7.5, 5.55))
    assert second.force_n is not None and len(s.changes) == 2
    assert s.changes[0]["how"] == "new_change" and s.changes[0]["release_s"] == pytest.approx(t * 1e-9)
    assert s.changes[1]["start_s"] == pytest.approx(t * 1e-9) and s.changes[1].get("tracked", True)
    assert second.reference.tau_s == pytest.approx(0.0, abs=0.06)
    # without a new indicator the settle ends at the timeout: 1 s after the lateral end
    s2 = MpcSession(build(MpcParams, {"jerk_max_mps3": 5.0}), VEH, road, LookupParams(), SettleParams())
    s2.step(0, c.Odom(0, 0.0, 1.85, 0.0, 25.0), None, drv(0, False), c.Trajectory.empty(0))
    s2.step(TICK_NS, c.Odom(TICK_NS, 1.25, 1.85, 0.0, 25.0), None, drv(TICK_NS, True), plan_sample(TICK_NS, 1.25))
    forces = []
    for k in range(21, 60):
        tk = k * TICK_NS
        forces.append(s2.step(tk, c.Odom(tk, 5.0 + 1.25 * (k - 21), 5.55, 0.0, 25.0), None, drv(tk, True),
                              None).force_n)
    released = next(k for k, f in zip(range(21, 60), forces) if f is None)
    assert s2.changes[0]["how"] == "timeout" and (released - 21) * 0.05 == pytest.approx(1.0, abs=1e-9)


def plan_sample_from(t_ns, x0, y0):
    req = PlanRequest(25.0, 25.0, 3.576, 89.4, W, y0_m=y0)
    tr = trajectory(req, 0.0, np.linspace(0.0, req.T_s, 51))
    return c.Trajectory(t_ns, tr.t, x0 + tr.x[0], tr.y[0], tr.x[1], tr.y[1], tr.x[2], tr.y[2])


@pytest.mark.parametrize("ahead_m, vx, aborts", [(8.0, 18.0, True), (60.0, 20.0, False)],
                         ids=["cuts_in_close", "far_ahead"])
def test_a_car_entering_the_target_lane_during_the_change_is_an_abort(ahead_m, vx, aborts):
    """Issue 17 item 4 (D41): a car moves into lane 1 while the ego is changing into it, its centre still in
    lane 0.  Closer than the start indicators allow (8 m at 20 m/s: TIV 0.4 s < 0.5 s) the driver is told to
    abort: ERROR, event ``abort``, on every tick from then on, while the plan of the start stays the one driven
    (phase hold) until the driver steers back.  Far ahead at the same speed (TIV 3 s) nothing changes."""
    def rows(k, y):
        ego_x = 20.0 * k * 0.05
        out = [(40.0 + 18.0 * k * 0.05, 1.85, 18.0, c.Role.A if y < W else c.Role.RIGHT_AHEAD)]
        if k >= 20:
            out.append((ego_x + ahead_m + 4.8 + (vx - 20.0) * (k - 20) * 0.05, 5.55, vx, c.Role.LEFT_AHEAD))
        return out

    def y_of(k):           # the driver starts at tick 12; the centre crosses the line at tick 26
        return 1.85 if k < 12 else min(1.85 + (k - 12) * (W / 28), 5.55)

    s, out = maneuver(rows, y_of, lambda k: 12 <= k < 50, 40)
    assert out[12].request.phase is c.Phase.START and s.planned_ids == frozenset()
    assert all(o.advice.level is c.AdviceLevel.OK for o in out[12:20])
    later = out[20:40]
    assert all(o.request.phase is c.Phase.HOLD for o in later[:5])
    if aborts:
        assert all(o.advice.level is c.AdviceLevel.ERROR and o.advice.event == c.ABORT_EVENT for o in later[:5])
        assert "vehicle 2 entered the target lane" in later[0].advice.reason
        assert later[0].advice.tiv_front == pytest.approx(ahead_m / 20.0) and later[0].advice.side == 1
    else:
        assert all(o.advice.level is c.AdviceLevel.OK for o in later)


def test_a_change_begun_into_a_gap_that_is_not_advised_is_told_to_steer_back_until_the_centre_crosses():
    """D41's steer-back for a change nobody advised (the random_2lane sweep: the advice withdrawn during the
    driver's 1.27 s reaction, the driver went anyway and b ran into the ego): a car 6 m behind in lane 1 at 26 m/s
    (TIV 0.23 s) and the driver signalling from tick 5.  From the first signalled tick the advice is ERROR with
    event ``abort`` and nothing is planned; once the ego's centre is in lane 1 the abort is over (steering back
    would cross the line twice), the ERROR stays."""
    def rows(k, y):
        ego_x = 20.0 * k * 0.05
        return [(ego_x - 6.0 - 4.8 + 6.0 * k * 0.05, 5.55, 26.0, c.Role.LEFT_BEHIND)]

    def y_of(k):           # steering from tick 10; the centre crosses the line at tick 24
        return 1.85 if k < 10 else min(1.85 + (k - 10) * (W / 28), 5.55)

    s, out = maneuver(rows, y_of, lambda k: k >= 5, 30)
    assert all(o.advice.level is c.AdviceLevel.WARN and o.advice.event != c.ABORT_EVENT for o in out[:5])
    centre_in_lane_0 = [k for k in range(5, 30) if y_of(k) < W]
    assert all(out[k].advice.level is c.AdviceLevel.ERROR and out[k].advice.event == c.ABORT_EVENT
               and out[k].advice.side == 1 and "steer back" in out[k].advice.reason for k in centre_in_lane_0)
    assert all(out[k].request.phase is c.Phase.NONE for k in centre_in_lane_0)
    after = [k for k in range(5, 30) if y_of(k) >= W]
    assert after and all(out[k].advice.event != c.ABORT_EVENT for k in after)


def test_the_mpc_keeps_off_a_car_merging_into_the_target_lane_from_beyond():
    """D45 in lc_mpc: changing left from lane 0 of 3, the leads are the origin lane's and the target lane's; a
    lane-2 car 12 m ahead moving right at 1 m/s from y = 8.2 m (over the 7.4 m line in 0.8 s) is the target
    lane's lead, in front of a lane-1 car 40 m ahead; one at 9.25 m holding its lane is not."""
    from lc_mpc.core import LookupParams, MpcParams, SettleParams
    from lc_mpc.session import MpcSession
    s = MpcSession(build(MpcParams, {"jerk_max_mps3": 5.0}), VEH, RoadParams(lanes=3), LookupParams(), SettleParams())
    assert s.watch.update(True, False, 1.85) is not None and (s.watch.origin_lane, s.watch.target_lane) == (0, 1)
    odom = c.Odom(0, 0.0, 1.85, 0.0, 25.0)

    def objs(y, vy):
        o = np.zeros(3, dtype=c.PERCEPTION_DTYPE)
        o["id"], o["x"], o["vx"], o["length"], o["width"] = [1, 2, 3], [12.0, 40.0, 30.0], [20.0, 24.0, 22.0], 4.8, 1.8
        o["lane"], o["y"], o["vy"] = [2, 1, 0], [y, 5.55, 1.85], [vy, 0.0, 0.0]
        return o
    half = 0.5 * (VEH.length_m + 4.8)
    leads, follower = s.neighbours(objs(8.2, -1.0), odom)
    assert sorted(leads) == [(12.0, 20.0, half), (30.0, 22.0, half)] and follower is None
    leads, _ = s.neighbours(objs(9.25, 0.0), odom)
    assert sorted(leads) == [(30.0, 22.0, half), (40.0, 24.0, half)]


def test_d53_an_advice_at_the_limit_holds_while_a_new_one_needs_the_margin():
    """D53 through lc_maneuver's session (regulation): b keeps the ego's speed behind it in the left lane, a slower
    car ahead.  ``first_ok`` finds the nearest distance of b at which a fresh session advises.  A session advised
    there stays OK when b comes 1 m nearer (inside the 2 m entry margin); a fresh session with b at that nearer
    distance never advises."""
    reg = build(ManeuverParams, {"profile": "regulation", "a_lat_max_mps2": 1.5, "a_dec_mps2": -2.0})

    def run(gaps):
        s = ManeuverSession(reg, ROAD, VEH, 0.3, 0.3)
        out = []
        for k, d in enumerate(gaps):
            t_ns, x_e = k * TICK_NS, 20.0 * k * 0.05
            rows = [(x_e + 60.0 - 2.0 * k * 0.05, 1.85, 18.0, c.Role.A), (x_e - d, 5.55, 20.0, c.Role.LEFT_BEHIND)]
            out.append(s.step(t_ns, objects(t_ns, rows), c.Odom(t_ns, x_e, 1.85, 0.0, 20.0),
                              c.DriverInput(t_ns, 0.0, 25.0, False, False)).advice.level)
        return out

    def advises(d):
        return c.AdviceLevel.OK in run([d] * 12)
    coarse = next(float(d) for d in np.arange(10.0, 80.0, 4.0) if advises(float(d)))
    first_ok = next(float(d) for d in np.arange(coarse - 3.5, coarse + 0.1, 0.5) if advises(float(d)))
    assert not advises(first_ok - 0.5)
    held = run([first_ok] * 12 + [first_ok - 1.0] * 20)
    assert held[11] is c.AdviceLevel.OK and all(lv is c.AdviceLevel.OK for lv in held[12:])
    assert c.AdviceLevel.OK not in run([first_ok - 1.0] * 32)
