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

A driver who does not signal (issue 31) starts a change too: without an indicator, when the ego's centre is
more than ``intent_offset_m`` off its lane centre and moving further off at ``intent_vy_mps`` or more, held for
``intent_hold_s`` (its lateral speed from the odometry's y between ticks, so every node computes the same).
Lane keeping wanders about 0.3 m and settles back; a lane change does not.  After a change ends or is aborted the
rule waits until the ego is within ``intent_offset_m`` of a lane centre and no longer moving off it (a car
still moving out when the driver gave up is not a new change).  Such a change is ``signalled:
False``: it is aborted only by steering back (there is no indicator to switch off), and an indicator toward
its side that comes later joins it (from then on it is signalled) instead of starting another.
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
    signalled: bool = True   # started by the indicator (False: by the lateral motion alone)


class LaneChangeWatch:
    def __init__(self, lane_width_m: float, lanes: int, tol_m: float = 0.3, abort_depart_m: float = 0.5,
                 abort_back_m: float = 0.3, intent_offset_m: float = 0.0, intent_vy_mps: float = 0.25,
                 intent_hold_s: float = 0.2):
        self.w, self.lanes, self.tol, self.depart, self.back = lane_width_m, lanes, tol_m, abort_depart_m, abort_back_m
        self.intent = (intent_offset_m, intent_vy_mps, intent_hold_s)
        self.signalled = True
        self._last: tuple[float, float] | None = None    # (t, y) of the previous tick
        self._intent_since: tuple[float, int] | None = None   # (t, side) the lateral motion has shown a change
        self._armed = True        # the lateral motion may start a change (not while still moving out of an abort)
        self.active = False
        self.side = 0
        self.origin_lane = -1
        self.target_lane = -1
        self._furthest = 0.0      # furthest lateral progress towards the target [m]
        self._prev = (False, False)

    @classmethod
    def of(cls, road: RoadParams) -> "LaneChangeWatch":
        """The watch every node runs, on the shared road and its end tolerance."""
        return cls(road.lane_width_m, road.lanes, road.lc_lateral_tol_m, intent_offset_m=road.intent_offset_m,
                   intent_vy_mps=road.intent_vy_mps, intent_hold_s=road.intent_hold_s)

    def centre(self, lane: int) -> float:
        return lane_centre(lane, self.w)

    def _intent(self, t_s: float | None, y_m: float, signalling: bool) -> int:
        """The side a change without the indicator is shown on this tick (0: none yet)."""
        last, self._last = self._last, (None if t_s is None else (t_s, y_m))
        offset_min, vy_min, hold = self.intent
        if t_s is None or offset_min <= 0.0 or last is None or t_s <= last[0] or signalling or self.active:
            self._intent_since = None
            return 0
        lane = lane_index(y_m, self.w, self.lanes)
        off = y_m - self.centre(lane)
        vy = (y_m - last[1]) / (t_s - last[0])
        if not self._armed:      # after a change ended or was aborted: once near a centre and no longer moving off
            self._armed = abs(off) < offset_min and vy * (1 if off > 0 else -1) < vy_min
            return 0
        side = 1 if off > 0 else -1
        if not (abs(off) > offset_min and vy * side >= vy_min and 0 <= lane + side < self.lanes):
            self._intent_since = None
            return 0
        if self._intent_since is None or self._intent_since[1] != side:
            self._intent_since = (t_s, side)
        return side if t_s - self._intent_since[0] >= hold - 1e-9 else 0

    def update(self, left: bool, right: bool, y_m: float, t_s: float | None = None) -> LaneChangeEvent | None:
        """Advance one tick (at ``t_s``: without it, only the indicator starts a change); the event of this tick,
        if any."""
        rising_l, rising_r = left and not self._prev[0], right and not self._prev[1]
        self._prev = (bool(left), bool(right))
        unsignalled = self._intent(t_s, y_m, bool(left or right))
        if self.active:
            if not self.signalled and (left if self.side > 0 else right):
                self.signalled = True          # the indicator came late: it joins the change in progress
            if abs(y_m - self.centre(self.target_lane)) < self.tol:
                self.active, self._armed = False, False
                return LaneChangeEvent("end", self.side, self.target_lane)
            progress = (y_m - self.centre(self.origin_lane)) * self.side
            self._furthest = max(self._furthest, progress)
            signalling = left if self.side > 0 else right
            if self.signalled and not signalling and progress < 0.5 * self.w:
                self.active, self._armed = False, False
                return LaneChangeEvent("abort", self.side, self.origin_lane, "indicator off before the lane line")
            if self._furthest > self.depart and self._furthest - progress > self.back:
                self.active, self._armed = False, False
                return LaneChangeEvent("abort", self.side, self.origin_lane, "steering back to the original lane")
            return None
        if not (rising_l or rising_r or unsignalled):
            return None
        side = (1 if rising_l else -1) if (rising_l or rising_r) else unsignalled
        lane = lane_index(y_m, self.w, self.lanes)
        target = lane + side
        if not 0 <= target < self.lanes:
            return LaneChangeEvent("ignored", side, target, f"indicator towards lane {target}, which does not exist")
        self.active, self.side, self.origin_lane, self.target_lane = True, side, lane, target
        self.signalled = bool(rising_l or rising_r)
        self._furthest = 0.0 if self.signalled else (y_m - self.centre(lane)) * side
        return LaneChangeEvent("start", side, target, "" if self.signalled else "lateral motion without the indicator",
                               self.signalled)
