"""bringup/replay_bag.py republishes a recorded bag, /clock included, message for message."""
import os
import subprocess
import sys
import time

import pytest

from conftest import REPO, run_highway, summary_of

pytestmark = pytest.mark.graph


def test_replay_republishes_every_recorded_message(tmp_path):
    out = tmp_path / "run"
    assert run_highway("--scenario", "follow_short", "--out", str(out)).returncode == 0
    recorded = summary_of(out)["message_counts"]
    from lc_bringup.launch import claim_domain
    from lc_common.rosnode import QOS_SUB, ros_environment
    domain, lock = claim_domain()
    env = ros_environment() | {"ROS_DOMAIN_ID": str(domain)}
    saved = dict(os.environ)
    os.environ.update(env)
    import rclpy
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import PointCloud2
    rclpy.init()
    node = rclpy.create_node("replay_listener")
    got = {"/clock": [], "/sim/ground_truth": []}
    node.create_subscription(Clock, "/clock", got["/clock"].append, QOS_SUB)
    node.create_subscription(PointCloud2, "/sim/ground_truth", got["/sim/ground_truth"].append, QOS_SUB)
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
