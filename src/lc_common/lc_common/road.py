"""Road geometry of the topic contract: lane k (0 = rightmost) spans [k w, (k + 1) w).

``RoadParams`` is the one road description every node reads (``bringup/params/road.yaml``,
parameters ``road.*``); run_highway writes the scenario's road into the run's own copy.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from .params import param


@dataclass(frozen=True)
class RoadParams:
    """The road every node shares, and where a driver-steered lane change ends (the same rule in every node)."""

    lanes: int = param(2, "", 1, 6, "number of lanes (lane 0 = rightmost)")
    lane_width_m: float = param(3.7, "m", 2.5, 5.0, "lane width: lane k centred at y = (k + 0.5) w")
    lc_lateral_tol_m: float = param(0.3, "m", 0.01, 2.0, "a lane change ends (E14) within this of the target "
                                                         "lane's centre (lc_common.lanechange)")


def lane_index(y_m: float, lane_width_m: float, lanes: int) -> int:
    """The lane containing lateral position y, clamped to the road's lanes."""
    return int(min(max(math.floor(y_m / lane_width_m), 0), lanes - 1))


def lane_centre(lane: int, lane_width_m: float) -> float:
    """The centre line of lane k: y = (k + 0.5) w."""
    return (lane + 0.5) * lane_width_m
