"""lc_maneuver put together, ROS-free (lc_common.wiring): the decision of every tick, the driver's advice and
the planner's request.  The ROS node (node.py) and the headless engine both run ``wire``'s result."""
from __future__ import annotations

from dataclasses import dataclass

from lc_common import contract as c
from lc_common.params import param
from lc_common.road import RoadParams
from lc_common.sync import SyncParams
from lc_common.vehicle import VehicleParams
from lc_common.wiring import EVERY, Input, Outputs, Wiring

from .fsm import ManeuverParams
from .session import ManeuverSession

NAME = "lc_maneuver"


@dataclass(frozen=True)
class ManeuverNodeParams(SyncParams):
    advise_after_s: float = param(0.3, "s", 0.0, 5.0, "a change is advised after it held this long")
    withdraw_after_s: float = param(0.3, "s", 0.0, 5.0, "advice is withdrawn after no change held this long")


def wire(load) -> Wiring:
    """``load(cls, prefix)``: the node's parameters (ROS parameters, or lc_common.wiring.ParamFiles)."""
    n = load(ManeuverNodeParams, "")
    session = ManeuverSession(load(ManeuverParams, "maneuver."), load(RoadParams, "road."),
                              load(VehicleParams, "vehicle."), n.advise_after_s, n.withdraw_after_s)

    def encode(t_ns: int, out, how: Outputs = EVERY) -> list:
        return [(c.MANEUVER_STATE, c.encode_state(out.state)),
                (c.ADVICE, how.emit(c.ADVICE, out.advice, c.encode_advice)),
                (c.REQUEST, how.emit(c.REQUEST, out.request, c.encode_request))]

    def describe(out) -> str | None:
        tr = out.transition
        return f"t={tr['t_s']:.2f}s {tr['event']} -> {tr['state']} ({tr['reason']})" if tr else None

    return Wiring(NAME, n, session, n.input_sync_for(("objects", "odom", "driver"), "objects"),
                  (Input("objects", c.PERCEPTION), Input("odom", c.ODOM), Input("driver", c.DRIVER)),
                  (c.MANEUVER_STATE, c.ADVICE, c.REQUEST), encode,
                  stats=lambda: {"transitions": session.transitions, "commitment": session.commit.log},
                  describe=describe)
