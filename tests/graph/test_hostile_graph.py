"""Issue 15, through the real processes: the five controller nodes in ``latest`` mode on a point-mass vehicle
stack (tests/stackharness.py, 20 Hz wall clock, rclpy-default publishers), and a faulty publisher that injects,
one after another, the bus cases of the issue: mistyped object clouds (3 s), an odometry stamped an hour ahead,
values of 1e300, duplicate ids, an inconsistent row_step, a cloud in another frame, x = 1e300 in odometry, a set
speed of 1e9, a /maneuver/request stamped 1e30 ns, 1000 objects per frame, and a forged /mpc/cmd (1e7 N, then
2e4 N) during LANE_CHANGE.  Asserted: no node dies; every /control/cmd is inside the safety envelope; the ego
never accelerates on invalid inputs; every refusal is on /diagnostics; the overloaded frames are answered.

(Cases 5-7 of the issue are not bus messages: a dead recorder is tests/graph/test_faults.py, malformed scenario files
and arguments tests/unit/lc_sim/test_scenario_mutants.py, foreign bags tests/graph/test_replay.py.)"""
import math
import os

import numpy as np
import pytest

from stackharness import DAMPING, MASS_KG, PointMassStack, sensing_cloud

pytestmark = pytest.mark.graph

STALE_S = 0.25        # latest mode: a refused odometry or driver input is replaced by the previous one this long

#: (start s, end s, case): the faulty publisher's schedule
SCHEDULE = [      # one refusal of a kind per second at most is reported (per key): the cases are 1 s apart
    (3.0, 6.0, "mistyped_cloud"),       # issue 15 item 3: 3 s of wrongly typed /sensing/objects
    (7.0, 7.05, "future_odom"),         # item 1: one odometry an hour ahead (v = 0)
    (8.0, 8.5, "cloud_1e300"),
    (9.0, 9.5, "duplicate_ids"),
    (10.0, 10.5, "row_step"),
    (11.0, 11.5, "other_frame"),
    (12.0, 13.0, "odom_1e300"),
    (14.0, 15.0, "set_speed_1e9"),
    (16.0, 16.05, "request_1e30"),      # item 4: killed lc_planner
    (16.5, 18.5, "objects_1000"),       # item 4: stalled lc_perception
    (19.5, 20.5, "mpc_1e7"),            # item 2: forwarded as /control/cmd = 1e7 N
    (20.5, 21.5, "mpc_2e4"),            # inside the decoder's range, outside the envelope (12.7 m/s^2)
]
RUN_S = 24.0
#: the plant's speed moves within the tick a command is in flight: the drag b dv of one tick (<= 0.1 m/s) is
#: 1.6e-3 m/s^2 of apparent acceleration in a command that holds the speed
HOLD_TOL_MPS2 = 2e-3
COAST_S = 0.1         # lc_perception bridges refused clouds by prediction this long (tracker.coast_s)


def case_at(t):
    for a, b, name in SCHEDULE:
        if a - 1e-9 <= t < b - 1e-9:
            return name, t - a
    return None, 0.0


def inject(tick, stack):
    from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
    from geometry_msgs.msg import WrenchStamped
    case, into = case_at(tick.t_s)
    hdr = tick.sensing.header
    x_lead = tick.lead_x
    rows = [(1, x_lead, 1.85, 20.0, 0.0, 4.8, 1.8)]
    if case in ("mpc_1e7", "mpc_2e4") or 19.0 <= tick.t_s < 22.0:
        tick.driver.buttons = [1, 0]                  # the driver signals left: LANE_CHANGE
    if case == "mistyped_cloud":
        fields = tuple((n, 7, 4) if n == "x" else (n, d, s) for n, d, s in
                       (("id", 6, 4), ("x", 8, 8), ("y", 8, 8), ("vx", 8, 8), ("vy", 8, 8), ("length", 8, 8),
                        ("width", 8, 8)))
        tick.sensing, tick.invalid = sensing_cloud(hdr, rows, fields=fields), into >= COAST_S - 1e-9
    elif case == "future_odom":
        tick.odom.header.stamp.sec += 3600
        tick.odom.twist.twist.linear.x = 0.0
    elif case == "cloud_1e300":
        tick.sensing, tick.invalid = sensing_cloud(hdr, rows + [(2, 1e300, 5.55, 20.0, 0.0, 4.8, 1.8)]), \
            into >= COAST_S - 1e-9
    elif case == "duplicate_ids":
        tick.sensing, tick.invalid = sensing_cloud(hdr, rows + [(1, x_lead + 40, 1.85, 20.0, 0.0, 4.8, 1.8)]), \
            into >= COAST_S - 1e-9
    elif case == "row_step":
        tick.sensing, tick.invalid = sensing_cloud(hdr, rows, row_step_extra=8), into >= COAST_S - 1e-9
    elif case == "other_frame":
        hdr.frame_id = "base_link"
        tick.sensing, tick.invalid = sensing_cloud(hdr, rows), into >= COAST_S - 1e-9
    elif case == "odom_1e300":
        tick.odom.pose.pose.position.x = 1e300
        tick.invalid = into >= STALE_S
    elif case == "set_speed_1e9":
        tick.driver.axes = [0.0, 1e9]
        tick.invalid = into >= STALE_S
    elif case == "request_1e30":
        tick.extra.append(("/maneuver/request", DiagnosticStatus(
            name="lane_change_request", values=[KeyValue(key="stamp_ns", value=str(10 ** 30)),
                                                KeyValue(key="phase", value="none")])))
    elif case == "objects_1000":
        far = [(10 + i, x_lead + 200.0 + 10.0 * i, 9.25, 20.0, 0.0, 4.8, 1.8) for i in range(999)]
        tick.sensing = sensing_cloud(hdr, rows + far)
    elif case in ("mpc_1e7", "mpc_2e4"):
        w = WrenchStamped(header=stack.header(-0.005, "base_link"))
        w.wrench.force.x = 1.0e7 if case == "mpc_1e7" else 2.0e4
        tick.extra.append(("/mpc/cmd", w))


