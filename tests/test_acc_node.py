"""lc_acc as a real stack would run it: no simulator, inputs with unaligned stamps
(input_sync latest), and bad messages that are refused on /diagnostics while the node
keeps answering."""
import math
import os
import subprocess
import sys
import time

import numpy as np
import pytest

from lc_common.rosnode import ros_environment

pytestmark = pytest.mark.graph


@pytest.fixture
def ros_domain():
    from lc_bringup.launch import claim_domain
    domain, lock = claim_domain()
    env = ros_environment() | {"ROS_DOMAIN_ID": str(domain)}
    saved = dict(os.environ)
    os.environ.update(env)
    yield env
    os.environ.clear()
    os.environ.update(saved)
    lock.close()


def test_acc_node_without_simulator_refuses_bad_input_and_keeps_running(ros_domain):
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import WrenchStamped
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import Joy, PointCloud2, PointField
    from std_msgs.msg import Header

    from lc_common.cloud import SENSING_FIELDS, dtype_of, encode
    from lc_common.rosnode import QOS_PUB, QOS_SUB

    proc = subprocess.Popen([sys.executable, "-m", "lc_acc.node", "--ros-args", "-p", "input_sync:=latest"],
                            env=ros_domain, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    rclpy.init()
    node = rclpy.create_node("fake_vehicle_stack")
    try:
        p_odom = node.create_publisher(Odometry, "/vehicle/odom", QOS_PUB)
        p_obj = node.create_publisher(PointCloud2, "/sensing/objects", QOS_PUB)
        p_drv = node.create_publisher(Joy, "/driver/input", QOS_PUB)
        cmds, diags = [], []
        node.create_subscription(WrenchStamped, "/control/cmd", cmds.append, QOS_SUB)
        node.create_subscription(DiagnosticArray, "/diagnostics", lambda m: diags.extend(m.status), QOS_SUB)

        def spin(seconds):
            end = time.time() + seconds
            while time.time() < end:
                rclpy.spin_once(node, timeout_sec=0.01)

        end = time.time() + 30
        while min(p.get_subscription_count() for p in (p_odom, p_obj, p_drv)) < 1:
            assert time.time() < end, "lc_acc did not subscribe"
            spin(0.05)

        def stamp(dt=0.0):
            h = Header(frame_id="map")
            ns = node.get_clock().now().nanoseconds + int(dt * 1e9)
            h.stamp.sec, h.stamp.nanosec = divmod(ns, 1_000_000_000)
            return h

        def objects(x_lead=60.0, bad=None):
            a = np.zeros(1, dtype=dtype_of(SENSING_FIELDS))
            a[0] = (1, x_lead, 1.85, 20.0, 0.0, 4.8, 1.8)
            if bad == "nan":
                a["x"][0] = math.nan
            msg = encode(PointCloud2, PointField, stamp(), a)
            if bad == "field":
                msg.fields = msg.fields[:3]
            if bad == "frame":
                msg.header.frame_id = "base_link"
            return msg

        def cycle(obj_msg, v=20.0, odom_nan=False):
            od = Odometry(header=stamp(-0.01), child_frame_id="base_link")  # stamps not aligned
            od.twist.twist.linear.x = math.nan if odom_nan else v
            od.pose.pose.position.y = 1.85
            p_odom.publish(od)
            p_drv.publish(Joy(header=stamp(-0.02), axes=[0.0, 25.0], buttons=[0, 0]))
            spin(0.02)
            p_obj.publish(obj_msg)
            spin(0.05)

        for _ in range(10):
            cycle(objects())
        assert len(cmds) >= 9                              # answers every object list
        n = len(cmds)
        for bad in ("nan", "field", "frame"):
            cycle(objects(bad=bad))
        cycle(objects(), odom_nan=True)
        old = objects()
        old.header.stamp.sec -= 10                         # older than the previous one, and stale
        p_obj.publish(old)
        spin(0.3)
        keys = {d.name for d in diags}
        assert "lc_acc: bad_objects" in keys and "lc_acc: bad_odom" in keys
        assert any(k.startswith("lc_acc: stale:objects") for k in keys)
        # refused object lists never make the car accelerate: force <= what holds the speed
        bad_cmds = [c.wrench.force.x for c in cmds[n:n + 3]]
        assert bad_cmds and all(f <= 25.0 * 20.0 + 1e-6 for f in bad_cmds)
        for _ in range(5):
            cycle(objects())
        assert proc.poll() is None                         # still running
        assert len(cmds) >= n + 3 + 4
    finally:
        node.destroy_node()
        rclpy.shutdown()
        proc.send_signal(2)
        out, _ = proc.communicate(timeout=20)
    assert proc.returncode == 0, out.decode()
