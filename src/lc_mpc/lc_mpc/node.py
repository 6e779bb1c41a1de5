"""lc_mpc node: during a lane change, the longitudinal force that makes the ego end where
the planned trajectory says, for the lateral position the driver has reached.

Inputs: /vehicle/odom and /perception/objects (exact-stamp synchronised), the latest
/planner/trajectory and /acc/state.  When the ACC enters LANE_CHANGE the newest
non-empty trajectory becomes the reference (a trajectory with non-monotonic lateral
positions, too few points or NaN is refused with a diagnostic, and the ACC's own law
keeps control).  Outputs while in LANE_CHANGE: /mpc/cmd (WrenchStamped force.x) and
/mpc/prediction (nav_msgs/Path of the predicted positions).
"""
from __future__ import annotations

import math
import sys

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import PoseStamped, WrenchStamped
from nav_msgs.msg import Odometry, Path
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Header, String
from trajectory_msgs.msg import MultiDOFJointTrajectory

from lc_common.rosnode import LcNode, run, stamp_ns, to_stamp
from lc_common.sync import InputSync
from lc_common.vehicle import VehicleParams
from lc_perception.tracker import PERCEPTION_FIELDS

from .core import LongitudinalMpc, MpcParams, PlanClock, Reference, TrajectoryError


def reference_of(msg: MultiDOFJointTrajectory) -> Reference:
    if not msg.points:
        raise TrajectoryError("empty trajectory")
    t = [p.time_from_start.sec + p.time_from_start.nanosec * 1e-9 for p in msg.points]
    x = [p.transforms[0].translation.x if p.transforms else math.nan for p in msg.points]
    y = [p.transforms[0].translation.y if p.transforms else math.nan for p in msg.points]
    v_end = msg.points[-1].velocities[0].linear.x if msg.points[-1].velocities else math.nan
    return Reference.from_arrays(t, x, y, v_end)


class MpcNode(LcNode):
    def __init__(self):
        super().__init__("lc_mpc")
        self.p = self.load_params(MpcParams, "mpc.")
        veh = self.load_params(VehicleParams, "vehicle.")
        self.mpc = LongitudinalMpc(self.p, veh.mass_kg, veh.damping_n_s_per_m)
        self.alpha = veh.damping_n_s_per_m
        self.ego_length_m = self.declare_parameter("ego_length_m", 4.8).value
        self.sync = InputSync(("odom", "objects"), "objects", "exact", 0.2)
        self.pub_cmd = self.publisher(WrenchStamped, "/mpc/cmd")
        self.pub_pred = self.publisher(Path, "/mpc/prediction")
        self.subscription(Odometry, "/vehicle/odom", self.on_odom)
        self.subscription(PointCloud2, "/perception/objects", self.on_objects)
        self.subscription(MultiDOFJointTrajectory, "/planner/trajectory", self.on_traj, required=False)
        self.subscription(String, "/acc/state", self.on_acc, required=False)
        self.latest_traj: MultiDOFJointTrajectory | None = None
        self.acc_state = "CRUISE"
        self.clock: PlanClock | None = None
        self.t_start = 0
        self.solves = {"ok": 0, "failed": 0}

    def on_traj(self, msg: MultiDOFJointTrajectory) -> None:
        if msg.points:
            self.latest_traj = msg

    def on_acc(self, msg: String) -> None:
        self.acc_state = msg.data
        if msg.data != "LANE_CHANGE":
            self.clock = None

    def on_odom(self, msg: Odometry) -> None:
        v = (msg.pose.pose.position.x, msg.pose.pose.position.y, msg.twist.twist.linear.x)
        self.feed("odom", stamp_ns(msg.header.stamp), v if all(map(math.isfinite, v)) else None)

    def on_objects(self, msg: PointCloud2) -> None:
        objs = self.decode_objects(msg, PERCEPTION_FIELDS)
        self.feed("objects", stamp_ns(msg.header.stamp), objs)


    def step(self, t_ns: int, inputs: dict) -> None:
        self.now_ns = t_ns
        if self.acc_state != "LANE_CHANGE":
            return
        odom = inputs["odom"]
        if odom is None:
            self.warn("bad_odom", "no valid odometry: no MPC command (the ACC's fallback takes over)", level=2)
            return
        if self.clock is None:
            try:
                if self.latest_traj is None:
                    raise TrajectoryError("no trajectory planned")
                self.clock = PlanClock(reference_of(self.latest_traj))
            except TrajectoryError as exc:
                self.warn("bad_trajectory", f"trajectory refused: {exc}", level=2)
                return
            self.t_start = t_ns
            self.mpc.reset(self.alpha * odom[2])
        ref = self.clock.ref
        tau = self.clock.tau((t_ns - self.t_start) * 1e-9, odom[1])
        leads = self.leads(inputs["objects"], odom)
        res = self.mpc.step(np.array([odom[0], odom[2]]), ref.horizon(tau, self.p.np_steps, self.p.dt_s), leads)
        self.solves["ok" if res.ok else "failed"] += 1
        if not res.ok:
            self.warn("solver", f"OSQP {res.status}: holding the previous plan's next move", level=2)
        hdr = Header(stamp=to_stamp(Time, t_ns), frame_id="base_link")
        cmd = WrenchStamped(header=hdr)
        cmd.wrench.force.x = res.force_n
        self.pub_cmd.publish(cmd)
        path = Path(header=Header(stamp=hdr.stamp, frame_id="map"))
        for p in res.predicted_p:
            ps = PoseStamped(header=path.header)
            ps.pose.position.x, ps.pose.position.y = float(p), float(odom[1])
            ps.pose.orientation.w = 1.0
            path.poses.append(ps)
        self.pub_pred.publish(path)

    def leads(self, objs, odom) -> list:
        """The nearest vehicles ahead in the current and the target lane (roles 1, 2 and 4)."""
        if objs is None:
            return []
        out = []
        for role in (1, 2, 4):
            r = objs[(objs["role"] == role)]
            if r.size:
                out.append((float(r["x"][0]), float(r["vx"][0]), 0.5 * (self.ego_length_m + float(r["length"][0]))))
        return out[:2]

    def stats_extra(self) -> dict:
        return {"solves": self.solves}


def main() -> None:
    sys.exit(run(MpcNode))


if __name__ == "__main__":
    main()
