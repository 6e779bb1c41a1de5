"""lc_planner core (thesis ch. 4): polynomials, the no-obstacle optimum, the exact
admissible a6 set, and the explain CLI."""
import math

import numpy as np
import pytest

from lc_planner import optimal as opt
from lc_planner.obstacle import Obstacle, PlannerError, Request, clearance, plan, trajectory
from lc_planner.polynomials import k_terms, lateral, sextic_coeffs, polyval_derivs
from lc_sim.world import rect_corners, rects_overlap

W = 3.7


@pytest.mark.parametrize("v0, vf, T, d, a6", [(25, 28, 3.576, 101, 0.05), (30, 25, 3.585, 80, -0.01),
                                              (20, 20, 3.0, 60, 0.0), (10, 35, 6.0, 130, 1.3)])
def test_boundary_conditions_hold_for_every_a6(v0, vf, T, d, a6):
    x = polyval_derivs(sextic_coeffs(v0, vf, T, d, a6), np.array([0.0, T]), order=2)
    np.testing.assert_allclose(x[:, 0], [0.0, v0, 0.0], atol=1e-9)
    np.testing.assert_allclose(x[:, 1], [d, vf, 0.0], atol=1e-9)
    k1, k2 = k_terms(v0, vf, T, d, np.array([0.0, T]))
    np.testing.assert_allclose(k2[:3], 0.0, atol=1e-9)       # k2 = t^3 (t - T)^3: no effect at the ends
    y = lateral(1.85, W, T, np.array([0.0, T]), order=2)
    np.testing.assert_allclose(y[:, 0], [1.85, 0, 0], atol=1e-12)
    np.testing.assert_allclose(y[:, 1], [1.85 + W, 0, 0], atol=1e-12)


def test_cost_and_peak_acceleration_closed_forms():
    """eq. 4.1.27 against the integral eq. 4.1.26; eq. 4.1.33 against the sampled maximum."""
    for v, T, d in [(25.0, 3.3, 81.0), (20.0, 3.0, 65.0), (30.0, 4.0, 118.0)]:
        t = np.linspace(0, T, 200001)
        x = polyval_derivs(sextic_coeffs(v, v, T, d, 0.0), t, order=2)
        y = lateral(0.0, W, T, t, order=2)
        integrand = x[1] ** 2 + y[1] ** 2
        J = float(np.sum(0.5 * (integrand[1:] + integrand[:-1]) * np.diff(t)))
        assert opt.cost(v, W, T, d) == pytest.approx(J, rel=1e-9)
        assert opt.peak_accel(v, W, T, d) == pytest.approx(np.hypot(x[2], y[2]).max(), rel=1e-6)


def test_exact_optimum_is_the_minimum_of_a_dense_scan():
    for v in (10.0, 20.0, 30.0, 40.0):
        a = 0.2 * 9.81
        T, d = opt.optimal(v, W, a)
        assert opt.peak_accel(v, W, T, d) == pytest.approx(a, rel=1e-6)   # the bound is active
        # dense scan over T and d: no point that satisfies the bound costs less
        Ts = np.linspace(opt.t_min(W, a), 3 * T, 1500)
        for Tt in Ts:
            Dmax = math.sqrt(max(0.0, 3 * a * a * Tt ** 4 / 100 - W * W))
            for D in np.linspace(-Dmax, Dmax, 41):
                assert opt.cost(v, W, Tt, v * Tt + D) >= opt.cost(v, W, T, d) - 1e-6


def test_thesis_approximation_against_the_exact_optimum_10_to_40_mps():
    """eq. 4.1.45-4.1.46 (D17) stay within 1 % of the exact T*, d* over the highway range."""
    a = 0.2 * 9.81
    worst_T = worst_d = 0.0
    for v in np.linspace(10, 40, 31):
        T, d = opt.optimal(v, W, a)
        Ta, da = opt.approximate(v, W, a)
        worst_T, worst_d = max(worst_T, abs(Ta - T) / T), max(worst_d, abs(da - d) / d)
    assert worst_T < 0.01 and worst_d < 0.01
    assert worst_T > 1e-4 and worst_d > 1e-4      # they are approximations, not the optimum
    assert opt.t_min(W, a) == pytest.approx(2.4 * math.sqrt(W / a), rel=0.002)  # the thesis's 2.4


def test_min_speed_claim_only_holds_for_d_at_least_vT():
    """D18: eq. 4.1.29 has a third root at T/2; below d = vT the speed dips there."""
    v, T = 25.0, 3.3
    for d in (v * T + 5.0, v * T):
        assert opt.speed_profile(v, T, d).min() == pytest.approx(v, abs=1e-9)
    d = v * T - 5.0
    assert opt.speed_profile(v, T, d).min() == pytest.approx(opt.min_speed(v, T, d), abs=1e-9)
    assert opt.min_speed(v, T, d) < v - 2.0
    T_opt, d_opt = opt.optimal(v, W, 0.2 * 9.81)
    assert d_opt < v * T_opt                          # the optimum itself dips below v
    assert opt.min_speed(v, T_opt, d_opt) < v


