"""lc_maneuver's regulation profile (issue 29; docs/regulation.md): what it checks beyond section 3.2.

An advice passes the thesis's checks first (the start indicators, the end-gap window, lc_planner's plan); the
regulation profile then also asks, on the plan the driver is advised and the tracker's prediction of the
neighbours, that UN R79's S_rear and R171's 3 m/s^2 hold for the target lane's rear vehicle at the predicted
marking crossing, and that the lateral quintic stays within R171 6.2.3.  The formulas are lc_common.rules (the
judges of lc_record apply the same ones to the ground truth).
"""
from __future__ import annotations

import math

import numpy as np

from lc_common import rules
from lc_planner.obstacle import PlannerError, plan
from lc_planner.polynomials import k_terms

# the lateral quintic's progress s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 (eq. 4.1.24), increasing: its inverse by
# interpolation gives when the ego reaches a fraction of the lateral move
_TAU = np.linspace(0.0, 1.0, 4001)
_QUINTIC = 10 * _TAU ** 3 - 15 * _TAU ** 4 + 6 * _TAU ** 5


def lateral_bounds(dy: float, T: float) -> str:
    """Why the lateral quintic over ``dy`` in ``T`` breaks R171 6.2.3 ("" if it does not): its peak acceleration
    10 sqrt(3) / 3 dy / T^2 (eq. 4.1.33 without the longitudinal part), and its jerk 60 dy / T^3 (1 - 6 tau +
    6 tau^2) as a 0.5 s moving average (at most its peak 60 dy / T^3, so computed only when that is over)."""
    a = 10.0 * math.sqrt(3.0) / 3.0 * dy / (T * T)
    if a > rules.R171_LAT_ACCEL_MPS2 + 1e-9:
        return f"R171 6.2.3: the plan's lateral acceleration {a:.2f} m/s^2 > {rules.R171_LAT_ACCEL_MPS2}"
    if 60.0 * dy / T ** 3 > rules.R171_LAT_JERK_MPS3:
        t = np.arange(-rules.JERK_WINDOW_S, T + rules.JERK_WINDOW_S, 0.01)
        tau = np.clip(t / T, 0.0, 1.0)
        jerk = np.where((t >= 0) & (t <= T), 60.0 * dy / T ** 3 * (1 - 6 * tau + 6 * tau * tau), 0.0)
        j = float(np.max(np.abs(rules.moving_average(jerk, t))))
        if j > rules.R171_LAT_JERK_MPS3 + 1e-9:
            return f"R171 6.2.3: the plan's lateral jerk {j:.2f} m/s^3 > {rules.R171_LAT_JERK_MPS3}"
    return ""


def check(core, s, dec, side: int, cands: list, a6: float | None) -> str:
    """Why the regulation profile refuses ``core``'s (a ManeuverCore) decision ``dec`` ("" if it does not), on
    the plan the driver is advised (lc_planner's quintic, eq. 4.1.24 and 4.2.16; ``a6`` the plan check's) and
    the neighbours' prediction (``core.predict``, the pessimistic side as in ``_window``): R171 6.2.3's lateral acceleration and jerk on the plan, then, at the
    predicted marking crossing (the ego's side reaching the line, and its centre), R79's S_rear and R171
    6.2.4's 3 m/s^2 for every candidate behind the ego then (lc_common.rules)."""
    req = core._request(s, dec, side)
    if a6 is None:
        try:
            a6 = plan(req, None).a6
        except PlannerError as exc:
            return f"no plan: {exc}"
        if a6 is None:
            return "no plan within the acceleration bounds"
    why = lateral_bounds(abs(req.dy_m), req.T_s)
    if why:
        return why
    w, half_w = core.road.lane_width_m, 0.5 * core.vehicle.width_m
    levels = np.array([0.5 * w - half_w, 0.5 * w]) / abs(req.dy_m)
    tc = np.interp(levels, _QUINTIC, _TAU) * req.T_s          # when the side and the centre cross
    k1, k2 = k_terms(req.v0_mps, req.vf_mps, req.T_s, req.d_m, tc, order=1)
    x_e, v_e = k1[0] + a6 * k2[0], k1[1] + a6 * k2[1]
    for k, what in enumerate(("its side", "its centre")):
        t = float(tc[k])
        for b in cands:
            moved, v_b, sigma = core.predict(b, t)
            moved, v_b = max(moved, b.v_mps * t), max(v_b, b.v_mps)
            x_b = b.x_m - s.x_m + moved + core.p.sigma_k * sigma
            if x_b >= x_e[k]:
                continue
            gap = float(x_e[k] - x_b) - 0.5 * (core.vehicle.length_m + b.length_m)
            need = rules.s_rear_m(v_b, float(v_e[k]))
            if gap < need:
                return (f"R79: vehicle {b.id} {gap:.1f} m behind when {what} crosses the line "
                        f"(in {t:.1f} s); S_rear {need:.1f} m")
            brake = rules.rear_decel_needed_mps2(gap, v_b, float(v_e[k]))
            if brake > rules.R171_REAR_DECEL_MPS2:
                return f"R171 6.2.4: vehicle {b.id} would brake {brake:.1f} m/s^2 when {what} crosses the line"
    return ""
