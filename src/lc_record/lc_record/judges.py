"""The rules of the road applied to a run's ground truth: UN R79's rear gap and R171's bounds, per lane change.

These judge what happened (lc_sim's ground truth, every vehicle), not what the controllers believed: the same
closed forms (lc_common.rules) that lc_maneuver's regulation profile applies to its prediction.  Per change
(the interval of lc_acc's E4 .. E14, lc_record.lanechanges):

* ``r79``: from the tick the ego's side reaches the marking toward the target lane until its centre crosses
  it, the nearest vehicle behind in the target lane and its gap against S_rear (5.6.4.8.3); the worst tick is
  reported (``margin_m`` = gap - S_rear, ok when >= 0).  A change that never reached the marking has none.
* ``r171``: the lateral acceleration (R79 Annex 8's 0.5 Hz low-pass) and jerk (0.5 s moving average) peaks
  over the change (6.2.3), the deceleration the target lane's nearest rear vehicle would need from the side's
  crossing to the end (6.2.4), and the ego's strongest deceleration during the change (6.2.4.3).

Per run, ``hard_braking``: the ego's deceleration beyond ISO 15622's 3.5 m/s^2 where no vehicle in its path was
at a TTC below 1.5 s nor needed more than 3.5 m/s^2 to keep 0.5 s behind (issue 30, class 5: a following car is
the one at risk from such braking).
"""
from __future__ import annotations

import math

import numpy as np

from lc_common import rules


def _rear(others: dict, k: int, lane: int, x_e: float) -> tuple[int, dict] | None:
    """The nearest vehicle behind ``x_e`` in ``lane`` at tick ``k``."""
    best = None
    for vid, o in others.items():
        x = o["x"][k]
        if not np.isfinite(x) or o["lane"][k] != lane or x >= x_e:
            continue
        if best is None or x > others[best]["x"][k]:
            best = vid
    return None if best is None else (best, others[best])


