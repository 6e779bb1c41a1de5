"""lc_perception's tick, ROS-free: detections and odometry in, the tracked object list out."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lc_common.contract import Diag, ObjectList, Odom
from lc_common.road import RoadParams

from .tracker import Tracker, TrackerParams

@dataclass
class PerceptionOutput:
    objects: np.ndarray | None            # /perception/objects rows (PERCEPTION_DTYPE); None: nothing to publish
    diags: list[Diag] = field(default_factory=list)
    degraded: bool = False                # the list is predicted, not measured (ObjectList.degraded)


class PerceptionSession:
    def __init__(self, p: TrackerParams, road: RoadParams):
        self.tracker = Tracker(p, road)
        self.frames = 0
        self.coast_ns = int(p.coast_s * 1e9)
        self.ego_xy: tuple[float, float] | None = None     # the last valid odometry's position ...
        self.odom_ns: int | None = None                    # ... and its stamp
        self.detections_ns: int | None = None              # the last valid detection list's stamp

    def _recent(self, since_ns: int | None, t_ns: int) -> bool:
        return since_ns is not None and t_ns - since_ns <= self.coast_ns

    def step(self, t_ns: int, odom: Odom | None, objects: ObjectList | None) -> PerceptionOutput:
        """A refused or missing detection list (None) is not an empty road: the tracks are predicted (none is
        missed or deleted). Up to ``coast_s`` after the last valid list the prediction bridges the gap; later
        the output is flagged degraded.  Without odometry the roles are assigned from the last valid position
        for ``coast_s``; later they cannot be, and the output is degraded too (a controller reading vehicle a
        from the roles must not take "no role" for "no lead").  Of more than ``max_objects`` detections the
        nearest to the ego are tracked."""
        diags = []
        if odom is not None:
            self.ego_xy, self.odom_ns = (odom.x_m, odom.y_m), t_ns
        try:
            if objects is None:
                self.tracker.predict(t_ns)
            else:
                self.tracker.step(t_ns, self._nearest(objects.objects, diags))
                self.detections_ns = t_ns
        except ValueError as exc:
            return PerceptionOutput(None, [Diag("time_jump", str(exc))])
        self.frames += 1
        degraded = False
        if objects is None and not self._recent(self.detections_ns, t_ns):
            degraded = True
            diags.append(Diag("degraded:objects", "no valid detections: tracks predicted, output degraded"))
        if odom is None and not self._recent(self.odom_ns, t_ns):
            diags.append(Diag("missing:odom", "no valid odometry: roles not assigned, output degraded"))
            return PerceptionOutput(self.tracker.objects(None, None), diags, True)
        return PerceptionOutput(self.tracker.objects(*self.ego_xy), diags, degraded)

    def _nearest(self, det: np.ndarray, diags: list) -> np.ndarray:
        n_max = self.tracker.p.max_objects
        if len(det) <= n_max:
            return det
        x0, y0 = self.ego_xy if self.ego_xy is not None else (0.0, 0.0)
        keep = np.sort(np.argsort(np.hypot(det["x"] - x0, det["y"] - y0), kind="stable")[:n_max])
        diags.append(Diag("overload:objects", f"{len(det)} detections: the nearest {n_max} tracked, "
                                              f"{len(det) - n_max} dropped"))
        return det[keep]
