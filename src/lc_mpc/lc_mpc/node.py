"""lc_mpc node: during a lane change, the longitudinal force that makes the ego end where the
planned trajectory says, for the lateral position the driver has reached (thesis ch. 5).

subscriptions -> contract decode -> synchroniser -> ``MpcSession.step`` -> encode -> publish.
Inputs, exact-stamp synchronised (lock-step): /vehicle/odom, /perception/objects, /driver/input
and /planner/trajectory (lc_planner answers every tick).  Outputs every tick: /mpc/cmd (force.x
in frame base_link while a change is tracked; frame_id "" = no command this tick, the lock-step
answer only) and, with a command, /mpc/prediction and /mpc/reference (lc_common.contract).
"""
from __future__ import annotations

import sys

from lc_common import contract as c
from lc_common.rosnode import LcNode, run
from lc_common.sync import SyncParams

from .core import LookupParams, MpcParams, SettleParams
from .session import MpcSession


class MpcNode(LcNode):
    def __init__(self):
        super().__init__("lc_mpc", SyncParams)
        self.load_shared(road=True, vehicle=True)
        self.session = MpcSession(self.load_params(MpcParams, "mpc."), self.vehicle, self.road,
                                  self.load_params(LookupParams, "lookup."), self.load_params(SettleParams, "settle."))
        self.sync = self.params.input_sync_for(("odom", "objects", "driver", "trajectory"), "objects")
        self.pub_cmd = self.output(c.MPC_CMD)
        self.pub_pred = self.output(c.MPC_PREDICTION)
        self.pub_ref = self.output(c.MPC_REFERENCE)
        self.input("odom", c.ODOM, c.decode_odom)
        self.input("objects", c.PERCEPTION, lambda m: c.decode_objects(m, c.PERCEPTION_FIELDS))
        self.input("driver", c.DRIVER, c.decode_driver)
        self.input("trajectory", c.TRAJECTORY, c.decode_trajectory)

    def step(self, t_ns: int, inputs: dict) -> None:
        self.now_ns = t_ns
        out = self.session.step(t_ns, **inputs)
        self.report(out.diags)
        self.pub_cmd.publish(c.encode_command(c.Command(t_ns, out.force_n)))
        if out.predicted_x_m is not None:
            self.pub_pred.publish(c.encode_prediction(t_ns, out.predicted_x_m, out.reference.y_m))
            self.pub_ref.publish(c.encode_reference(out.reference))

    def stats_extra(self) -> dict:
        return {"solves": self.session.solves, "changes": self.session.changes}


def main() -> None:
    sys.exit(run(MpcNode))


if __name__ == "__main__":
    main()
