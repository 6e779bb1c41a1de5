"""bringup/replay_bag.py republishes a recorded bag, /clock included, message for message."""
import os
import subprocess
import sys
import time

import pytest

from harness import REPO, run_highway, summary_of

pytestmark = pytest.mark.graph


def test_replay_republishes_every_recorded_message(follow_short_run):
    out = follow_short_run
    recorded = summary_of(out)["message_counts"]
    from harness import claim_own_domain
    from lc_common.contract import QOS_SUB
    from lc_common.rosnode import ros_environment
    domain, lock = claim_own_domain()
    env = ros_environment() | {"ROS_DOMAIN_ID": str(domain)}
    saved = dict(os.environ)
    os.environ.update(env)
    import rclpy
    from rclpy.qos import QoSProfile
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import PointCloud2
    rclpy.init()
    node = rclpy.create_node("replay_listener")
    got = {"/clock": [], "/sim/ground_truth": []}
    # keep-all: a slow listener holds the writer back instead of losing samples from a full history
    from rclpy.qos import HistoryPolicy
    keep_all = QoSProfile(history=HistoryPolicy.KEEP_ALL, reliability=QOS_SUB.reliability,
                          durability=QOS_SUB.durability)
    node.create_subscription(Clock, "/clock", got["/clock"].append, keep_all)
    node.create_subscription(PointCloud2, "/sim/ground_truth", got["/sim/ground_truth"].append, keep_all)
    try:
        proc = subprocess.Popen([sys.executable, str(REPO / "bringup" / "replay_bag.py"), str(out / "bag"),
                                 "--rate", "10"], env=env, stderr=subprocess.PIPE, text=True)
        end = time.time() + 60
        while proc.poll() is None and time.time() < end:
            rclpy.spin_once(node, timeout_sec=0.01)
        t_quiet = time.time() + 1.0
        while time.time() < t_quiet:
            rclpy.spin_once(node, timeout_sec=0.01)
        assert proc.returncode == 0, proc.stderr.read()
        assert len(got["/clock"]) == recorded["/clock"]["recorded"]
        assert len(got["/sim/ground_truth"]) == recorded["/sim/ground_truth"]["recorded"]
        stamps = [c.clock.sec * 10**9 + c.clock.nanosec for c in got["/clock"]]
        assert stamps == sorted(stamps) and stamps[-1] == 25 * 10**9     # in order, to the end
    finally:
        node.destroy_node()
        rclpy.shutdown()
        os.environ.clear()
        os.environ.update(saved)
        lock.close()


@pytest.fixture(scope="module")
def event3_run(tmp_path_factory):
    """thesis_event3 (a planned, MPC-controlled lane change), recorded once for the --through tests."""
    out = tmp_path_factory.mktemp("through") / "run"
    assert run_highway("--scenario", "thesis_event3", "--out", str(out), "--quiet").returncode == 0
    return out


