"""Model-predictive longitudinal control during a driver-steered lane change (thesis ch. 5).

Model, eq. 5.1.1-5.1.6: m p'' + alpha p' = F, state x = [p, p'], Euler step dT:
    x(k+1) = Ad x(k) + Bd u(k),  Ad = [[1, dT], [0, 1 - alpha dT / m]],  Bd = [0, dT / m].
Predictions over Np steps with Nc free moves (the last one held), eq. 5.1.7-5.1.11:
    X = F x(k) + Phi U.
Cost, eq. 5.1.12-5.1.13: sum Q (r - p)^2 + R_du (du)^2 + R_u u^2, plus rho s^2 for a slack s.
Constraints, eq. 5.1.14-5.1.15 and 5.2.1: F in [-10000, 10000] N, |dF| <= 3000 N per step,
p' in [0, 40] m/s; and one the thesis lacks: p_k + h_min p'_k <= x_lead(k) - (l + l_lead)/2 + s
for the leads in the current and the target lane, soft (s >= 0, heavily penalised), so the
QP is always feasible.

The reference is the thesis's look-up table (section 5.2) from the planned trajectory's
lateral position to its longitudinal position: for the lateral position the driver has
reached, the plan says when (tau) and where (x) the ego should be; over the horizon the
reference follows the plan's timing from tau on (past the end: constant final speed).

OSQP solves it; the problem is set up once (P and A constant) and each step updates only
q, l and u, warm-started.  A failed or late solve returns the previous plan's next move,
bounded by dF, and says so.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import osqp
from scipy import sparse

from lc_common.params import param


@dataclass(frozen=True)
class MpcParams:
    dt_s: float = param(0.05, "s", 0.005, 1.0, "dT of eq. 5.1.6 (the control period)")
    np_steps: int = param(50, "", 2, 400, "prediction horizon Np")
    nc_steps: int = param(10, "", 1, 400, "control horizon Nc (<= Np)")
    q_track: float = param(1.0, "1/m^2", 1e-6, 1e6, "Q, tracking weight")
    r_du: float = param(1e-6, "1/N^2", 0.0, 1.0, "R_du, input-rate weight")
    r_u: float = param(1e-9, "1/N^2", 0.0, 1.0, "R_u, input weight")
    f_min_n: float = param(-10000.0, "N", -1e5, 0.0, "eq. 5.2.1")
    f_max_n: float = param(10000.0, "N", 0.0, 1e5, "eq. 5.2.1")
    df_max_n: float = param(3000.0, "N", 1.0, 1e5, "|dF| per step, eq. 5.2.1")
    v_min_mps: float = param(0.0, "m/s", 0.0, 100.0, "eq. 5.2.1")
    v_max_mps: float = param(40.0, "m/s", 1.0, 100.0, "eq. 5.2.1")
    h_min_s: float = param(0.8, "s", 0.0, 3.0, "time gap kept to the leads (soft)")
    slack_weight: float = param(1e4, "1/m^2", 1.0, 1e9, "rho, penalty of the gap slack")
    eps: float = param(1e-3, "", 1e-8, 1e-1, "OSQP eps_abs and eps_rel")
    time_limit_s: float = param(0.02, "s", 1e-4, 1.0, "OSQP time limit per solve")

    def check(self) -> None:
        if self.nc_steps > self.np_steps:
            raise ValueError("nc_steps: must not exceed np_steps")
        if self.f_min_n >= self.f_max_n:
            raise ValueError("f_min_n: must be below f_max_n")


class TrajectoryError(ValueError):
    pass


@dataclass
class Reference:
    """The planned trajectory as the look-up tables of section 5.2."""

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    vx_end: float

    @classmethod
    def from_arrays(cls, t, x, y, vx_end) -> "Reference":
        t, x, y = (np.asarray(a, dtype=float) for a in (t, x, y))
        if len(t) < 2:
            raise TrajectoryError("the trajectory has fewer than 2 points")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(x)) and np.all(np.isfinite(y))
                and math.isfinite(vx_end)):
            raise TrajectoryError("the trajectory holds a non-finite value")
        if np.any(np.diff(t) <= 0):
            raise TrajectoryError("time_from_start is not increasing")
        dy = np.diff(y) * np.sign(y[-1] - y[0] or 1.0)
        if np.any(dy < -1e-9) or abs(y[-1] - y[0]) < 1e-6:
            raise TrajectoryError("the lateral positions are not monotonic from start to end")
        return cls(t, x, y, float(vx_end))

    def tau_of_y(self, y: float) -> float:
        """When the plan reaches lateral position y (clamped to [0, T]: the driver may be beyond it)."""
        s = (y - self.y[0]) / (self.y[-1] - self.y[0])
        prog = (self.y - self.y[0]) / (self.y[-1] - self.y[0])
        return float(np.interp(s, prog, self.t))

    def x_at(self, tau: np.ndarray) -> np.ndarray:
        """Planned longitudinal position at plan time tau; after the end at the final speed."""
        x = np.interp(tau, self.t, self.x)
        after = tau > self.t[-1]
        return np.where(after, self.x[-1] + self.vx_end * (tau - self.t[-1]), x)

    def progress(self, y: float) -> float:
        return (y - self.y[0]) / (self.y[-1] - self.y[0])

    def horizon(self, tau0: float, n: int, dt: float) -> np.ndarray:
        """r_1 .. r_n from plan time tau0 on the plan's timing."""
        return self.x_at(tau0 + dt * np.arange(1, n + 1))