def judge_change(series: dict, rec: dict, lane_width_m: float, a_lat_f: np.ndarray, j_lat: np.ndarray) -> dict:
    """R79 and R171 figures of one lane-change record (lc_record.lanechanges), from ``series``' ground truth."""
    t, ego, others = series["t"], series["ego"], series["others"]
    stop = rec["end_s"] if rec["end_s"] is not None else float(t[-1])
    ks = np.flatnonzero((t >= rec["start_s"] - 1e-9) & (t <= stop + 1e-9))
    y0 = (rec["from_lane"] + 0.5) * lane_width_m
    dy = ego["y"][ks] - y0
    side = 1 if rec["to_lane"] > rec["from_lane"] else -1 if rec["to_lane"] < rec["from_lane"] else \
        (1 if dy[np.argmax(np.abs(dy))] > 0 else -1)
    target = rec["from_lane"] + side
    line = (rec["from_lane"] + (1 if side > 0 else 0)) * lane_width_m
    edge = side * (ego["y"][ks] + side * 0.5 * ego["width"][ks] - line)      # >= 0: its side over the line
    centre = side * (ego["y"][ks] - line)                                    # >= 0: its centre over the line
    r79 = None
    over = np.flatnonzero(edge >= 0)
    rear_from = None
    if over.size:
        k_side = over[0]
        crossed = np.flatnonzero(centre >= 0)
        k_end = crossed[0] if crossed.size else ks.size - 1
        rear_from = ks[k_side]
        worst = None
        for k in ks[k_side:k_end + 1]:
            x_e, v_e = ego["x"][k], ego["vx"][k]
            r = _rear(others, k, target, x_e)
            if r is None:
                continue
            vid, o = r
            gap = x_e - o["x"][k] - 0.5 * (ego["length"][k] + o["length"][k])
            need = rules.s_rear_m(o["vx"][k], v_e)
            if worst is None or gap - need < worst["margin_m"]:
                worst = {"t_s": float(t[k]), "rear_id": int(vid), "gap_m": float(gap), "s_rear_m": float(need),
                         "v_rear_mps": float(o["vx"][k]), "v_ego_mps": float(v_e), "margin_m": float(gap - need)}
        r79 = worst if worst is not None else {"t_s": float(t[ks[k_side]]), "rear_id": None, "margin_m": None}
        r79["ok"] = bool(r79["margin_m"] is None or r79["margin_m"] >= 0.0)
    brake = 0.0     # what the rear vehicle needs; infinite (it would reach the ego during its reaction) -> None
    if rear_from is not None:
        for k in ks[ks >= rear_from]:
            r = _rear(others, k, target, ego["x"][k])
            if r is not None:
                _, o = r
                gap = ego["x"][k] - o["x"][k] - 0.5 * (ego["length"][k] + o["length"][k])
                brake = max(brake, rules.rear_decel_needed_mps2(gap, o["vx"][k], ego["vx"][k]))
    a_peak = float(np.max(np.abs(a_lat_f[ks]))) if ks.size else 0.0
    j_peak = float(np.max(np.abs(j_lat[ks]))) if ks.size else 0.0
    def decel_of(k):
        return float(max(0.0, -np.min(ego["ax"][k]))) if k.size else 0.0
    decel = decel_of(ks)
    # the same over R79's manoeuvre (from the side reaching the line: the ego moving into the target lane) and
    # before it (the indicator on, the ego still in its lane: its ACC's braking for its own lead, a change
    # waiting or suppressed); R171 6.2.4.3 says "during a lane change", the headline keeps the whole procedure
    decel_manoeuvre = None if rear_from is None else decel_of(ks[ks >= rear_from])
    decel_before = decel_of(ks if rear_from is None else ks[ks < rear_from])
    r171 = {"lat_accel_mps2": a_peak, "lat_jerk_mps3": j_peak,
            "rear_decel_needed_mps2": brake if math.isfinite(brake) else None,
            "decel_mps2": decel, "decel_before_manoeuvre_mps2": decel_before,
            "decel_manoeuvre_mps2": decel_manoeuvre,
            "ok_lat_accel": bool(a_peak <= rules.R171_LAT_ACCEL_MPS2),
            "ok_lat_jerk": bool(j_peak <= rules.R171_LAT_JERK_MPS3),
            "ok_rear_decel": bool(brake <= rules.R171_REAR_DECEL_MPS2),
            "ok_decel": bool(decel <= rules.R171_DECEL_MPS2)}
    r171["ok"] = bool(all(r171[k] for k in ("ok_lat_accel", "ok_lat_jerk", "ok_rear_decel", "ok_decel")))
    r171["violated"] = [k[3:] for k in ("ok_lat_accel", "ok_lat_jerk", "ok_rear_decel", "ok_decel") if not r171[k]]
    return {"target_lane": target, "r79": r79, "r171": r171}


def lateral_signals(series: dict) -> tuple[np.ndarray, np.ndarray]:
    """The ego's lateral acceleration as R79 Annex 8 filters it, and its jerk (0.5 s moving average)."""
    t, vy = series["t"], series["ego"]["vy"]
    if len(t) < 3:
        z = np.zeros(len(t))
        return z, z
    a = rules.lateral_accel_filtered(np.gradient(vy, t), t)
    return a, rules.lateral_jerk(a, t)


def totals(changes: list[dict]) -> dict:
    """A run's judged figures: its changes that broke R79 and R171 (and which R171 bound)."""
    r79 = [c for c in changes if c.get("judges", {}).get("r79") is not None]
    bad79 = [c for c in r79 if not c["judges"]["r79"]["ok"]]
    bad171 = [c for c in changes if "judges" in c and not c["judges"]["r171"]["ok"]]
    margins = [c["judges"]["r79"]["margin_m"] for c in r79 if c["judges"]["r79"]["margin_m"] is not None]
    return {"r79_checked": len(r79), "r79_violations": len(bad79),
            "r79_min_margin_m": min(margins) if margins else None,
            "r171_violations": len(bad171),
            "r171_violated": sorted({v for c in bad171 for v in c["judges"]["r171"]["violated"]})}


