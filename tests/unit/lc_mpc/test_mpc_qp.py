"""lc_mpc.qp: the two QP back-ends solve the problem of eq. 5.1.12-5.1.15 - DAQP exactly,
OSQP to its eps - and refuse data they cannot solve without touching the solver.

DAQP's optimum is certified here without trusting DAQP: from the constraints it reports
active, the equality-constrained KKT system is solved with numpy; a convex QP's point is
optimal when that system's solution is the point, it is feasible and the multipliers
have the right signs (KKT conditions, sufficient for convex QPs)."""
import numpy as np
import pytest

from lc_common.params import build
from lc_common.vehicle import VehicleParams
from lc_mpc.core import LongitudinalMpc, MpcParams, PlanClock
from lc_mpc.qp import DaqpBackend, OsqpBackend, check_data
from lc_sim.models import V, X, rk4_step
from mpc_cases import REF, REQ, TR

VEH = VehicleParams()


def qp_sequence(np_steps=50, steps=200):
    """The (q, l, u) of a closed loop behind a 27 m/s lead, 40 m ahead at the start, with
    the driver at 1.2 x the plan's lateral pace: the lead's time-gap rows become active."""
    p = build(MpcParams, {"np_steps": np_steps})
    mpc = LongitudinalMpc(p, VEH.mass_kg, VEH.damping_n_s_per_m)
    mpc.reset(25.0 * VEH.damping_n_s_per_m)
    clock, s, seq = PlanClock(REF), np.array([0.0, 1.85, 0, 25.0, 0, 0]), []
    for k in range(steps):
        t = k * p.tick_s
        y = np.interp(min(1.2 * t, REQ.T_s), TR.t, TR.y[0])
        r = clock.horizon(t, y, p.np_steps, p.tick_s)
        x0, leads = np.array([s[X], s[V]]), [(40.0 + 27.0 * t, 27.0, 4.8)]
        seq.append(mpc.vectors(x0, mpc.u_prev, r, leads))
        res = mpc.step(x0, r, leads)
        for _ in range(5):
            s = rk4_step(VEH, "point_mass", s, res.force_n, 0.0, p.tick_s / 5)
    return mpc, seq


@pytest.fixture(scope="module")
def problem():
    return qp_sequence()


def kkt_certificate(H, A, q, l, u, x, tol=1e-6):
    """Re-solve the QP's KKT system on the rows active at x; return (x_kkt, lam)."""
    Ax = A @ x
    scale = 1.0 + np.abs(np.where(np.isfinite(u), u, l))
    at_u = np.isfinite(u) & (np.abs(Ax - u) <= tol * scale)
    at_l = np.isfinite(l) & (np.abs(Ax - l) <= tol * scale) & ~at_u
    act = np.flatnonzero(at_u | at_l)
    W = A[act]
    # independent rows only (DAQP's working set is linearly independent; keep a maximal subset)
    keep = []
    for i in range(len(act)):
        if np.linalg.matrix_rank(W[keep + [i]]) == len(keep) + 1:
            keep.append(i)
    W, act = W[keep], act[keep]
    b = np.where(at_u[act], u[act], l[act])
    n, m = H.shape[0], len(act)
    K = np.block([[H, W.T], [W, np.zeros((m, m))]])
    sol = np.linalg.solve(K, np.concatenate([-q, b]))
    return sol[:n], sol[n:], at_u[act]


def test_daqp_returns_the_kkt_optimum_on_every_step(problem):
    mpc, seq = problem
    qp = DaqpBackend(mpc.P, mpc.A)
    H, A = qp.H, qp.A
    n_active = []
    for q, l, u in seq:
        res = qp.solve(q, l, u)
        assert res.ok, res.status
        x_kkt, lam, upper = kkt_certificate(H, A, q, l, u, res.x)
        n_active.append(len(lam))
        np.testing.assert_allclose(res.x[:mpc.nc], x_kkt[:mpc.nc], atol=0.5)     # within 0.5 N
        # multiplier signs: an upper bound pushes down (lam >= 0), a lower one up (lam <= 0)
        lam_scale = 1e-6 * (1.0 + np.abs(lam).max(initial=0.0))
        assert np.all(lam[upper] >= -lam_scale) and np.all(lam[~upper] <= lam_scale)
        assert np.all(A @ res.x <= u + 1e-5 * (1 + np.abs(u))) and np.all(A @ res.x >= l - 1e-5 * (1 + np.abs(l)))
    # the sequence exercises the constraints: moves at a bound and the lead's gap rows active
    assert max(n_active) >= 3 and min(n_active) <= 1


