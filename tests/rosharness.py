"""A stand-in for a vehicle stack in the test process: start one node as a real process,
publish its inputs, collect its outputs (including /diagnostics)."""
from __future__ import annotations

import math
import os
import subprocess
import sys
import time

import numpy as np

from harness import shutdown_ros
from lc_common.rosnode import ros_environment


class NodeUnderTest:
    def __init__(self, module: str, *ros_args: str):
        from harness import claim_own_domain
        self.domain, self._lock = claim_own_domain()
        self.env = ros_environment() | {"ROS_DOMAIN_ID": str(self.domain)}
        self._saved = dict(os.environ)
        os.environ.update(self.env)
        self.proc = subprocess.Popen([sys.executable, "-m", module, "--ros-args", *ros_args], env=self.env,
                                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        import rclpy
        rclpy.init()
        self.rclpy = rclpy
        self.node = rclpy.create_node("fake_vehicle_stack")
        self.pubs, self.got, self.diags = {}, {}, []
        from diagnostic_msgs.msg import DiagnosticArray
        from lc_common.contract import QOS_SUB
        self.node.create_subscription(DiagnosticArray, "/diagnostics", lambda m: self.diags.extend(m.status), QOS_SUB)

    def publisher(self, msg_type, topic):
        from lc_common.contract import QOS_PUB
        self.pubs[topic] = self.node.create_publisher(msg_type, topic, QOS_PUB)
        return self.pubs[topic]

    def collect(self, msg_type, topic):
        from lc_common.contract import QOS_SUB
        self.got[topic] = []
        self.node.create_subscription(msg_type, topic, self.got[topic].append, QOS_SUB)
        return self.got[topic]

    def spin(self, seconds: float) -> None:
        end = time.time() + seconds
        while time.time() < end:
            self.rclpy.spin_once(self.node, timeout_sec=0.005)

    def wait_subscribed(self, timeout: float = 30.0) -> None:
        end = time.time() + timeout
        while min(p.get_subscription_count() for p in self.pubs.values()) < 1:
            assert time.time() < end, "the node under test did not subscribe"
            self.spin(0.05)
        # the node's readers may match our writers a moment after ours matched theirs (DDS discovery is not
        # symmetric in time); a best-effort reader (input_sync latest) loses what is sent before that
        self.spin(0.5)

    def header(self, dt: float = 0.0, frame: str = "map"):
        from std_msgs.msg import Header
        h = Header(frame_id=frame)
        ns = self.node.get_clock().now().nanoseconds + int(dt * 1e9)
        h.stamp.sec, h.stamp.nanosec = divmod(ns, 1_000_000_000)
        return h

    def diag_keys(self) -> set[str]:
        return {d.name for d in self.diags}

    def close(self) -> int:
        shutdown_ros(self.node, self.rclpy, self._saved)
        self.proc.send_signal(2)
        self.output, _ = self.proc.communicate(timeout=20)
        self._lock.close()
        return self.proc.returncode


def sensing_cloud(header, rows, nan=False, drop_fields=0):
    """A /sensing/objects cloud from (x, y, vx) rows."""
    from sensor_msgs.msg import PointCloud2, PointField
    from lc_common.cloud import dtype_of, encode
    from lc_common.contract import SENSING_FIELDS
    a = np.zeros(len(rows), dtype=dtype_of(SENSING_FIELDS))
    for i, (x, y, vx) in enumerate(rows):
        a[i] = (i + 1, x, y, vx, 0.0, 4.8, 1.8)
    if nan and len(a):
        a["x"][0] = math.nan
    msg = encode(PointCloud2, PointField, header, a)
    if drop_fields:
        msg.fields = msg.fields[:-drop_fields]
    return msg
