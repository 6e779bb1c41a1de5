"""lc_mpc put together, ROS-free (lc_common.wiring): during a lane change, the longitudinal force that makes
the ego end where the plan says.  The ROS node (node.py) and the headless engine both run ``wire``'s result."""
from __future__ import annotations

from lc_common import contract as c
from lc_common.road import RoadParams
from lc_common.sync import SyncParams
from lc_common.vehicle import VehicleParams
from lc_common.wiring import EVERY, Input, Outputs, Wiring

from .core import LookupParams, MpcParams, SettleParams
from .session import MpcSession

NAME = "lc_mpc"


def wire(load) -> Wiring:
    """``load(cls, prefix)``: the node's parameters (ROS parameters, or lc_common.wiring.ParamFiles)."""
    n = load(SyncParams, "")
    session = MpcSession(load(MpcParams, "mpc."), load(VehicleParams, "vehicle."), load(RoadParams, "road."),
                         load(LookupParams, "lookup."), load(SettleParams, "settle."))

    def encode(t_ns: int, out, how: Outputs = EVERY) -> list:
        msgs = [(c.MPC_CMD, how.emit(c.MPC_CMD, c.Command(t_ns, out.force_n), c.encode_command))]
        if out.predicted_x_m is not None:
            if how.wanted(c.MPC_PREDICTION):
                msgs.append((c.MPC_PREDICTION, c.encode_prediction(t_ns, out.predicted_x_m, out.reference.y_m)))
            msgs.append((c.MPC_REFERENCE, c.encode_reference(out.reference)))
        return msgs

    return Wiring(NAME, n, session, n.input_sync_for(("odom", "objects", "driver", "trajectory"), "objects"),
                  (Input("odom", c.ODOM), Input("objects", c.PERCEPTION), Input("driver", c.DRIVER),
                   Input("trajectory", c.TRAJECTORY)),
                  (c.MPC_CMD, c.MPC_PREDICTION, c.MPC_REFERENCE), encode,
                  stats=lambda: {"solves": session.solves, "changes": session.changes})
