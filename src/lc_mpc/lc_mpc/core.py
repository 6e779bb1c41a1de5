"""Model-predictive longitudinal control during a driver-steered lane change (thesis ch. 5).

Model, eq. 5.1.1-5.1.6: m p'' + alpha p' = F, state x = [p, p'], Euler step dT:
    x(k+1) = Ad x(k) + Bd u(k),  Ad = [[1, dT], [0, 1 - alpha dT / m]],  Bd = [0, dT / m].
Predictions over Np steps with Nc free moves (the last one held), eq. 5.1.7-5.1.11:
    X = F x(k) + Phi U.
Cost, eq. 5.1.12-5.1.13: sum Q (r - p)^2 + R_du (du)^2 + R_u u^2, plus rho s^2 for a slack s.
Constraints, eq. 5.1.14-5.1.15 and 5.2.1: F in [-10000, 10000] N, |dF| <= 3000 N per step,
p' in [0, 40] m/s; three the thesis lacks: the acceleration (F - alpha p')/m of every move
within the planner's bounds (eq. 4.2.36, D31), p_k >= x_f(k) + (l + l_f)/2 + h_min v_f - s
ahead of the follower in the target lane (D33), and p_k + h_min p'_k <= x_lead(k) - (l + l_lead)/2 + s
for the leads in the current and the target lane, soft (s >= 0, heavily penalised), so the
QP is always feasible.

The reference is the thesis's look-up table (section 5.2) from the planned trajectory's
lateral position to its longitudinal position: for the lateral position the driver has
reached, the plan says when (tau) and where (x) the ego should be; over the horizon the
reference follows the plan's timing from tau on (past the end: constant final speed).

The QP (11 variables for Nc = 10) is set up once (P and A constant) and each step updates
only q, l and u, warm-started; DAQP (a dense dual active-set method, exact) solves it, or
OSQP with ``solver: osqp`` (lc_mpc.qp says why DAQP is shipped).  A failed or late solve
returns the previous plan's next move, bounded by dF, and says so.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from scipy import sparse

from lc_common import rules
from lc_common.params import param
from lc_mpc.qp import make_backend


@dataclass(frozen=True)
class MpcParams:
    tick_s: float = param(0.05, "s", 0.005, 1.0, "dT of eq. 5.1.6: the control period, lc_sim's tick_s")
    np_steps: int = param(50, "", 2, 400, "prediction horizon Np")
    nc_steps: int = param(10, "", 1, 400, "control horizon Nc (<= Np)")
    q_track: float = param(1.0, "1/m^2", 1e-6, 1e6, "Q, tracking weight")
    r_du: float = param(1e-6, "1/N^2", 0.0, 1.0, "R_du, input-rate weight")
    r_u: float = param(1e-9, "1/N^2", 0.0, 1.0, "R_u, input weight")
    f_min_n: float = param(-10000.0, "N", -1e5, 0.0, "eq. 5.2.1")
    f_max_n: float = param(10000.0, "N", 0.0, 1e5, "eq. 5.2.1")
    df_max_n: float = param(3000.0, "N", 1.0, 1e5, "|dF| per step, eq. 5.2.1")
    jerk_max_mps3: float = param(0.0, "m/s^3", 0.0, 100.0, "if > 0, |dF| per step is also at most m * jerk * dT "
                                                         "(ISO 15622's 2.5 m/s^3: D31); 0 = eq. 5.2.1 alone")
    v_min_mps: float = param(0.0, "m/s", 0.0, 100.0, "eq. 5.2.1")
    v_max_mps: float = param(40.0, "m/s", 1.0, 100.0, "eq. 5.2.1")
    a_min_mps2: float = param(-2.94, "m/s^2", -12.0, -0.1, "deceleration bound of the moves (the planner's "
                                                          "eq. 4.2.36, 0.3 g; not in the thesis's MPC: D31)")
    a_max_mps2: float = param(2.94, "m/s^2", 0.1, 12.0, "acceleration bound of the moves (eq. 4.2.36, 0.3 g)")
    h_min_s: float = param(0.5, "s", 0.0, 3.0, "time gap kept to the leads (soft); the TIV threshold of section 3.2")
    brake_margin_mps2: float = param(0.0, "m/s^2", 0.0, 12.0,
                                     "D50: if > 0, each lead's gap also holds the distance the ego needs to shed its "
                                     "closing speed at this deceleration, (v - v_lead)^2 / (2 b), with v the last "
                                     "plan's predicted speed; 0 = the time gap alone (the thesis)")
    slack_weight: float = param(1e4, "1/m^2", 1.0, 1e9, "rho, penalty of the gap slack")
    solver: str = param("daqp", "", doc="QP solver: daqp (dual active set, exact; shipped) or osqp (ADMM to eps)",
                        choices=("daqp", "osqp"))
    eps: float = param(1e-3, "", 1e-8, 1e-1, "OSQP eps_abs and eps_rel (solver: osqp)")
    time_limit_s: float = param(0.0, "s", 0.0, 1.0, "the solver's wall-clock limit per solve; 0 = none, so a "
                                                   "lock-step run does not depend on the machine's load "
                                                   "(its iteration limit bounds it)")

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

    def v_at(self, tau: float) -> float:
        """Planned longitudinal speed at plan time tau (finite differences of the table)."""
        tm = 0.5 * (self.t[1:] + self.t[:-1])
        return float(np.interp(tau, tm, np.diff(self.x) / np.diff(self.t)))

    def progress(self, y: float) -> float:
        return (y - self.y[0]) / (self.y[-1] - self.y[0])

    def horizon(self, tau0: float, n: int, dt: float) -> np.ndarray:
        """r_1 .. r_n from plan time tau0 on the plan's timing."""
        return self.x_at(tau0 + dt * np.arange(1, n + 1))


