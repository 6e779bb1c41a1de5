"""Lane change past one obstacle: the sextic's free coefficient a6 (thesis section 4.2).

Each vehicle is a chain of circles of radius R whose centres run from its rear to
its front bumper on its axis (eq. 4.2.19-4.2.21); with the small-yaw assumption
(eq. 4.2.24) the chains stay parallel, and eq. 4.2.22-4.2.23 over all circle pairs
(mu_E, mu_P in [0, 1]) say: no collision at time t iff

    |x_E(t) - x_P(t)| > (l_E + l_P) / 2 + sqrt((R_E + R_P)^2 - dy(t)^2)   when |dy| < R_E + R_P.

With x_E = k1 + k2 a6 (eq. 4.2.16) and k2 = t^3 (t - T)^3 != 0 inside (0, T) (it is
negative there), each sample time forbids one open a6 interval: the root interval of eq. 4.2.29-4.2.30 of the front
and rear end circles.  The dynamic bounds a_dec <= k1'' + k2'' a6 <= a_acc
(eq. 4.2.32-4.2.36) allow one closed interval per sample; note that k2'' changes
sign at t = (5 -+ sqrt 5) T / 10, where eq. 4.2.36 as printed would flip its
inequality (D19).  The admissible set is the intersection of the dynamic intervals
minus the union of the forbidden ones: a union of intervals, computed exactly on
the sample grid.  From it we take the a6 that minimises the integrated squared
jerk int (x''')^2 dt, a convex quadratic in a6 whose free minimiser is projected on
the admissible set.  R is the half width plus a margin that grows with the
obstacle's predicted position standard deviation (D20).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .polynomials import k_terms, lateral


class PlannerError(ValueError):
    """The request cannot be planned (bad numbers or an impossible situation)."""


@dataclass(frozen=True)
class Obstacle:
    """Vehicle b at t = 0, relative to the ego's centre, predicted at constant acceleration."""

    x_m: float
    v_mps: float
    y_m: float
    a_mps2: float = 0.0
    length_m: float = 4.8
    width_m: float = 1.8
    sigma_x0_m: float = 0.0          # predicted position standard deviation ...
    sigma_growth_mps: float = 0.0    # ... sigma(t) = sigma_x0 + growth * t (from lc_perception)

    @classmethod
    def tracked(cls, x_m: float, v_mps: float, y_m: float, a_mps2: float, length_m: float, width_m: float,
                var_x: float, var_vx: float) -> "Obstacle":
        """b as a track predicts it: its acceleration, and sigma(t) ~ sigma_x + sigma_vx t, the linear growth of
        the predicted position spread (lc_planner's session and lc_maneuver's plan check alike)."""
        return cls(float(x_m), float(v_mps), float(y_m), float(a_mps2), float(length_m), float(width_m),
                   math.sqrt(max(float(var_x), 0.0)), math.sqrt(max(float(var_vx), 0.0)))

    def x(self, t: np.ndarray) -> np.ndarray:
        return self.x_m + self.v_mps * t + 0.5 * self.a_mps2 * t * t

    def sigma(self, t: np.ndarray) -> np.ndarray:
        return self.sigma_x0_m + self.sigma_growth_mps * t


@dataclass(frozen=True)
class Request:
    v0_mps: float
    vf_mps: float
    T_s: float
    d_m: float
    dy_m: float                 # signed lateral displacement: + left
    y0_m: float = 0.0
    length_m: float = 4.8
    width_m: float = 1.8
    a_acc_mps2: float = 0.3 * 9.81
    a_dec_mps2: float = -0.3 * 9.81
    margin_m: float = 0.2       # added to the circle radii
    sigma_k: float = 2.0        # radius grows by sigma_k * predicted sigma
    n_samples: int = 401

    def check(self) -> None:
        for name in ("v0_mps", "vf_mps", "T_s", "d_m", "dy_m", "y0_m", "length_m", "width_m",
                     "a_acc_mps2", "a_dec_mps2", "margin_m", "sigma_k"):
            if not math.isfinite(getattr(self, name)):
                raise PlannerError(f"{name} must be finite, got {getattr(self, name)}")
        if self.T_s <= 0:
            raise PlannerError(f"T must be > 0 s, got {self.T_s}")
        if self.d_m <= 0:
            raise PlannerError(f"d must be > 0 m, got {self.d_m}")
        if self.v0_mps < 0 or self.vf_mps < 0:
            raise PlannerError("speeds must be >= 0")
        if not self.a_dec_mps2 < 0 < self.a_acc_mps2:
            raise PlannerError("need a_dec < 0 < a_acc")