def _through(bag, nodes, *extra):
    return subprocess.run([sys.executable, str(REPO / "bringup" / "replay_bag.py"), str(bag), "--through", nodes,
                           *extra], capture_output=True, text=True, timeout=180, cwd=REPO,
                          env={k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"})


def _rows(stdout):
    """{topic: (recorded, new, differ)} from the comparison table."""
    rows = {}
    for line in stdout.splitlines():
        parts = line.split()
        if len(parts) >= 4 and parts[0].startswith("/") and parts[1].isdigit():
            rows[parts[0]] = (int(parts[1]), int(parts[2]), int(parts[3]))
    return rows


def test_through_every_controller_reproduces_the_recorded_outputs(event3_run):
    r = _through(event3_run / "bag", "lc_perception,lc_maneuver,lc_planner,lc_mpc,lc_acc")
    assert r.returncode == 0, r.stdout + r.stderr
    rows = _rows(r.stdout)
    counts = summary_of(event3_run)["message_counts"]
    for topic in ("/perception/objects", "/maneuver/state", "/planner/trajectory", "/mpc/cmd", "/mpc/prediction",
                  "/control/cmd", "/acc/state"):
        assert rows[topic] == (counts[topic]["recorded"], counts[topic]["recorded"], 0), topic
    assert "/acc/state states (equal): CRUISE -> APPROACH -> FOLLOW -> LANE_CHANGE -> CRUISE" in r.stdout
    assert "outputs equal" in r.stdout


def test_through_finds_the_change_a_different_parameter_makes(event3_run, tmp_path):
    # the recording's lc_acc with a 1.0 s instead of 1.5 s time gap: a regression to catch
    import json
    import shutil
    run = tmp_path / "run"
    shutil.copytree(event3_run, run)
    launch = json.loads((run / "launch.json").read_text())
    launch["nodes"]["lc_acc"]["acc.time_gap_s"] = 1.0
    (run / "launch.json").write_text(json.dumps(launch))
    r = _through(run / "bag", "lc_acc")
    assert r.returncode == 1, r.stdout + r.stderr
    rec, new, differ = _rows(r.stdout)["/control/cmd"]
    assert rec == new and differ > 0 and "DIFFERENT outputs" in r.stdout


def test_through_refuses_an_unknown_node(event3_run):
    r = _through(event3_run / "bag", "lc_perception,lc_radar")
    assert r.returncode == 2 and "unknown node 'lc_radar'" in r.stderr


def test_replay_refuses_a_damaged_bag(tmp_path):
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(b"\x89MCAP0\r\n" + bytes(range(200)))
    r = subprocess.run([sys.executable, str(REPO / "bringup" / "replay_bag.py"), str(bad)], capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 2 and "cannot read" in r.stderr and "Traceback" not in r.stderr


def test_through_refuses_a_missing_or_damaged_bag(tmp_path):
    r = _through(tmp_path / "nothing", "lc_acc")
    assert r.returncode == 2 and "cannot read" in r.stderr and "Traceback" not in r.stderr
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(b"\x89MCAP0\r\n" + bytes(range(200)))
    r = _through(bad, "lc_acc")
    assert r.returncode == 2 and "cannot read" in r.stderr and "Traceback" not in r.stderr


def _foreign_bag(path, channels):
    """An MCAP as another stack writes it: ``channels`` = [(topic, schema name, [serialized messages])]."""
    from mcap.writer import Writer
    with open(path, "wb") as fh:
        w = Writer(fh)
        w.start(profile="ros2", library="foreign")
        for k, (topic, schema, msgs) in enumerate(channels):
            sid = w.register_schema(name=schema, encoding="ros2msg", data=b"float64 x\n")
            cid = w.register_channel(topic=topic, message_encoding="cdr", schema_id=sid)
            for j, data in enumerate(msgs):
                w.add_message(channel_id=cid, log_time=(j + 1) * 50_000_000, publish_time=(j + 1) * 50_000_000,
                              data=data, sequence=j)
        w.finish()
    return path


def _odom_bytes():
    from nav_msgs.msg import Odometry
    from rclpy.serialization import serialize_message
    return serialize_message(Odometry())


def test_plain_replay_skips_unknown_types_with_a_warning(tmp_path):
    """Issue 15 item 7: a type it does not know (foo_msgs/...) or a schema name without a package gave a
    traceback."""
    bag = _foreign_bag(tmp_path / "foreign.mcap", [("/foo", "foo_msgs/msg/Bar", [b"\0" * 12]),
                                                  ("/odd", "Bar", [b"\0" * 12]),
                                                  ("/vehicle/odom", "nav_msgs/msg/Odometry", [_odom_bytes()] * 3)])
    from harness import claim_own_domain
    domain, lock = claim_own_domain()
    try:
        r = subprocess.run([sys.executable, str(REPO / "bringup" / "replay_bag.py"), str(bag), "--delay", "0"],
                           capture_output=True, text=True, timeout=60, env=os.environ | {"ROS_DOMAIN_ID": str(domain)})
    finally:
        lock.close()
    assert r.returncode == 0 and "Traceback" not in r.stderr, r.stderr
    assert "skipping /foo: unknown message type 'foo_msgs/msg/Bar'" in r.stderr
    assert "skipping /odd: 'Bar' is not a ROS message type name" in r.stderr
    assert "3 messages on 1 topics" in r.stderr


def test_through_refuses_a_bag_without_the_inputs_it_needs_with_the_list(tmp_path):
    """Issue 15 item 7: --through on such a bag gave exit 3 after 30 s; now exit 2 at once with what is missing
    (or of the wrong type)."""
    bag = _foreign_bag(tmp_path / "foreign.mcap", [("/foo", "foo_msgs/msg/Bar", [b"\0" * 12]),
                                                  ("/vehicle/odom", "nav_msgs/msg/Odometry", [_odom_bytes()] * 3)])
    t0 = time.monotonic()
    r = _through(bag, "lc_acc")
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    assert "the bag lacks topics the nodes need: /clock, /driver/input, /perception/objects or /sensing/objects" \
        in r.stderr
    assert time.monotonic() - t0 < 20.0
    bag = _foreign_bag(tmp_path / "wrong.mcap", [("/vehicle/odom", "foo_msgs/msg/Odom", [b"\0" * 12])])
    r = _through(bag, "lc_perception")
    assert r.returncode == 2 and "/vehicle/odom is foo_msgs/msg/Odom, the contract's is nav_msgs/msg/Odometry" \
        in r.stderr, r.stderr
