"""lc_perception node: /sensing/objects + /vehicle/odom in, tracked /perception/objects out.

subscriptions -> contract decode -> synchroniser -> ``PerceptionSession.step`` -> encode ->
publish.  The output carries the track state, its variances, the lane and the role of each
confirmed track (lc_common.contract).  A refused input (NaN, missing or mistyped fields, wrong
frame, implausible values, time going backwards) is reported on /diagnostics; the tracks
survive (predicted, not deleted) and, in lock-step, the tick is still answered with the
predicted tracks, flagged degraded, so that the controllers downstream keep running and
know not to accelerate on them.
"""
from __future__ import annotations

import sys
from dataclasses import dataclass

from lc_common import contract as c
from lc_common.rosnode import LcNode, run
from lc_common.sync import SyncParams

from .session import PerceptionSession
from .tracker import TrackerParams


@dataclass(frozen=True)
class PerceptionNodeParams(SyncParams):
    """The input synchronisation only; the tracker's parameters are under ``tracker.``."""


class PerceptionNode(LcNode):
    def __init__(self):
        super().__init__("lc_perception", PerceptionNodeParams)
        self.load_shared(road=True)
        self.session = PerceptionSession(self.load_params(TrackerParams, "tracker."), self.road)
        self.sync = self.params.input_sync_for(("odom", "objects"), "objects")
        self.pub = self.output(c.PERCEPTION)
        self.input("odom", c.ODOM, c.decode_odom)
        self.input("objects", c.SENSING, lambda m: c.decode_objects(m, c.SENSING_FIELDS))

    def step(self, t_ns: int, inputs: dict) -> None:
        self.now_ns = t_ns
        out = self.session.step(t_ns, inputs["odom"], inputs["objects"])
        self.report(out.diags)
        if out.objects is not None:
            self.pub.publish(c.encode_objects(t_ns, out.objects, out.degraded))

    def stats_extra(self) -> dict:
        return {"frames": self.session.frames, "tracks_created": self.session.tracker.next_id - 1}


def main() -> None:
    sys.exit(run(PerceptionNode))


if __name__ == "__main__":
    main()
