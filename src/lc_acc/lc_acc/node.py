"""lc_acc node: messages in, ``AccSession.step()``, one force command out.

subscriptions -> contract decode -> synchroniser -> session -> encode -> publish (put together in
wiring.py, which the headless engine runs too).  Inputs (exact-stamp synchronised): /vehicle/odom,
the object list (``objects_topic``), /driver/input, and with ``use_maneuver`` /maneuver/advice, with
``use_mpc`` /mpc/cmd (lc_mpc answers every tick, frame_id "" when it has no command), whose force is
forwarded while in LANE_CHANGE.  Outputs: /control/cmd (WrenchStamped, force.x in N, stamped with
the inputs' time: the lock-step answer), /control/accel (the same command as an acceleration),
/acc/state and /acc/status (the state with the tick's stamp).
"""
from __future__ import annotations

import sys

from lc_common.rosnode import LcNode, run

from .wiring import NAME, wire


class AccNode(LcNode):
    def __init__(self):
        super().__init__(NAME)
        self.wire(wire(self.load_params))


def main() -> None:
    sys.exit(run(AccNode))


if __name__ == "__main__":
    main()
