"""Plant models of thesis ch. 2.1 against closed-form solutions."""
import math

import numpy as np
import pytest

from lc_common.vehicle import VehicleParams
from lc_sim.models import PSI, R, V, VY, X, Y, rk4_step, yaw_rate_gain

P = VehicleParams()


def _run(model, s0, force, delta, t_end, dt=0.01):
    s = np.array(s0, dtype=float)
    for _ in range(int(round(t_end / dt))):
        s = rk4_step(P, model, s, force, delta, dt)
    return s


@pytest.mark.parametrize("model", ["point_mass", "bicycle"])
def test_longitudinal_point_mass_under_constant_force(model):
    """eq. 2.1.1 with constant F: v(t) = F/b + (v0 - F/b) exp(-b t / m), x = integral of v."""
    m, b, F, v0, T = P.mass_kg, P.damping_n_s_per_m, 3000.0, 10.0, 8.0
    s = _run(model, [0, 0, 0, v0, 0, 0], F, 0.0, T)
    vinf, tau = F / b, m / b
    v_exact = vinf + (v0 - vinf) * math.exp(-T / tau)
    x_exact = vinf * T + (v0 - vinf) * tau * (1 - math.exp(-T / tau))
    assert s[V] == pytest.approx(v_exact, abs=1e-9)
    assert s[X] == pytest.approx(x_exact, abs=1e-7)
    assert s[Y] == 0.0


def test_brakes_do_not_reverse_the_car():
    s = _run("point_mass", [0, 0, 0, 2.0, 0, 0], -5000.0, 0.0, 3.0)
    assert s[V] == 0.0
    assert s[X] == pytest.approx(2.0 ** 2 / (2 * 5000.0 / P.mass_kg), rel=0.02)


def test_lateral_point_mass_circle():
    """eq. 2.1.2 with constant speed and steering: a circle of radius L / tan(delta)."""
    v, delta = 20.0, 0.02
    radius = P.wheelbase_m / math.tan(delta)
    t_end = 0.005 * round(0.25 * 2 * math.pi * radius / v / 0.005)  # about a quarter circle
    # hold speed exactly: force balances the damping
    s = _run("point_mass", [0, 0, 0, v, 0, 0], P.damping_n_s_per_m * v, delta, t_end, dt=0.005)
    psi = v * t_end / radius
    assert psi == pytest.approx(math.pi / 2, abs=0.01)
    assert s[PSI] == pytest.approx(psi, abs=1e-9)
    assert s[X] == pytest.approx(radius * math.sin(psi), rel=1e-6)
    assert s[Y] == pytest.approx(radius * (1 - math.cos(psi)), rel=1e-6)


def test_bicycle_steady_state_matches_linear_model():
    """eq. 2.1.3-2.1.4: the steady state solves A [vy, r] = -B delta; independent of the K formula."""
    v, delta = 25.0, 0.01
    kf, kr, a, b, m, iz = P.kf_n_per_rad, P.kr_n_per_rad, P.a_m, P.b_m, P.mass_kg, P.iz_kgm2
    A = np.array([[-(kf + kr) / (m * v), -(a * kf - b * kr) / (m * v) - v],
                  [-(a * kf - b * kr) / (iz * v), -(a * a * kf + b * b * kr) / (iz * v)]])
    B = np.array([kf / m, a * kf / iz])
    vy_ss, r_ss = np.linalg.solve(A, -B * delta)
    assert np.all(np.linalg.eigvals(A).real < 0)  # Table 2.1 vehicle is stable at 25 m/s
    s = _run("bicycle", [0, 0, 0, v, 0, 0], P.damping_n_s_per_m * v, delta, 3.0)
    assert s[R] == pytest.approx(r_ss, rel=1e-6)
    assert s[VY] == pytest.approx(vy_ss, rel=1e-6)
    assert r_ss / delta == pytest.approx(yaw_rate_gain(P, "bicycle", v), rel=1e-9)
    # Table 2.1 understeers: less yaw rate than kinematic steering
    assert yaw_rate_gain(P, "bicycle", v) < yaw_rate_gain(P, "point_mass", v)


