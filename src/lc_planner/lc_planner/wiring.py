"""lc_planner put together, ROS-free (lc_common.wiring): a lane-change request in, a time-parameterised
trajectory out.  The ROS node (node.py) and the headless engine both run ``wire``'s result."""
from __future__ import annotations

from lc_common import contract as c
from lc_common.road import RoadParams
from lc_common.vehicle import VehicleParams
from lc_common.wiring import Input, Wiring

from .session import PlannerParams, PlannerSession

NAME = "lc_planner"


def wire(load) -> Wiring:
    """``load(cls, prefix)``: the node's parameters (ROS parameters, or lc_common.wiring.ParamFiles)."""
    p = load(PlannerParams, "")
    session = PlannerSession(p, load(RoadParams, "road."), load(VehicleParams, "vehicle."))

    def encode(t_ns: int, out) -> list:
        traj, path = c.encode_trajectory(out.trajectory)
        return [(c.TRAJECTORY, traj), (c.PLANNER_PATH, path)]

    return Wiring(NAME, p, session, p.input_sync_for(("request", "odom", "objects"), "request"),
                  (Input("request", c.REQUEST, c.decode_request), Input("odom", c.ODOM, c.decode_odom),
                   Input("objects", c.PERCEPTION, lambda m: c.decode_objects(m, c.PERCEPTION_FIELDS))),
                  (c.TRAJECTORY, c.PLANNER_PATH), encode, stats=lambda: {"plans": session.plans})
