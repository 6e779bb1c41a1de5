"""Road geometry of the topic contract: lane k (0 = rightmost) spans [k w, (k + 1) w)."""
from __future__ import annotations

import math


def lane_index(y_m: float, lane_width_m: float, lanes: int) -> int:
    """The lane containing lateral position y, clamped to the road's lanes."""
    return int(min(max(math.floor(y_m / lane_width_m), 0), lanes - 1))
