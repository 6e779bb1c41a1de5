"""lc_perception node: /sensing/objects + /vehicle/odom in, tracked /perception/objects out.

The output carries the track state, its variances, the lane and the role of each
confirmed track (docs/interfaces.md).  A refused input (NaN, missing or mistyped
fields, wrong frame, time going backwards) is reported on /diagnostics; the tracks
survive and, in lock-step, the tick is still answered with the predicted tracks so
that the controllers downstream keep running.
"""
from __future__ import annotations

import math
import sys
from dataclasses import dataclass

import numpy as np
from builtin_interfaces.msg import Time
from nav_msgs.msg import Odometry
from sensor_msgs.msg import PointCloud2, PointField
from std_msgs.msg import Header

from lc_common.cloud import SENSING_FIELDS, dtype_of, encode
from lc_common.rosnode import LcNode, run, stamp_ns, to_stamp
from lc_common.sync import SyncParams

from .tracker import Tracker, TrackerParams


NO_DETECTIONS = np.zeros(0, dtype=dtype_of(SENSING_FIELDS))


@dataclass(frozen=True)
class PerceptionNodeParams(SyncParams):
    """The input synchronisation only; the tracker's parameters are under ``tracker.``."""


class PerceptionNode(LcNode):
    def __init__(self):
        super().__init__("lc_perception", PerceptionNodeParams)
        self.tracker = Tracker(self.load_params(TrackerParams, "tracker."))
        self.sync = self.params.input_sync_for(("odom", "objects"), "objects")
        self.pub = self.publisher(PointCloud2, "/perception/objects")
        self.subscription(Odometry, "/vehicle/odom", self.on_odom)
        self.subscription(PointCloud2, "/sensing/objects", self.on_objects)
        self.frames = 0

    def on_odom(self, msg: Odometry) -> None:
        xy = (msg.pose.pose.position.x, msg.pose.pose.position.y)
        if not all(math.isfinite(v) for v in xy):
            self.warn("bad_odom", f"odometry refused (x, y = {xy})")
            xy = None
        self.feed("odom", stamp_ns(msg.header.stamp), xy)

    def on_objects(self, msg: PointCloud2) -> None:
        det = self.decode_objects(msg, SENSING_FIELDS)
        if det is not None and ((det["length"] <= 0).any() or (det["width"] <= 0).any()):
            self.warn("bad_objects", "detections refused: non-positive length or width")
            det = None
        self.feed("objects", stamp_ns(msg.header.stamp), det)

    def step(self, t_ns: int, inputs: dict) -> None:
        self.now_ns = t_ns
        det = inputs["objects"]
        try:
            # a refused detection list is a frame without detections: tracks coast on prediction
            self.tracker.step(t_ns, det if det is not None else NO_DETECTIONS)
        except ValueError as exc:
            self.warn("time_jump", str(exc))
            return
        self.frames += 1
        ego = inputs["odom"]
        objs = self.tracker.objects(*(ego if ego is not None else (None, None)))
        if ego is None:
            self.warn("missing:odom", "no valid odometry: roles not assigned this frame")
        self.pub.publish(encode(PointCloud2, PointField, Header(stamp=to_stamp(Time, t_ns), frame_id="map"), objs))

    def stats_extra(self) -> dict:
        return {"frames": self.frames, "tracks_created": self.tracker.next_id - 1}


def main() -> None:
    sys.exit(run(PerceptionNode))


if __name__ == "__main__":
    main()
