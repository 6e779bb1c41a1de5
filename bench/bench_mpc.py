#!/usr/bin/env python3
"""Per-step MPC solve time for Np = 20, 50, 100: warm-started vector updates (the shipped path)
against a naive path that builds and sets up the QP every step, and CVXPY if installed.

Last stdout line: one JSON object keyed by horizon:
{"20": {"p50_ms", "p99_ms", "max_ms", "naive_p99_ms", "cvxpy_p99_ms"}, "50": ..., "100": ...}.
"""
import json
import time

import numpy as np

from lc_common.params import build
from lc_common.vehicle import VehicleParams
from lc_mpc.core import LongitudinalMpc, MpcParams, PlanClock, Reference
from lc_planner.obstacle import Request, trajectory
from lc_sim.models import V, X, rk4_step

VEH = VehicleParams()
REQ = Request(25.0, 28.0, 3.576, 101.0, 3.7, y0_m=1.85)
TR = trajectory(REQ, 0.0, np.linspace(0, REQ.T_s, 201))
REF = Reference.from_arrays(TR.t, TR.x[0], TR.y[0], 28.0)


def run(np_steps: int, naive: bool, steps: int = 200) -> np.ndarray:
    p = build(MpcParams, {"np_steps": np_steps, "nc_steps": min(10, np_steps)})
    mpc = LongitudinalMpc(p, VEH.mass_kg, VEH.damping_n_s_per_m)
    mpc.reset(25.0 * VEH.damping_n_s_per_m)
    clock, s, times = PlanClock(REF), np.array([0.0, 1.85, 0, 25.0, 0, 0]), []
    for k in range(steps):
        t = k * p.dt_s
        y = np.interp(min(1.2 * t, REQ.T_s), TR.t, TR.y[0])
        r = REF.horizon(clock.tau(t, y), p.np_steps, p.dt_s)
        if naive:
            mpc._solver = None                       # rebuild and set up the QP every step
        t0 = time.perf_counter()
        res = mpc.step(np.array([s[X], s[V]]), r, [(40.0 + 27.0 * t, 27.0, 4.8)])
        times.append(time.perf_counter() - t0)
        for _ in range(5):
            s = rk4_step(VEH, "point_mass", s, res.force_n, 0.0, 0.01)
    return np.array(times[5:]) * 1e3


def cvxpy_p99(np_steps: int):
    """The same QP in CVXPY, when it is installed (it is not a dependency of this project)."""
    import importlib.util
    if importlib.util.find_spec("cvxpy") is None:
        return None
    import cvxpy as cp
    p = build(MpcParams, {"np_steps": np_steps, "nc_steps": min(10, np_steps)})
    mpc = LongitudinalMpc(p, VEH.mass_kg, VEH.damping_n_s_per_m)
    q, lo, hi = mpc.vectors(np.array([0.0, 25.0]), 625.0, REF.horizon(0.0, np_steps, p.dt_s), [])
    z = cp.Variable(len(q))
    keep = np.isfinite(hi)
    prob = cp.Problem(cp.Minimize(0.5 * cp.quad_form(z, cp.psd_wrap(mpc.P.toarray() + np.triu(mpc.P.toarray(), 1).T))
                                  + q @ z), [mpc.A.toarray()[keep] @ z <= hi[keep], mpc.A.toarray() @ z >= np.where(np.isfinite(lo), lo, -1e12)])
    times = []
    for _ in range(20):
        t0 = time.perf_counter()
        prob.solve()
        times.append(time.perf_counter() - t0)
    return float(np.percentile(np.array(times) * 1e3, 99))


if __name__ == "__main__":
    out = {}
    for n in (20, 50, 100):
        warm, naive = run(n, False), run(n, True)
        out[str(n)] = {"p50_ms": float(np.percentile(warm, 50)), "p99_ms": float(np.percentile(warm, 99)),
                       "max_ms": float(warm.max()), "naive_p99_ms": float(np.percentile(naive, 99)),
                       "cvxpy_p99_ms": cvxpy_p99(n)}
    print(json.dumps(out))
