"""lc_mpc node: during a lane change, the longitudinal force that makes the ego end where
the planned trajectory says, for the lateral position the driver has reached (thesis ch. 5).

Inputs, exact-stamp synchronised (lock-step): /vehicle/odom, /perception/objects,
/driver/input and /planner/trajectory (lc_planner answers every tick).  The change
begins at the indicator's rising edge and ends at the target lane's centre (or back in
the original lane): lc_common.lanechange, the rule lc_acc's E4/E14 apply to the same
inputs, so both switch on the same tick.  At the start the trajectory of that tick (the
plan of the change being driven) becomes the reference; one with non-monotonic lateral
positions, too few points or NaN is refused on /diagnostics and the ACC's own law keeps
control.  Outputs every tick: /mpc/cmd (WrenchStamped force.x in frame base_link while
a change is tracked; frame_id "" = no command this tick, the lock-step answer only) and,
with a command, /mpc/prediction (nav_msgs/Path of the predicted positions) and
/mpc/reference (geometry_msgs/PointStamped: x the look-up reference position now, y the
driver's lateral position, z the plan time tau).
"""
from __future__ import annotations

import math
import sys
from dataclasses import dataclass

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import PointStamped, PoseStamped, WrenchStamped
from nav_msgs.msg import Odometry, Path
from sensor_msgs.msg import Joy, PointCloud2
from std_msgs.msg import Header
from trajectory_msgs.msg import MultiDOFJointTrajectory

from lc_common.lanechange import LaneChangeWatch, lateral_tol_param
from lc_common.params import param
from lc_common.road import lane_index
from lc_common.rosnode import LcNode, run, stamp_ns, to_stamp
from lc_common.sync import SyncParams
from lc_common.vehicle import VehicleParams
from lc_perception.tracker import PERCEPTION_FIELDS

from .core import (LongitudinalMpc, LookupParams, MpcParams, PlanClock, Reference, SettleParams, Tracking,
                   TrajectoryError)


@dataclass(frozen=True)
class MpcNodeParams(SyncParams):
    ego_length_m: float = param(4.8, "m", 2.0, 25.0, "ego length, for the gap to the leads")
    lane_width_m: float = param(3.7, "m", 2.5, 5.0, "lane width")
    lanes: int = param(2, "", 1, 6, "number of lanes (0 = rightmost)")
    lc_lateral_tol_m: float = lateral_tol_param()


def reference_of(msg: MultiDOFJointTrajectory) -> Reference:
    if not msg.points:
        raise TrajectoryError("empty trajectory (no plan for this change)")
    t = [p.time_from_start.sec + p.time_from_start.nanosec * 1e-9 for p in msg.points]
    x = [p.transforms[0].translation.x if p.transforms else math.nan for p in msg.points]
    y = [p.transforms[0].translation.y if p.transforms else math.nan for p in msg.points]
    v_end = msg.points[-1].velocities[0].linear.x if msg.points[-1].velocities else math.nan
    return Reference.from_arrays(t, x, y, v_end)


