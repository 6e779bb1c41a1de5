"""report.png: the figures a reader of the thesis looks for, from a run's bag.

Panels: speeds of ego and lead (Fig. 2.8), ego lateral position (Fig. 2.9), gap
to the lead against the desired gap (Fig. 2.10), longitudinal positions
(Fig. 2.11), ego acceleration and jerk against the comfort limits, and the ACC
state timeline with the driver's indicator; with a planned lane change three more rows
of chapters 4 and 5 (``report_lc``).  The desired gap and the comfort bounds drawn are
the run's own (lc_acc's parameters), not constants.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np


STATE_ORDER = ["CRUISE", "APPROACH", "FOLLOW", "LANE_CHANGE"]


def judged_line(m: dict) -> str:
    """The judges' verdict on the run's lane changes (lc_record.judges) and on its hard braking, one line for the
    report's title."""
    changes = m.get("lane_changes") or []
    parts = [] if changes else ["no lane change"]
    for c in changes:
        j = c.get("judges", {})
        r79, r171 = j.get("r79"), j.get("r171", {})
        if r79 is None:
            w = "R79 n/a (the line not reached)"
        elif r79.get("rear_id") is None:
            w = "R79 ok (nobody behind)"
        else:
            w = (f"R79 {'ok' if r79['ok'] else 'VIOLATED'}: vehicle {r79['rear_id']} {r79['gap_m']:.1f} m behind, "
                 f"S_rear {r79['s_rear_m']:.1f} m")
        bad = r171.get("violated") or []
        w += "; R171 " + ("ok" if not bad else "VIOLATED: " + ", ".join(bad))
        parts.append(f"change at {c['start_s']:.1f} s: {w}")
    b = m.get("braking") or {}
    if b.get("unthreatened_decel_mps2") is not None:
        parts.append(f"braking {b['unthreatened_decel_mps2']:.1f} m/s^2 from {b['t_s']:.1f} s with no threat in the "
                     f"path (ISO 15622: 3.5)")
    return "Judged on ground truth: " + " | ".join(parts)


