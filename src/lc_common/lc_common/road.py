"""Road geometry of the topic contract: lane k (0 = rightmost) spans [k w, (k + 1) w)."""
from __future__ import annotations

import math


def lane_index(y_m: float, lane_width_m: float, lanes: int) -> int:
    """The lane containing lateral position y, clamped to the road's lanes."""
    return int(min(max(math.floor(y_m / lane_width_m), 0), lanes - 1))


def lane_centre(lane: int, lane_width_m: float) -> float:
    """The centre line of lane k: y = (k + 0.5) w."""
    return (lane + 0.5) * lane_width_m
