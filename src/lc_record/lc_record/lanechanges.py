"""Per-lane-change metrics for summary.json, from the bag's ground truth.

A change runs from lc_acc's E4 to its E14 (the MPC's hand-back, D32).  For each: its
times, lanes, the minimum bumper gap, TTC and time gap to every vehicle of the lane it
left or entered, over the ticks when the ego's body covers that vehicle's lane (the
follower's speed in the time gap, as TIV in section 3.2), the
ego's peak longitudinal and lateral acceleration and jerk, and lc_mpc's account of
how it tracked the plan (error at the lateral end and at the hand-back), and the judges' figures (UN R79's rear
gap at the marking crossing, R171's bounds: lc_record.judges).
"""
from __future__ import annotations

import numpy as np

from .judges import judge_change, lateral_signals

NEIGHBOUR_RANGE_M = 150.0   # vehicles further than this along the road all through the change are not neighbours


def intervals(transitions: list[dict], t_end: float) -> list[tuple[float, float | None]]:
    """(start, end) of each LANE_CHANGE of lc_acc's transitions; end None if the run ended first."""
    out, start = [], None
    for tr in transitions or []:
        if tr["state"] == "LANE_CHANGE":
            start = tr["t_s"]
        elif start is not None:
            out.append((start, tr["t_s"]))
            start = None
    if start is not None:
        out.append((start, None))
    return out


def _peak(a: np.ndarray) -> float | None:
    a = a[np.isfinite(a)]
    return float(np.abs(a).max()) if a.size else None


def _min(a) -> float | None:
    a = np.asarray(a, dtype=float)
    a = a[np.isfinite(a)]
    return float(a.min()) if a.size else None


def neighbour_metrics(ego, others: dict, sel: np.ndarray, lanes: set[int], lane_width_m: float) -> dict:
    """Min gap / TTC / time gap to each vehicle of ``lanes`` during the ticks ``sel``, counted
    where the ego's body (y +- width/2) covers the vehicle's lane."""
    out = {}
    lo = np.floor((ego["y"][sel] - 0.5 * ego["width"][sel]) / lane_width_m)
    hi = np.floor((ego["y"][sel] + 0.5 * ego["width"][sel]) / lane_width_m)
    for vid, o in others.items():
        lane = o["lane"][sel]
        in_lanes = np.isin(lane, list(lanes)) & (lane >= lo) & (lane <= hi) & np.isfinite(o["x"][sel])
        if not in_lanes.any():
            continue
        dx = o["x"][sel] - ego["x"][sel]
        if np.nanmin(np.abs(dx)) > NEIGHBOUR_RANGE_M:
            continue
        gap = np.abs(dx) - 0.5 * (o["length"][sel] + ego["length"][sel])
        ahead = dx > 0
        v_f = np.where(ahead, ego["vx"][sel], o["vx"][sel])        # the follower's speed
        closing = np.where(ahead, ego["vx"][sel] - o["vx"][sel], o["vx"][sel] - ego["vx"][sel])
        with np.errstate(divide="ignore", invalid="ignore"):
            ttc = np.where(closing > 1e-6, gap / closing, np.inf)
            tgap = np.where(v_f > 0.5, gap / v_f, np.inf)
        out[str(vid)] = {"position_at_start": "ahead" if ahead[0] else "behind",
                         "min_gap_m": _min(gap[in_lanes]), "min_ttc_s": _min(ttc[in_lanes]),
                         "min_time_gap_s": _min(tgap[in_lanes])}
    return out


def lane_change_metrics(series: dict, transitions: list[dict], mpc_changes: list[dict] | None,
                        lane_width_m: float) -> list[dict]:
    t, ego = series["t"], series["ego"]
    if len(t) < 3:
        return []
    vy = ego["vy"]
    a_lat = np.gradient(vy, t)
    j_lat = np.gradient(a_lat, t)
    j_lon = np.gradient(ego["ax"], t)
    a_lat_f, j_lat_f = lateral_signals(series)
    out = []
    for start, end in intervals(transitions, float(t[-1])):
        stop = end if end is not None else float(t[-1])
        sel = (t >= start - 1e-9) & (t <= stop + 1e-9)
        if sel.sum() < 2:
            continue
        k0, k1 = np.flatnonzero(sel)[[0, -1]]
        lanes = {int(ego["lane"][k0]), int(ego["lane"][k1])}
        rec = {"start_s": start, "end_s": end, "duration_s": None if end is None else end - start,
               "from_lane": int(ego["lane"][k0]), "to_lane": int(ego["lane"][k1]),
               "peak_accel_mps2": _peak(ego["ax"][sel]), "peak_lat_accel_mps2": _peak(a_lat[sel]),
               "peak_jerk_mps3": _peak(j_lon[sel]), "peak_lat_jerk_mps3": _peak(j_lat[sel]),
               "neighbours": neighbour_metrics(ego, series["others"], sel, lanes, lane_width_m)}
        nb = rec["neighbours"].values()
        rec["min_ttc_s"] = _min([n["min_ttc_s"] for n in nb if n["min_ttc_s"] is not None])
        rec["min_time_gap_s"] = _min([n["min_time_gap_s"] for n in nb if n["min_time_gap_s"] is not None])
        mpc = next((c for c in mpc_changes or [] if abs(c.get("start_s", -1e9) - start) < 0.06), None)
        if mpc is not None:
            rec["mpc"] = {k: mpc.get(k) for k in ("tracked", "how", "lateral_end_s", "release_s",
                                                  "error_at_lateral_end_m", "final_error_m", "final_speed_mps",
                                                  "v_ref_mps", "reason") if k in mpc}
        rec["judges"] = judge_change(series, rec, lane_width_m, a_lat_f, j_lat_f)
        out.append(rec)
    return out
