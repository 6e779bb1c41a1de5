"""lc_perception node: /sensing/objects + /vehicle/odom in, tracked /perception/objects out.

subscriptions -> contract decode -> synchroniser -> ``PerceptionSession.step`` -> encode ->
publish (put together in wiring.py, which the headless engine runs too).  The output carries the
track state, its variances, the lane and the role of each confirmed track (lc_common.contract).
A refused input (NaN, missing or mistyped fields, wrong frame, implausible values, time going
backwards) is reported on /diagnostics; the tracks survive (predicted, not deleted) and, in
lock-step, the tick is still answered with the predicted tracks, flagged degraded, so that the
controllers downstream keep running and know not to accelerate on them.
"""
from __future__ import annotations

import sys

from lc_common.rosnode import LcNode, run

from .wiring import NAME, wire


class PerceptionNode(LcNode):
    def __init__(self):
        super().__init__(NAME)
        self.wire(wire(self.load_params))


def main() -> None:
    sys.exit(run(PerceptionNode))


if __name__ == "__main__":
    main()
