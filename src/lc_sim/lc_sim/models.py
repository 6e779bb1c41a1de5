"""Ego vehicle plant models of thesis chapter 2.1 (Zhang, OSU 2015).

* Longitudinal point mass, eq. 2.1.1:  c*u = F = m*x'' + b*x'
* Lateral point mass, eq. 2.1.2:       x' = Vs cos(Theta), y' = Vs sin(Theta), Theta' = u
* Linear bicycle model, eq. 2.1.3-2.1.4 with the parameters of Table 2.1

Both lateral models share the longitudinal eq. 2.1.1 for the speed along the
vehicle's axis and are integrated together with a fixed-step RK4.  The input of
eq. 2.1.2 is a heading rate; we derive it from the driver's steering angle with
the kinematic relation Theta' = Vs * delta / L (docs/thesis-deviations.md, D1),
so that both models are driven by the same steering wheel angle.
"""
from __future__ import annotations

import math
import numpy as np

from lc_common.vehicle import VehicleParams


# State vector indices: position, heading, speed along the body axis, body lateral
# speed and yaw rate (the last two are only dynamic in the bicycle model).
X, Y, PSI, V, VY, R = range(6)
#: eq. 2.1.3-2.1.4 divide by u: their yaw mode, about -(a^2 Kf + b^2 Kr) / (Iz u), grows stiff as the car slows,
#: and with Table 2.1's Iz the fixed 10 ms RK4 step leaves its stability region below about 3.6 m/s (the
#: state blew up at 3 m/s with a large steering angle).  Below this speed the kinematic relation drives the
#: car instead (D44; tests/unit/lc_sim/test_sim_models.py checks RK4's amplification at this speed and at 3 m/s).
MIN_BICYCLE_SPEED_MPS = 5.0


def longitudinal_accel(p: VehicleParams, v: float, force_n: float) -> float:
    """x'' from eq. 2.1.1: (c*u - b*x') / m."""
    return (p.transmission_c * force_n - p.damping_n_s_per_m * v) / p.mass_kg


def derivative(p: VehicleParams, model: str, s: np.ndarray, force_n: float, delta_rad: float) -> np.ndarray:
    """ds/dt for ``model`` in {'point_mass', 'bicycle'}; ``delta_rad`` is the front wheel angle."""
    v = s[V]
    ds = np.zeros(6)
    ds[V] = longitudinal_accel(p, v, force_n)
    if v <= 0.0 and ds[V] < 0.0:
        ds[V] = 0.0  # brakes hold a stopped car; they do not drive it backwards
    c, sn = math.cos(s[PSI]), math.sin(s[PSI])
    if model == "bicycle" and v > MIN_BICYCLE_SPEED_MPS:
        kf, kr, a, b, m, iz = p.kf_n_per_rad, p.kr_n_per_rad, p.a_m, p.b_m, p.mass_kg, p.iz_kgm2
        vy, r = s[VY], s[R]
        # eq. 2.1.3 and 2.1.4 (T_f and R_f neglected, as in the thesis)
        ds[VY] = -(kf + kr) / (m * v) * vy - ((a * kf - b * kr) / (m * v) + v) * r + kf / m * delta_rad
        ds[R] = -(a * kf - b * kr) / (iz * v) * vy - (a * a * kf + b * b * kr) / (iz * v) * r + a * kf / iz * delta_rad
        ds[X] = v * c - vy * sn
        ds[Y] = v * sn + vy * c
        ds[PSI] = r
    else:
        # eq. 2.1.2, heading rate from the kinematic steering relation (D1)
        ds[X] = v * c
        ds[Y] = v * sn
        ds[PSI] = v * math.tan(delta_rad) / p.wheelbase_m
    return ds


def _derivative(p: VehicleParams, bicycle: bool, x: float, y: float, psi: float, v: float, vy: float, r: float,
                force_n: float, delta_rad: float) -> tuple[float, float, float, float, float, float]:
    """:func:`derivative` on plain floats, the same operations in the same order (so the same bits): RK4's four
    evaluations per step without six numpy temporaries each."""
    dv = (p.transmission_c * force_n - p.damping_n_s_per_m * v) / p.mass_kg
    if v <= 0.0 and dv < 0.0:
        dv = 0.0
    c, sn = math.cos(psi), math.sin(psi)
    if bicycle and v > MIN_BICYCLE_SPEED_MPS:
        kf, kr, a, b, m, iz = p.kf_n_per_rad, p.kr_n_per_rad, p.a_m, p.b_m, p.mass_kg, p.iz_kgm2
        dvy = -(kf + kr) / (m * v) * vy - ((a * kf - b * kr) / (m * v) + v) * r + kf / m * delta_rad
        dr = -(a * kf - b * kr) / (iz * v) * vy - (a * a * kf + b * b * kr) / (iz * v) * r + a * kf / iz * delta_rad
        return v * c - vy * sn, v * sn + vy * c, r, dv, dvy, dr
    return v * c, v * sn, v * math.tan(delta_rad) / p.wheelbase_m, dv, 0.0, 0.0


def rk4_step(p: VehicleParams, model: str, s: np.ndarray, force_n: float, delta_rad: float, dt: float) -> np.ndarray:
    """One fixed RK4 step with the inputs held over the step (zero-order hold): s + dt/6 (k1 + 2 k2 + 2 k3 + k4)
    with k = :func:`derivative`, computed on floats element by element in numpy's order (bit for bit the array
    formulation: tests/unit/lc_sim/test_sim_models.py), the six states written out (issue 28: no per-step lists)."""
    bicycle = model == "bicycle"
    x, y, psi, v, vy, r = s.tolist()
    h, f = 0.5 * dt, _derivative
    x1, y1, p1, v1, vy1, r1 = f(p, bicycle, x, y, psi, v, vy, r, force_n, delta_rad)
    x2, y2, p2, v2, vy2, r2 = f(p, bicycle, x + h * x1, y + h * y1, psi + h * p1, v + h * v1, vy + h * vy1,
                                r + h * r1, force_n, delta_rad)
    x3, y3, p3, v3, vy3, r3 = f(p, bicycle, x + h * x2, y + h * y2, psi + h * p2, v + h * v2, vy + h * vy2,
                                r + h * r2, force_n, delta_rad)
    x4, y4, p4, v4, vy4, r4 = f(p, bicycle, x + dt * x3, y + dt * y3, psi + dt * p3, v + dt * v3, vy + dt * vy3,
                                r + dt * r3, force_n, delta_rad)
    w = dt / 6.0
    v_out = max(v + w * (((v1 + 2 * v2) + 2 * v3) + v4), 0.0)
    if not bicycle or v_out <= MIN_BICYCLE_SPEED_MPS:
        # no slip states in the kinematic regime: lateral body speed 0, yaw rate = heading rate
        vy_out, r_out = 0.0, v_out * math.tan(delta_rad) / p.wheelbase_m
    else:
        vy_out, r_out = vy + w * (((vy1 + 2 * vy2) + 2 * vy3) + vy4), r + w * (((r1 + 2 * r2) + 2 * r3) + r4)
    return np.array((x + w * (((x1 + 2 * x2) + 2 * x3) + x4), y + w * (((y1 + 2 * y2) + 2 * y3) + y4),
                     psi + w * (((p1 + 2 * p2) + 2 * p3) + p4), v_out, vy_out, r_out))


def yaw_rate_gain(p: VehicleParams, model: str, v: float) -> float:
    """Steady-state yaw rate per front wheel angle, r/delta [1/s]."""
    k = p.understeer_s2_per_m if model == "bicycle" else 0.0
    return v / (p.wheelbase_m + k * v * v)
