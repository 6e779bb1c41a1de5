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
from lc_planner.polynomials import k_terms, lateral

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


def check(core, s, dec, side: int, cands: list, a6: float | None, margin_m: float = 0.0) -> str:
    """Why the regulation profile refuses ``core``'s (a ManeuverCore) decision ``dec`` ("" if it does not), on
    the plan the driver is advised (lc_planner's quintic, eq. 4.1.24 and 4.2.16; ``a6`` the plan check's) and
    the neighbours' prediction (``core.predict``, the pessimistic side as in ``_window``): R171 6.2.3's lateral
    acceleration and jerk on the plan; not while the ego already brakes beyond R171 6.2.4.3's 2 m/s^2 (its
    odometry's, ``s.a_mps2``) or would have to for vehicle a (``lead_brake_check``, D51); at the predicted
    marking crossing (the ego's side reaching the line, and its centre; at the driver's paces ``paces``, the
    steering begun at once or 1 s later, D52), R79's S_rear and R171 6.2.4's 3 m/s^2 for every candidate behind
    the ego then; and RSS's safe distances where the move makes the lateral distance unsafe (``rss_check``).
    The formulas are lc_common.rules.  ``margin_m``: the distances must exceed what they need by this much
    (D53, a change not advised yet)."""
    if s.a_mps2 < -rules.R171_DECEL_MPS2 - BRAKING_TOL_MPS2:
        # R171 6.2.4.3 bounds the ego's deceleration during a change: a change advised while the ACC brakes harder
        # for vehicle a would begin braking beyond it (issue 30's class 1: the change can no longer be made)
        return (f"R171 6.2.4.3: the ego brakes at {-s.a_mps2:.1f} m/s^2 (a change may brake at most "
                f"{rules.R171_DECEL_MPS2:g})")
    why = lead_brake_check(core, s, margin_m)
    if why:
        return why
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
    if not cands:        # nobody in the target lane: no distance to check
        return ""
    w, half_w = core.road.lane_width_m, 0.5 * core.vehicle.width_m
    levels = np.array([0.5 * w - half_w, 0.5 * w]) / abs(req.dy_m)
    tc = np.interp(levels, _QUINTIC, _TAU) * req.T_s          # when the side and the centre cross, at the plan's pace
    motions = Motions(core, s, dec, req, a6)
    for delay in STEER_DELAYS_S:     # the steering begins now or R79's second after the indicator (D52)
        for pace in motions.cover:   # a driver faster or slower than planned: the crossing earlier or later
            t = delay + tc / pace
            x_g, v_g = motions(delay, pace)[0]                                  # the slow side: b is behind
            x_e, v_e = np.interp(t, motions.t, x_g), np.interp(t, motions.t, v_g)
            for k, what in enumerate(("its side", "its centre")):
                for b in cands:
                    gap, v_b = _rear_gap(core, s, b, float(t[k]), float(x_e[k]))
                    if gap is None:
                        continue
                    need = rules.s_rear_m(v_b, float(v_e[k]))
                    if gap < need + margin_m:
                        return (f"R79: vehicle {b.id} {gap:.1f} m behind when {what} crosses the line "
                                f"(in {t[k]:.1f} s at {pace:.2f}x the plan's pace); S_rear {need:.1f} m"
                                f"{_plus(margin_m)}")
                    brake = rules.rear_decel_needed_mps2(gap - margin_m, v_b, float(v_e[k]))
                    if brake > rules.R171_REAR_DECEL_MPS2:
                        return (f"R171 6.2.4: vehicle {b.id} would brake {brake:.1f} m/s^2 when {what} crosses "
                                "the line")
    return rss_check(core, s, dec, req, a6, cands, margin_m, motions)


