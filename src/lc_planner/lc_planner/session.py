"""lc_planner's tick, ROS-free: the maneuver's request in, the trajectory to drive out.

The request's ``phase`` (lc_common.contract.Phase): NONE -> no trajectory; ADVISE / START -> a
fresh plan; HOLD -> the plan made at START again (the change being driven keeps its reference).
A request that cannot be planned gives no trajectory and a ``no_plan`` diagnostic naming the reason.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lc_common import contract as c
from lc_common.params import param
from lc_common.road import RoadParams, lane_centre, lane_index
from lc_common.sync import SyncParams
from lc_common.vehicle import VehicleParams

from .obstacle import Obstacle, PlannerError, Request, plan, trajectory


@dataclass(frozen=True)
class PlannerParams(SyncParams):
    a_acc_mps2: float = param(2.94, "m/s^2", 0.1, 10.0, "max longitudinal acceleration (eq. 4.2.36), 0.3 g")
    a_dec_mps2: float = param(-2.94, "m/s^2", -10.0, -0.1, "max longitudinal deceleration (eq. 4.2.36)")
    margin_m: float = param(0.2, "m", 0.0, 5.0, "added to each circle radius")
    sigma_k: float = param(2.0, "", 0.0, 10.0, "radius grows by sigma_k predicted standard deviations")
    samples: int = param(201, "", 21, 5001, "time samples of the a6 set (collision and bound checks)")
    publish_points: int = param(51, "", 2, 5001, "points of the published trajectory (lc_mpc interpolates; "
                                                 "each point costs the subscribers ~25 us to deserialise)")


@dataclass
class PlannerTick:
    trajectory: c.Trajectory             # empty: nothing requested or no plan
    diags: list[c.Diag] = field(default_factory=list)


class PlannerSession:
    def __init__(self, p: PlannerParams, road: RoadParams, vehicle: VehicleParams):
        self.p, self.road, self.vehicle = p, road, vehicle
        self.plans = 0
        self.held: c.Trajectory | None = None     # the plan of the change being driven

    def step(self, t_ns: int, request: c.Request | None, odom: c.Odom | None,
             objects: c.ObjectList | None) -> PlannerTick:
        phase = request.phase if request is not None else None
        if phase is c.Phase.NONE:
            self.held = None
            return PlannerTick(c.Trajectory.empty(t_ns))
        if phase is c.Phase.HOLD and self.held is not None:
            return PlannerTick(self.held.restamped(t_ns))
        try:
            if request is None:
                raise PlannerError("no valid request this tick")
            if phase is c.Phase.HOLD:
                raise PlannerError("hold without a plan of the change's start")
            if odom is None:
                raise PlannerError("no valid odometry")
            req, obs = self.build(request, odom, objects)
            p = plan(req, obs)
            if p.a6 is None:
                raise PlannerError(p.reason)
        except (PlannerError, ValueError, ArithmeticError) as exc:    # ArithmeticError: e.g. T near 0 underflows
            return PlannerTick(c.Trajectory.empty(t_ns), [c.Diag("no_plan", f"request not planned: {exc}", 2)])
        self.plans += 1
        tr = trajectory(req, p.a6, np.linspace(0.0, req.T_s, self.p.publish_points))
        out = c.Trajectory(t_ns, tr.t, odom.x_m + tr.x[0], tr.y[0], tr.x[1], tr.y[1], tr.x[2], tr.y[2])
        self.held = out if phase is c.Phase.START else None
        return PlannerTick(out)

    def build(self, r: c.Request, odom: c.Odom, objects: c.ObjectList | None) -> tuple[Request, Obstacle | None]:
        p, road = self.p, self.road
        lane = lane_index(odom.y_m, road.lane_width_m, road.lanes)
        y0 = lane_centre(lane, road.lane_width_m)
        req = Request(r.v0 if r.v0 is not None else odom.v_mps, r.v_ef, r.T, r.d, r.side * road.lane_width_m,
                      y0_m=y0, length_m=self.vehicle.length_m, width_m=self.vehicle.width_m,
                      a_acc_mps2=p.a_acc_mps2, a_dec_mps2=p.a_dec_mps2, margin_m=p.margin_m, sigma_k=p.sigma_k,
                      n_samples=p.samples)
        if r.obstacle_id < 0:
            return req, None
        if objects is None:
            raise PlannerError("vehicle b requested but no valid object list")
        row = objects.objects[objects.objects["id"] == r.obstacle_id]
        if row.size == 0:
            raise PlannerError(f"vehicle b (track {r.obstacle_id}) is not in /perception/objects")
        b = row[0]
        obs = Obstacle.tracked(b["x"] - odom.x_m, b["vx"], b["y"], b["ax"], b["length"], b["width"], b["var_x"],
                               b["var_vx"])
        return req, obs
