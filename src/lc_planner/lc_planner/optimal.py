"""The no-obstacle optimum of thesis section 4.1.2: T* and d* of the quintic lane change.

With D = d - v T (the distance gained on constant speed), the kinetic-energy cost
eq. 4.1.26 evaluates in closed form to

    J(T, d) = v^2 T + 2 v D + 10 (w^2 + D^2) / (7 T)                    (eq. 4.1.27)

and the peak acceleration of the manoeuvre is

    |a|max = 10 sqrt(3) / (3 T^2) * sqrt(w^2 + D^2)                     (eq. 4.1.33).

For fixed T the cost falls with D (a slower lane change costs less kinetic energy),
so the bound |a|max <= A (eq. 4.1.34) is active and D = -sqrt(3 A^2 T^4 / 100 - w^2):
the negative root, as in eq. 4.1.40 (eq. 4.1.38-4.1.39 print 3/10 and the positive
root; see docs/thesis-deviations.md D15).  What is left is the one-dimensional

    J(T) = 3/70 A^2 T^3 + v^2 T - 2 v sqrt(3 A^2 T^4 / 100 - w^2),  T >= T_min,
    T_min = (100 w^2 / (3 A^2))^(1/4) = 2.4028 sqrt(w / A)

which we minimise exactly (bounded golden-section on its unique minimum; the thesis
calls J convex, which holds only for T < 3^(1/4) T_min, D16).  The thesis's
approximation eq. 4.1.45, d* ~ 2.4 v sqrt(w / A), is v T_min: its 2.4 is (100/3)^(1/4).
"""
from __future__ import annotations

import math

import numpy as np

GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0


def cost(v: float, w: float, T: float, d: float) -> float:
    """eq. 4.1.27."""
    D = d - v * T
    return v * v * T + 2 * v * D + 10.0 * (w * w + D * D) / (7.0 * T)


def peak_accel(v: float, w: float, T: float, d: float) -> float:
    """eq. 4.1.33: the largest |(x'', y'')| along the quintic."""
    return 10.0 * math.sqrt(3.0) / (3.0 * T * T) * math.hypot(w, d - v * T)


def t_min(w: float, a_max: float) -> float:
    """Shortest lane change the acceleration bound allows (D = 0)."""
    return (100.0 * w * w / (3.0 * a_max * a_max)) ** 0.25


def gain_on_bound(w: float, a_max: float, T: float) -> float:
    """D(T) on the active bound, negative root: the cheaper of the two."""
    return -math.sqrt(max(0.0, 3.0 * a_max * a_max * T ** 4 / 100.0 - w * w))


def cost_on_bound(v: float, w: float, a_max: float, T: float) -> float:
    """J(T) with d eliminated (eq. 4.1.40, corrected)."""
    return cost(v, w, T, v * T + gain_on_bound(w, a_max, T))


def optimal(v: float, w: float, a_max: float, tol: float = 1e-10) -> tuple[float, float]:
    """Exact (T*, d*) minimising eq. 4.1.27 subject to eq. 4.1.34."""
    if not (v > 0 and w > 0 and a_max > 0) or not all(map(math.isfinite, (v, w, a_max))):
        raise ValueError(f"v, w and a_max must be positive and finite (got {v}, {w}, {a_max})")
    lo = t_min(w, a_max)
    # J falls steeply just above T_min (dJ/dT -> -inf) and rises for large T: grow a bracket
    hi = lo * 1.05
    while cost_on_bound(v, w, a_max, hi * 1.5) < cost_on_bound(v, w, a_max, hi):
        hi *= 1.5
    hi *= 1.5
    a, b = lo, hi
    c, e = b - GOLDEN * (b - a), a + GOLDEN * (b - a)
    fc, fe = cost_on_bound(v, w, a_max, c), cost_on_bound(v, w, a_max, e)
    while b - a > tol * max(1.0, b):
        if fc < fe:
            b, e, fe = e, c, fc
            c = b - GOLDEN * (b - a)
            fc = cost_on_bound(v, w, a_max, c)
        else:
            a, c, fc = c, e, fe
            e = a + GOLDEN * (b - a)
            fe = cost_on_bound(v, w, a_max, e)
    T = 0.5 * (a + b)
    return T, v * T + gain_on_bound(w, a_max, T)


def approximate(v: float, w: float, a_max: float) -> tuple[float, float]:
    """The closed-form approximation (eq. 4.1.45-4.1.46).

    d* ~ 2.4 v sqrt(w / A) is eq. 4.1.45.  Eq. 4.1.46's correction term for T* is
    unreadable in the source; we use the leading terms of the expansion of the exact
    optimum for large v, T* ~ T_min + 4 w^2 / (v^2 T_min), whose first term is the
    2.4 sqrt(w / A) the thesis also has (D17).
    """
    tm = t_min(w, a_max)
    return tm + 4.0 * w * w / (v * v * tm), 2.4 * v * math.sqrt(w / a_max)


def min_speed(v: float, T: float, d: float) -> float:
    """Smallest x' of the quintic (eq. 4.1.28): v if d >= v T, else v + 1.875 (d - v T) / T at T/2.

    eq. 4.1.29 has the roots t = 0, T/2, T (the thesis lists 0 and T only), so the
    claim that the minimum speed is v for every T and d holds only for d >= v T (D18).
    """
    D = d - v * T
    return v if D >= 0 else v + 1.875 * D / T


def speed_profile(v: float, T: float, d: float, n: int = 2001) -> np.ndarray:
    """x'(t) of eq. 4.1.28 on n samples (for tests and plots)."""
    s = np.linspace(0.0, 1.0, n)
    return v + (d - v * T) / T * (30 * s ** 2 - 60 * s ** 3 + 30 * s ** 4)
