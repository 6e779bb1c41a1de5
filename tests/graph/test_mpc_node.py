"""lc_mpc node on its own, fed tick by tick as lc_sim / lc_perception / lc_planner would:
an answer on /mpc/cmd for every tick, a command only while a change with a valid plan is
tracked, bad trajectories and NaN odometry refused on /diagnostics without a crash."""
import math

import numpy as np
import pytest
from builtin_interfaces.msg import Duration
from geometry_msgs.msg import PointStamped, Transform, Twist, WrenchStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Joy, PointCloud2, PointField
from std_msgs.msg import Header
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint

from lc_common.cloud import encode
from lc_common.contract import PERCEPTION_DTYPE
from lc_planner.obstacle import Request, trajectory

from rosharness import NodeUnderTest

pytestmark = pytest.mark.graph

DT = 0.05
REQ = Request(25.0, 28.0, 3.576, 101.0, 3.7, y0_m=1.85)       # thesis Table 4.1
TR = trajectory(REQ, 0.0, np.linspace(0, REQ.T_s, 51))


def traj_msg(hdr, x0: float, bad: bool = False, dy: float = 0.0) -> MultiDOFJointTrajectory:
    msg = MultiDOFJointTrajectory(header=hdr, joint_names=["ego"])
    y = TR.y[0].copy() + dy
    if bad:
        y[25] = y[10]                      # lateral positions no longer monotonic
    for k, t in enumerate(TR.t):
        pt = MultiDOFJointTrajectoryPoint()
        tf = Transform()
        tf.translation.x, tf.translation.y = float(x0 + TR.x[0][k]), float(y[k])
        vel = Twist()
        vel.linear.x = float(TR.x[1][k])
        pt.transforms, pt.velocities, pt.accelerations = [tf], [vel], [Twist()]
        pt.time_from_start = Duration(sec=int(t), nanosec=int(round((t - int(t)) * 1e9)))
        msg.points.append(pt)
    return msg


def test_mpc_node_answers_every_tick_and_refuses_bad_input():
    h = NodeUnderTest("lc_mpc.node", "-p", "mpc.tick_s:=0.05", "-p", "road.lanes:=3")
    try:
        pubs = {"odom": h.publisher(Odometry, "/vehicle/odom"), "obj": h.publisher(PointCloud2, "/perception/objects"),
                "drv": h.publisher(Joy, "/driver/input"), "traj": h.publisher(MultiDOFJointTrajectory, "/planner/trajectory")}
        cmds = h.collect(WrenchStamped, "/mpc/cmd")
        refs = h.collect(PointStamped, "/mpc/reference")
        h.wait_subscribed()
        state = {"x": 0.0, "tick": 0}

        def tick(left=False, y=1.85, traj="empty", nan=False):
            k = state["tick"] = state["tick"] + 1
            hdr = Header(frame_id="map")
            hdr.stamp.sec, hdr.stamp.nanosec = divmod(1_000_000_000 + k * 50_000_000, 1_000_000_000)
            state["x"] += 25.0 * DT
            od = Odometry(header=hdr)
            od.pose.pose.position.x = math.nan if nan else state["x"]
            od.pose.pose.position.y, od.twist.twist.linear.x = y, 25.0
            pubs["odom"].publish(od)
            pubs["obj"].publish(encode(PointCloud2, PointField, hdr, np.zeros(0, dtype=PERCEPTION_DTYPE)))
            pubs["drv"].publish(Joy(header=hdr, axes=[0.0, 26.0], buttons=[int(left), 0]))
            t = MultiDOFJointTrajectory(header=hdr, joint_names=["ego"]) if traj == "empty" else \
                traj_msg(hdr, state["x"], bad=(traj == "bad"), dy=y - 1.85)
            pubs["traj"].publish(t)
            h.spin(0.15)

        for _ in range(3):
            tick()
        tick(left=True, traj="bad")                         # the driver begins: the plan is refused
        tick(y=5.55)                                        # ... and ends the change in lane 1 unaided
        tick(y=5.55)
        tick(left=True, y=5.55, traj="ok")                  # a change to lane 2, with a valid plan
        for k in range(1, 5):
            tick(left=True, y=5.55 + 0.01 * k)
        tick(left=True, y=5.6, nan=True)                    # NaN odometry mid-change
        tick(left=True, y=5.6)
        h.spin(0.5)
        frames = [c.header.frame_id for c in cmds]
        assert len(cmds) == state["tick"], frames           # one answer per tick, in order
        stamps = [c.header.stamp.sec * 10**9 + c.header.stamp.nanosec for c in cmds]
        assert stamps == sorted(stamps)
        assert frames[:6] == [""] * 6                       # before, at the refused start, after
        assert frames[6:11] == ["base_link"] * 5            # tracking the valid plan
        assert frames[11] == "" and frames[12] == "base_link"   # NaN tick: no command, then on again
        assert all(math.isfinite(c.wrench.force.x) and abs(c.wrench.force.x) <= 10000 for c in cmds)
        assert len(refs) == 6
        keys = h.diag_keys()
        assert "lc_mpc: bad_trajectory" in keys and "lc_mpc: bad_input" in keys, keys
    finally:
        assert h.close() == 0
