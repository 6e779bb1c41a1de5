"""The rules of the road a lane change is judged by, as closed forms (no ROS, no state).

The numbers and their sources are collected in ../shared/standards.md (docs/regulation.md says how each is
used here).  lc_maneuver's regulation profile checks its advice with them on its prediction; lc_record's
judges apply the same formulas to the ground truth of a run.  A formula is one function, so the two cannot
disagree about what the rule says; they disagree only where the prediction and the truth do.

* UN R79 5.6.4.8.3 (ACSF category C): when the ego crosses the lane marking, the approaching vehicle in the
  target lane is at least ``S_rear = dv t_B + dv^2 / (2 a) + v_ego t_G`` behind it, dv = v_rear - v_ego when
  positive (else 0: the time gap term remains), a = 3 m/s^2, t_B = 0.4 s, t_G = 1.0 s.
* UN R171 6.2.4: the approaching vehicle in the target lane need not brake harder than 3 m/s^2; here the
  constant deceleration it needs, after the same t_B, not to reach the ego (a car of the ego's speed).
* UN R171 6.2.3: lateral acceleration at most 1.5 m/s^2 (on a straight road), lateral jerk at most 5 m/s^3,
  measured as R79 Annex 8 does: the acceleration low-passed (4th-order Butterworth, 0.5 Hz), the jerk the
  0.5 s moving average of its derivative.
* UN R171 6.2.4.3: the ego's deceleration during a lane change at most 2 m/s^2.
"""
from __future__ import annotations

import math

import numpy as np

R79_A_MPS2 = 3.0            # the rear vehicle's assumed deceleration (R79 5.6.4.8.3)
R79_T_B_S = 0.4             # its reaction before braking
R79_T_G_S = 1.0             # the time gap left after it has braked
R171_REAR_DECEL_MPS2 = 3.0  # 6.2.4: what the approaching vehicle may need at most
R171_LAT_ACCEL_MPS2 = 1.5   # 6.2.3 (on a straight road: the curve's own is 0)
R171_LAT_JERK_MPS3 = 5.0    # 6.2.3 (moving average)
R171_DECEL_MPS2 = 2.0       # 6.2.4.3: the ego's deceleration during the change
JERK_WINDOW_S = 0.5         # R79 Annex 8: the jerk's moving average
ACCEL_CUTOFF_HZ = 0.5       # R79 Annex 8: the lateral acceleration's low-pass
R79_LATERAL_AFTER_S = 1.0   # R79 category C: the lateral movement starts no earlier than 1 s after the indicator
# lc_mpc's plan clock (D29, D30, D35): plan time follows the driver's lateral progress between these fractions of
# the move; before S_LO it runs with the clock up to the plan's time there and then waits, the plan translated
# at its speed there.  lc_maneuver's regulation checks predict the ego's motion with the same timing (D52).
PLAN_CLOCK_S_LO = 0.05
PLAN_CLOCK_S_HI = 0.95
# D51 (regulation profile): a change is advised only if the ego can stay ADVISED_TIME_GAP_S behind vehicle a
# braking at most ADVISED_BRAKE_MPS2 (R171 6.2.4.3's 2 m/s^2 less the plant's overshoot at the handover to
# lc_mpc); while it is advised, lc_acc's approach and following laws brake no harder where that suffices
ADVISED_BRAKE_MPS2 = 1.8
ADVISED_TIME_GAP_S = 0.6    # lc_mpc's least time gap to its leads under regulation (h_min_s, D50)
# ISO 15622 (ACC): decelerations beyond 3.5 m/s^2 belong to emergencies (issue 30, class 5).  A tick's braking is
# answered by a threat when, at the tick or within THREAT_LOOKBACK_S before it (braking raises the TTC it answers;
# the look-back covers R79's t_B and the braking's build-up), a vehicle in the ego's path (or entering it within
# THREAT_LOOKAHEAD_S) was at a TTC below THREAT_TTC_S, or keeping the time-gap floor behind it (the thesis's
# TIV, section 3.2) needed more than the comfort bound (brake_need_mps2)
COMFORT_DECEL_MPS2 = 3.5
THREAT_TTC_S = 1.5
THREAT_TIME_GAP_S = 0.5
THREAT_LOOKBACK_S = 1.0
THREAT_LOOKAHEAD_S = 1.0


def s_rear_m(v_rear_mps: float, v_ego_mps: float) -> float:
    """R79 5.6.4.8.3's least distance of the approaching vehicle behind the ego, at the marking crossing."""
    dv = max(v_rear_mps - v_ego_mps, 0.0)
    return dv * R79_T_B_S + dv * dv / (2.0 * R79_A_MPS2) + max(v_ego_mps, 0.0) * R79_T_G_S


def rear_decel_needed_mps2(gap_m: float, v_rear_mps: float, v_ego_mps: float) -> float:
    """The constant deceleration the vehicle ``gap_m`` (bumper to bumper) behind needs, braking after R79's t_B,
    to come down to the ego's speed before it reaches the ego (R171 6.2.4's figure): dv^2 / (2 (gap - dv t_B)),
    0 when it is not faster, infinite when it reaches the ego during its reaction."""
    dv = v_rear_mps - v_ego_mps
    if dv <= 0.0:
        return 0.0
    room = gap_m - dv * R79_T_B_S
    return math.inf if room <= 0.0 else dv * dv / (2.0 * room)