def write_report(s: dict, png: Path, sc, summary: dict, time_gap_s: float = 1.5,
                 accel_bounds_mps2: tuple[float, float] = (2.0, -3.5)) -> None:
    """Draw the run's series (``summary.load_series``) into ``png``."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from . import report_lc

    t, ego = s["t"], s["ego"]
    rows = 6 if s.get("plans") else 3
    fig = plt.figure(figsize=(15, 3.7 * rows))
    h_in = 3.7 * rows
    # fixed margins in inches (tight_layout measured every label's box: a second of the run's end for the same page)
    grid = fig.add_gridspec(rows, 2, left=0.75 / 15, right=1 - 0.3 / 15, bottom=0.55 / h_in,
                            top=1 - 1.25 / h_in, hspace=0.36, wspace=0.3)
    axes = np.empty((3, 2), dtype=object)
    for r in range(3):
        for c in range(2):
            axes[r, c] = fig.add_subplot(grid[r, c], sharex=axes[0, 0] if (r or c) else None)
    fig.suptitle(f"{sc.name} ({summary.get('profile', sc.profile)} profile): {summary['headline']}\n"
                 f"{judged_line(summary.get('metrics', {}))}", fontsize=13, y=1 - 0.2 / h_in, va="top")

    ax = axes[0, 0]
    ax.plot(t, ego["vx"], label="ego", lw=2)
    ax.plot(t, s["v_lead"], label="lead (nearest ahead, ego lane)", lw=1.5)
    drv = np.array([(d[0], d[2]) for d in s["driver"]]) if s["driver"] else np.zeros((0, 2))
    if len(drv):
        ax.plot(drv[:, 0], drv[:, 1], "k--", lw=1, label="set speed")
    ax.set_ylabel("speed [m/s]")
    ax.set_title("Longitudinal velocity (cf. Fig. 2.8)")
    ax.legend(loc="lower right")

    ax = axes[0, 1]
    ax.plot(t, ego["y"], lw=2, label="ego y")
    for k in range(sc.lanes):
        ax.axhline((k + 0.5) * sc.lane_width_m, color="grey", ls=":", lw=1)
    for k in range(sc.lanes + 1):
        ax.axhline(k * sc.lane_width_m, color="k", lw=0.8)
    ax.set_ylabel("lateral position y [m]")
    ax.set_title("Ego lateral position (cf. Fig. 2.9); dotted: lane centres")

    ax = axes[1, 0]
    ax.plot(t, s["gap"], lw=2, label="bumper gap to lead")
    ax.plot(t, time_gap_s * ego["vx"], "k--", lw=1, label=f"desired gap h*v (h = {time_gap_s} s)")
    ax.plot(t, 3.0 * ego["vx"], ":", color="grey", lw=1, label="d_max = 3 s * v")
    ax.set_ylabel("gap [m]")
    ax.set_title("Inter-vehicle distance (cf. Fig. 2.10)")
    ax.legend(loc="upper right")

    ax = axes[1, 1]
    if len(s["others"]) <= 8:
        ax.plot(t, ego["x"], lw=2, label="ego")
        for vid, o in s["others"].items():
            ax.plot(t, o["x"], lw=1, label=f"vehicle {vid} (lane {int(np.nanmax(o['lane']))})")
        ax.set_ylabel("x [m]")
        ax.set_title("Longitudinal positions (cf. Fig. 2.11)")
        ax.legend(loc="upper left", fontsize=8)
    else:
        # dense (SUMO) traffic: everyone within 150 m of the ego, relative to it, coloured by the lane it is in,
        # so a lane change (a cut-in, a merge) shows as a change of colour
        lanes = sorted({int(v) for o in s["others"].values() for v in np.unique(o["lane"][np.isfinite(o["lane"])])})
        colours = {ln: f"C{i % 10}" for i, ln in enumerate(lanes)}
        for o in s["others"].values():
            rel = o["x"] - ego["x"]
            near = np.abs(rel) < 150.0
            for ln in lanes:
                m = near & (o["lane"] == ln)
                if m.any():
                    ax.scatter(t[m], rel[m], s=0.5, color=colours[ln])
        for ln in lanes:
            ax.scatter([], [], s=10, color=colours[ln], label=f"lane {ln}" + (" (off the road)" if ln < 0 else ""))
        ax.plot(t, np.zeros_like(t), color="k", lw=2, label="ego")
        ax.set_ylim(-150, 150)
        ax.set_ylabel("x - x_ego [m]")
        ax.set_title(f"Traffic within 150 m of the ego ({len(s['others'])} vehicles), colour = lane")
        ax.legend(loc="upper left", fontsize=7, ncol=2)

    ax = axes[2, 0]
    ax.plot(t, ego["ax"], lw=1.5, label="ego acceleration")
    dt = np.diff(t)
    ax.plot(t[1:], np.diff(ego["ax"]) / np.where(dt > 0, dt, np.nan), lw=0.8, alpha=0.7, label="jerk [m/s^3]")
    for lim in accel_bounds_mps2:
        ax.axhline(lim, color="r", ls="--", lw=0.8)
    ax.set_ylabel("[m/s^2], [m/s^3]")
    ax.set_xlabel("time [s]")
    ax.set_title("Acceleration and jerk (dashed: ISO 15622 comfort bounds)")
    ax.legend(loc="lower right")

    ax = axes[2, 1]
    if s["states"]:
        st_t = np.array([x[0] for x in s["states"]])
        st_v = np.array([STATE_ORDER.index(x[1]) if x[1] in STATE_ORDER else -1 for x in s["states"]])
        ax.step(st_t, st_v, where="post", lw=2, label="ACC state")
    if len(drv):
        ind = np.array([(d[0], d[3] - d[4]) for d in s["driver"]])
        ax.step(ind[:, 0], ind[:, 1] * 0.4 - 0.8, where="post", color="orange", lw=1.2,
                label="indicator (up: left, down: right)")
    ax.set_yticks(range(len(STATE_ORDER)))
    ax.set_yticklabels(STATE_ORDER)
    ax.set_ylim(-1.4, len(STATE_ORDER) - 0.5)
    ax.set_xlabel("time [s]")
    ax.set_title("ACC state machine (Fig. 2.6) and driver indicator")
    ax.legend(loc="upper left", fontsize=8)

    if rows > 3:
        lc_axes = np.array([[fig.add_subplot(grid[r, c]) for c in range(2)] for r in range(3, 6)])
        report_lc.draw(lc_axes, s, summary, sc)
    for a in fig.axes:
        a.grid(True, alpha=0.3)
    fig.savefig(png, dpi=90)
    plt.close(fig)
