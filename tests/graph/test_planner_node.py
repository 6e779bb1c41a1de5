"""lc_planner node on its own: a request in, a trajectory that meets the boundary
conditions out; an impossible request gives an empty trajectory and a diagnostic."""
import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from nav_msgs.msg import Odometry, Path
from sensor_msgs.msg import PointCloud2, PointField
from trajectory_msgs.msg import MultiDOFJointTrajectory

from lc_common.cloud import encode
from lc_common.contract import PERCEPTION_DTYPE

from rosharness import NodeUnderTest

pytestmark = pytest.mark.graph


def test_planner_node_plans_and_refuses():
    h = NodeUnderTest("lc_planner.node", "-p", "input_sync:=latest", "-p", "stale_s:=1.0")
    try:
        p_req = h.publisher(DiagnosticStatus, "/maneuver/request")
        p_odom = h.publisher(Odometry, "/vehicle/odom")
        p_obj = h.publisher(PointCloud2, "/perception/objects")
        trajs = h.collect(MultiDOFJointTrajectory, "/planner/trajectory")
        paths = h.collect(Path, "/planner/path")
        h.wait_subscribed()

        def send(T, d, v_ef=27.0, obstacle_id=7):
            hdr = h.header()
            od = Odometry(header=hdr)
            od.pose.pose.position.x, od.pose.pose.position.y = 1000.0, 1.85
            od.twist.twist.linear.x = 25.0
            p_odom.publish(od)
            objs = np.zeros(1, dtype=PERCEPTION_DTYPE)
            objs[0]["id"], objs[0]["x"], objs[0]["y"], objs[0]["vx"] = 7, 988.0, 5.55, 27.0
            objs[0]["length"], objs[0]["width"], objs[0]["lane"] = 4.8, 1.8, 1
            objs[0]["var_x"], objs[0]["var_vx"] = 0.04, 0.01
            p_obj.publish(encode(PointCloud2, PointField, hdr, objs))
            h.spin(0.2)  # the first samples of a new writer may need a heartbeat (50 ms) to arrive
            stamp = hdr.stamp.sec * 10**9 + hdr.stamp.nanosec
            vals = {"stamp_ns": stamp, "side": "left", "v0": 25.0, "v_ef": v_ef, "T": T, "d": d,
                    "obstacle_id": obstacle_id}
            p_req.publish(DiagnosticStatus(name="lane_change_request",
                                           values=[KeyValue(key=k, value=str(v)) for k, v in vals.items()]))
            h.spin(0.2)

        send(3.5, 94.0)
        assert trajs and trajs[-1].points, [d.message for d in h.diags]
        pts = trajs[-1].points
        first, last = pts[0], pts[-1]
        assert first.transforms[0].translation.x == pytest.approx(1000.0)
        assert last.transforms[0].translation.x == pytest.approx(1094.0)
        assert last.transforms[0].translation.y == pytest.approx(5.55)
        assert last.velocities[0].linear.x == pytest.approx(27.0)
        assert first.velocities[0].linear.x == pytest.approx(25.0)
        assert last.time_from_start.sec + last.time_from_start.nanosec * 1e-9 == pytest.approx(3.5)
        assert len(paths[-1].poses) == len(pts)
        n = len(trajs)
        send(-1.0, 94.0)                                  # bad request
        send(3.576, 101.0, v_ef=28.0)                     # no a6 within 0.3 g
        send(3.5, 94.0, obstacle_id=42)                   # vehicle b unknown
        assert len(trajs) == n + 3 and all(not t.points for t in trajs[n:])
        assert "lc_planner: no_plan" in h.diag_keys()
        # issue 15: a stamp_ns of 10^30 killed the node (OverflowError while reporting it); now it is refused
        p_req.publish(DiagnosticStatus(name="lane_change_request", values=[
            KeyValue(key="stamp_ns", value=str(10 ** 30)), KeyValue(key="phase", value="none")]))
        h.spin(0.3)
        assert "lc_planner: bad_request" in h.diag_keys() and h.proc.poll() is None
        send(3.5, 94.0)                                   # and goes on planning
        assert len(trajs) == n + 4 and trajs[-1].points
        assert h.proc.poll() is None
    finally:
        code = h.close()
    assert code == 0, h.output.decode()
