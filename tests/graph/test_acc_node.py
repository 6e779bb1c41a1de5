"""lc_acc as a real stack would run it: no simulator, inputs with unaligned stamps
(input_sync latest), and bad messages that are refused on /diagnostics while the node
keeps answering."""
import math

import pytest
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Joy, PointCloud2
from std_msgs.msg import String

from rosharness import NodeUnderTest, sensing_cloud

pytestmark = pytest.mark.graph


def vehicle_inputs(h):
    """Publishers of a vehicle stack's three inputs (odometry, objects, driver) and the collected /control/cmd."""
    pubs = (h.publisher(Odometry, "/vehicle/odom"), h.publisher(PointCloud2, "/sensing/objects"),
            h.publisher(Joy, "/driver/input"))
    return pubs, h.collect(WrenchStamped, "/control/cmd")


def odometry(h, v, dt=-0.01, y=1.85):
    od = Odometry(header=h.header(dt), child_frame_id="base_link")   # stamps not aligned with the objects'
    od.twist.twist.linear.x, od.pose.pose.position.y = v, y
    return od


def test_acc_node_without_simulator_refuses_bad_input_and_keeps_running():
    h = NodeUnderTest("lc_acc.node", "-p", "input_sync:=latest")
    try:
        (p_odom, p_obj, p_drv), cmds = vehicle_inputs(h)
        h.wait_subscribed()

        def cycle(obj_msg, v=20.0, odom_nan=False):
            p_odom.publish(odometry(h, math.nan if odom_nan else v))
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


@pytest.mark.parametrize("qos_name", ["default", "sensor_data"])
def test_latest_mode_answers_publishers_with_rclpy_default_and_sensor_data_qos(qos_name):
    """A vehicle stack's publishers as rclpy makes them (issue 17: volatile ones never matched the
    transient-local readers, best-effort ones never matched the reliable readers)."""
    from rclpy.qos import QoSProfile, qos_profile_sensor_data
    qos = QoSProfile(depth=10) if qos_name == "default" else qos_profile_sensor_data
    h = NodeUnderTest("lc_acc.node", "-p", "input_sync:=latest")
    try:
        pubs = {t: h.node.create_publisher(m, t, qos) for t, m in
                (("/vehicle/odom", Odometry), ("/sensing/objects", PointCloud2), ("/driver/input", Joy))}
        h.pubs.update(pubs)
        cmds = h.collect(WrenchStamped, "/control/cmd")
        h.wait_subscribed()
        for _ in range(20):
            pubs["/vehicle/odom"].publish(odometry(h, 20.0))
            pubs["/driver/input"].publish(Joy(header=h.header(-0.01), axes=[0.0, 25.0], buttons=[0, 0]))
            h.spin(0.02)
            pubs["/sensing/objects"].publish(sensing_cloud(h.header(), [(60.0, 1.85, 20.0)]))
            h.spin(0.03)
        assert len(cmds) >= 15, f"{len(cmds)} commands for 20 object lists"
    finally:
        code = h.close()
    assert code == 0, h.output.decode()


def acc_with_mpc():
    """lc_acc in latest mode forwarding /mpc/cmd, with the vehicle's inputs, an /mpc/cmd publisher and the
    collected /control/cmd and /acc/state."""
    h = NodeUnderTest("lc_acc.node", "-p", "input_sync:=latest", "-p", "use_mpc:=true")
    pubs, cmds = vehicle_inputs(h)
    return h, pubs, cmds, h.publisher(WrenchStamped, "/mpc/cmd"), h.collect(String, "/acc/state")


def test_a_forged_mpc_command_never_leaves_the_stack():
    """Issue 15: /mpc/cmd = 1e7 N during LANE_CHANGE was forwarded as /control/cmd = 1e7 N, and stayed near it
    in CRUISE after the forgery stopped (the jerk limiter started from the forged acceleration)."""
    h, (p_odom, p_obj, p_drv), cmds, p_mpc, states = acc_with_mpc()
    try:
        h.wait_subscribed()

        def cycle(left, forged):
            p_odom.publish(odometry(h, 20.0))
            p_drv.publish(Joy(header=h.header(-0.01), axes=[0.0, 25.0], buttons=[int(left), 0]))
            if forged is not None:
                w = WrenchStamped(header=h.header(-0.01, frame="base_link"))
                w.wrench.force.x = forged
                p_mpc.publish(w)
            h.spin(0.02)
            p_obj.publish(sensing_cloud(h.header(), [(80.0, 1.85, 20.0)]))
            h.spin(0.03)

        for _ in range(10):
            cycle(False, None)
        n0 = len(cmds)
        for _ in range(20):
            cycle(True, 1.0e7)
        n1 = len(cmds)
        for _ in range(20):                    # the forgery stops, the driver gives the change up
            cycle(False, None)
        assert "LANE_CHANGE" in {s.data for s in states[n0:n1]}
        forces = [c.wrench.force.x for c in cmds[n0:]]
        assert len(forces) >= 30
        # never more than the comfort acceleration (2 m/s^2) at 20 m/s: m a + b v
        assert max(forces) <= 1569.0 * 2.0 + 25.0 * 20.0 + 1e-6, max(forces)
        assert any("/mpc/cmd refused" in d.message for d in h.diags)
        assert h.proc.poll() is None
    finally:
        code = h.close()
    assert code == 0, h.output.decode()


