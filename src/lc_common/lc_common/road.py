"""Road geometry of the topic contract: lane k (0 = rightmost) spans [k w, (k + 1) w).

``RoadParams`` is the one road description every node reads (``bringup/params/road.yaml``,
parameters ``road.*``); run_highway writes the scenario's road into the run's own copy.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .params import param


@dataclass(frozen=True)
class RoadParams:
    """The road every node shares, and where a driver-steered lane change ends (the same rule in every node)."""

    lanes: int = param(2, "", 1, 6, "number of lanes (lane 0 = rightmost)")
    lane_width_m: float = param(3.7, "m", 2.5, 5.0, "lane width: lane k centred at y = (k + 0.5) w")
    lc_lateral_tol_m: float = param(0.3, "m", 0.01, 2.0, "a lane change ends (E14) within this of the target "
                                                         "lane's centre (lc_common.lanechange)")
    merge_horizon_s: float = param(3.0, "s", 0.0, 10.0, "a vehicle in the lane beyond a side lane whose lateral "
                                                       "speed takes its centre over that lane's line within this "
                                                       "time counts in the side lane (D45, ``merging_into``); 0: off")
    merge_vy_min_mps: float = param(0.2, "m/s", 0.0, 5.0, "... if it moves towards it at least this fast (below: "
                                                          "a tracker's noise)")
    intent_offset_m: float = param(0.35, "m", 0.0, 2.0, "a lane change without the indicator (issue 31): the "
                                   "ego's centre this far off its lane centre ... (0: only the indicator starts "
                                   "one; lane keeping wanders about 0.3 m)")
    intent_vy_mps: float = param(0.3, "m/s", 0.0, 3.0, "... moving further off at this lateral speed or more ...")
    intent_hold_s: float = param(0.1, "s", 0.0, 2.0, "... for this long (lc_common.lanechange)")


def lane_index(y_m: float, lane_width_m: float, lanes: int) -> int:
    """The lane containing lateral position y, clamped to the road's lanes."""
    return int(min(max(math.floor(y_m / lane_width_m), 0), lanes - 1))


def lane_centre(lane: int, lane_width_m: float) -> float:
    """The centre line of lane k: y = (k + 0.5) w."""
    return (lane + 0.5) * lane_width_m


def merging_into(lane: np.ndarray, y: np.ndarray, vy: np.ndarray, target: int, side: int,
                 road: RoadParams) -> np.ndarray:
    """D45: which rows are in lane ``target`` for a change to it from lane ``target - side`` (side +1 = left):
    those in it, and those in the lane beyond it (``target + side``) moving towards it at ``merge_vy_min_mps``
    or more whose centre, at that lateral speed, is over the line between the two within ``merge_horizon_s``.
    The thesis's road has two lanes (Fig. 3.3): nothing lies beyond its target lane.  On three, a car from the
    far lane can take the gap the ego is changing into at the same time (sumo_traffic run 10)."""
    mask = lane == target
    beyond = target + side
    if road.merge_horizon_s <= 0.0 or not 0 <= beyond < road.lanes:
        return mask
    line = (target + (1 if side > 0 else 0)) * road.lane_width_m
    towards = -side * vy >= road.merge_vy_min_mps
    crosses = -side * (y + vy * road.merge_horizon_s - line) > 0.0
    return mask | ((lane == beyond) & towards & crosses)
