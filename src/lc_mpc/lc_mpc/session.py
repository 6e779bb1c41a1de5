"""lc_mpc's tick, ROS-free: the life of one tracked lane change and the MPC step within it.

A change begins at the indicator's rising edge and ends at the target lane's centre, or is aborted
back to the original lane (lc_common.lanechange: the rule lc_acc's E4/E14 apply to the same inputs,
so both switch on the same tick).  At the start the trajectory of that tick (the plan of the change
being driven) becomes the reference; one that is empty, goes to the other side, has non-monotonic
lateral positions or too few points is refused and the ACC's own law keeps control.  The MPC
starts bumpless (from the force applied now) and lets go on the plan's end state (``Tracking``).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lc_common import contract as c
from lc_common.lanechange import LaneChangeWatch
from lc_common.road import RoadParams, lane_index, merging_into
from lc_common.vehicle import VehicleParams

from .core import (LongitudinalMpc, LookupParams, MpcParams, PlanClock, Reference, SettleParams, Tracking,
                   TrajectoryError)


def reference_of(tr: c.Trajectory) -> Reference:
    if len(tr) == 0:
        raise TrajectoryError("empty trajectory (no plan for this change)")
    return Reference.from_arrays(tr.t, tr.x, tr.y, tr.vx[-1])


@dataclass
class MpcTick:
    force_n: float | None                    # None: no command this tick (the ACC's law is in charge)
    predicted_x_m: np.ndarray | None = None  # the predicted positions over the horizon, with a command
    reference: c.MpcReference | None = None
    diags: list[c.Diag] = field(default_factory=list)


class MpcSession:
    def __init__(self, p: MpcParams, vehicle: VehicleParams, road: RoadParams, lookup: LookupParams,
                 settle: SettleParams):
        self.p, self.vehicle, self.road, self.lookup, self.settle = p, vehicle, road, lookup, settle
        self.mpc = LongitudinalMpc(p, vehicle.mass_kg, vehicle.damping_n_s_per_m)
        self.watch = LaneChangeWatch.of(road)
        self.v_prev: float | None = None
        self.track: Tracking | None = None
        self.gap_limited = False
        self.solves = {"ok": 0, "failed": 0}
        self.failed = False        # the last solve failed: the next one starts from the force applied
        self.changes: list[dict] = []

    def step(self, t_ns: int, odom: c.Odom | None, objects: c.ObjectList | None, driver: c.DriverInput | None,
             trajectory: c.Trajectory | None) -> MpcTick:
        try:
            return self._step(t_ns, odom, objects, driver, trajectory)
        except Exception as exc:  # noqa: BLE001 - answer the tick anyway: lock-step must not stall
            self.track = None
            return MpcTick(None, diags=[c.Diag("internal_error", f"{type(exc).__name__}: {exc}", 2)])

    def _step(self, t_ns, odom, objects, driver, trajectory) -> MpcTick:
        if odom is None or driver is None:
            return MpcTick(None, diags=[] if self.track is None else [c.Diag(
                "bad_input", "no valid odometry or driver input: no MPC command (the ACC's fallback takes over)", 2)])
        t_s = t_ns * 1e-9
        lc = self.watch.update(driver.left, driver.right, odom.y_m, t_s)
        v_prev, self.v_prev = self.v_prev, odom.v_mps
        if lc is not None and lc.kind == "abort" and self.track is not None:
            self.track.record.update(release_s=t_s, how="abort")
            self.track = None
        if lc is not None and lc.kind == "start":
            if self.track is not None:
                # a new indicator while this change settles (D32): that one is over, the new one starts afresh
                self.track.record.update(release_s=t_s, how="new_change")
            self.track = None
            try:
                if trajectory is None:
                    raise TrajectoryError("no valid trajectory this tick")
                ref = reference_of(trajectory)
                if (ref.y[-1] - ref.y[0]) * lc.side <= 0:
                    raise TrajectoryError("the plan goes to the other side than the driver signals")
            except TrajectoryError as exc:
                self.changes.append({"start_s": t_s, "tracked": False, "reason": str(exc)})
                return MpcTick(None, diags=[c.Diag("bad_trajectory", f"no reference for the change the driver "
                                                                     f"began: {exc}", 2)])
            self.track = Tracking(PlanClock(ref, pace_min=self.lookup.pace_min), t_s, self.settle)
            self.gap_limited = False
            self.changes.append(self.track.record)
            self.restart_bumpless(v_prev, odom.v_mps)
        if self.track is None:
            return MpcTick(None)
        why, tau, x_ref = self.track.update(t_s, odom.x_m, odom.y_m, odom.v_mps, lc is not None and lc.kind == "end",
                                            self.gap_limited)
        if why:
            self.track = None
            return MpcTick(None)
        r = self.track.horizon(t_s, tau, self.p.np_steps, self.p.tick_s)
        leads, follower = self.neighbours(None if objects is None else objects.objects, odom)
        if self.failed and v_prev is not None:
            self.restart_bumpless(v_prev, odom.v_mps)     # the last tick lc_acc's law drove
        res = self.mpc.step(np.array([odom.x_m, odom.v_mps]), r, leads, follower)
        self.gap_limited = res.gap_limited
        self.solves["ok" if res.ok else "failed"] += 1
        self.failed = not res.ok
        if not res.ok:
            # never a held force: no command this tick, lc_acc's own law drives from the acceleration it applied
            return MpcTick(None, diags=[c.Diag("solver", f"{self.p.solver} {res.status}: no command this tick "
                                                         "(lc_acc's law drives)", 2)])
        return MpcTick(res.force_n, res.predicted_p, c.MpcReference(t_ns, x_ref, odom.y_m, float(tau)))

    def restart_bumpless(self, v_prev: float | None, v: float) -> None:
        """Start the moves from the force applied now, estimated from the last two speeds (eq. 2.1.1)."""
        a_now = 0.0 if v_prev is None else (v - v_prev) / self.p.tick_s
        self.mpc.reset(self.vehicle.mass_kg * a_now + self.vehicle.damping_n_s_per_m * v)

    def neighbours(self, objs: np.ndarray | None, odom: c.Odom) -> tuple[list, tuple | None]:
        """The nearest vehicle ahead (centre ahead of the ego's centre) in the lane the change started from and in
        its target lane, and the nearest behind in the target lane: by lane, not by role, because the roles follow
        the ego's lane and swap as it crosses.  In the target lane counts a car merging into it from the lane beyond
        (D45, lc_common.road.merging_into), as for lc_perception's roles."""
        if objs is None:
            return [], None
        ego_length = self.vehicle.length_m
        out, follower = [], None
        target = self.watch.target_lane
        in_lane = {self.watch.origin_lane: objs["lane"] == self.watch.origin_lane,
                   target: merging_into(objs["lane"], objs["y"], objs["vy"], target,
                                        1 if target > self.watch.origin_lane else -1, self.road)}
        r = objs[in_lane[target] & (objs["x"] <= odom.x_m)]
        if r.size:
            k = int(np.argmax(r["x"]))
            follower = (float(r["x"][k]), float(r["vx"][k]), 0.5 * (ego_length + float(r["length"][k])))
        # the original lane's lead matters until the ego's centre is over the line
        in_target = lane_index(odom.y_m, self.road.lane_width_m, self.road.lanes) == self.watch.target_lane
        for lane in (self.watch.target_lane,) if in_target else (self.watch.origin_lane, self.watch.target_lane):
            r = objs[in_lane[lane] & (objs["x"] > odom.x_m)]
            if r.size:
                k = int(np.argmin(r["x"]))
                out.append((float(r["x"][k]), float(r["vx"][k]), 0.5 * (ego_length + float(r["length"][k]))))
        return out, follower
