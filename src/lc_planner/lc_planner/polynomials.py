"""Lane-change polynomials of thesis chapter 4 (Zhang, OSU 2015).

Longitudinal, with x(0) = 0, x'(0) = v0, x''(0) = 0, x(T) = d, x'(T) = vf, x''(T) = 0:

    x(t) = k1(t) + k2(t) * a6                                        (eq. 4.2.16)
    k1(t) = v0 t + a3 t^3 + a4 t^4 + a5 t^5, the quintic              (eq. 4.2.15, 4.2.17)
        a3 = (10 d - 6 v0 T - 4 vf T) / T^3
        a4 = (-15 d + 8 v0 T + 7 vf T) / T^4
        a5 = (6 d - 3 v0 T - 3 vf T) / T^5
    k2(t) = t^6 - 3 T t^5 + 3 T^2 t^4 - T^3 t^3 = t^3 (t - T)^3        (eq. 4.2.18)

a6 = 0 is the quintic of eq. 4.1.23 (with v0 = vf = v_des).  k2 and its first two
derivatives vanish at 0 and T, so every a6 meets the six boundary conditions.
Lateral, from lane centre to lane centre (eq. 4.1.24, started at y0):

    y(t) = y0 + dy (10 s^3 - 15 s^4 + 6 s^5),  s = t / T.
"""
from __future__ import annotations

import numpy as np


def quintic_coeffs(v0: float, vf: float, T: float, d: float) -> np.ndarray:
    """[a0 .. a5] of k1 (eq. 4.2.15 alpha_i)."""
    return np.array([0.0, v0, 0.0,
                     (10 * d - 6 * v0 * T - 4 * vf * T) / T ** 3,
                     (-15 * d + 8 * v0 * T + 7 * vf * T) / T ** 4,
                     (6 * d - 3 * v0 * T - 3 * vf * T) / T ** 5])


def sextic_coeffs(v0: float, vf: float, T: float, d: float, a6: float) -> np.ndarray:
    """[a0 .. a6] of eq. 4.2.8: a_i = alpha_i + beta_i a6 (eq. 4.2.14-4.2.15)."""
    beta = np.array([0.0, 0.0, 0.0, -T ** 3, 3 * T ** 2, -3 * T, 1.0])
    return np.concatenate([quintic_coeffs(v0, vf, T, d), [0.0]]) + beta * a6


def polyval_derivs(coeffs: np.ndarray, t: np.ndarray, order: int = 3) -> np.ndarray:
    """Rows: p(t), p'(t), ..., p^(order)(t) for ascending coefficients.

    Horner's scheme and the derivative's coefficients j c_j exactly as numpy.polynomial's polyval and polyder
    compute them (the same operations in the same order: the same bits), without their per-call overhead
    (the planner evaluates these every tick)."""
    out = np.empty((order + 1, len(t)))
    t = np.asarray(t, dtype=float)
    c = [float(v) for v in np.asarray(coeffs, dtype=float)]
    for k in range(order + 1):
        acc = c[-1] + t * 0
        for ci in reversed(c[:-1]):
            acc = ci + acc * t
        out[k] = acc
        c = [j * c[j] for j in range(1, len(c))] if len(c) > 1 else [0.0]
    return out


def k_terms(v0: float, vf: float, T: float, d: float, t: np.ndarray, order: int = 3):
    """k1 and k2 of eq. 4.2.16 with their derivatives: two (order+1, len(t)) arrays."""
    k1 = polyval_derivs(quintic_coeffs(v0, vf, T, d), t, order)
    k2 = polyval_derivs(np.array([0.0, 0.0, 0.0, -T ** 3, 3 * T ** 2, -3 * T, 1.0]), t, order)
    return k1, k2


def lateral(y0: float, dy: float, T: float, t: np.ndarray, order: int = 2) -> np.ndarray:
    """Rows y, y', y'' (..) of the minimum-jerk lateral profile (eq. 4.1.24)."""
    s = np.clip(t / T, 0.0, 1.0)
    q = [10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5,
         (30 * s ** 2 - 60 * s ** 3 + 30 * s ** 4) / T,
         (60 * s - 180 * s ** 2 + 120 * s ** 3) / T ** 2,
         (60 - 360 * s + 360 * s ** 2) / T ** 3]
    out = np.array([dy * qi for qi in q[: order + 1]])
    out[0] += y0
    inside = (t >= 0) & (t <= T)
    out[1:, ~inside] = 0.0
    return out
