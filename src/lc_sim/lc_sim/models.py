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
    formulation: tests/unit/lc_sim/test_sim_models.py)."""
    bicycle = model == "bicycle"
    s0 = [float(v) for v in s]
    h = 0.5 * dt
    k1 = _derivative(p, bicycle, *s0, force_n, delta_rad)
    k2 = _derivative(p, bicycle, *[a + h * b for a, b in zip(s0, k1)], force_n, delta_rad)
    k3 = _derivative(p, bicycle, *[a + h * b for a, b in zip(s0, k2)], force_n, delta_rad)
    k4 = _derivative(p, bicycle, *[a + dt * b for a, b in zip(s0, k3)], force_n, delta_rad)
    w = dt / 6.0
    out = [a + w * (((b1 + 2 * b2) + 2 * b3) + b4) for a, b1, b2, b3, b4 in zip(s0, k1, k2, k3, k4)]
    out[V] = max(out[V], 0.0)
    if not bicycle or out[V] <= MIN_BICYCLE_SPEED_MPS:
        # no slip states in the kinematic regime: lateral body speed 0, yaw rate = heading rate
        out[VY] = 0.0
        out[R] = out[V] * math.tan(delta_rad) / p.wheelbase_m
    return np.array(out)


def yaw_rate_gain(p: VehicleParams, model: str, v: float) -> float:
    """Steady-state yaw rate per front wheel angle, r/delta [1/s]."""
    k = p.understeer_s2_per_m if model == "bicycle" else 0.0
    return v / (p.wheelbase_m + k * v * v)
