"""lc_planner node: a lane-change request in, a time-parameterised trajectory out.

Inputs (exact-stamp synchronised in lock-step): /maneuver/request
(diagnostic_msgs/DiagnosticStatus, the key/values of docs/interfaces.md, including
``stamp_ns``), /vehicle/odom and /perception/objects (vehicle b's state and its
variances).  Outputs, one per request (every tick in lock-step): /planner/trajectory
(trajectory_msgs/MultiDOFJointTrajectory, map frame, ``publish_points`` points) and
/planner/path (nav_msgs/Path, for display).  The request's ``phase``: ``none`` -> an
empty trajectory (nothing to plan); ``advise`` / ``start`` -> a fresh plan; ``hold`` ->
the plan made at ``start`` again (the change being driven keeps its reference).  A
request that cannot be planned gives an empty trajectory and a /diagnostics error
naming the reason.
"""
from __future__ import annotations

import math
import sys
from dataclasses import dataclass

import numpy as np
from builtin_interfaces.msg import Duration, Time
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import PoseStamped, Transform, Twist
from nav_msgs.msg import Odometry, Path
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Header
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint

from lc_common.params import param
from lc_common.road import lane_centre, lane_index
from lc_common.rosnode import LcNode, run, stamp_ns, to_stamp
from lc_common.sync import SyncParams
from lc_perception.tracker import PERCEPTION_FIELDS

from .obstacle import Obstacle, PlannerError, Request, plan, trajectory


@dataclass(frozen=True)
class PlannerParams(SyncParams):
    lane_width_m: float = param(3.7, "m", 2.5, 5.0, "lane width")
    lanes: int = param(2, "", 1, 6, "number of lanes (0 = rightmost)")
    ego_length_m: float = param(4.8, "m", 2.0, 25.0, "ego length")
    ego_width_m: float = param(1.8, "m", 1.0, 3.5, "ego width")
    a_acc_mps2: float = param(2.94, "m/s^2", 0.1, 10.0, "max longitudinal acceleration (eq. 4.2.36), 0.3 g")
    a_dec_mps2: float = param(-2.94, "m/s^2", -10.0, -0.1, "max longitudinal deceleration (eq. 4.2.36)")
    margin_m: float = param(0.2, "m", 0.0, 5.0, "added to each circle radius")
    sigma_k: float = param(2.0, "", 0.0, 10.0, "radius grows by sigma_k predicted standard deviations")
    samples: int = param(201, "", 21, 5001, "time samples of the a6 set (collision and bound checks)")
    publish_points: int = param(51, "", 2, 5001, "points of the published trajectory (lc_mpc interpolates; "
                                                 "each point costs the subscribers ~25 us to deserialise)")


def request_values(msg: DiagnosticStatus) -> dict[str, str]:
    return {kv.key: kv.value for kv in msg.values}