def brake_need_mps2(gap_m: float, v_mps: float, v_lead_mps: float, h_s: float) -> float:
    """The least constant deceleration b that keeps the time gap to a lead of constant speed at least ``h_s``
    (D51): with m = gap - h v (the margin now) and dv = v - v_lead, the gap margin
    f(t) = m - dv t + b t^2 / 2 + h b t is least at t = dv / b - h, where it is m - (dv - h b)^2 / (2 b);
    f >= 0 there gives h^2 b^2 - 2 (h dv + m) b + dv^2 <= 0, whose smaller root is the need:
    b = ((h dv + m) - sqrt(m^2 + 2 h dv m)) / h^2, computed as dv^2 / ((h dv + m) + sqrt(m^2 + 2 h dv m))
    (the same root, without the cancellation; dv^2 / (2 m) at h = 0).
    0 when the ego is not faster; infinite when it is and already within ``h_s`` (m < 0)."""
    dv = v_mps - v_lead_mps
    if dv <= 0.0:
        return 0.0
    m = gap_m - h_s * v_mps
    den = (h_s * dv + m) + math.sqrt(max(m * m + 2.0 * h_s * dv * m, 0.0)) if m >= 0.0 else 0.0
    return dv * dv / den if den > 0.0 else math.inf


def moving_average(x: np.ndarray, t: np.ndarray, window_s: float = JERK_WINDOW_S) -> np.ndarray:
    """The centred moving average of ``x`` over ``window_s`` on the uniform grid ``t`` (the ends averaged over
    what there is)."""
    x = np.asarray(x, dtype=float)
    if x.size < 2:
        return x.copy()
    dt = float(t[1] - t[0])
    n = max(1, int(round(window_s / dt)))
    if n <= 1:
        return x.copy()
    kernel = np.ones(n)
    return np.convolve(x, kernel, mode="same") / np.convolve(np.ones_like(x), kernel, mode="same")


def lateral_accel_filtered(a_lat: np.ndarray, t: np.ndarray) -> np.ndarray:
    """R79 Annex 8's lateral acceleration: a 4th-order Butterworth low-pass at 0.5 Hz (zero phase, so the
    peak is not moved in time)."""
    from scipy.signal import butter, sosfiltfilt
    a_lat = np.asarray(a_lat, dtype=float)
    dt = float(t[1] - t[0])
    if a_lat.size < 16 or not 0 < ACCEL_CUTOFF_HZ < 0.5 / dt:
        return a_lat.copy()
    sos = butter(4, ACCEL_CUTOFF_HZ, fs=1.0 / dt, output="sos")
    return sosfiltfilt(sos, a_lat, padlen=min(3 * 9, a_lat.size - 1))


def lateral_jerk(a_lat_filtered: np.ndarray, t: np.ndarray) -> np.ndarray:
    """R79 Annex 8's lateral jerk: the 0.5 s moving average of the filtered acceleration's derivative."""
    return moving_average(np.gradient(a_lat_filtered, t), t)


# -- RSS (Shalev-Shwartz, Shammah, Shashua 2017), the project's highway set (docs/regulation.md) -------------------
RSS_HIGHWAY_EGO = {"rho_s": 0.5, "a_acc": 2.0, "b_min": 6.0, "b_max": 8.0, "a_lat": 0.2, "b_lat": 0.8}
RSS_HIGHWAY_OTHER = {"rho_s": 1.0, "a_acc": 2.0, "b_min": 6.0, "b_max": 8.0, "a_lat": 0.2, "b_lat": 0.8}
RSS_MU_M = 0.1


def rss_lon_safe_m(v_rear: float, v_front: float, rear: dict, front: dict) -> float:
    """RSS's safe longitudinal distance, rear car behind front car, same direction:
    [v_r rho + a rho^2 / 2 + (v_r + rho a)^2 / (2 b_min) - v_f^2 / (2 b_max)]+ (the rear's rho, a, b_min; the
    front's b_max)."""
    rho, a = rear["rho_s"], rear["a_acc"]
    v_r, v_f = max(v_rear, 0.0), max(v_front, 0.0)
    d = v_r * rho + 0.5 * a * rho * rho + (v_r + rho * a) ** 2 / (2.0 * rear["b_min"]) - v_f * v_f / (2.0 * front["b_max"])
    return max(d, 0.0)


def _lat_reach_m(u: float, p: dict) -> float:
    """How far a car moving toward the other at ``u`` (negative: away) may come toward it: accelerating at a_lat
    for its response time, then braking laterally at b_lat."""
    rho, a, b = p["rho_s"], p["a_lat"], p["b_lat"]
    u1 = u + rho * a
    return u * rho + 0.5 * a * rho * rho + (u1 * u1 / (2.0 * b) if u1 > 0 else 0.0)


def rss_lat_safe_m(u_1: float, u_2: float, p_1: dict, p_2: dict) -> float:
    """RSS's safe lateral distance of two cars each moving toward the other at ``u_1`` and ``u_2`` [m/s]:
    mu + [reach_1 + reach_2]+."""
    return RSS_MU_M + max(_lat_reach_m(u_1, p_1) + _lat_reach_m(u_2, p_2), 0.0)


def rss_lat_safe_array_m(u_1: np.ndarray, u_2: float, p_1: dict, p_2: dict) -> np.ndarray:
    """``rss_lat_safe_m`` for an array of ``u_1`` (the same operations in the same order: the same bits)."""
    u_1 = np.asarray(u_1, dtype=float)
    rho, a, b = p_1["rho_s"], p_1["a_lat"], p_1["b_lat"]
    u1 = u_1 + rho * a
    reach_1 = u_1 * rho + 0.5 * a * rho * rho + np.where(u1 > 0, u1 * u1 / (2.0 * b), 0.0)
    return RSS_MU_M + np.maximum(reach_1 + _lat_reach_m(u_2, p_2), 0.0)
