#!/usr/bin/env python3
"""Time per plan: no obstacle (T*, d* + trajectory), one obstacle (exact admissible a6 set),
and the same obstacle plan by brute force (scan a6 on a grid, check every sample).

Last stdout line: one JSON object {"no_obstacle_ms", "obstacle_ms", "brute_force_ms",
"brute_force_grid", "agree"}.
"""
import json
import time

import numpy as np

from lc_planner import optimal
from lc_planner.obstacle import Obstacle, Request, plan, trajectory
from lc_planner.polynomials import k_terms, lateral

W = 3.7


def timed(fn, n):
    fn()
    t0 = time.perf_counter()
    for _ in range(n):
        out = fn()
    return (time.perf_counter() - t0) / n * 1e3, out


def no_obstacle():
    T, d = optimal.optimal(25.0, W, 0.2 * 9.81)
    return trajectory(Request(25.0, 25.0, T, d, W, y0_m=0.5 * W), 0.0)


REQ = Request(25.0, 27.0, 3.5, 94.0, W, y0_m=0.5 * W)
OBS = Obstacle(-8.0, 27.0, 1.5 * W)


def brute(grid=4001):
    """a6 on a grid over the acceleration-feasible range, every sample checked, vectorised."""
    t = np.linspace(0.0, REQ.T_s, REQ.n_samples)
    k1, k2 = k_terms(REQ.v0_mps, REQ.vf_mps, REQ.T_s, REQ.d_m, t, order=2)
    a6 = np.linspace(-0.1, 0.1, grid)[:, None]
    x, acc = k1[0] + a6 * k2[0], k1[2] + a6 * k2[2]
    y = lateral(REQ.y0_m, REQ.dy_m, REQ.T_s, t, order=0)[0]
    r = 0.5 * REQ.width_m + 0.5 * OBS.width_m + 2 * REQ.margin_m
    gx = np.maximum(np.abs(x - OBS.x(t)) - 0.5 * (REQ.length_m + OBS.length_m), 0.0)
    ok = ~np.any(gx ** 2 + (y - OBS.y_m) ** 2 < r * r, axis=1)
    ok &= np.all((acc <= REQ.a_acc_mps2) & (acc >= REQ.a_dec_mps2), axis=1)
    return a6[ok, 0]


if __name__ == "__main__":
    t_free, _ = timed(no_obstacle, 200)
    t_obs, p = timed(lambda: plan(REQ, OBS), 200)
    t_brute, feasible = timed(brute, 20)
    agree = bool(feasible.size and abs(feasible.min() - p.admissible[0][0]) < 1e-4
                 and abs(feasible.max() - p.admissible[-1][1]) < 1e-4)
    print(json.dumps({"no_obstacle_ms": t_free, "obstacle_ms": t_obs, "brute_force_ms": t_brute,
                      "brute_force_grid": 4001, "admissible": p.admissible, "agree": agree}))
