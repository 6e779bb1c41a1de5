"""lc_acc as a real stack would run it: no simulator, inputs with unaligned stamps
(input_sync latest), and bad messages that are refused on /diagnostics while the node
keeps answering."""
import math

import pytest
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Joy, PointCloud2

from rosharness import NodeUnderTest, sensing_cloud

pytestmark = pytest.mark.graph


def test_acc_node_without_simulator_refuses_bad_input_and_keeps_running():
    h = NodeUnderTest("lc_acc.node", "-p", "input_sync:=latest")
    try:
        p_odom = h.publisher(Odometry, "/vehicle/odom")
        p_obj = h.publisher(PointCloud2, "/sensing/objects")
        p_drv = h.publisher(Joy, "/driver/input")
        cmds = h.collect(WrenchStamped, "/control/cmd")
        h.wait_subscribed()

        def cycle(obj_msg, v=20.0, odom_nan=False):
            od = Odometry(header=h.header(-0.01), child_frame_id="base_link")  # stamps not aligned
            od.twist.twist.linear.x = math.nan if odom_nan else v
            od.pose.pose.position.y = 1.85
            p_odom.publish(od)
            p_drv.publish(Joy(header=h.header(-0.02), axes=[0.0, 25.0], buttons=[0, 0]))
            h.spin(0.02)
            p_obj.publish(obj_msg)
            h.spin(0.05)

        lead = [(60.0, 1.85, 20.0)]
        for _ in range(10):
            cycle(sensing_cloud(h.header(), lead))
        assert len(cmds) >= 9                              # answers every object list
        n = len(cmds)
        cycle(sensing_cloud(h.header(), lead, nan=True))
        cycle(sensing_cloud(h.header(), lead, drop_fields=2))
        cycle(sensing_cloud(h.header(frame="base_link"), lead))
        cycle(sensing_cloud(h.header(), lead), odom_nan=True)
        old = sensing_cloud(h.header(), lead)
        old.header.stamp.sec -= 10                         # older than the previous one, and stale
        p_obj.publish(old)
        h.spin(0.3)
        keys = h.diag_keys()
        assert "lc_acc: bad_objects" in keys and "lc_acc: bad_odom" in keys
        assert any(k.startswith("lc_acc: stale:objects") for k in keys)
        # refused object lists never make the car accelerate: force <= what holds the speed
        bad_cmds = [c.wrench.force.x for c in cmds[n:n + 3]]
        assert len(bad_cmds) == 3 and all(f <= 25.0 * 20.0 + 1e-6 for f in bad_cmds)
        for _ in range(5):
            cycle(sensing_cloud(h.header(), lead))
        assert h.proc.poll() is None                       # still running
        assert len(cmds) >= n + 3 + 4
    finally:
        code = h.close()
    assert code == 0, h.output.decode()