@dataclass
class PlanClock:
    """Plan time tau from the driver's lateral position: the look-up of section 5.2 where it
    is informative, the clock where it is not (D29).

    At the start and the end of a lane change the lateral position hardly moves, so
    y -> x is ill-conditioned there: before the driver has covered ``s_lo`` of the lateral
    distance, tau runs with the clock but does not pass the plan's time at s_lo; between
    s_lo and s_hi tau = the look-up of the lateral progress (ahead of the clock when the
    driver steers faster than planned, behind it when slower); past s_hi (and beyond the
    target lane centre) tau runs on with the clock from where it was.
    """

    ref: Reference
    s_lo: float = 0.05
    s_hi: float = 0.95
    _t_hi: float | None = None
    _tau_hi: float = 0.0

    def tau(self, t_elapsed: float, y: float) -> float:
        s = self.ref.progress(y)
        if self._t_hi is not None:
            return self._tau_hi + (t_elapsed - self._t_hi)
        if s >= self.s_hi:
            self._t_hi, self._tau_hi = t_elapsed, self.ref.tau_of_y(self.ref.y[0] + self.s_hi * (self.ref.y[-1] - self.ref.y[0]))
            return self._tau_hi
        if s < self.s_lo:
            return min(t_elapsed, self.ref.tau_of_y(self.ref.y[0] + self.s_lo * (self.ref.y[-1] - self.ref.y[0])))
        return self.ref.tau_of_y(y)


@dataclass
class MpcResult:
    force_n: float
    ok: bool
    status: str
    solve_s: float
    predicted_p: np.ndarray
    predicted_v: np.ndarray
    slack: float


