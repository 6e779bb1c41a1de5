"""The three longitudinal controllers of thesis section 2.2 and their limits.

All of them return a desired acceleration [m/s^2]; the one conversion to a force
happens at the edge (``accel_to_force``, eq. 2.1.1 inverted).

* Cruise: PI on the speed error, eq. 2.2.1, in setpoint-weighted ("I-P") form with
  clamping anti-windup (D3 in docs/thesis-deviations.md: eq. 2.2.1 as written
  puts a zero in the closed loop of the integrating plant and overshoots).
* Approach (transitional), eq. 2.2.9 written on the spacing error (D4).
* Following: constant-time-gap policy, eq. 2.2.4-2.2.7.
"""
from __future__ import annotations

from dataclasses import dataclass

from lc_common.vehicle import VehicleParams


# -- limits: pure functions -------------------------------------------------------------
def jerk_limit_mps3(v_mps: float, jerk_low_speed: float, jerk_high_speed: float) -> float:
    """ISO 15622-style jerk bound: jerk_low below 5 m/s, jerk_high above 20 m/s, linear between."""
    if v_mps <= 5.0:
        return jerk_low_speed
    if v_mps >= 20.0:
        return jerk_high_speed
    return jerk_low_speed + (jerk_high_speed - jerk_low_speed) * (v_mps - 5.0) / 15.0


def rate_limit(a_new: float, a_prev: float, max_step: float) -> float:
    return min(max(a_new, a_prev - max_step), a_prev + max_step)


def accel_to_force(p: VehicleParams, a_mps2: float, v_mps: float) -> float:
    """eq. 2.1.1 solved for the input: u = (m a + b v) / c."""
    return (p.mass_kg * a_mps2 + p.damping_n_s_per_m * v_mps) / p.transmission_c


def force_to_accel(p: VehicleParams, force_n: float, v_mps: float) -> float:
    return (p.transmission_c * force_n - p.damping_n_s_per_m * v_mps) / p.mass_kg


# -- controllers --------------------------------------------------------------------------
@dataclass
class CruisePI:
    """u = Ki * integral(v_ref - v) - Kp * v  (eq. 2.2.1 with setpoint weight 0 on P).

    With the plant made an integrator by the force conversion (v' = u), the closed
    loop is Ki / (s^2 + Kp s + Ki); Kp = 2*omega, Ki = omega^2 makes it critically
    damped: no overshoot, zero steady-state error (the integral absorbs any
    model mismatch in c, b or m).
    """

    omega: float
    integral: float = 0.0  # carries Kp*v at steady state
    last_output: float | None = None

    @property
    def kp(self) -> float:
        return 2.0 * self.omega

    @property
    def ki(self) -> float:
        return self.omega ** 2

    def output(self, v_mps: float) -> float:
        return self.integral - self.kp * v_mps

    def update(self, v_ref: float, v_mps: float, dt: float, applied_prev: float, lo: float, hi: float) -> float:
        """One step. ``applied_prev`` is what was really commanded last step (bumpless)."""
        # Bumpless transfer and anti-windup by tracking: when a limit or another
        # controller overrode the last output, shift the integral so that the last
        # output would have been what was applied; the integral cannot wind up.
        if self.last_output is None:
            self.integral = applied_prev + self.kp * v_mps
        else:
            self.integral += applied_prev - self.last_output
        u = self.output(v_mps)
        step = self.ki * (v_ref - v_mps) * dt
        # clamping: do not integrate further into a saturated direction
        if not ((u >= hi and step > 0) or (u <= lo and step < 0)):
            self.integral += step
        self.last_output = self.output(v_mps)
        return self.last_output


def approach_accel(gap_m: float, v_ego: float, v_lead: float, h_s: float, omega: float) -> float:
    """Transitional controller, eq. 2.2.9 on the spacing error (D4).

    u = Kp (gap - h v_lead) - Kd (v_ego - v_lead), Kp = omega^2, Kd = 2 omega: with a
    constant-speed lead the gap error obeys e'' + Kd e' + Kp e = 0, critically damped,
    so the ego reaches the steady-state gap h*v_lead without overshooting it as long as
    the closing speed at entry is below omega times the initial gap error.
    """
    return omega ** 2 * (gap_m - h_s * v_lead) - 2.0 * omega * (v_ego - v_lead)


def ctg_accel(gap_m: float, v_ego: float, v_lead: float, h_s: float, lam: float) -> float:
    """Constant-time-gap law, eq. 2.2.7: u = -(1/h) (e_dot + lambda * delta).

    With bumper gap g, the spacing error of eq. 2.2.5 is delta = h v - g (positive
    when too close) and e_dot = v_ego - v_lead (eq. 2.2.6), so delta' = e_dot + h u =
    -lambda delta: the spacing error decays as exp(-lambda t) (individual stability).
    """
    delta = h_s * v_ego - gap_m
    return -(1.0 / h_s) * ((v_ego - v_lead) + lam * delta)


def string_gain(omega: float, h_s: float, lam: float, tau_s: float) -> float:
    """|H(j omega)| of eq. 2.2.8 for the CTG law with a first-order actuator lag tau.

    delta_i / delta_{i-1} = (s + lambda) / (h tau s^3 + h s^2 + (1 + lambda h) s + lambda)
    (Rajamani, Vehicle Dynamics and Control, sec. 7.6; tau = 0 gives the ideal case).
    """
    s = 1j * omega
    return abs((s + lam) / (h_s * tau_s * s ** 3 + h_s * s ** 2 + (1 + lam * h_s) * s + lam))