@pytest.fixture(scope="module")
def hostile_run(tmp_path_factory):
    # LC_HARNESS_QOS=graph: the publishers copy the nodes' QoS (to run this file against commits before issue 17's
    # interop fix, where rclpy's default QoS never matched)
    stack = PointMassStack(tmp_path_factory.mktemp("hostile"), publisher_qos=os.environ.get("LC_HARNESS_QOS",
                                                                                           "default"))
    try:
        stack.wait_ready()
        rec = stack.run(RUN_S, inject)
        dead = stack.dead()
    finally:
        codes = stack.close()
    return rec, dead, codes


def test_no_node_dies(hostile_run):
    rec, dead, codes = hostile_run
    assert dead == {} and set(codes.values()) == {0}, (dead, codes)


def test_every_command_is_inside_the_envelope(hostile_run):
    """At most envelope_a_max_mps2 (3 m/s^2), at least the emergency braking (-8 m/s^2), from every source:
    the forged 1e7 N was 6373 m/s^2."""
    rec = hostile_run[0]
    assert len(rec.commands) > 0.8 * len(rec.t), (len(rec.commands), len(rec.t))
    acc = np.array([(f - DAMPING * v) / MASS_KG for _, f, v in rec.commands])
    assert acc.max() <= 3.0 + 1e-6 and acc.min() >= -8.0 - 1e-6, (acc.max(), acc.min())


def test_the_ego_never_accelerates_on_invalid_inputs(hostile_run):
    """Issue 15 item 3: 3 s of mistyped clouds took the ego 20.0 -> 24.1 m/s towards a 20 m/s lead."""
    rec = hostile_run[0]
    invalid_stamps = {s for s, bad in zip(rec.stamp_of_tick, rec.invalid) if bad}
    answers = [(f - DAMPING * v) / MASS_KG for s, f, v in rec.commands if s in invalid_stamps]
    assert len(answers) > 0.8 * len(invalid_stamps), (len(answers), len(invalid_stamps))
    assert max(answers) <= HOLD_TOL_MPS2, max(answers)
    # what the plant applied: every tick whose command answered an invalid frame, the speed did not rise
    applied_invalid = np.array([s in invalid_stamps for s in rec.applied])
    accel = np.array(rec.accel)
    assert applied_invalid.sum() > 0.8 * len(invalid_stamps)
    assert accel[applied_invalid].max() <= HOLD_TOL_MPS2, accel[applied_invalid].max()
    gap = np.array(rec.gap)
    assert gap.min() > 15.0, gap.min()                   # was 14.3 m at 746bbec


def test_every_refusal_is_on_diagnostics(hostile_run):
    rec = hostile_run[0]
    names, msgs = rec.diag_names(), " ".join(m for _, m in rec.diags)
    for want in ("lc_perception: bad_objects", "lc_acc: future:odom", "lc_perception: future:odom",
                 "lc_acc: bad_odom", "lc_acc: bad_driver", "lc_planner: bad_request",
                 "lc_perception: overload:objects", "lc_acc: bad_mpc", "lc_acc: degraded"):
        assert want in names, (want, sorted(names))
    for words in ("`x` 1e+300", "appears 2 times", "row_step", "frame 'base_link'", "position x [m] 1e+300",
                  "set speed [m/s] 1000000000.0", "/mpc/cmd refused"):
        assert words in msgs, words


def test_an_overloaded_perception_keeps_answering(hostile_run):
    """Issue 15 item 4: 1000 objects per frame: one /control/cmd in 2 s."""
    rec = hostile_run[0]
    frames = {s for s, t in zip(rec.stamp_of_tick, rec.t) if case_at(t)[0] == "objects_1000"}
    answered = {s for s, _, _ in rec.commands} & frames
    assert len(answered) >= 0.8 * len(frames), (len(answered), len(frames))


def test_after_the_faults_the_ego_follows_its_lead_again(hostile_run):
    rec = hostile_run[0]
    assert "LANE_CHANGE" in rec.states
    assert math.isfinite(rec.v[-1]) and 12.0 < rec.v[-1] < 25.0 and rec.gap[-1] > 15.0