def ego_lon(req, a6: float, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The ego's position and speed on the plan at plan time ``t`` (eq. 4.2.16), held at v_f after T (where the
    sextic no longer describes the ego: lc_mpc keeps the final speed)."""
    T = req.T_s
    tt = np.minimum(t, T)
    k1, k2 = k_terms(req.v0_mps, req.vf_mps, T, req.d_m, tt.ravel(), order=1)   # element by element: any shape
    x_e, v_e = (k1[0] + a6 * k2[0]).reshape(tt.shape), (k1[1] + a6 * k2[1]).reshape(tt.shape)
    late = t > T
    if np.any(late):
        x_e = np.where(late, x_e + req.vf_mps * (t - T), x_e)
        v_e = np.where(late, req.vf_mps, v_e)
    return x_e, v_e


def ego_driven(req, a6: float, t: np.ndarray, delay: float, pace: float, speed_up: bool = True) -> np.ndarray:
    """D52: the speed of lc_mpc's reference at ``t`` after the check when the driver begins the lateral quintic
    ``delay`` later at ``pace`` times the plan's rate, with lc_mpc's plan clock (D29, D30, D35 with the shipped
    pace_min 1): plan time tau runs with the clock up to tau_lo (the plan's time at PLAN_CLOCK_S_LO of the move)
    and waits there, the plan translated at v(tau_lo), until the driver reaches that progress; it then follows
    the driver's progress, tau = pace (t - delay), and the reference moves at pace v(tau) for a faster driver,
    at v(tau) for a slower one (D35); past PLAN_CLOCK_S_HI plan time runs with the clock again.  (A fast driver
    who reaches that progress before the clock reaches tau_lo steps the reference forward in one tick; the
    speeds leave the step out: lc_mpc does not follow a step.)  ``speed_up`` False: v(tau) for every driver."""
    v, ref = _driven(req, a6, t, delay, pace)
    return ref if speed_up else v


def _driven(req, a6: float, t: np.ndarray, delay: float, pace: float) -> tuple[np.ndarray, np.ndarray]:
    """``ego_driven``'s v(tau), and the reference's speed (a faster driver's pace times it where tau follows the
    driver); ``delay`` and ``pace`` may be columns (one row per pair)."""
    T = req.T_s
    tau_lo, tau_hi = np.interp([rules.PLAN_CLOCK_S_LO, rules.PLAN_CLOCK_S_HI], _QUINTIC, _TAU) * T
    t_lo, t_hi = delay + tau_lo / pace, delay + tau_hi / pace
    tau = np.where(t < t_lo, np.minimum(t, tau_lo),
                   np.where(t < t_hi, pace * (t - delay), tau_hi + (t - t_hi)))
    v = ego_lon(req, a6, tau)[1]
    return v, np.where((t >= t_lo) & (t < t_hi), np.maximum(pace, 1.0) * v, v)


def ego_bounds(core, s, dec, req, a6: float, t: np.ndarray, delay: float, pace: float):
    """D52: the ego's (position, speed) on the grid ``t`` (from 0, evenly spaced) on its slow and its fast side.
    The fast side is lc_mpc's reference (``ego_driven``: a driver faster than the plan speeds it up), the slow
    side the plan's timing without that.  The governor under lc_mpc (D9, D39) keeps both below v_ref =
    max(v_des, v_Ef), and an ego above v_ref comes down to it no faster than the plan's deceleration bound
    (a_dec_mps2, R171's 2 m/s^2 under this profile) on the slow side, not at all on the fast side; the fast
    side gains speed no faster than the plan's acceleration bound (a_acc_mps2).  Positions are the speeds'
    integral."""
    return ego_bounds_many(core, s, dec, req, a6, t, [(delay, pace)])[(delay, pace)]


def ego_bounds_many(core, s, dec, req, a6: float, t: np.ndarray, pairs: list) -> dict:
    """``ego_bounds`` for every (delay, pace) of ``pairs`` at once, one row each (element by element the same
    operations: the same bits as one pair at a time)."""
    delay = np.array([d for d, _ in pairs], dtype=float)[:, None]
    pace = np.array([p for _, p in pairs], dtype=float)[:, None]
    v_ref = max(s.v_des_mps, dec.v_ef)
    floor = v_ref
    if s.a is not None and s.a.v_mps < s.v_mps:
        # closing on vehicle a while still in its lane: lc_acc (then lc_mpc) may brake toward a's speed until the
        # ego's centre crosses the line; then it holds what it has
        floor = min(v_ref, s.a.v_mps)
    v, ref = _driven(req, a6, t, delay, pace)
    slow = np.minimum(v, np.maximum(floor, s.v_mps + core.p.a_dec_mps2 * t))
    if floor < v_ref:
        t_c = delay[:, 0] + 0.5 * req.T_s / pace[:, 0]          # the quintic's centre crossing, at each pace
        slow = np.array([np.where(t > tc, np.interp(tc, t, row), row) for tc, row in zip(t_c, slow)])
    fast = np.minimum(np.minimum(ref, max(v_ref, s.v_mps)), s.v_mps + core.p.a_acc_mps2 * t)
    dt = np.diff(t)
    zero = np.zeros((len(pairs), 1))
    x_slow, x_fast = (np.concatenate([zero, np.cumsum(0.5 * (w[:, 1:] + w[:, :-1]) * dt, axis=1)], axis=1)
                      for w in (slow, fast))
    return {key: ((x_slow[i], slow[i]), (x_fast[i], fast[i])) for i, key in enumerate(pairs)}


#: the time step of the ego's predicted motion in the checks [s]
GRID_S = 0.05


class Motions:
    """D52's ego motions of one check on one grid, every (delay, pace) computed at once when first asked for: the
    R79 and the RSS checks share them (``ego_bounds``' (slow, fast) sides)."""

    def __init__(self, core, s, dec, req, a6: float):
        self._args = (core, s, dec, req, a6)
        self.cover = paces(core, req.T_s)
        self.t = np.arange(0.0, req.T_s / min(self.cover) + max(STEER_DELAYS_S) + GRID_S, GRID_S)
        self._memo: dict = {}

    def __call__(self, delay: float, pace: float):
        if not self._memo:
            pairs = [(d, p) for d in STEER_DELAYS_S for p in self.cover]
            self._memo = ego_bounds_many(*self._args, self.t, pairs)
        return self._memo[(delay, pace)]


def lead_brake_check(core, s, margin_m: float = 0.0) -> str:
    """D51: a change begins with the ego still behind vehicle a, after the driver's reaction; if staying
    ADVISED_TIME_GAP_S behind a needs braking beyond ADVISED_BRAKE_MPS2 (``rules.brake_need_mps2``, a at its
    tracked speed, its position sigma_k deviations closer), the change would begin braking beyond R171 6.2.4.3's
    2 m/s^2: it is not advised ("" when it may be)."""
    a = s.a
    if a is None:
        return ""
    gap = (a.x_m - s.x_m - 0.5 * (core.vehicle.length_m + a.length_m) - core.p.sigma_k * math.sqrt(max(a.var_x, 0.0))
           - margin_m)
    need = rules.brake_need_mps2(gap, s.v_mps, a.v_mps, rules.ADVISED_TIME_GAP_S)
    if need <= rules.ADVISED_BRAKE_MPS2:
        return ""
    return (f"R171 6.2.4.3: staying {rules.ADVISED_TIME_GAP_S:g} s behind vehicle a needs braking at "
            f"{need:.1f} m/s^2 (a change may brake at most {rules.R171_DECEL_MPS2:g})")


def _plus(margin_m: float) -> str:
    return f" + {margin_m:g} m to advise (D53)" if margin_m else ""


def paces(core, T: float) -> tuple[float, ...]:
    """The driver's paces against the plan's T that the checks cover (D52): the plan's own; 1.25x and 0.8x it
    (a driver who steers the advised T, a little faster or slower); and the driver's own lateral durations
    ``driver_lc_min_s`` and ``driver_lc_max_s``, whatever T was advised, where they lie beyond those."""
    p = core.p
    return (1.0, max(1.25, T / p.driver_lc_min_s), min(0.8, T / p.driver_lc_max_s))


#: D52: when the lateral move begins after a check: at once (a change steered before it is seen, or the commit
#: of a late indicator) or R79's 1 s after the indicator (the commit is the indicator; the driver then steers).
#: For the ego and its neighbours at constant speeds each check is monotone in the delay: the ends bound the rest.
STEER_DELAYS_S = (0.0, rules.R79_LATERAL_AFTER_S)
#: the measured braking above R171's 2 m/s^2 that still lets a change be advised (the odometry's noise)
BRAKING_TOL_MPS2 = 0.1


def _rear_gap(core, s, b, t: float, x_e: float) -> tuple[float | None, float]:
    """The bumper gap of ``b`` behind the ego at ``t`` (None if it is not behind) and its speed, on the
    pessimistic side of its prediction (the worse of it and its constant speed, sigma_k deviations closer)."""
    moved, v_b, sigma = core.predict(b, t)
    moved, v_b = max(moved, b.v_mps * t), max(v_b, b.v_mps)
    x_b = b.x_m - s.x_m + moved + core.p.sigma_k * sigma
    if x_b >= x_e:
        return None, v_b
    return x_e - x_b - 0.5 * (core.vehicle.length_m + b.length_m), v_b


def rss_check(core, s, dec, req, a6: float, cands: list, margin_m: float = 0.0, motions=None) -> str:
    """RSS (highway set, lc_common.rules) on the plan: wherever the ego's lateral move makes the lateral
    distance to a target-lane neighbour unsafe, the longitudinal distance must be safe (else the change would
    create a dangerous situation, the ego's doing by RSS's blame rule).  The neighbour keeps its lane and its
    predicted motion (the pessimistic side); the driver's paces (``paces``), the lateral move begun at
    once or R79's second after the indicator (D52)."""
    if not cands:
        return ""
    T = req.T_s
    motions = motions or Motions(core, s, dec, req, a6)
    t = motions.t
    for delay, pace in ((d, p) for d in STEER_DELAYS_S for p in motions.cover):
        # the planner's quintic at this pace, begun ``delay`` after the check, and the ego as lc_mpc drives it, on
        # the side that is worse for the neighbour's place (D52)
        slow, fast = motions(delay, pace)
        y_e, vy = lateral(req.y0_m, req.dy_m, T, pace * (t - delay), order=1)
        u_e = np.sign(req.dy_m) * pace * vy                                # toward the target lane
        lat_need = rules.rss_lat_safe_array_m(u_e, 0.0, rules.RSS_HIGHWAY_EGO, rules.RSS_HIGHWAY_OTHER)
        y_b = req.y0_m + req.dy_m
        for b in cands:
            unsafe = np.flatnonzero(~(np.abs(y_b - y_e) - 0.5 * (core.vehicle.width_m + b.width_m) >= lat_need))
            if unsafe.size:      # the first laterally unsafe sample of this pace decides for b
                k = int(unsafe[0])
                moved, v_b, sigma = core.predict(b, float(t[k]))
                x_e, v_e = fast if b.x_m > s.x_m else slow
                rel = b.x_m - s.x_m + moved - float(x_e[k])
                # the pessimistic side, as _window takes it: an accelerating leader or a braking follower may
                # stop doing so
                worse = min if rel > 0 else max
                moved, v_b = worse(moved, b.v_mps * float(t[k])), worse(v_b, b.v_mps)
                rel = b.x_m - s.x_m + moved - float(x_e[k])
                gap = abs(rel) - 0.5 * (core.vehicle.length_m + b.length_m)
                if rel > 0:      # b ahead: the ego is the rear car
                    need = rules.rss_lon_safe_m(float(v_e[k]), v_b, rules.RSS_HIGHWAY_EGO, rules.RSS_HIGHWAY_OTHER)
                else:
                    need = rules.rss_lon_safe_m(v_b, float(v_e[k]), rules.RSS_HIGHWAY_OTHER, rules.RSS_HIGHWAY_EGO)
                gap -= core.p.sigma_k * sigma
                if gap < need + margin_m:
                    where = "ahead" if rel > 0 else "behind"
                    return (f"RSS: vehicle {b.id} {gap:.1f} m {where} when the ego moves into its lane "
                            f"(in {t[k]:.1f} s at {pace:.2f}x the plan's pace, steering {delay:g} s after now); "
                            f"RSS needs {need:.1f} m{_plus(margin_m)}")
    return ""
