"""python -m lc_planner.explain: plan one lane change and explain it (JSON, optional a6-t plot).

The ego starts in lane 0 at x = 0 and changes to lane 1 (lane k is centred at
(k + 0.5) * lane width); the obstacle's x is relative to the ego's centre at t = 0.
Without --T/--d the optimal T*, d* of thesis eq. 4.1.36-4.1.37 for v0 under --a-max are
used.  Prints one JSON object: T, d, a6_admissible (list of [lo, hi]), a6 (the chosen
value, null when no a6 is admissible), min_clearance_m, peak_accel_mps2 and more.
Exit 0 on a plan (also when none is possible), 2 on bad input.
"""
from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

from lc_common.road import lane_centre

from . import optimal
from .obstacle import Obstacle, PlannerError, Request, clearance, dynamic_interval, plan, trajectory
from .polynomials import k_terms

G = 9.81


def parse(argv):
    ap = argparse.ArgumentParser(prog="python -m lc_planner.explain", description=__doc__.split("\n\n")[0],
                                 epilog=__doc__.split("\n\n", 1)[1], formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--v0", type=float, required=True, help="ego speed at the start [m/s]")
    ap.add_argument("--vf", type=float, help="ego speed at the end [m/s] (default v0)")
    ap.add_argument("--T", type=float, help="lane-change duration [s] (default: optimal T*)")
    ap.add_argument("--d", type=float, help="longitudinal distance of the lane change [m] (default: optimal d*)")
    ap.add_argument("--lane-width", type=float, default=3.7, help="lane width w [m] (default 3.7)")
    ap.add_argument("--length", type=float, default=4.8, help="length of both vehicles [m] (default 4.8)")
    ap.add_argument("--width", type=float, default=1.8, help="width of both vehicles [m] (default 1.8)")
    ap.add_argument("--a-max", type=float, default=0.2 * G,
                    help="acceleration bound of the optimal T*, d* (eq. 4.1.34) [m/s^2] (default 0.2 g)")
    ap.add_argument("--a-acc", type=float, default=0.3 * G, help="max longitudinal acceleration [m/s^2] (default 0.3 g)")
    ap.add_argument("--a-dec", type=float, default=-0.3 * G, help="max longitudinal deceleration, negative [m/s^2] (default -0.3 g)")
    ap.add_argument("--no-dynamic-bounds", action="store_true",
                    help="ignore --a-acc/--a-dec (as the thesis's first obstacle simulation does)")
    ap.add_argument("--obstacle-x", type=float, help="obstacle centre x at t = 0, relative to the ego's centre [m]")
    ap.add_argument("--obstacle-v", type=float, help="obstacle speed [m/s] (constant)")
    ap.add_argument("--obstacle-lane", type=int, default=1, help="obstacle lane (default 1, the target lane)")
    ap.add_argument("--margin", type=float, default=0.2, help="added to each circle radius [m] (default 0.2)")
    ap.add_argument("--plot", metavar="FILE.png", help="draw the a6-t map (thesis Fig. 4.7 / 4.13)")
    return ap.parse_args(argv)


def explain(a) -> dict:
    nums = {k: v for k, v in vars(a).items() if isinstance(v, float)}
    for k, v in nums.items():
        if not math.isfinite(v):
            raise PlannerError(f"--{k.replace('_', '-')} must be finite, got {v}")
    if (a.obstacle_x is None) != (a.obstacle_v is None):
        raise PlannerError("--obstacle-x and --obstacle-v go together")
    if a.v0 <= 0 or a.lane_width <= 0 or a.a_max <= 0:
        raise PlannerError("--v0, --lane-width and --a-max must be > 0")
    vf = a.v0 if a.vf is None else a.vf
    T_opt, d_opt = optimal.optimal(a.v0, a.lane_width, a.a_max)
    T = T_opt if a.T is None else a.T
    d = d_opt if a.d is None else a.d
    big = 1e9
    req = Request(a.v0, vf, T, d, a.lane_width, y0_m=0.5 * a.lane_width, length_m=a.length, width_m=a.width,
                  a_acc_mps2=big if a.no_dynamic_bounds else a.a_acc, a_dec_mps2=-big if a.no_dynamic_bounds else a.a_dec,
                  margin_m=a.margin)
    obs = None
    if a.obstacle_x is not None:
        obs = Obstacle(a.obstacle_x, a.obstacle_v, lane_centre(a.obstacle_lane, a.lane_width),
                       length_m=a.length, width_m=a.width)
    p = plan(req, obs)
    out = {"T": T, "d": d, "v0": a.v0, "vf": vf, "optimal_T": T_opt, "optimal_d": d_opt,
           "a6_admissible": [[float(lo), float(hi)] for lo, hi in p.admissible], "a6": p.a6,
           "dynamic_interval": [float(x) for x in p.dynamic] if p.dynamic else None,
           "reason": p.reason or None, "min_clearance_m": None, "peak_accel_mps2": None,
           "peak_lateral_accel_mps2": None, "min_speed_mps": None}
    if p.a6 is not None:
        tr = trajectory(req, p.a6)
        out.update(peak_accel_mps2=tr.peak_accel_mps2, peak_lateral_accel_mps2=tr.peak_lateral_accel_mps2,
                   min_speed_mps=float(tr.x[1].min()))
        if obs is not None:
            gap_end = obs.x(np.array([T]))[0] - tr.x[0][-1]
            out.update(min_clearance_m=float(clearance(req, obs, tr).min()), final_centre_gap_m=float(gap_end))
    if a.plot:
        draw(a.plot, req, obs, p)
    return out


def draw(png: str, req: Request, obs, p) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t = p.t
    k1, k2 = k_terms(req.v0_mps, req.vf_mps, req.T_s, req.d_m, t, order=2)
    fig, ax = plt.subplots(figsize=(9, 5.5))
    if p.forbidden is not None:
        f = p.forbidden
        ok = np.isfinite(f[:, 0]) & np.isfinite(f[:, 1])
        ax.fill_between(t[ok], f[ok, 0], f[ok, 1], color="tab:red", alpha=0.35, label="collision (eq. 4.2.30 roots)")
        ax.plot(t[ok], f[ok, 0], color="tab:red", lw=1)
        ax.plot(t[ok], f[ok, 1], color="tab:red", lw=1)
    # per-sample dynamic bounds (eq. 4.2.36), sign-aware
    lo_t = np.full(len(t), np.nan)
    hi_t = np.full(len(t), np.nan)
    for i in range(len(t)):
        lo_t[i], hi_t[i] = dynamic_interval(req, k1[2][i:i + 1], k2[2][i:i + 1])
    if req.a_acc_mps2 < 1e8:
        ax.plot(t, lo_t, "b--", lw=1, label="acceleration bounds (eq. 4.2.36)")
        ax.plot(t, hi_t, "b--", lw=1)
    for lo, hi in p.admissible:
        ax.axhspan(max(lo, -1e3), min(hi, 1e3), color="tab:green", alpha=0.12)
    if p.a6 is not None:
        ax.axhline(p.a6, color="k", lw=1.5, label=f"chosen a6 = {p.a6:.4g} (min jerk)")
    centre = p.a6 if p.a6 is not None else 0.0
    span = 0.5
    if p.forbidden is not None and np.isfinite(p.forbidden).any():
        mid = p.forbidden[len(t) // 2]
        if np.all(np.isfinite(mid)):
            span = max(span, 1.5 * abs(mid[1] - mid[0]))
    ax.set_ylim(centre - span, centre + span)
    ax.set_xlim(0.0, req.T_s)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("a6 [m/s^6]")
    title = f"a6-t map: v0 {req.v0_mps:g} -> vf {req.vf_mps:g} m/s, T {req.T_s:.3f} s, d {req.d_m:.1f} m"
    if obs is not None:
        title += f"; obstacle x0 {obs.x_m:g} m at {obs.v_mps:g} m/s"
    ax.set_title(title + ("" if p.a6 is not None else "\nno admissible a6: " + p.reason), fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=90)
    plt.close(fig)


def main(argv=None) -> int:
    a = parse(argv)
    try:
        out = explain(a)
    except (PlannerError, ValueError) as exc:
        print(f"lc_planner.explain: {exc}", file=sys.stderr)
        return 2
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