@dataclass
class PlanClock:
    """Plan time tau and the reference from the driver's lateral position: the look-up of
    section 5.2 where it is informative, the clock where it is not (D29, D30).

    At the start and the end of a lane change the lateral position hardly moves, so
    y -> x is ill-conditioned there: before the driver has covered ``s_lo`` of the lateral
    distance, tau runs with the clock but does not pass the plan's time tau_lo at s_lo;
    between s_lo and s_hi tau = the look-up of the lateral progress (ahead of the clock
    when the driver steers faster than planned, behind it when slower); past s_hi (and
    beyond the target lane centre) tau runs on with the clock from where it was.

    A driver who signals and steers later than the plan assumes (reaction time) would,
    read literally, have to stand still at x(tau_lo) until they steer: the look-up says
    "not yet moved sideways, so not yet moved along".  Instead, while tau waits at tau_lo
    the plan is translated along the road at its speed there (``shift_m`` grows by
    v(tau_lo) per second of waiting) and keeps the shift once the driver moves (D30).
    """

    ref: Reference
    s_lo: float = rules.PLAN_CLOCK_S_LO
    s_hi: float = rules.PLAN_CLOCK_S_HI
    pace_min: float = 0.0     # lowest plan pace (dtau/dt) the look-up may impose; the rest is translated
    shift_m: float = 0.0
    _t_hi: float | None = None
    _tau_hi: float = 0.0
    _started: bool = False
    _tau_last: float = 0.0
    _t_last: float = 0.0

    def __post_init__(self):
        span = self.ref.y[-1] - self.ref.y[0]
        self._tau_lo = self.ref.tau_of_y(self.ref.y[0] + self.s_lo * span)
        self._tau_hi0 = self.ref.tau_of_y(self.ref.y[0] + self.s_hi * span)
        self._v_lo = self.ref.v_at(self._tau_lo)

    def tau(self, t_elapsed: float, y: float) -> float:
        s = self.ref.progress(y)
        if self._t_hi is not None:
            return self._tau_hi + (t_elapsed - self._t_hi)
        if s >= self.s_hi:
            # from here tau runs on with the clock from where it was: at least one tick of
            # clock past the last tau (landing on tau(s_hi) itself stalled x_ref for a tick,
            # up to 1 m), and not before tau(s_hi) (a fast driver's last tau lags it); the
            # look-up of this tick is not used - near the lateral end it is ill-conditioned
            tau = max(self._tau_hi0, self._tau_last + (t_elapsed - self._t_last)) if self._started \
                else self._tau_hi0
            self._started = True
            self._t_hi, self._tau_hi = t_elapsed, tau
            return tau
        if s < self.s_lo and not self._started:
            if t_elapsed > self._tau_lo:
                self.shift_m = self._v_lo * (t_elapsed - self._tau_lo)
            return min(t_elapsed, self._tau_lo)
        tau = self.ref.tau_of_y(y)
        if not self._started and t_elapsed > self._tau_lo:
            # the driver crossed s_lo between two ticks: the wait was t - tau, not the ticks counted
            self.shift_m = self._v_lo * max(0.0, t_elapsed - tau)
        elif self._started and tau < self._tau_last:
            # the driver steers back (an abort begins): plan time does not run backwards - read
            # literally, x_ref would and the MPC would brake; the plan waits, translated (D30)
            self.shift_m += self.ref.v_at(self._tau_last) * max(0.0, t_elapsed - self._t_last)
            tau = self._tau_last
        elif self._started and self.pace_min > 0.0:
            # a driver slower than pace_min: tau follows the look-up, but x_ref does not fall
            # behind pace_min of the plan's speed - the deficit is translated as in D30 (D35)
            deficit = self.pace_min * (t_elapsed - self._t_last) - (tau - self._tau_last)
            if deficit > 0.0:
                self.shift_m += self.ref.v_at(tau) * deficit
        self._started = True
        self._tau_last, self._t_last = tau, t_elapsed
        return tau

    def horizon(self, t_elapsed: float, y: float, n: int, dt: float) -> np.ndarray:
        """r_1 .. r_n (eq. 5.1.12's reference) for the driver at lateral position y now.

        While the plan waits for the driver, the horizon assumes the wait goes on (constant
        speed v(tau_lo)): the MPC does not run ahead on a plan the driver has not begun."""
        return self.horizon_at(self.tau(t_elapsed, y), t_elapsed, n, dt)

    def horizon_at(self, tau: float, t_elapsed: float, n: int, dt: float) -> np.ndarray:
        """The same, for the tau this tick's ``tau()`` returned."""
        if not self._started and t_elapsed >= self._tau_lo:
            return self.x_ref(tau) + self._v_lo * dt * np.arange(1, n + 1)
        return self.ref.horizon(tau, n, dt) + self.shift_m

    def x_ref(self, tau: float) -> float:
        """The reference position at plan time tau (with the late-start shift)."""
        return float(self.ref.x_at(np.array([tau]))[0]) + self.shift_m