@dataclass
class Plan:
    a6: float | None
    admissible: list = field(default_factory=list)   # [[lo, hi], ...]
    dynamic: tuple | None = None                     # the dynamic-bound interval alone
    t: np.ndarray | None = None
    forbidden: np.ndarray | None = None              # (n, 2) per-sample forbidden a6 interval (nan: none)
    reason: str = ""


def subtract(intervals: list, lo: float, hi: float) -> list:
    """Closed intervals minus the open interval (lo, hi)."""
    out = []
    for a, b in intervals:
        if hi <= a or lo >= b:
            out.append([a, b])
            continue
        if a <= lo:
            out.append([a, lo])
        if hi <= b:
            out.append([hi, b])
    return out


def _radii(req: Request, obs: Obstacle, t: np.ndarray) -> np.ndarray:
    return 0.5 * req.width_m + 0.5 * obs.width_m + 2 * req.margin_m + req.sigma_k * obs.sigma(t)


def forbidden_intervals(req: Request, obs: Obstacle, t: np.ndarray, k1: np.ndarray, k2: np.ndarray) -> np.ndarray:
    """Per sample the open a6 interval of eq. 4.2.30 (nan where nothing is forbidden)."""
    y_e = lateral(req.y0_m, req.dy_m, req.T_s, t, order=0)[0]
    dy = obs.y_m - y_e
    r = _radii(req, obs, t)
    reach = np.where(np.abs(dy) < r, np.sqrt(np.maximum(r * r - dy * dy, 0.0)), np.nan)
    half = 0.5 * (req.length_m + obs.length_m) + reach       # forbidden |x_E - x_P| < half
    xp = obs.x(t)
    out = np.full((len(t), 2), np.nan)
    # k2 = t^3 (t - T)^3 is negative inside (0, T): divide, then order the two roots
    inner = np.abs(k2) > 1e-9 * req.T_s ** 6
    r1 = (xp[inner] - half[inner] - k1[inner]) / k2[inner]
    r2 = (xp[inner] + half[inner] - k1[inner]) / k2[inner]
    out[inner, 0], out[inner, 1] = np.minimum(r1, r2), np.maximum(r1, r2)
    # at t = 0 and t = T (k2 = 0) a6 has no effect: a collision there makes the set empty
    edge = ~inner & np.isfinite(half) & (np.abs(k1 - xp) < half)
    out[edge] = [-np.inf, np.inf]
    return out


def dynamic_interval(req: Request, k1dd: np.ndarray, k2dd: np.ndarray) -> tuple[float, float]:
    """a6 with a_dec <= k1'' + k2'' a6 <= a_acc at every sample (eq. 4.2.36, sign-aware)."""
    lo, hi = -math.inf, math.inf
    pos, neg, zero = k2dd > 1e-12, k2dd < -1e-12, np.abs(k2dd) <= 1e-12
    if pos.any():
        lo = max(lo, float(np.max((req.a_dec_mps2 - k1dd[pos]) / k2dd[pos])))
        hi = min(hi, float(np.min((req.a_acc_mps2 - k1dd[pos]) / k2dd[pos])))
    if neg.any():
        lo = max(lo, float(np.max((req.a_acc_mps2 - k1dd[neg]) / k2dd[neg])))
        hi = min(hi, float(np.min((req.a_dec_mps2 - k1dd[neg]) / k2dd[neg])))
    if zero.any() and (np.any(k1dd[zero] > req.a_acc_mps2 + 1e-9) or np.any(k1dd[zero] < req.a_dec_mps2 - 1e-9)):
        return (math.inf, -math.inf)
    return lo, hi


