"""Collision indicators of thesis section 3.2, on bumper-to-bumper gaps.

* TTC, eq. 3.2.1, and TIV, eq. 3.2.2, live in lc_common.indicators (lc_acc uses them too).
  The definition text of TIV divides by the front vehicle's speed v_f, but every use in
  section 3.3 (eq. 3.3.1, 3.3.4, E3, E7) divides by the follower's speed, which is what
  a time gap is (D22).
* The collision-possibility curves of Fig. 3.1/3.2 as functions.
"""
from __future__ import annotations

import numpy as np

from lc_common.indicators import tiv_s, ttc_s

__all__ = ["ttc_s", "tiv_s", "ttc_possibility", "tiv_possibility"]


def ttc_possibility(ttc: np.ndarray | float) -> np.ndarray:
    """Fig. 3.1: 1 at TTC <= 1 s, 0 at TTC >= 10 s, through the ARCOS/PREVENT levels
    (1.3 s second warning, 1.5 s first warning) piecewise linearly in between."""
    knots_t = [1.0, 1.3, 1.5, 10.0]
    knots_p = [1.0, 0.8, 0.6, 0.0]
    return np.interp(np.asarray(ttc, dtype=float), knots_t, knots_p)


def tiv_possibility(tiv: np.ndarray | float) -> np.ndarray:
    """Fig. 3.2: 1 at TIV <= 0.5 s falling linearly to 0 at 2 s."""
    return np.interp(np.asarray(tiv, dtype=float), [0.5, 2.0], [1.0, 0.0])