@dataclass(frozen=True)
class LookupParams:
    pace_min: float = param(0.0, "", 0.0, 1.0, "lowest pace dtau/dt the look-up may impose on the reference: a driver "
                                              "slower than this does not slow x_ref further (0 = section 5.2 as written)")


@dataclass(frozen=True)
class SettleParams:
    pos_tol_m: float = param(0.5, "m", 0.01, 10.0, "released when |x - x_ref| is below this ...")
    speed_tol_mps: float = param(0.3, "m/s", 0.01, 5.0, "... and |v - v_ref| below this, after the lateral end")
    timeout_s: float = param(1.0, "s", 0.0, 30.0, "released at the latest this long after the lateral end "
                                                             "(issue 17: LANE_CHANGE ends within 1 s of it, D32)")


class Tracking:
    """One lane change as lc_mpc tracks it: from the indicator edge through the lateral end
    (the driver in the target lane, lc_acc's E14 condition) to the release, once the ego is
    on the plan's end state (position and speed within tolerance) or after a timeout (D32).

    Why not release at the lateral end: a driver who steers faster or slower than planned
    ends laterally with the ego off the reference (the look-up couples x to y); handing
    back then leaves the ego metres off the planned gap to b and off v_Ef.  On an abort
    (the driver back in the original lane) it releases at once: the plan no longer applies.
    """

    def __init__(self, clock: PlanClock, t0_s: float, p: SettleParams):
        self.clock, self.t0, self.p = clock, t0_s, p
        self.lateral_end_s: float | None = None
        self.record: dict = {"start_s": t0_s}

    def update(self, t_s: float, x: float, y: float, v: float, lateral_end: bool,
               gap_limited: bool = False) -> tuple[str | None, float, float]:
        """One tick with the ego at (x, y, v): (why the MPC lets go now - "settled" | "timeout",
        or None while it keeps control; plan time tau; the look-up reference x_ref).

        ``lateral_end``: the driver reached the target lane this tick.  ``gap_limited``: the
        last step's gap constraint held the ego off the reference (the plan ends closer to a
        vehicle than h_min allows): at the reference's speed that is settled too - safety
        before tracking."""
        tau = self.clock.tau(t_s - self.t0, y)
        x_ref, ref = self.clock.x_ref(tau), self.clock.ref
        if lateral_end:
            self.lateral_end_s = t_s
            self.record.update(lateral_end_s=t_s, error_at_lateral_end_m=x - x_ref)
        if self.lateral_end_s is None:
            return None, tau, x_ref
        at_end = tau >= ref.t[-1]         # the plan's end state: x_f (translated) and v_Ef
        v_ref = ref.vx_end if at_end else ref.v_at(tau)
        settled = at_end and abs(v - v_ref) < self.p.speed_tol_mps and (abs(x - x_ref) < self.p.pos_tol_m
                                                                        or gap_limited)
        why = "settled" if settled else ("timeout" if t_s - self.lateral_end_s >= self.p.timeout_s else None)
        if why:
            self.record.update(release_s=t_s, how=why, final_error_m=x - x_ref, final_speed_mps=v,
                               v_ref_mps=v_ref, gap_limited=gap_limited)
        return why, tau, x_ref

    def horizon(self, t_s: float, tau: float, n: int, dt: float) -> np.ndarray:
        """r_1 .. r_n for this tick's tau (from ``update``)."""
        return self.clock.horizon_at(tau, t_s - self.t0, n, dt)