class MpcNode(LcNode):
    def __init__(self):
        super().__init__("lc_mpc", MpcNodeParams)
        self.p = self.load_params(MpcParams, "mpc.")
        veh = self.load_params(VehicleParams, "vehicle.")
        self.mpc = LongitudinalMpc(self.p, veh.mass_kg, veh.damping_n_s_per_m)
        self.alpha, self.mass = veh.damping_n_s_per_m, veh.mass_kg
        self.v_prev: float | None = None
        n = self.params
        self.watch = LaneChangeWatch(n.lane_width_m, n.lanes, n.lc_lateral_tol_m)
        self.sync = n.input_sync_for(("odom", "objects", "driver", "trajectory"), "objects")
        self.pub_cmd = self.publisher(WrenchStamped, "/mpc/cmd")
        self.pub_pred = self.publisher(Path, "/mpc/prediction")
        self.pub_ref = self.publisher(PointStamped, "/mpc/reference")
        self.subscription(Odometry, "/vehicle/odom", self.on_odom)
        self.subscription(PointCloud2, "/perception/objects", self.on_objects)
        self.subscription(Joy, "/driver/input", self.on_driver)
        self.subscription(MultiDOFJointTrajectory, "/planner/trajectory", self.on_traj)
        self.settle = self.load_params(SettleParams, "settle.")
        self.lookup = self.load_params(LookupParams, "lookup.")
        self.track: Tracking | None = None
        self.gap_limited = False
        self.solves = {"ok": 0, "failed": 0}
        self.changes: list[dict] = []

    def on_traj(self, msg: MultiDOFJointTrajectory) -> None:
        self.feed("trajectory", stamp_ns(msg.header.stamp), msg)   # decoded only when a change starts

    def on_odom(self, msg: Odometry) -> None:
        v = (msg.pose.pose.position.x, msg.pose.pose.position.y, msg.twist.twist.linear.x)
        self.feed("odom", stamp_ns(msg.header.stamp), v if all(map(math.isfinite, v)) else None)

    def on_objects(self, msg: PointCloud2) -> None:
        self.feed("objects", stamp_ns(msg.header.stamp), self.decode_objects(msg, PERCEPTION_FIELDS))

    def on_driver(self, msg: Joy) -> None:
        ok = len(msg.buttons) >= 2
        self.feed("driver", stamp_ns(msg.header.stamp), (bool(msg.buttons[0]), bool(msg.buttons[1])) if ok else None)

    def step(self, t_ns: int, inputs: dict) -> None:
        self.now_ns = t_ns
        try:
            force, pred, ref = self._step(t_ns, inputs)
        except Exception as exc:  # noqa: BLE001 - answer the tick anyway: lock-step must not stall
            self.warn("internal_error", f"{type(exc).__name__}: {exc}", level=2)
            self.track, force, pred, ref = None, None, None, None
        cmd = WrenchStamped(header=Header(stamp=to_stamp(Time, t_ns), frame_id="base_link" if force is not None else ""))
        cmd.wrench.force.x = float(force) if force is not None else 0.0
        self.pub_cmd.publish(cmd)
        if pred is not None:
            self.pub_pred.publish(pred)
            self.pub_ref.publish(ref)

    def _step(self, t_ns: int, inputs: dict):
        odom, drv = inputs["odom"], inputs["driver"]
        if odom is None or drv is None:
            if self.track is not None:
                self.warn("bad_input", "no valid odometry or driver input: no MPC command (the ACC's fallback "
                                       "takes over)", level=2)
            return None, None, None
        lc = self.watch.update(drv[0], drv[1], odom[1])
        t_s = t_ns * 1e-9
        v_prev, self.v_prev = self.v_prev, odom[2]
        if lc is not None and lc.kind == "abort" and self.track is not None:
            self.track.record.update(release_s=t_s, how="abort")
            self.track = None
        if lc is not None and lc.kind == "start":
            self.track = None
            try:
                if inputs["trajectory"] is None:
                    raise TrajectoryError("no valid trajectory this tick")
                ref = reference_of(inputs["trajectory"])
                if (ref.y[-1] - ref.y[0]) * lc.side <= 0:
                    raise TrajectoryError("the plan goes to the other side than the driver signals")
            except TrajectoryError as exc:
                self.changes.append({"start_s": t_s, "tracked": False, "reason": str(exc)})
                self.warn("bad_trajectory", f"no reference for the change the driver began: {exc}", level=2)
                return None, None, None
            self.track, self.gap_limited = Tracking(PlanClock(ref, pace_min=self.lookup.pace_min), t_s, self.settle), False
            self.changes.append(self.track.record)
            # bumpless: start from the force applied now, estimated from the last two speeds
            a_now = 0.0 if v_prev is None else (odom[2] - v_prev) / self.p.dt_s
            self.mpc.reset(self.mass * a_now + self.alpha * odom[2])
        if self.track is None:
            return None, None, None
        why, tau, x_ref = self.track.update(t_s, odom[0], odom[1], odom[2], lc is not None and lc.kind == "end",
                                            self.gap_limited)
        if why:
            self.track = None
            return None, None, None
        r = self.track.horizon(t_s, tau, self.p.np_steps, self.p.dt_s)
        leads, follower = self.neighbours(inputs["objects"], odom)
        res = self.mpc.step(np.array([odom[0], odom[2]]), r, leads, follower)
        self.gap_limited = res.gap_limited
        self.solves["ok" if res.ok else "failed"] += 1
        if not res.ok:
            self.warn("solver", f"{self.p.solver} {res.status}: holding the previous plan's next move", level=2)
        path = Path(header=Header(stamp=to_stamp(Time, t_ns), frame_id="map"))
        for p in res.predicted_p:
            ps = PoseStamped(header=path.header)
            ps.pose.position.x, ps.pose.position.y = float(p), float(odom[1])
            ps.pose.orientation.w = 1.0
            path.poses.append(ps)
        ref = PointStamped(header=path.header)
        ref.point.x, ref.point.y, ref.point.z = x_ref, float(odom[1]), float(tau)
        return res.force_n, path, ref

    def neighbours(self, objs, odom) -> tuple[list, tuple | None]:
        """The nearest vehicle ahead (centre ahead of the ego's centre) in the lane the change
        started from and in its target lane, and the nearest behind in the target lane: by
        lane, not by role, because the roles follow the ego's lane and swap as it crosses."""
        if objs is None:
            return [], None
        out, follower = [], None
        r = objs[(objs["lane"] == self.watch.target_lane) & (objs["x"] <= odom[0])]
        if r.size:
            k = int(np.argmax(r["x"]))
            follower = (float(r["x"][k]), float(r["vx"][k]), 0.5 * (self.params.ego_length_m + float(r["length"][k])))
        # the original lane's lead matters until the ego's centre is over the line
        in_target = lane_index(odom[1], self.params.lane_width_m, self.params.lanes) == self.watch.target_lane
        for lane in (self.watch.target_lane,) if in_target else (self.watch.origin_lane, self.watch.target_lane):
            r = objs[(objs["lane"] == lane) & (objs["x"] > odom[0])]
            if r.size:
                k = int(np.argmin(r["x"]))
                out.append((float(r["x"][k]), float(r["vx"][k]), 0.5 * (self.params.ego_length_m + float(r["length"][k]))))
        return out, follower

    def stats_extra(self) -> dict:
        return {"solves": self.solves, "changes": self.changes}


def main() -> None:
    sys.exit(run(MpcNode))


if __name__ == "__main__":
    main()
