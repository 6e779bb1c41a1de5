"""sweep.png: histograms of the run figures, the failures by kind and the possibility map of thesis Fig. 3.1/3.2
(vehicle b's relative speed and position, each run's outcome)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .stats import kinds_count


def tiv_ttc_curves(v_ego: float, ttc: float = 1.0, tiv: float = 0.5, length_m: float = 4.8):
    """Thesis section 3.2 on the (relative speed, relative position) plane of b: the TTC and TIV limits.
    b behind (x < 0), gap g = -x - L: TTC = g / dv (dv > 0), TIV = g / (v_ego + dv); b ahead, g = x - L:
    TTC = g / -dv (dv < 0), TIV = g / v_ego.  Returns dv and the four boundary positions."""
    dv = np.linspace(-15, 15, 301)
    rear_ttc = np.where(dv > 0, -(length_m + ttc * dv), np.nan)
    rear_tiv = -(length_m + tiv * np.maximum(v_ego + dv, 0.0))
    front_ttc = np.where(dv < 0, length_m + ttc * -dv, np.nan)
    front_tiv = np.full_like(dv, length_m + tiv * v_ego)
    return dv, rear_ttc, rear_tiv, front_ttc, front_tiv


def outcome_of(r: dict) -> str:
    if r["failure"]:
        return "failure"
    if r["lc_completed"]:
        return "changed"
    if r["lc_aborted"]:
        return "aborted"
    return "advised" if r["advised"] else "not advised"


COLOURS = {"changed": "tab:green", "advised": "tab:olive", "not advised": "tab:gray", "aborted": "tab:orange",
           "failure": "tab:red"}


def _say(ax, text: str) -> None:
    """An empty panel says why it is empty (an empty pair of axes reads as a bug)."""
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", fontsize=10, color="0.35")


def hist_bins(v: np.ndarray, n: int = 40) -> dict:
    """``ax.hist``'s bins for ``v``: ``n`` over its range, or one bin a unit wide around a range too small for
    ``n`` finite bins (1,000 runs of one lane-change duration up to rounding: numpy refuses 40 bins there)."""
    lo, hi = float(v.min()), float(v.max())
    if hi - lo > 1e-9 * max(1.0, abs(lo), abs(hi)):
        return {"bins": n}
    return {"bins": 1, "range": (lo - 0.5, hi + 0.5)}


def write_plot(rows: list[dict], out: Path, title: str, search_rows: list[dict] | None = None) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 4, figsize=(20, 8.5))
    panels = (("min_ttc_s", "least TTC to the lead [s] (finite only, capped at 20)", 20.0, 1.0),
              ("min_time_gap_s", "least time gap to the lead [s]", 5.0, 0.5),
              ("min_gap_m", "least bumper gap to the lead [m]", 150.0, None),
              ("max_jerk_mps3", "peak |jerk| [m/s^3]", 30.0, None),
              ("lc_time_s", "lane-change duration (completed) [s]", 15.0, None))
    for ax, (key, label, cap, limit) in zip(axes.flat, panels):
        v = np.array([min(r[key], cap) for r in rows if r[key] is not None and math.isfinite(r[key])])
        if v.size:
            ax.hist(v, **hist_bins(v), color="tab:blue", alpha=0.8)
        else:
            _say(ax, "no run has a value here" if key != "lc_time_s" else "no lane change completed in this family")
        if limit is not None:
            ax.axvline(limit, color="tab:red", ls="--", lw=1, label=f"failure below {limit:g}")
            ax.legend(fontsize=8)
        ax.set_xlabel(label)
        ax.set_ylabel("runs")
    ax = axes.flat[5]
    kinds = kinds_count(rows)
    extra = {"handed time gap": sum(1 for r in rows if r.get("handed_time_gap")),
             "invalid (traffic)": sum(1 for r in rows if r.get("invalid"))}
    names = list(kinds) + list(extra)
    ax.barh(names, [kinds.get(n, extra.get(n)) for n in names],
            color=["tab:red"] * len(kinds) + ["tab:gray"] * len(extra))
    ax.set_xlabel(f"runs of {len(rows)} (red: failures by kind, a run may have several)")
    pts = [r for r in rows if r["b_rel_v_mps"] is not None]
    v_ego = float(np.median([r["p.ego.v_mps"] for r in rows if r.get("p.ego.v_mps") is not None] or [25.0]))
    dv, rttc, rtiv, fttc, ftiv = tiv_ttc_curves(v_ego)
    states = sorted({str(r["first_maneuver_state"]) for r in pts})
    cmap = plt.get_cmap("tab10")
    ax = axes.flat[7]
    for i, st in enumerate(states):
        sel = [r for r in pts if str(r["first_maneuver_state"]) == st]
        ax.scatter([r["b_rel_v_mps"] for r in sel], [r["b_rel_x_m"] for r in sel], s=6, color=cmap(i % 10),
                   label=f"{'none (S8)' if st == 'None' else st} ({len(sel)})", alpha=0.8, linewidths=0)
    ax.set_title("first decision by b's start (Table 3.1 states)", fontsize=10)
    ax.set_xlabel("v_b - v_E at t = 0 [m/s]")
    ax.set_ylabel("x_b - x_E at t = 0 [m]")
    if pts:                     # a family without a vehicle beside the ego (SUMO's traffic) has no map
        ax.legend(fontsize=6, loc="upper left", markerscale=2)
    else:
        for a in (axes.flat[6], axes.flat[7]):
            _say(a, "no scripted vehicle b in this family\n(its traffic is SUMO's): no map, the curves only")
    ax = axes.flat[6]
    for name, colour in COLOURS.items():
        sel = [r for r in pts if outcome_of(r) == name]
        if sel:
            ax.scatter([r["b_rel_v_mps"] for r in sel], [r["b_rel_x_m"] for r in sel], s=6 if name != "failure" else 14,
                       c=colour, label=f"{name} ({len(sel)})", alpha=0.7, linewidths=0)
    if search_rows:
        sel = [r for r in search_rows if r["failure"] and r["b_rel_v_mps"] is not None]
        if sel:
            ax.scatter([r["b_rel_v_mps"] for r in sel], [r["b_rel_x_m"] for r in sel], s=18, marker="x",
                       c="black", label=f"search failures ({len(sel)})")
    for a in (axes.flat[6], axes.flat[7]):
        a.plot(dv, rttc, "k-", lw=1)
        a.plot(dv, rtiv, "k--", lw=1)
        a.plot(dv, fttc, "k-", lw=1)
        a.plot(dv, ftiv, "k--", lw=1)
    ax.plot(dv, rttc, "k-", lw=1, label="TTC = 1 s")
    ax.plot(dv, rtiv, "k--", lw=1, label=f"TIV = 0.5 s (v_E = {v_ego:.0f} m/s)")
    ax.plot(dv, fttc, "k-", lw=1)
    ax.plot(dv, ftiv, "k--", lw=1)
    ax.set_xlabel("v_b - v_E at t = 0 [m/s]")
    ax.set_ylabel("x_b - x_E at t = 0 [m]")
    ax.set_title("possibility map (thesis Fig. 3.1/3.2): outcome by b's start", fontsize=10)
    ax.legend(fontsize=7, loc="upper left", markerscale=2)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out / "sweep.png", dpi=110)
    plt.close(fig)
