"""The last stage before the force: the comfort and emergency bounds (ISO 15622) and the jerk limiter, for
every source but lc_mpc's own (which enforces its constraints, eq. 5.1.14-5.1.15) and the governor's (continuous
by construction)."""
from __future__ import annotations

from .controllers import jerk_limit_mps3, rate_limit


def limit_accel(a: float, a_prev: float, v: float, p, dt: float, emergency: bool, floored: bool,
                degraded: bool) -> float:
    """``a`` within [a_min, a_max] (down to the emergency bound in an emergency or when the time-gap floor needs
    it), its change from ``a_prev`` within the speed-dependent jerk bound; braking builds up faster in an
    emergency (4x, not as a step) and as fast as brakes do for the floor (``floor_jerk_mps3``), and braking beyond
    the comfort bound is released as fast (``release_jerk_mps3``, D54) up to it.  Blind
    (``degraded``): never above 0, comfort second."""
    lo = p.emergency_a_min_mps2 if emergency or floored else p.a_min_mps2
    a = min(max(a, lo), p.a_max_mps2)
    j = jerk_limit_mps3(v, p.jerk_low_speed_mps3, p.jerk_high_speed_mps3) * dt
    if p.resistance_observer_s > 0:
        j = max(j - p.resistance_rate_mps3 * dt, 0.5 * j)   # the observer may add its rate
    if floored and a < a_prev:
        a = max(a, a_prev - p.floor_jerk_mps3 * dt)    # braking builds up as fast as brakes do
    elif emergency and a < a_prev:
        a = max(a, a_prev - 4.0 * j)  # braking may build up faster, but not as a step
    elif a > a_prev and a_prev < p.a_min_mps2 and p.release_jerk_mps3 > 0:
        # D54: braking beyond the comfort bound ends as fast as it built up, up to the bound; then comfort
        a = min(a, max(min(a_prev + p.release_jerk_mps3 * dt, p.a_min_mps2), a_prev + j))
    else:
        a = rate_limit(a, a_prev, j)
    if degraded:
        a = min(a, 0.0)  # blind: stop accelerating now; comfort (jerk) comes second
    return a
