"""When a driver-steered lane change begins and ends: one rule for every node.

The driver commands a lane change with the indicator (the system advises, it never
steers).  lc_acc (its E4 / E14), lc_maneuver (which holds the decision it advised)
and lc_mpc (which tracks the plan) must agree on the same ticks, and in lock-step
they must agree without waiting for each other: so each runs this watch on the
same inputs of the tick (driver input and odometry) instead of listening to another
node's state of the previous tick.

* start: the rising edge of an indicator towards a lane that exists (E4);
* end (E14): the lateral position within ``tol_m`` of the target lane's centre;
* abort: the indicator goes off before the ego's centre is over the lane line, or the
  driver, having left the original lane's centre by more than ``abort_depart_m``, steers
  back by more than ``abort_back_m`` from the furthest point reached - the change is over
  and the ego returns to the lane it started from (lc_mpc releases it to lc_acc, which
  follows that lane's lead).  Both read the driver, not the plan: the indicator is the
  earlier sign (a driver who gives up cancels it); steering back catches one who does not.
A new indicator edge during a change is ignored (the change in progress is finished first).
"""
from __future__ import annotations

from dataclasses import dataclass

from .road import RoadParams, lane_centre, lane_index


@dataclass(frozen=True)
class LaneChangeEvent:
    kind: str            # "start" | "end" | "abort" | "ignored"
    side: int            # +1 left, -1 right
    target_lane: int
    reason: str = ""


class LaneChangeWatch:
    def __init__(self, lane_width_m: float, lanes: int, tol_m: float = 0.3, abort_depart_m: float = 0.5,
                 abort_back_m: float = 0.3):
        self.w, self.lanes, self.tol, self.depart, self.back = lane_width_m, lanes, tol_m, abort_depart_m, abort_back_m
        self.active = False
        self.side = 0
        self.origin_lane = -1
        self.target_lane = -1
        self._furthest = 0.0      # furthest lateral progress towards the target [m]
        self._prev = (False, False)

    @classmethod
    def of(cls, road: RoadParams) -> "LaneChangeWatch":
        """The watch every node runs, on the shared road and its end tolerance."""
        return cls(road.lane_width_m, road.lanes, road.lc_lateral_tol_m)

    def centre(self, lane: int) -> float:
        return lane_centre(lane, self.w)

    def update(self, left: bool, right: bool, y_m: float) -> LaneChangeEvent | None:
        """Advance one tick; the event of this tick, if any."""
        rising_l, rising_r = left and not self._prev[0], right and not self._prev[1]
        self._prev = (bool(left), bool(right))
        if self.active:
            if abs(y_m - self.centre(self.target_lane)) < self.tol:
                self.active = False
                return LaneChangeEvent("end", self.side, self.target_lane)
            progress = (y_m - self.centre(self.origin_lane)) * self.side
            self._furthest = max(self._furthest, progress)
            signalling = left if self.side > 0 else right
            if not signalling and progress < 0.5 * self.w:
                self.active = False
                return LaneChangeEvent("abort", self.side, self.origin_lane, "indicator off before the lane line")
            if self._furthest > self.depart and self._furthest - progress > self.back:
                self.active = False
                return LaneChangeEvent("abort", self.side, self.origin_lane, "steering back to the original lane")
            return None
        if not (rising_l or rising_r):
            return None
        side = 1 if rising_l else -1
        lane = lane_index(y_m, self.w, self.lanes)
        target = lane + side
        if not 0 <= target < self.lanes:
            return LaneChangeEvent("ignored", side, target, f"indicator towards lane {target}, which does not exist")
        self.active, self.side, self.origin_lane, self.target_lane = True, side, lane, target
        self._furthest = 0.0
        return LaneChangeEvent("start", side, target)