def _within(t: np.ndarray, mask: np.ndarray, before_s: float, after_s: float) -> np.ndarray:
    """Per tick k: is ``mask`` true at some tick of [t_k - before_s, t_k + after_s]?"""
    count = np.concatenate(([0], np.cumsum(mask)))
    lo = np.searchsorted(t, t - before_s - 1e-9)
    hi = np.searchsorted(t, t + after_s + 1e-9)
    return count[hi] > count[lo]


def path_threat(series: dict, lane_width_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Per tick, over the vehicles ahead of the ego in its path: the least TTC (s, inf when none closes; 0 for one
    whose rear is beside the ego's front) and the largest deceleration that keeps ``rules.THREAT_TIME_GAP_S``
    behind it (``rules.brake_need_mps2``).  In the path, by ground truth, now or within
    ``rules.THREAT_LOOKAHEAD_S``: a vehicle whose body reaches into a lane the ego's body is in (its own lane, and
    the one it is moving into): a car moving over in front of it, or one over the line, as lc_acc's D43 sees it."""
    t, ego, others = series["t"], series["ego"], series["others"]
    ttc, need = np.full(len(t), np.inf), np.zeros(len(t))
    front = ego["x"] + 0.5 * ego["length"]
    lo = np.floor((ego["y"] - 0.5 * ego["width"]) / lane_width_m) * lane_width_m        # the ego's lanes' span
    hi = (np.floor((ego["y"] + 0.5 * ego["width"]) / lane_width_m) + 1.0) * lane_width_m
    brake_need = np.frompyfunc(rules.brake_need_mps2, 4, 1)
    for o in others.values():
        with np.errstate(invalid="ignore"):
            touching = (o["y"] + 0.5 * o["width"] > lo) & (o["y"] - 0.5 * o["width"] < hi)
            in_path = _within(t, touching, 0.0, rules.THREAT_LOOKAHEAD_S) & (o["x"] > ego["x"])
            gap = np.maximum(o["x"] - 0.5 * o["length"] - front, 0.0)
            closing = ego["vx"] - o["vx"]
            mine = np.flatnonzero(in_path & (closing > 0.0))
        ttc[mine] = np.minimum(ttc[mine], gap[mine] / closing[mine])
        if mine.size:
            got = brake_need(gap[mine], ego["vx"][mine], o["vx"][mine], rules.THREAT_TIME_GAP_S).astype(float)
            need[mine] = np.maximum(need[mine], got)
    return ttc, need


def hard_braking(series: dict, lane_width_m: float) -> dict:
    """The ego's braking beyond ``rules.COMFORT_DECEL_MPS2`` (ground truth ``ax``) at ticks no threat answers
    (``path_threat``: a TTC below ``rules.THREAT_TTC_S``, or the time-gap floor needing more than the comfort
    bound, at the tick or within ``rules.THREAT_LOOKBACK_S`` before it): ``unthreatened_decel_mps2`` the strongest
    such deceleration (None: none), ``t_s`` its first tick, ``unthreatened_s`` the time spent so; over all braking
    beyond the bound, ``hard_s`` the time spent there."""
    out = {"unthreatened_decel_mps2": None, "t_s": None, "unthreatened_s": 0.0, "hard_s": 0.0}
    t = series["t"]
    if len(t) < 2:
        return out
    ax = series["ego"]["ax"]
    hard = ax < -rules.COMFORT_DECEL_MPS2
    if not hard.any():
        return out
    ttc, need = path_threat(series, lane_width_m)
    threat = (ttc < rules.THREAT_TTC_S) | (need > rules.COMFORT_DECEL_MPS2)
    free = hard & ~_within(t, threat, rules.THREAT_LOOKBACK_S, 0.0)
    dt = np.diff(t, append=t[-1])
    out["hard_s"] = float(dt[hard].sum())
    if free.any():
        out["unthreatened_decel_mps2"] = float(-ax[free].min())
        out["t_s"] = float(t[np.flatnonzero(free)[0]])
        out["unthreatened_s"] = float(dt[free].sum())
    return out
