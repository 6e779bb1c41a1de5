"""lc_perception's tick, ROS-free: detections and odometry in, the tracked object list out."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lc_common.contract import SENSING_DTYPE, Diag, ObjectList, Odom
from lc_common.road import RoadParams

from .tracker import Tracker, TrackerParams

NO_DETECTIONS = np.zeros(0, dtype=SENSING_DTYPE)


@dataclass
class PerceptionOutput:
    objects: np.ndarray | None            # /perception/objects rows (PERCEPTION_DTYPE); None: nothing to publish
    diags: list[Diag] = field(default_factory=list)


class PerceptionSession:
    def __init__(self, p: TrackerParams, road: RoadParams):
        self.tracker = Tracker(p, road)
        self.frames = 0

    def step(self, t_ns: int, odom: Odom | None, objects: ObjectList | None) -> PerceptionOutput:
        """A refused detection list (None) is a frame without detections: the tracks coast on their prediction.
        Without odometry the roles are not assigned this frame."""
        try:
            self.tracker.step(t_ns, objects.objects if objects is not None else NO_DETECTIONS)
        except ValueError as exc:
            return PerceptionOutput(None, [Diag("time_jump", str(exc))])
        self.frames += 1
        if odom is None:
            return PerceptionOutput(self.tracker.objects(None, None),
                                    [Diag("missing:odom", "no valid odometry: roles not assigned this frame")])
        return PerceptionOutput(self.tracker.objects(odom.x_m, odom.y_m))