class PlannerNode(LcNode):
    def __init__(self):
        super().__init__("lc_planner", PlannerParams)
        self.sync = self.params.input_sync_for(("request", "odom", "objects"), "request")
        self.pub_traj = self.publisher(MultiDOFJointTrajectory, "/planner/trajectory")
        self.pub_path = self.publisher(Path, "/planner/path")
        self.subscription(DiagnosticStatus, "/maneuver/request", self.on_request)
        self.subscription(Odometry, "/vehicle/odom", self.on_odom)
        self.subscription(PointCloud2, "/perception/objects", self.on_objects)
        self.plans = 0
        self.held: tuple[MultiDOFJointTrajectory, Path] | None = None   # the plan of the change being driven


    def on_request(self, msg: DiagnosticStatus) -> None:
        v = request_values(msg)
        try:
            t_ns = int(v["stamp_ns"])
        except (KeyError, ValueError):
            self.warn("bad_request", "request without a valid stamp_ns", level=2)
            return
        self.feed("request", t_ns, v)

    def on_odom(self, msg: Odometry) -> None:
        p, tw = msg.pose.pose.position, msg.twist.twist.linear
        vals = (p.x, p.y, tw.x)
        self.feed("odom", stamp_ns(msg.header.stamp), vals if all(map(math.isfinite, vals)) else None)

    def on_objects(self, msg: PointCloud2) -> None:
        objs = self.decode_objects(msg, PERCEPTION_FIELDS)
        self.feed("objects", stamp_ns(msg.header.stamp), objs)

    def step(self, t_ns: int, inputs: dict) -> None:
        self.now_ns = t_ns
        req_v, odom, objs = inputs["request"], inputs["odom"], inputs["objects"]
        hdr = Header(stamp=to_stamp(Time, t_ns), frame_id="map")
        phase = req_v.get("phase", "advise")
        if phase == "none":
            self.held = None
            self.pub_traj.publish(MultiDOFJointTrajectory(header=hdr, joint_names=["ego"]))
            self.pub_path.publish(Path(header=hdr))
            return
        if phase == "hold" and self.held is not None:
            traj, path = self.held
            traj.header = path.header = hdr
            for ps in path.poses:
                ps.header = hdr
            self.pub_traj.publish(traj)
            self.pub_path.publish(path)
            return
        try:
            if phase == "hold":
                raise PlannerError("hold without a plan of the change's start")
            if phase not in ("advise", "start"):
                raise PlannerError(f"unknown request phase {phase!r}")
            if odom is None:
                raise PlannerError("no valid odometry")
            req, obs = self.build(req_v, odom, objs)
            p = plan(req, obs)
            if p.a6 is None:
                raise PlannerError(p.reason)
        except (PlannerError, KeyError, ValueError) as exc:
            self.warn("no_plan", f"request not planned: {exc}", level=2)
            self.pub_traj.publish(MultiDOFJointTrajectory(header=hdr, joint_names=["ego"]))
            self.pub_path.publish(Path(header=hdr))
            return
        self.plans += 1
        tr = trajectory(req, p.a6, np.linspace(0.0, req.T_s, self.params.publish_points))
        msgs = self.publish(hdr, odom[0], tr)
        self.held = msgs if phase == "start" else None

    def build(self, v: dict, odom, objs) -> tuple[Request, Obstacle | None]:
        p = self.params
        side = {"left": 1.0, "right": -1.0}[v["side"]]
        lane = lane_index(odom[1], p.lane_width_m, p.lanes)
        y0 = lane_centre(lane, p.lane_width_m)
        req = Request(float(v["v0"]) if "v0" in v else odom[2], float(v["v_ef"]), float(v["T"]), float(v["d"]),
                      side * p.lane_width_m, y0_m=y0, length_m=p.ego_length_m, width_m=p.ego_width_m,
                      a_acc_mps2=p.a_acc_mps2, a_dec_mps2=p.a_dec_mps2, margin_m=p.margin_m, sigma_k=p.sigma_k,
                      n_samples=p.samples)
        obs = None
        b = int(v.get("obstacle_id", "-1"))
        if b >= 0:
            if objs is None:
                raise PlannerError("vehicle b requested but no valid object list")
            row = objs[objs["id"] == b]
            if row.size == 0:
                raise PlannerError(f"vehicle b (track {b}) is not in /perception/objects")
            r = row[0]
            # sigma(t) ~ sigma_x + sigma_vx * t: the linear growth of the predicted position spread
            obs = Obstacle(float(r["x"] - odom[0]), float(r["vx"]), float(r["y"]), float(r["ax"]),
                           float(r["length"]), float(r["width"]), math.sqrt(max(r["var_x"], 0.0)),
                           math.sqrt(max(r["var_vx"], 0.0)))
        return req, obs

    def publish(self, hdr: Header, x0: float, tr) -> tuple[MultiDOFJointTrajectory, Path]:
        msg = MultiDOFJointTrajectory(header=hdr, joint_names=["ego"])
        path = Path(header=hdr)
        for k, t in enumerate(tr.t):
            pt = MultiDOFJointTrajectoryPoint()
            tf = Transform()
            tf.translation.x, tf.translation.y = float(x0 + tr.x[0][k]), float(tr.y[0][k])
            yaw = math.atan2(tr.y[1][k], tr.x[1][k])
            tf.rotation.z, tf.rotation.w = math.sin(yaw / 2), math.cos(yaw / 2)
            vel, acc = Twist(), Twist()
            vel.linear.x, vel.linear.y = float(tr.x[1][k]), float(tr.y[1][k])
            acc.linear.x, acc.linear.y = float(tr.x[2][k]), float(tr.y[2][k])
            pt.transforms, pt.velocities, pt.accelerations = [tf], [vel], [acc]
            sec = int(t)
            pt.time_from_start = Duration(sec=sec, nanosec=int(round((t - sec) * 1e9)))
            msg.points.append(pt)
            ps = PoseStamped(header=hdr)
            ps.pose.position.x, ps.pose.position.y = tf.translation.x, tf.translation.y
            ps.pose.orientation = tf.rotation
            path.poses.append(ps)
        self.pub_traj.publish(msg)
        self.pub_path.publish(path)
        return msg, path

    def stats_extra(self) -> dict:
        return {"plans": self.plans}


def main() -> None:
    sys.exit(run(PlannerNode))


if __name__ == "__main__":
    main()
