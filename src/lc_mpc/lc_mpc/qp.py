"""The two QP solvers lc_mpc can run its problem on (``mpc.solver``).

The problem of eq. 5.1.12-5.1.15 is dense and small: Nc moves + 1 slack (11 variables),
P and A constant, only q, l and u change from step to step.  Both back-ends are set up
once and then get only the three vectors, warm-started from the previous step:

- ``daqp`` (shipped): DAQP, a dual active-set method (Arnstroem, Bemporad, Axehill,
  "A dual active-set solver for embedded quadratic programming using recursive LDL^T
  updates", IEEE TAC 2022).  It solves the QP exactly (primal tolerance 1e-6) and keeps
  the working set between steps, so a step whose active set did not change takes one
  iteration.  The thesis's Matlab MPC block uses the same class of solver (a dense
  active-set method, KWIK).
- ``osqp``: OSQP (ADMM), eps_abs = eps_rel = ``mpc.eps``.  On this problem ADMM needs
  100-500 iterations whenever a time-gap row is nearly active (cond(P) ~ 5e10 and the gap
  rows of neighbouring horizon steps are almost parallel) and stops with the first move
  up to ~100 N (Np 50) from the exact optimum; ``bench/bench_mpc.py`` measures both.

``solve`` returns a :class:`QpSolution`; it never raises for a failed or late solve
(the caller falls back), and it refuses non-finite data before the solver sees it: a NaN
in q would otherwise come back as a NaN solution that DAQP reports as optimal, and bounds
with l > u in one row are not checked by DAQP.
"""
from __future__ import annotations

from typing import NamedTuple

import daqp
import numpy as np
import osqp
from scipy import sparse

# DAQP takes no inf in its bounds; it ignores a bound at or beyond +-1e30
_DAQP_INF = 1e30
# the solution is checked against l <= A x <= u with this tolerance (relative to the bound)
_FEAS_TOL = 1e-5


class QpSolution(NamedTuple):
    x: np.ndarray | None
    ok: bool
    status: str
    iterations: int


def check_data(q: np.ndarray, l: np.ndarray, u: np.ndarray) -> str | None:
    """Why (q, l, u) cannot be solved, or None: a non-finite cost, a NaN bound, l > u."""
    if not np.all(np.isfinite(q)):
        return "non-finite QP data: q"
    if np.isnan(l).any() or np.isnan(u).any():
        return "non-finite QP data: a bound is NaN"
    if np.any(l > u):
        return f"infeasible: row {int(np.argmax(l > u))} has l > u"
    return None


class DaqpBackend:
    """DAQP's workspace, set up on the first solve and updated with q, l, u afterwards."""

    name = "daqp"

    def __init__(self, P_upper: sparse.spmatrix, A: sparse.spmatrix, time_limit_s: float = 0.0):
        Pu = P_upper.toarray()
        self.H = np.ascontiguousarray(Pu + np.triu(Pu, 1).T)      # DAQP wants the full symmetric H
        self.A = np.ascontiguousarray(A.toarray())
        self.time_limit_s = time_limit_s
        self._model = None

    def solve(self, q: np.ndarray, l: np.ndarray, u: np.ndarray) -> QpSolution:
        why = check_data(q, l, u)
        if why:
            return QpSolution(None, False, why, 0)
        lo, hi = np.maximum(l, -_DAQP_INF), np.minimum(u, _DAQP_INF)
        if self._model is None:
            self._model = daqp.Model()
            flag, _ = self._model.setup(self.H, q, self.A, hi, lo)
            if flag < 0:
                self._model = None
                return QpSolution(None, False, f"daqp setup failed ({flag})", 0)
            if self.time_limit_s > 0:
                self._model.settings = {"time_limit": self.time_limit_s}
        else:
            self._model.update(f=q, bupper=hi, blower=lo)
        x, _, flag, info = self._model.solve()
        it = int(info["iterations"])
        if flag < 0:
            return QpSolution(None, False, _DAQP_EXIT.get(flag, f"daqp exit {flag}"), it)
        Ax = self.A @ x
        tol = _FEAS_TOL * (1.0 + np.abs(np.where(np.isfinite(u), u, l)))
        if not (np.all(np.isfinite(x)) and np.all(Ax <= u + tol) and np.all(Ax >= l - tol)):
            return QpSolution(None, False, "daqp returned a point outside the bounds", it)
        return QpSolution(x, True, "solved", it)


_DAQP_EXIT = {-1: "infeasible", -2: "cycling", -3: "unbounded", -4: "iteration limit", -5: "non-convex",
              -6: "overdetermined initial working set", -7: "time limit", -8: "unsupported problem"}


class OsqpBackend:
    """OSQP, set up on the first solve, then only q, l, u updated (warm started)."""

    name = "osqp"

    def __init__(self, P_upper: sparse.spmatrix, A: sparse.spmatrix, eps: float, time_limit_s: float = 0.0):
        self.P, self.A = sparse.csc_matrix(P_upper), sparse.csc_matrix(A)
        self.eps, self.time_limit_s = eps, time_limit_s
        self._solver = None

    def solve(self, q: np.ndarray, l: np.ndarray, u: np.ndarray) -> QpSolution:
        why = check_data(q, l, u)
        if why:
            return QpSolution(None, False, why, 0)
        if self._solver is None:
            self._solver = osqp.OSQP()
            self._solver.setup(P=self.P, q=q, A=self.A, l=l, u=u, eps_abs=self.eps, eps_rel=self.eps,
                               warm_starting=True, verbose=False, polishing=False, max_iter=4000,
                               **({"time_limit": self.time_limit_s} if self.time_limit_s > 0 else {}))
        else:
            self._solver.update(q=q, l=l, u=u)
        res = self._solver.solve(raise_error=False)
        ok = res.info.status_val in (1, 2) and res.x is not None and bool(np.all(np.isfinite(res.x)))
        return QpSolution(res.x if ok else None, ok, str(res.info.status), int(res.info.iter))


def make_backend(name: str, P_upper, A, eps: float, time_limit_s: float):
    if name == "daqp":
        return DaqpBackend(P_upper, A, time_limit_s)
    if name == "osqp":
        return OsqpBackend(P_upper, A, eps, time_limit_s)
    raise ValueError(f"solver: unknown QP solver {name!r} (daqp | osqp)")
