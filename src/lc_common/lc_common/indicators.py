"""Collision indicators of thesis section 3.2 on bumper-to-bumper gaps (shared by lc_acc and
lc_maneuver).

* TTC, eq. 3.2.1: gap / (v_rear - v_front), infinite when the gap is not closing.
* TIV, eq. 3.2.2 as section 3.3 uses it: gap / v_rear, the follower's speed
  (docs/thesis-deviations.md D22).
"""
from __future__ import annotations

import math


def ttc_s(gap_m: float, v_rear_mps: float, v_front_mps: float) -> float:
    closing = v_rear_mps - v_front_mps
    return gap_m / closing if closing > 1e-9 else math.inf


def tiv_s(gap_m: float, v_rear_mps: float) -> float:
    return gap_m / v_rear_mps if v_rear_mps > 1e-9 else math.inf
