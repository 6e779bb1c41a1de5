"""Collision indicators of thesis section 3.2, on bumper-to-bumper gaps.

* TTC, eq. 3.2.1: gap / (v_rear - v_front), infinite when the gap is not closing.
* TIV, eq. 3.2.2: gap / v_rear.  The definition text divides by the front vehicle's
  speed v_f, but every use in section 3.3 (eq. 3.3.1, 3.3.4, E3, E7) divides by the
  follower's speed, which is what a time gap is (D22).
* The collision-possibility curves of Fig. 3.1/3.2 as functions.
"""
from __future__ import annotations

import math

import numpy as np


def ttc_s(gap_m: float, v_rear_mps: float, v_front_mps: float) -> float:
    closing = v_rear_mps - v_front_mps
    return gap_m / closing if closing > 1e-9 else math.inf


def tiv_s(gap_m: float, v_rear_mps: float) -> float:
    return gap_m / v_rear_mps if v_rear_mps > 1e-9 else math.inf


def ttc_possibility(ttc: np.ndarray | float) -> np.ndarray:
    """Fig. 3.1: 1 at TTC <= 1 s, 0 at TTC >= 10 s, through the ARCOS/PREVENT levels
    (1.3 s second warning, 1.5 s first warning) piecewise linearly in between."""
    knots_t = [1.0, 1.3, 1.5, 10.0]
    knots_p = [1.0, 0.8, 0.6, 0.0]
    return np.interp(np.asarray(ttc, dtype=float), knots_t, knots_p)


def tiv_possibility(tiv: np.ndarray | float) -> np.ndarray:
    """Fig. 3.2: 1 at TIV <= 0.5 s falling linearly to 0 at 2 s."""
    return np.interp(np.asarray(tiv, dtype=float), [0.5, 2.0], [1.0, 0.0])