def test_osqp_solves_the_same_problem_to_its_tolerance(problem):
    """Both back-ends get the same (P, A) and (q, l, u): OSQP's first move (eps 1e-3) stays
    within 150 N (0.1 m/s^2) of DAQP's exact one; a wrongly built problem would be far off."""
    mpc, seq = problem
    d, o = DaqpBackend(mpc.P, mpc.A), OsqpBackend(mpc.P, mpc.A, eps=1e-3)
    diff = []
    for q, l, u in seq:
        rd, ro = d.solve(q, l, u), o.solve(q, l, u)
        assert rd.ok and ro.ok
        diff.append(abs(rd.x[0] - ro.x[0]))
    assert max(diff) < 150.0
    assert np.median(diff) < 30.0


def test_bad_data_is_refused_and_the_workspace_survives(problem):
    mpc, seq = problem
    q, l, u = seq[150]
    for backend in (DaqpBackend(mpc.P, mpc.A), OsqpBackend(mpc.P, mpc.A, eps=1e-3)):
        good = backend.solve(q, l, u)
        assert good.ok
        bad_q = q.copy()
        bad_q[3] = np.nan
        r = backend.solve(bad_q, l, u)
        assert not r.ok and r.x is None and "non-finite" in r.status
        bad_u = u.copy()
        bad_u[0] = l[0] - 1.0
        r = backend.solve(q, l, bad_u)
        assert not r.ok and "infeasible: row 0" in r.status
        again = backend.solve(q, l, u)              # the next good step solves as before
        assert again.ok
        np.testing.assert_allclose(again.x[0], good.x[0], atol=1e-6 if backend.name == "daqp" else 50.0)
    assert check_data(q, l, u) is None


def test_a_start_outside_the_bounds_starts_from_the_state_not_infeasible():
    """Issue 17 item 6: a force of 20 kN applied at the start (above F_max = 10 kN and the 0.3 g bound; dF cannot
    bring it back in one move) made the rate rows and the force rows conflict: DAQP said infeasible and the step
    held a fallback.  Now the move starts from the nearest force from which the bounds are reachable: solved, and
    the first move is at the acceleration bound (m a_max + b v = 5238 N at 25 m/s)."""
    p = build(MpcParams, {})
    mpc = LongitudinalMpc(p, VEH.mass_kg, VEH.damping_n_s_per_m)
    mpc.reset(20000.0)
    res = mpc.step(np.array([0.0, 25.0]), REF.horizon(0.0, p.np_steps, p.tick_s), [])
    assert res.ok, res.status
    assert res.force_n == pytest.approx(VEH.mass_kg * p.a_max_mps2 + VEH.damping_n_s_per_m * 25.0, abs=1e-6)


def test_an_infeasible_qp_falls_back_within_the_force_bounds():
    """An ego above the speed bound (45 m/s against v_max 40 m/s) cannot be brought under it in one step at
    -2.94 m/s^2: the speed rows are infeasible, DAQP says so and the step's force stays within eq. 5.2.1's
    bounds (lc_mpc's session then sends no command: tests/unit/lc_common/test_sessions.py)."""
    p = build(MpcParams, {})
    mpc = LongitudinalMpc(p, VEH.mass_kg, VEH.damping_n_s_per_m)
    mpc.reset(VEH.damping_n_s_per_m * 45.0)
    res = mpc.step(np.array([0.0, 45.0]), REF.horizon(0.0, p.np_steps, p.tick_s), [])
    assert not res.ok and res.status == "infeasible"
    assert p.f_min_n <= res.force_n <= p.f_max_n


def test_an_unknown_solver_is_refused():
    from lc_common.params import ParamError
    with pytest.raises(ParamError, match="solver"):
        build(MpcParams, {"solver": "quadprog"})