def _rk4_amplification(v: float, dt: float = 0.01) -> float:
    """The largest |R(lambda dt)| of RK4 (R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24) over the eigenvalues of
    eq. 2.1.3-2.1.4's (vy, r) dynamics at speed v: above 1 the fixed step diverges."""
    kf, kr, a, b, m, iz = P.kf_n_per_rad, P.kr_n_per_rad, P.a_m, P.b_m, P.mass_kg, P.iz_kgm2
    A = np.array([[-(kf + kr) / (m * v), -(a * kf - b * kr) / (m * v) - v],
                  [-(a * kf - b * kr) / (iz * v), -(a * a * kf + b * b * kr) / (iz * v)]])
    z = np.linalg.eigvals(A) * dt
    return float(np.max(np.abs(1 + z + z ** 2 / 2 + z ** 3 / 6 + z ** 4 / 24)))


def test_the_bicycle_model_is_integrated_only_where_the_10_ms_rk4_step_is_stable():
    """D44: with Table 2.1's Iz the yaw mode leaves RK4's stability region below about 3.6 m/s; lc_sim steers
    kinematically below MIN_BICYCLE_SPEED_MPS, where the step is stable with margin."""
    from lc_sim.models import MIN_BICYCLE_SPEED_MPS
    assert _rk4_amplification(3.0) > 1.0                        # what blew up
    for v in (MIN_BICYCLE_SPEED_MPS, 8.0, 15.0, 25.0, 40.0):
        assert _rk4_amplification(v) < 0.95                    # every mode decays, with margin
    # at 3 m/s with a large steering angle the plant stays finite and on the kinematic circle
    delta = 0.3
    s = _run("bicycle", [0, 0, 0, 3.0, 0, 0], P.damping_n_s_per_m * 3.0, delta, 5.0)
    assert np.all(np.isfinite(s)) and s[VY] == 0.0
    assert s[R] == pytest.approx(3.0 * math.tan(delta) / P.wheelbase_m, rel=1e-6)


def _rk4_arrays(p, model, s, force, delta, dt):
    """The RK4 step as numpy arrays of lc_sim.models.derivative (eq. 2.1.1-2.1.4): the formulation rk4_step
    computes on floats."""
    from lc_sim.models import MIN_BICYCLE_SPEED_MPS, derivative
    k1 = derivative(p, model, s, force, delta)
    k2 = derivative(p, model, s + 0.5 * dt * k1, force, delta)
    k3 = derivative(p, model, s + 0.5 * dt * k2, force, delta)
    k4 = derivative(p, model, s + dt * k3, force, delta)
    out = s + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    out[V] = max(out[V], 0.0)
    if model != "bicycle" or out[V] <= MIN_BICYCLE_SPEED_MPS:
        out[VY] = 0.0
        out[R] = out[V] * math.tan(delta) / p.wheelbase_m
    return out


def test_the_float_rk4_step_is_the_array_formulation_bit_for_bit():
    """rk4_step works on plain floats for speed (issue 28); over random states, forces and steering, both
    models, above and below the bicycle's speed floor and at a standstill, it is the array formulation to the
    bit (tobytes, so -0.0 and NaN count too)."""
    rng = np.random.default_rng(28)
    for model in ("point_mass", "bicycle"):
        for _ in range(3000):
            s = np.array([rng.uniform(-1e3, 1e4), rng.uniform(-2, 12), rng.normal(0, 0.2),
                          rng.choice([0.0, rng.uniform(0, 6), rng.uniform(0, 45)]), rng.normal(0, 0.5),
                          rng.normal(0, 0.3)])
            force, delta = rng.uniform(-3e4, 1e4), rng.normal(0, 0.05)
            dt = rng.choice([0.01, 0.005, 0.05])
            assert rk4_step(P, model, s, force, delta, dt).tobytes() == _rk4_arrays(P, model, s, force, delta,
                                                                                    dt).tobytes()
