"""lc_planner put together, ROS-free (lc_common.wiring): a lane-change request in, a time-parameterised
trajectory out.  The ROS node (node.py) and the headless engine both run ``wire``'s result."""
from __future__ import annotations

from lc_common import contract as c
from lc_common.road import RoadParams
from lc_common.vehicle import VehicleParams
from lc_common.wiring import EVERY, Input, Outputs, Wiring

from .session import PlannerParams, PlannerSession

NAME = "lc_planner"


def wire(load) -> Wiring:
    """``load(cls, prefix)``: the node's parameters (ROS parameters, or lc_common.wiring.ParamFiles)."""
    p = load(PlannerParams, "")
    session = PlannerSession(p, load(RoadParams, "road."), load(VehicleParams, "vehicle."))

    def encode(t_ns: int, out, how: Outputs = EVERY) -> list:
        msgs = [(c.TRAJECTORY, how.emit(c.TRAJECTORY, out.trajectory, c.encode_plan))]
        if how.wanted(c.PLANNER_PATH):
            msgs.append((c.PLANNER_PATH, c.encode_path(out.trajectory)))
        return msgs

    return Wiring(NAME, p, session, p.input_sync_for(("request", "odom", "objects"), "request"),
                  (Input("request", c.REQUEST), Input("odom", c.ODOM), Input("objects", c.PERCEPTION)),
                  (c.TRAJECTORY, c.PLANNER_PATH), encode, stats=lambda: {"plans": session.plans})
