"""report.png, lane-change rows: the figures of thesis chapters 4 and 5 for the first change
the driver began with a plan (request phase ``start``).

* planned path and the traffic around it, in the road frame (cf. Fig. 4.8 / 4.14);
* reference vs driver vs controlled trajectory (cf. Fig. 5.1 / 5.2): the plan's y -> x,
  the path the driver's steering would have given at the start speed (no speed control),
  the path driven, and lc_mpc's look-up reference points;
* x and y velocity and acceleration of the plan against the ego (cf. Fig. 4.10 / 4.11,
  4.16 / 4.17);
* bumper gap to every neighbour of the change (cf. Fig. 4.12 / 4.18);
* lc_maneuver's decisions and advice with lc_acc's states as one timeline.
"""
from __future__ import annotations

import numpy as np

MANEUVER_ORDER = ["S8_CRUISE", "S2_WAIT", "S1_NORMAL_LC", "S3_ACCEL_LEAD_B", "S4_ACCEL_FOLLOW_B",
                  "S5_ACCEL_LEAD_B_VDES", "S6_DECEL_FOLLOW_B", "S7_ACCEL_LEAD_B_DSTAR"]
ADVICE_COLOURS = {"OK": "tab:green", "WARN": "tab:orange", "ERROR": "tab:red"}


def change_window(s: dict, summary: dict) -> tuple[float, float, dict] | None:
    """(start, end, plan) of the first planned change; end = lc_acc's E14 (or the run's end)."""
    if not s["plans"]:
        return None
    t0 = min(s["plans"])
    changes = summary.get("metrics", {}).get("lane_changes") or []
    end = next((c["end_s"] for c in changes if abs(c["start_s"] - t0) < 0.06 and c["end_s"] is not None), None)
    return t0, (end if end is not None else float(s["t"][-1])), s["plans"][t0]


