"""lc_mpc node: during a lane change, the longitudinal force that makes the ego end where the
planned trajectory says, for the lateral position the driver has reached (thesis ch. 5).

subscriptions -> contract decode -> synchroniser -> ``MpcSession.step`` -> encode -> publish (put
together in wiring.py, which the headless engine runs too).  Inputs, exact-stamp synchronised
(lock-step): /vehicle/odom, /perception/objects, /driver/input and /planner/trajectory (lc_planner
answers every tick).  Outputs every tick: /mpc/cmd (force.x in frame base_link while a change is
tracked; frame_id "" = no command this tick, the lock-step answer only) and, with a command,
/mpc/prediction and /mpc/reference (lc_common.contract).
"""
from __future__ import annotations

import sys

from lc_common.rosnode import LcNode, run

from .wiring import NAME, wire


class MpcNode(LcNode):
    def __init__(self):
        super().__init__(NAME)
        self.wire(wire(self.load_params))


def main() -> None:
    sys.exit(run(MpcNode))


if __name__ == "__main__":
    main()
