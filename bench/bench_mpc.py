#!/usr/bin/env python3
"""Per-step MPC solve time for Np = 20, 50, 100: the shipped path (DAQP, set up once, then
q, l, u updated and warm-started) against a naive path that sets up the QP every step, the
same two for OSQP (``solver: osqp``), and CVXPY if installed.  All solve the same QPs.

Last stdout line: one JSON object keyed by horizon:
{"20": {"solver", "p50_ms", "p99_ms", "max_ms", "naive_p99_ms", "iters_p99", "step_p99_ms",
        "osqp": {"p50_ms", "p99_ms", "max_ms", "naive_p99_ms", "iters_p99", "first_move_diff_max_n"},
        "cvxpy_p99_ms", "samples"}, "50": ..., "100": ...}
``step_p99_ms`` is lc_mpc's whole step (building q, l, u, the solve, bounding the move);
``first_move_diff_max_n`` is how far OSQP's first move (eps 1e-3) lies from DAQP's exact one.
"""
import json
import time

import numpy as np

from lc_common.params import build
from lc_common.vehicle import VehicleParams
from lc_mpc.core import LongitudinalMpc, MpcParams, PlanClock, Reference
from lc_mpc.qp import make_backend
from lc_planner.obstacle import Request, trajectory
from lc_sim.models import V, X, rk4_step

VEH = VehicleParams()
REQ = Request(25.0, 28.0, 3.576, 101.0, 3.7, y0_m=1.85)
TR = trajectory(REQ, 0.0, np.linspace(0, REQ.T_s, 201))
REF = Reference.from_arrays(TR.t, TR.x[0], TR.y[0], 28.0)


def run(np_steps: int, repeats: int = 5, steps: int = 200) -> dict:
    """The closed loop of the shipped path (lc_mpc's step on the eq. 2.1.1 plant, a driver at
    1.2 x the plan's lateral pace behind a 27 m/s lead), repeated; at every step the same QP
    (q, l, u) also goes to the other back-ends, each warm-started from its own last solve."""
    p = build(MpcParams, {"np_steps": np_steps, "nc_steps": min(10, np_steps)})
    mpc = LongitudinalMpc(p, VEH.mass_kg, VEH.damping_n_s_per_m)
    t = {k: [] for k in ("step", "daqp", "daqp_naive", "osqp", "osqp_naive")}
    it = {"daqp": [], "osqp": []}
    dF0 = []
    for _ in range(repeats):
        mpc.qp, osqp_warm = mpc.new_solver(), make_backend("osqp", mpc.P, mpc.A, p.eps, 0.0)
        mpc.reset(25.0 * VEH.damping_n_s_per_m)
        clock, s = PlanClock(REF), np.array([0.0, 1.85, 0, 25.0, 0, 0])
        for k in range(steps):
            tk = k * p.tick_s
            y = np.interp(min(1.2 * tk, REQ.T_s), TR.t, TR.y[0])
            r = REF.horizon(clock.tau(tk, y), p.np_steps, p.tick_s)
            x0, leads = np.array([s[X], s[V]]), [(40.0 + 27.0 * tk, 27.0, 4.8)]
            q, lo, hi = mpc.vectors(x0, mpc.u_prev, r, leads)
            for name, backend in (("daqp_naive", make_backend("daqp", mpc.P, mpc.A, p.eps, 0.0)), ("osqp", osqp_warm),
                                  ("osqp_naive", make_backend("osqp", mpc.P, mpc.A, p.eps, 0.0))):
                t0 = time.perf_counter()
                sol = backend.solve(q, lo, hi)
                t[name].append(time.perf_counter() - t0)
                if name == "osqp":
                    it["osqp"].append(sol.iterations)
                    osqp_u0 = sol.x[0] if sol.ok else np.nan
            t0 = time.perf_counter()
            res = mpc.step(x0, r, leads)                  # the shipped path: vectors, solve, bounds
            t["step"].append(time.perf_counter() - t0)
            t["daqp"].append(res.solve_s)
            it["daqp"].append(res.iterations)
            dF0.append(abs(osqp_u0 - res.force_n) if res.ok else np.nan)
            for _ in range(5):
                s = rk4_step(VEH, "point_mass", s, res.force_n, 0.0, 0.01)
    # the first steps of each repeat set the solvers up: not the per-step distribution
    skip = np.tile(np.arange(steps) >= 5, repeats)
    return {k: np.asarray(v)[skip] * 1e3 for k, v in t.items()} | {
        "it_" + k: np.asarray(v)[skip] for k, v in it.items()} | {"dF0": np.asarray(dF0)[skip]}


def pct(a, q):
    return float(np.nanpercentile(a, q))


def cvxpy_p99(np_steps: int):
    """The same QP in CVXPY, when it is installed (it is not a dependency of this project)."""
    import importlib.util
    if importlib.util.find_spec("cvxpy") is None:
        return None
    import cvxpy as cp
    p = build(MpcParams, {"np_steps": np_steps, "nc_steps": min(10, np_steps)})
    mpc = LongitudinalMpc(p, VEH.mass_kg, VEH.damping_n_s_per_m)
    q, lo, hi = mpc.vectors(np.array([0.0, 25.0]), 625.0, REF.horizon(0.0, np_steps, p.tick_s), [])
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
        r = run(n)
        out[str(n)] = {
            "solver": "daqp", "p50_ms": pct(r["daqp"], 50), "p99_ms": pct(r["daqp"], 99),
            "max_ms": float(r["daqp"].max()),
            "naive_p99_ms": pct(r["daqp_naive"], 99), "iters_p99": pct(r["it_daqp"], 99),
            "step_p99_ms": pct(r["step"], 99),
            "osqp": {"p50_ms": pct(r["osqp"], 50), "p99_ms": pct(r["osqp"], 99), "max_ms": float(r["osqp"].max()),
                     "naive_p99_ms": pct(r["osqp_naive"], 99), "iters_p99": pct(r["it_osqp"], 99),
                     "first_move_diff_max_n": float(np.nanmax(r["dF0"]))},
            "cvxpy_p99_ms": cvxpy_p99(n), "samples": int(len(r["daqp"]))}
    print(json.dumps(out))