class LongitudinalMpc:
    def __init__(self, p: MpcParams, mass_kg: float, alpha_n_s_per_m: float, n_leads: int = 2):
        self.p, self.m, self.alpha, self.n_leads = p, mass_kg, alpha_n_s_per_m, n_leads
        dt, N, Nc = p.dt_s, p.np_steps, p.nc_steps
        self.Ad = np.array([[1.0, dt], [0.0, 1.0 - alpha_n_s_per_m * dt / mass_kg]])
        self.Bd = np.array([0.0, dt / mass_kg])
        # prediction matrices F (2N x 2) and Phi (2N x Nc), moves held after Nc (eq. 5.1.10-5.1.11)
        F = np.zeros((2 * N, 2))
        Phi = np.zeros((2 * N, Nc))
        powers = [np.eye(2)]
        for _ in range(N):
            powers.append(self.Ad @ powers[-1])
        for i in range(N):
            F[2 * i:2 * i + 2] = powers[i + 1]
            for j in range(i + 1):
                col = min(j, Nc - 1)
                Phi[2 * i:2 * i + 2, col] += powers[i - j] @ self.Bd
        self.Fp, self.Fv, self.Pp, self.Pv = F[0::2], F[1::2], Phi[0::2], Phi[1::2]
        # difference operator: du_0 = u_0 - u_prev, du_j = u_j - u_{j-1}
        D = np.eye(Nc) - np.eye(Nc, k=-1)
        self.D = D
        nz = Nc + 1  # moves + one slack
        P = np.zeros((nz, nz))
        P[:Nc, :Nc] = 2 * (p.q_track * self.Pp.T @ self.Pp + p.r_du * D.T @ D + p.r_u * np.eye(Nc))
        P[Nc, Nc] = 2 * p.slack_weight
        self.P = sparse.csc_matrix(np.triu(P))
        rows = [np.hstack([np.eye(Nc), np.zeros((Nc, 1))]),          # force bounds
                np.hstack([D, np.zeros((Nc, 1))]),                   # force-rate bounds
                np.hstack([self.Pv, np.zeros((N, 1))])]              # speed bounds
        for _ in range(n_leads):                                     # soft gap to each lead
            rows.append(np.hstack([self.Pp + p.h_min_s * self.Pv, -np.ones((N, 1))]))
        rows.append(np.hstack([np.zeros((1, Nc)), np.ones((1, 1))]))  # s >= 0
        self.A = sparse.csc_matrix(np.vstack(rows))
        self.nc, self.N = Nc, N
        self._solver = None
        self._u_prev = 0.0
        self._last_plan: np.ndarray | None = None

    def _setup(self, q, l, u):
        s = osqp.OSQP()
        s.setup(P=self.P, q=q, A=self.A, l=l, u=u, eps_abs=self.p.eps, eps_rel=self.p.eps, warm_starting=True,
                verbose=False, polish=False, time_limit=self.p.time_limit_s, max_iter=4000)
        return s

    def vectors(self, x0: np.ndarray, u_prev: float, r: np.ndarray, leads: list) -> tuple:
        """q, l, u of the QP for the current state, previous force, reference and leads.

        leads: up to n_leads tuples (x_now, v, half_length_sum) at constant speed, or None.
        """
        p, N, Nc = self.p, self.N, self.nc
        e = r - self.Fp @ x0
        q = np.zeros(Nc + 1)
        e0 = np.zeros(Nc)
        e0[0] = u_prev
        q[:Nc] = -2 * p.q_track * self.Pp.T @ e - 2 * p.r_du * self.D.T @ e0
        vfree = self.Fv @ x0
        lo = [np.full(Nc, p.f_min_n), np.full(Nc, -p.df_max_n) + e0, p.v_min_mps - vfree]
        hi = [np.full(Nc, p.f_max_n), np.full(Nc, p.df_max_n) + e0, p.v_max_mps - vfree]
        k = np.arange(1, N + 1) * p.dt_s
        free = self.Fp @ x0 + p.h_min_s * vfree
        for i in range(self.n_leads):
            ld = leads[i] if i < len(leads) else None
            lo.append(np.full(N, -np.inf))
            if ld is None:
                hi.append(np.full(N, np.inf))
            else:
                x_l, v_l, half = ld
                hi.append(x_l + v_l * k - half - free)
        lo.append(np.zeros(1))
        hi.append(np.full(1, np.inf))
        return q, np.concatenate(lo), np.concatenate(hi)

    def step(self, x0: np.ndarray, r: np.ndarray, leads: list) -> MpcResult:
        """One MPC step from state x0 = [p, v] with reference r (Np positions)."""
        import time
        q, l, u = self.vectors(np.asarray(x0, dtype=float), self._u_prev, r, leads)
        t0 = time.perf_counter()
        if self._solver is None:
            self._solver = self._setup(q, l, u)
        else:
            self._solver.update(q=q, l=l, u=u)
        res = self._solver.solve(raise_error=False)
        dt = time.perf_counter() - t0
        status = str(res.info.status)
        ok = res.info.status_val in (1, 2) and res.x is not None and np.all(np.isfinite(res.x))
        if ok:
            U = res.x[:self.nc]
            self._last_plan = U
            # the solver meets the bounds to its tolerance (eps); the command meets them exactly
            force = float(np.clip(U[0], max(self.p.f_min_n, self._u_prev - self.p.df_max_n),
                                  min(self.p.f_max_n, self._u_prev + self.p.df_max_n)))
            slack = float(res.x[self.nc])
        else:
            # safe fallback: the previous plan's next move, within the force-rate bound
            nxt = self._last_plan[1] if self._last_plan is not None and len(self._last_plan) > 1 else self._u_prev
            force = float(np.clip(nxt, self._u_prev - self.p.df_max_n, self._u_prev + self.p.df_max_n))
            force = float(np.clip(force, self.p.f_min_n, self.p.f_max_n))
            U, slack = np.full(self.nc, force), math.nan
            if self._last_plan is not None:
                self._last_plan = np.append(self._last_plan[1:], self._last_plan[-1])
        self._u_prev = force
        Ufull = np.asarray(U)
        pp = self.Fp @ x0 + self.Pp @ Ufull
        pv = self.Fv @ x0 + self.Pv @ Ufull
        return MpcResult(force, ok, status, dt, pp, pv, slack)

    def reset(self, u_prev: float) -> None:
        """Start a new lane change from the force currently applied (bumpless)."""
        self._u_prev, self._last_plan = float(u_prev), None

    @property
    def u_prev(self) -> float:
        return self._u_prev
