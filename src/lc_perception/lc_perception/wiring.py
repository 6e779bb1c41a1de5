"""lc_perception put together, ROS-free (lc_common.wiring): /sensing/objects + /vehicle/odom in, the tracked
/perception/objects out.  The ROS node (node.py) and the headless engine both run ``wire``'s result."""
from __future__ import annotations

from dataclasses import dataclass

from lc_common import contract as c
from lc_common.road import RoadParams
from lc_common.sync import SyncParams
from lc_common.wiring import EVERY, Input, Outputs, Wiring

from .session import PerceptionSession
from .tracker import TrackerParams

NAME = "lc_perception"


@dataclass(frozen=True)
class PerceptionNodeParams(SyncParams):
    """The input synchronisation only; the tracker's parameters are under ``tracker.``."""


def wire(load) -> Wiring:
    """``load(cls, prefix)``: the node's parameters (ROS parameters, or lc_common.wiring.ParamFiles)."""
    n = load(PerceptionNodeParams, "")
    session = PerceptionSession(load(TrackerParams, "tracker."), load(RoadParams, "road."))

    def encode(t_ns: int, out, how: Outputs = EVERY) -> list:
        if out.objects is None:
            return []
        return [(c.PERCEPTION, how.emit(c.PERCEPTION, c.ObjectList(t_ns, out.objects, out.degraded),
                                        lambda ol: c.encode_objects(ol.t_ns, ol.objects, ol.degraded)))]

    return Wiring(NAME, n, session, n.input_sync_for(("odom", "objects"), "objects"),
                  (Input("odom", c.ODOM), Input("objects", c.SENSING)),
                  (c.PERCEPTION,), encode,
                  stats=lambda: {"frames": session.frames, "tracks_created": session.tracker.next_id - 1})