def test_one_odometry_stamped_an_hour_ahead_is_refused_and_poisons_nothing():
    """Issue 15: a single /vehicle/odom stamped one hour ahead (v = 0) made every real one after it
    "out of order"; the ego accelerated at full force towards its lead."""
    h = NodeUnderTest("lc_acc.node", "-p", "input_sync:=latest")
    try:
        (p_odom, p_obj, p_drv), cmds = vehicle_inputs(h)
        h.wait_subscribed()

        def cycle(ahead_s=None):
            p_odom.publish(odometry(h, 20.0) if ahead_s is None else odometry(h, 0.0, ahead_s))
            p_drv.publish(Joy(header=h.header(-0.01), axes=[0.0, 20.0], buttons=[0, 0]))   # set speed = speed
            h.spin(0.02)
            p_obj.publish(sensing_cloud(h.header(), [(150.0, 1.85, 20.0)]))
            h.spin(0.03)

        for _ in range(10):
            cycle()
        n = len(cmds)
        cycle(3600.0)
        for _ in range(15):
            cycle()
        keys = h.diag_keys()
        assert "lc_acc: future:odom" in keys and not any("out_of_order:odom" in k for k in keys), keys
        # cruising at the set speed: about the drag force (25 N s/m * 20 m/s), not the 2 m/s^2 of a "stopped" ego
        assert len(cmds) >= n + 12 and max(c.wrench.force.x for c in cmds[n:]) < 25.0 * 20.0 + 1569.0 * 0.2
    finally:
        code = h.close()
    assert code == 0, h.output.decode()


def test_latest_mode_forwards_the_mpc_answer_to_the_same_object_list_one_command_per_tick():
    """Issue 17 item 5: lc_acc and lc_mpc both step on the same object list; lc_acc forwarded sometimes this tick's
    MPC force and sometimes the previous one (329 of 3,142 ticks repeated one, peak jerk 10-11 m/s^3).  Here the
    MPC's answer comes 10 ms after the object list on odd ticks and before it on even ones: every forwarded force
    must be the answer of its own tick."""
    h, (p_odom, p_obj, p_drv), cmds, p_mpc, states = acc_with_mpc()
    try:
        h.wait_subscribed()
        answers = {}

        def mpc_answer(hdr, k):
            w = WrenchStamped()
            w.header.stamp, w.header.frame_id = hdr.stamp, "base_link"
            w.wrench.force.x = 400.0 + 20.0 * k
            answers[hdr.stamp.sec * 1_000_000_000 + hdr.stamp.nanosec] = w.wrench.force.x
            return w

        for k in range(40):
            p_odom.publish(odometry(h, 20.0))
            p_drv.publish(Joy(header=h.header(-0.01), axes=[0.0, 25.0], buttons=[int(k >= 5), 0]))
            h.spin(0.01)
            hdr = h.header()
            if k % 2 == 0:
                p_mpc.publish(mpc_answer(hdr, k))
                h.spin(0.005)
                p_obj.publish(sensing_cloud(hdr, [(80.0, 1.85, 20.0)]))
            else:
                p_obj.publish(sensing_cloud(hdr, [(80.0, 1.85, 20.0)]))
                h.spin(0.01)
                p_mpc.publish(mpc_answer(hdr, k))
            h.spin(0.04)
        h.spin(0.2)
        lc = [i for i, s in enumerate(states) if s.data == "LANE_CHANGE"]
        assert len(lc) >= 25, [s.data for s in states]
        forwarded = [(c.header.stamp.sec * 1_000_000_000 + c.header.stamp.nanosec, c.wrench.force.x)
                     for i, c in enumerate(cmds) if i in lc[1:]]
        assert len(forwarded) >= 25
        wrong = [(t, f, answers.get(t)) for t, f in forwarded if f != answers.get(t)]
        assert not wrong, wrong
    finally:
        code = h.close()
    assert code == 0, h.output.decode()
