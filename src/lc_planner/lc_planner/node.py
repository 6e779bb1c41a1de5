"""lc_planner node: a lane-change request in, a time-parameterised trajectory out.

subscriptions -> contract decode -> synchroniser -> ``PlannerSession.step`` -> encode ->
publish (put together in wiring.py, which the headless engine runs too).  Inputs (exact-stamp
synchronised in lock-step): /maneuver/request (its tick in the value ``stamp_ns``), /vehicle/odom
and /perception/objects (vehicle b's state and its variances).  Outputs, one per request (every
tick in lock-step): /planner/trajectory and /planner/path (for display); an empty trajectory when
nothing is requested or no plan exists.
"""
from __future__ import annotations

import sys

from lc_common.rosnode import LcNode, run

from .wiring import NAME, wire


class PlannerNode(LcNode):
    def __init__(self):
        super().__init__(NAME)
        self.wire(wire(self.load_params))


def main() -> None:
    sys.exit(run(PlannerNode))


if __name__ == "__main__":
    main()