def jerk_optimal_a6(req: Request, t: np.ndarray, k1ddd: np.ndarray, k2ddd: np.ndarray) -> float:
    """argmin over a6 of int (k1''' + k2''' a6)^2 dt (trapezoidal on the grid)."""
    w = np.full(len(t), t[1] - t[0])
    w[0] = w[-1] = 0.5 * (t[1] - t[0])
    return float(-np.sum(w * k1ddd * k2ddd) / np.sum(w * k2ddd * k2ddd))


def plan(req: Request, obs: Obstacle | None) -> Plan:
    """The admissible a6 set and the chosen a6 (None when the set is empty)."""
    req.check()
    t = np.linspace(0.0, req.T_s, req.n_samples)
    k1, k2 = k_terms(req.v0_mps, req.vf_mps, req.T_s, req.d_m, t, order=3)
    lo, hi = dynamic_interval(req, k1[2], k2[2])
    free = jerk_optimal_a6(req, t, k1[3], k2[3])
    if obs is not None:
        if not all(math.isfinite(getattr(obs, f)) for f in ("x_m", "v_mps", "y_m", "a_mps2")):
            raise PlannerError("obstacle state must be finite")
        dy0 = abs(obs.y_m - req.y0_m)
        if abs(obs.x_m) < 0.5 * (req.length_m + obs.length_m) and dy0 < 0.5 * (req.width_m + obs.width_m):
            raise PlannerError(f"obstacle overlaps the ego at t = 0 (dx {obs.x_m} m, dy {dy0:.2f} m)")
    forb = None if obs is None else forbidden_intervals(req, obs, t, k1[0], k2[0])
    if lo > hi:
        return Plan(None, [], (lo, hi), t, forb, "the acceleration bounds admit no a6")
    sets = [[lo, hi]]
    if forb is not None:
        for a, b in forb[~np.isnan(forb[:, 0])]:
            sets = subtract(sets, a, b)
            if not sets:
                break
    sets = [s for s in sets if s[1] - s[0] > 1e-12 or (s[0] == s[1] == free)]
    if not sets:
        return Plan(None, [], (lo, hi), t, forb, "no a6 is collision-free within the acceleration bounds")
    # the jerk-optimal a6, projected on the admissible set (nearest point)
    best = min(sets, key=lambda s: 0.0 if s[0] <= free <= s[1] else min(abs(free - s[0]), abs(free - s[1])))
    a6 = min(max(free, best[0]), best[1])
    return Plan(a6, sets, (lo, hi), t, forb, "")


@dataclass
class Trajectory:
    t: np.ndarray
    x: np.ndarray      # rows: position, speed, acceleration, jerk (longitudinal, ego frame at t = 0)
    y: np.ndarray      # rows: position, speed, acceleration (map y)

    @property
    def peak_accel_mps2(self) -> float:
        return float(np.max(np.abs(self.x[2])))

    @property
    def peak_lateral_accel_mps2(self) -> float:
        return float(np.max(np.abs(self.y[2])))


def trajectory(req: Request, a6: float, t: np.ndarray | None = None) -> Trajectory:
    """x(t) = k1 + k2 a6 and y(t) with their derivatives on ``t`` (default: the request's grid)."""
    t = np.linspace(0.0, req.T_s, req.n_samples) if t is None else t
    k1, k2 = k_terms(req.v0_mps, req.vf_mps, req.T_s, req.d_m, t, order=3)
    return Trajectory(t, k1 + a6 * k2, lateral(req.y0_m, req.dy_m, req.T_s, t, order=2))


def clearance(req: Request, obs: Obstacle, tr: Trajectory) -> np.ndarray:
    """Distance between the two vehicle rectangles at each time (0 when they touch), axis-aligned."""
    gx = np.maximum(np.abs(tr.x[0] - obs.x(tr.t)) - 0.5 * (req.length_m + obs.length_m), 0.0)
    gy = np.maximum(np.abs(tr.y[0] - obs.y_m) - 0.5 * (req.width_m + obs.width_m), 0.0)
    return np.hypot(gx, gy)
