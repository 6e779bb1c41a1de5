"""lc_maneuver node: the decision of every tick, the driver's advice, the planner's request.

subscriptions -> contract decode -> synchroniser -> ``ManeuverSession.step`` -> encode ->
publish (put together in wiring.py, which the headless engine runs too).  Inputs (exact-stamp
synchronised): /perception/objects (roles a and the b candidates), /vehicle/odom, /driver/input
(set speed, indicators).  Outputs every tick: /maneuver/state, /maneuver/advice and
/maneuver/request for lc_planner, whose ``phase`` says what to do (lc_common.contract.Phase; the
session's Commitment machine decides it).
"""
from __future__ import annotations

import sys

from lc_common.rosnode import LcNode, run

from .wiring import NAME, wire


class ManeuverNode(LcNode):
    def __init__(self):
        super().__init__(NAME)
        self.wire(wire(self.load_params))


def main() -> None:
    sys.exit(run(ManeuverNode))


if __name__ == "__main__":
    main()