def draw(axes, s: dict, summary: dict, sc) -> None:
    """Fill the 3 x 2 ``axes`` (rows 4-6 of report.png)."""
    win = change_window(s, summary)
    if win is None:
        for a in axes.flat:
            a.set_visible(False)
        return
    t0, t1, plan = win
    t, ego = s["t"], s["ego"]
    sel = (t >= t0 - 1.0) & (t <= t1 + 1.0)
    k0 = int(np.argmin(np.abs(t - t0)))
    x0 = float(plan["x"][0])
    tp = t0 + plan["t"]

    ax = axes[0, 0]
    ax.plot(plan["x"] - x0, plan["y"], "k--", lw=2, label="planned path")
    ax.plot(ego["x"][sel] - x0, ego["y"][sel], lw=2, label="ego, driven")
    for vid, o in s["others"].items():
        ok = sel & np.isfinite(o["x"])
        if ok.any() and np.nanmin(np.abs(o["x"][ok] - ego["x"][ok])) < 150.0:
            ax.plot(o["x"][ok] - x0, o["y"][ok], lw=1, label=f"vehicle {vid}")
            ax.plot(o["x"][k0] - x0, o["y"][k0], "o", ms=5, color=ax.lines[-1].get_color())
    for k in range(sc.lanes + 1):
        ax.axhline(k * sc.lane_width_m, color="k", lw=0.6)
    ax.set_xlabel(f"x - {x0:.0f} m [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"Planned path and traffic, change at t = {t0:.2f} s (dots: at the start; cf. Fig. 4.8/4.14)")
    ax.legend(loc="lower right", fontsize=8)

    ax = axes[0, 1]
    during = (t >= t0) & (t <= t1)
    ax.plot(plan["x"] - x0, plan["y"], "k--", lw=2, label="reference (plan: y -> x, section 5.2)")
    v0 = float(ego["vx"][k0])
    ax.plot(ego["x"][k0] - x0 + v0 * (t[during] - t[k0]), ego["y"][during], lw=1.5,
            label=f"driver's steering at the start speed ({v0:.1f} m/s)")
    ax.plot(ego["x"][during] - x0, ego["y"][during], lw=2, label="controlled (driven)")
    if s["mpc_ref"]:
        r = np.array([m for m in s["mpc_ref"] if t0 <= m[0] <= t1])
        if len(r):
            ax.plot(r[:, 1] - x0, r[:, 2], ".", ms=3, color="tab:red", label="lc_mpc's look-up reference")
    ax.set_xlabel(f"x - {x0:.0f} m [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("Reference vs driver vs controlled trajectory (cf. Fig. 5.1/5.2)")
    ax.legend(loc="lower right", fontsize=8)

    a_lat = np.gradient(ego["vy"], t)
    ax = axes[1, 0]
    ax.plot(tp, plan["vx"], "k--", lw=1.5, label="plan vx")
    ax.plot(t[sel], ego["vx"][sel], lw=2, label="ego vx")
    ax2 = ax.twinx()
    ax2.plot(tp, plan["vy"], "--", color="tab:purple", lw=1.2, label="plan vy")
    ax2.plot(t[sel], ego["vy"][sel], color="tab:purple", lw=1.5, label="ego vy")
    ax2.set_ylabel("vy [m/s]", color="tab:purple")
    ax.set_ylabel("vx [m/s]")
    ax.set_title("Velocities: plan vs ego (cf. Fig. 4.10/4.16)")
    ax.legend(loc="upper left", fontsize=8)
    ax2.legend(loc="upper right", fontsize=8)

    ax = axes[1, 1]
    ax.plot(tp, plan["ax"], "k--", lw=1.5, label="plan ax")
    ax.plot(t[sel], ego["ax"][sel], lw=2, label="ego ax")
    ax.plot(tp, plan["ay"], "--", color="tab:purple", lw=1.2, label="plan ay")
    ax.plot(t[sel], a_lat[sel], color="tab:purple", lw=1.5, label="ego ay")
    ax.set_ylabel("[m/s^2]")
    ax.set_title("Accelerations: plan vs ego (cf. Fig. 4.11/4.17)")
    ax.legend(loc="upper right", fontsize=8)

    ax = axes[2, 0]
    for vid, o in s["others"].items():
        ok = sel & np.isfinite(o["x"])
        if not ok.any() or np.nanmin(np.abs(o["x"][ok] - ego["x"][ok])) > 150.0:
            continue
        dx = o["x"][ok] - ego["x"][ok]
        gap = np.abs(dx) - 0.5 * (o["length"][ok] + ego["length"][ok])
        ax.plot(t[ok], np.sign(dx) * gap, lw=1.5, label=f"vehicle {vid} (+ ahead, - behind)")
    ax.axhline(0.0, color="k", lw=0.6)
    ax.axvspan(t0, t1, color="grey", alpha=0.15, label="lane change (E4 - E14)")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("bumper gap [m]")
    ax.set_title("Relative distance to the neighbours (cf. Fig. 4.12/4.18)")
    ax.legend(loc="best", fontsize=8)

    ax = axes[2, 1]
    if s["maneuver"]:
        mt = np.array([m[0] for m in s["maneuver"]])
        mv = np.array([MANEUVER_ORDER.index(m[1]) if m[1] in MANEUVER_ORDER else -1 for m in s["maneuver"]])
        ax.step(mt, mv, where="post", lw=2, color="tab:blue", label="lc_maneuver state")
    for lvl, col in ADVICE_COLOURS.items():
        at = [a[0] for a in s["advice"] if a[1] == lvl]
        if at:
            ax.plot(at, np.full(len(at), -1.0), "|", ms=10, color=col, label=f"advice {lvl}")
    ax.axvspan(t0, t1, color="grey", alpha=0.15)
    ax.set_yticks(range(-1, len(MANEUVER_ORDER)))
    ax.set_yticklabels(["advice"] + MANEUVER_ORDER, fontsize=8)
    ax.set_xlabel("time [s]")
    ax.set_title("Maneuver decisions (Table 3.1) and advice to the driver")
    ax.legend(loc="upper left", fontsize=8)