@dataclass
class MpcResult:
    force_n: float
    ok: bool
    status: str
    solve_s: float
    predicted_p: np.ndarray
    predicted_v: np.ndarray
    slack: float
    gap_limited: bool = False      # a lead's time-gap constraint is (nearly) active over the horizon
    iterations: int = 0            # the solver's iterations this step


class LongitudinalMpc:
    def __init__(self, p: MpcParams, mass_kg: float, alpha_n_s_per_m: float, n_leads: int = 2):
        if p.jerk_max_mps3 > 0:
            p = dataclasses.replace(p, df_max_n=min(p.df_max_n, mass_kg * p.jerk_max_mps3 * p.tick_s))
        self.p, self.m, self.alpha, self.n_leads = p, mass_kg, alpha_n_s_per_m, n_leads
        dt, N, Nc = p.tick_s, p.np_steps, p.nc_steps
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
        # acceleration of move i: (u_i - alpha v_i) / m, v_0 measured, v_i predicted (i < Nc)
        S = np.zeros((Nc, Nc))
        S[1:] = self.Pv[:Nc - 1] if N >= Nc else 0.0
        self.Fv_acc = np.vstack([np.array([[0.0, 1.0]]), self.Fv[:Nc - 1]])
        rows.append(np.hstack([np.eye(Nc) - alpha_n_s_per_m * S, np.zeros((Nc, 1))]))
        self.G = self.Pp + p.h_min_s * self.Pv                       # p_k + h_min p'_k, the moves' part
        for _ in range(n_leads):                                     # soft gap to each lead
            rows.append(np.hstack([self.G, -np.ones((N, 1))]))
        # soft gap ahead of the follower in the target lane: p_k + s >= x_f(k) + half + h_min v_f
        rows.append(np.hstack([self.Pp, np.ones((N, 1))]))
        rows.append(np.hstack([np.zeros((1, Nc)), np.ones((1, 1))]))  # s >= 0
        self.A = sparse.csc_matrix(np.vstack(rows))
        self.nc, self.N = Nc, N
        self.qp = self.new_solver()
        self._u_prev = 0.0
        self._last_plan: np.ndarray | None = None
        self._last_v: np.ndarray | None = None     # the last plan's predicted speeds, one step on (D50)

    def new_solver(self):
        """A QP back-end for this problem, not set up yet (it sets up on its first solve)."""
        return make_backend(self.p.solver, self.P, self.A, self.p.eps, self.p.time_limit_s)

    def vectors(self, x0: np.ndarray, u_prev: float, r: np.ndarray, leads: list, follower=None) -> tuple:
        """q, l, u of the QP for the current state, previous force, reference and leads.

        leads: up to n_leads tuples (x_now, v, half_length_sum) at constant speed, or None;
        follower: the same tuple for the vehicle behind in the target lane (or None).
        """
        p, N, Nc = self.p, self.N, self.nc
        e = r - self.Fp @ x0
        q = np.zeros(Nc + 1)
        e0 = np.zeros(Nc)
        e0[0] = u_prev
        q[:Nc] = -2 * p.q_track * self.Pp.T @ e - 2 * p.r_du * self.D.T @ e0
        vfree = self.Fv @ x0
        va = self.alpha * (self.Fv_acc @ x0)
        lo = [np.full(Nc, p.f_min_n), np.full(Nc, -p.df_max_n) + e0, p.v_min_mps - vfree, self.m * p.a_min_mps2 + va]
        hi = [np.full(Nc, p.f_max_n), np.full(Nc, p.df_max_n) + e0, p.v_max_mps - vfree, self.m * p.a_max_mps2 + va]
        k = np.arange(1, N + 1) * p.tick_s
        free = self.Fp @ x0 + p.h_min_s * vfree
        v_bar = vfree if self._last_v is None else self._last_v
        for i in range(self.n_leads):
            ld = leads[i] if i < len(leads) else None
            lo.append(np.full(N, -np.inf))
            if ld is None:
                hi.append(np.full(N, np.inf))
            else:
                x_l, v_l, half = ld
                hi.append(x_l + v_l * k - half - free - self.brake_margin(v_bar, v_l))
        if follower is None:
            lo.append(np.full(N, -np.inf))
        else:
            x_f, v_f, half = follower
            lo.append(x_f + v_f * k + half + p.h_min_s * v_f - self.Fp @ x0)
        hi.append(np.full(N, np.inf))
        lo.append(np.zeros(1))
        hi.append(np.full(1, np.inf))
        return q, np.concatenate(lo), np.concatenate(hi)

    def brake_margin(self, v: np.ndarray, v_lead: float) -> np.ndarray:
        """D50: the distance to shed the closing speed ``v - v_lead`` at ``brake_margin_mps2`` [m], per step (0 when
        not closing, or with the margin off).  ``v`` is the last plan's prediction, so the bound stays linear in
        the moves (one linearisation per tick, as a real-time iteration does).  With it the short horizon (Np dT
        = 2.5 s) sees a fast-closing lead early enough to be left at the comfort deceleration; without it the
        time gap alone becomes active only within 2.5 s of it, too late for 2 m/s^2 (random_3lane run 17)."""
        b = self.p.brake_margin_mps2
        if b <= 0.0:
            return np.zeros(self.N)
        dv = np.maximum(np.asarray(v, dtype=float) - v_lead, 0.0)
        return dv * dv / (2.0 * b)

    def step(self, x0: np.ndarray, r: np.ndarray, leads: list, follower=None) -> MpcResult:
        """One MPC step from state x0 = [p, v] with reference r (Np positions)."""
        import time
        # bumpless from the state: a previous force the first move cannot leave within the force-rate bound and
        # reach the force and acceleration bounds (lc_acc braked harder than a_min_mps2 when the change began)
        # would make the QP infeasible; the move starts from the nearest force that can
        drag = self.alpha * float(x0[1])
        band_lo = max(self.p.f_min_n, self.m * self.p.a_min_mps2 + drag)
        band_hi = min(self.p.f_max_n, self.m * self.p.a_max_mps2 + drag)
        self._u_prev = min(max(self._u_prev, band_lo - self.p.df_max_n), band_hi + self.p.df_max_n)
        q, l, u = self.vectors(np.asarray(x0, dtype=float), self._u_prev, r, leads, follower)
        t0 = time.perf_counter()
        sol = self.qp.solve(q, l, u)
        dt = time.perf_counter() - t0
        status, ok = sol.status, sol.ok
        if ok:
            U = sol.x[:self.nc]
            self._last_plan = U
            # the solver meets the bounds to its tolerance (eps); the command meets them exactly
            lo = max(self.p.f_min_n, self._u_prev - self.p.df_max_n, self.m * self.p.a_min_mps2 + drag)
            hi = min(self.p.f_max_n, self._u_prev + self.p.df_max_n, self.m * self.p.a_max_mps2 + drag)
            force = float(np.clip(U[0], lo, hi)) if lo <= hi else float(np.clip(U[0], self._u_prev - self.p.df_max_n,
                                                                                 self._u_prev + self.p.df_max_n))
            slack = float(sol.x[self.nc])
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
        pu = self.Pp @ Ufull
        pp = self.Fp @ x0 + pu
        pv = self.Fv @ x0 + self.Pv @ Ufull
        self._last_v = np.append(pv[1:], pv[-1])
        n0 = 3 * self.nc + self.N                # rows before the gap constraints
        gap_hi = u[n0:n0 + self.n_leads * self.N].reshape(self.n_leads, self.N)
        lhs = self.G @ Ufull
        f_lo = l[n0 + self.n_leads * self.N:n0 + (self.n_leads + 1) * self.N]
        gap_limited = bool(np.any(gap_hi - lhs < 0.5) or np.any(pu - f_lo < 0.5))
        return MpcResult(force, ok, status, dt, pp, pv, slack, gap_limited, sol.iterations)

    def reset(self, u_prev: float) -> None:
        """Start a new lane change from the force currently applied (bumpless)."""
        self._u_prev, self._last_plan, self._last_v = float(u_prev), None, None

    @property
    def u_prev(self) -> float:
        return self._u_prev
