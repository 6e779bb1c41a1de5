"""Traffic vehicles: a constant acceleration or a piecewise-linear speed profile, and
at most one lane change (a cut-in) on a minimum-jerk lateral profile.  They do not
react to anyone (yet), so their whole motion is known in closed form and is evaluated
on the simulation grid at once, vectorised.
"""
from __future__ import annotations

import numpy as np

from lc_common.road import lane_centre

from .scenario import VehicleSpec


def speed_knots(spec: VehicleSpec) -> tuple[np.ndarray, np.ndarray]:
    """Knots (t, v) of the speed profile, starting at (0, v_mps)."""
    pts = list(spec.speed_profile)
    if not pts or pts[0][0] > 0.0:
        pts.insert(0, (0.0, spec.v_mps))
    t = np.array([p[0] for p in pts], dtype=float)
    v = np.array([p[1] for p in pts], dtype=float)
    return t, v


def motion(spec: VehicleSpec, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact x(t), v(t), a(t) on the times ``t`` (ascending, t >= 0)."""
    if spec.speed_profile:
        tk, vk = speed_knots(spec)
        # distance at each knot: integral of the piecewise-linear speed (trapezoids are exact)
        xk = np.concatenate([[0.0], np.cumsum(0.5 * (vk[1:] + vk[:-1]) * np.diff(tk))])
        v = np.interp(t, tk, vk)
        seg = np.clip(np.searchsorted(tk, t, side="right") - 1, 0, len(tk) - 1)
        slope = np.zeros(len(tk))
        slope[:-1] = np.diff(vk) / np.diff(tk)
        a = np.where(t < tk[-1], slope[seg], 0.0)
        x = spec.x_m + xk[seg] + 0.5 * (vk[seg] + v) * (t - tk[seg])
        return x, v, a
    a0 = spec.accel_mps2 or 0.0
    if a0 < 0.0:
        t_stop = spec.v_mps / -a0
        tc = np.minimum(t, t_stop)
        v = spec.v_mps + a0 * tc
        x = spec.x_m + spec.v_mps * tc + 0.5 * a0 * tc * tc
        a = np.where(t < t_stop, a0, 0.0)
        return x, v, a
    v = spec.v_mps + a0 * t
    x = spec.x_m + spec.v_mps * t + 0.5 * a0 * t * t
    return x, v, np.full_like(t, a0)


def lateral(spec: VehicleSpec, t: np.ndarray, lane_width_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact y(t), vy(t): the lane centre, or the minimum-jerk change to ``to_lane``
    y0 + dy (10 s^3 - 15 s^4 + 6 s^5), s = (t - t0) / T clipped to [0, 1]."""
    y0 = lane_centre(spec.lane, lane_width_m)
    if spec.to_lane is None:
        return np.full_like(t, y0), np.zeros_like(t)
    dy = lane_centre(spec.to_lane, lane_width_m) - y0
    T = spec.lane_change_s
    s = np.clip((t - spec.lane_change_at_s) / T, 0.0, 1.0)
    y = y0 + dy * (10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5)
    vy = dy * (30 * s ** 2 - 60 * s ** 3 + 30 * s ** 4) / T
    return y, vy


class Traffic:
    """All traffic vehicles' motion on the step grid ``k * dt``, k = 0..n_steps."""

    def __init__(self, specs: tuple, dt: float, n_steps: int, lane_width_m: float):
        self.specs = specs
        self.dt = dt
        self.n = len(specs)
        t = np.arange(n_steps + 1) * dt
        self.x = np.zeros((n_steps + 1, self.n))
        self.v = np.zeros_like(self.x)
        self.a = np.zeros_like(self.x)
        self.y = np.zeros_like(self.x)
        self.vy = np.zeros_like(self.x)
        for j, s in enumerate(specs):
            self.x[:, j], self.v[:, j], self.a[:, j] = motion(s, t)
            self.y[:, j], self.vy[:, j] = lateral(s, t, lane_width_m)
        self.ids = np.array([s.id for s in specs], dtype=np.uint32)
        # the lane a vehicle is in at each step: the one its centre is over
        self.lane = np.floor(self.y / lane_width_m).astype(np.int32)
        self.length = np.array([s.length_m for s in specs], dtype=float)
        self.width = np.array([s.width_m for s in specs], dtype=float)