def _request(**kw):
    base = dict(v0_mps=25.0, vf_mps=28.0, T_s=3.576, d_m=101.0, dy_m=W, y0_m=0.5 * W)
    base.update(kw)
    return Request(**base)


def _violates(req, obs, a6, t):
    """Independent of the interval code: capsule distance and acceleration on the grid t."""
    tr = trajectory(req, a6, t)
    r = 0.5 * req.width_m + 0.5 * obs.width_m + 2 * req.margin_m + req.sigma_k * obs.sigma(t)
    gx = np.maximum(np.abs(tr.x[0] - obs.x(t)) - 0.5 * (req.length_m + obs.length_m), 0.0)
    dy = np.abs(tr.y[0] - obs.y_m)
    hit = np.any(gx ** 2 + dy ** 2 < r ** 2 - 1e-9)
    dyn = np.any(tr.x[2] > req.a_acc_mps2 + 1e-9) or np.any(tr.x[2] < req.a_dec_mps2 - 1e-9)
    return hit or dyn


@pytest.mark.parametrize("case", ["event3_no_bounds", "event3_slow_b", "event3_both_bind", "event11_long"])
def test_admissible_set_agrees_with_sampling(case):
    if case == "event3_no_bounds":
        req, obs = _request(a_acc_mps2=1e9, a_dec_mps2=-1e9), Obstacle(-17.0, 28.0, 1.5 * W)
    elif case == "event3_both_bind":   # the obstacle cuts into the acceleration-feasible interval
        req, obs = _request(v0_mps=25, vf_mps=27, T_s=3.5, d_m=94.0), Obstacle(-8.0, 27.0, 1.5 * W)
        p = plan(req, obs)
        assert p.admissible[-1][1] < p.dynamic[1] - 0.01
    elif case == "event3_slow_b":
        req, obs = _request(v0_mps=25, vf_mps=25, d_m=88.0, T_s=3.5), Obstacle(-12.0, 26.0, 1.5 * W)
    else:
        req, obs = _request(v0_mps=30, vf_mps=25, T_s=5.0, d_m=130.0), Obstacle(20.0, 25.0, 1.5 * W)
    p = plan(req, obs)
    assert p.admissible, p.reason
    t = p.t
    if case == "event3_no_bounds":
        assert p.admissible[0][1] == pytest.approx(0.298, abs=0.002)   # the collision boundary of Fig. 4.7
    inside_lo = min(lo for lo, _ in p.admissible if lo > -1e5)
    span = max(1.0, max(min(hi, 1e3) for _, hi in p.admissible) - inside_lo)
    for a6 in np.linspace(inside_lo - span, inside_lo + 2 * span, 1201):
        inside = any(lo < a6 < hi for lo, hi in p.admissible)
        outside = all(a6 < lo or a6 > hi for lo, hi in p.admissible)
        if inside:
            assert not _violates(req, obs, a6, t), a6
        elif outside:
            assert _violates(req, obs, a6, t), a6


def test_chosen_trajectory_passes_a_dense_independent_rectangle_check():
    req, obs = _request(v0_mps=25, vf_mps=25, d_m=88.0, T_s=3.5), Obstacle(-12.0, 26.0, 1.5 * W)
    p = plan(req, obs)
    t = np.linspace(0, req.T_s, 20 * req.n_samples)          # 20x finer than the planner's grid
    tr = trajectory(req, p.a6, t)
    heading = np.arctan2(tr.y[1], tr.x[1])
    for k in range(len(t)):
        ego = rect_corners(tr.x[0][k], tr.y[0][k], heading[k], req.length_m, req.width_m)
        other = rect_corners(obs.x(t[k:k + 1])[0], obs.y_m, 0.0, obs.length_m, obs.width_m)
        assert not rects_overlap(ego, other), t[k]
    assert clearance(req, obs, tr).min() > 0.3


def test_left_and_right_are_mirror_images():
    left = plan(_request(dy_m=W, y0_m=1.5 * W), Obstacle(-12.0, 27.0, 2.5 * W))
    right = plan(_request(dy_m=-W, y0_m=1.5 * W), Obstacle(-12.0, 27.0, 0.5 * W))
    assert left.a6 == pytest.approx(right.a6)
    np.testing.assert_allclose(np.array(left.admissible), np.array(right.admissible))


def test_empty_set_is_reported_not_raised():
    """Table 4.2 as printed (d = 80 m): any sextic needs > 9 m/s^2 (D21)."""
    p = plan(_request(v0_mps=30, vf_mps=25, T_s=3.585, d_m=80.0), Obstacle(3.0, 25.0, 1.5 * W))
    assert p.a6 is None and p.admissible == [] and "acceleration" in p.reason


@pytest.mark.parametrize("kw, obs, words", [
    ({"T_s": 0.0}, None, "T must be > 0"), ({"d_m": -5.0}, None, "d must be > 0"),
    ({"v0_mps": math.nan}, None, "finite"),
    ({}, Obstacle(1.0, 25.0, 0.5 * W), "overlaps the ego"),
])
def test_bad_requests_raise_a_clear_error(kw, obs, words):
    with pytest.raises(PlannerError, match=words):
        plan(_request(**kw), obs)
