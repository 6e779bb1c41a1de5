"""After a run: time series from the bag, summary.json, and the scenario's expectations."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from lc_common import contract as c

from .bag import read_bag
from .judges import hard_braking, totals
from .rss import judge_run
from .lanechanges import lane_change_metrics

SERIES_TOPICS = {t.name for t in (c.TRUTH, c.ACC_STATE, c.CONTROL_CMD, c.DRIVER, c.PERCEPTION, c.MANEUVER_STATE,
                                  c.ADVICE, c.REQUEST, c.TRAJECTORY, c.MPC_REFERENCE)}


def plan_arrays(tr: c.Trajectory) -> dict:
    """A /planner/trajectory as arrays: t, x, y [m], vx, vy [m/s], ax, ay [m/s^2]."""
    return {k: getattr(tr, k) for k in ("t", "x", "y", "vx", "vy", "ax", "ay")}


def _sample(msg, decode):
    """A message's sample, or the headless engine's in-process sample (contract.Passed)."""
    if isinstance(msg, c.Passed):
        if isinstance(msg.value, c.Refused):
            raise msg.value
        return msg.value
    return decode(msg)


def load_series(bag_dir: Path) -> dict:
    """Ego and traffic states per tick, ACC states, commands and driver inputs from a bag (decoded by the
    contract; a recorded message the contract refuses is left out)."""
    return series_of(read_bag(str(bag_dir), SERIES_TOPICS))


def series_of(messages) -> dict:
    """The series of ``load_series`` from (topic, log time [ns], message) triples (a bag's, or the headless
    engine's, which keeps them in memory)."""
    truth_t, rows, states, cmds, driver, track_a, mstates = [], [], [], [], [], {}, []
    advice, mpc_ref, starts, trajs = [], [], set(), {}
    for topic, t_log, msg in messages:
        try:
            if topic == c.TRUTH.name:
                truth = _sample(msg, c.decode_truth)
                truth_t.append(truth.t_ns * 1e-9)
                rows.append(truth.objects)
            elif topic in (c.ACC_STATE.name, c.MANEUVER_STATE.name):
                (states if topic == c.ACC_STATE.name else mstates).append((t_log * 1e-9, msg.data))
            elif topic == c.ADVICE.name:
                a = _sample(msg, c.decode_advice)
                advice.append((a.t_ns * 1e-9, a.level.name, c.SIDES.get(a.side, "")))
            elif topic == c.REQUEST.name:
                r = _sample(msg, c.decode_request)
                if r.phase is c.Phase.START:
                    starts.add(r.t_ns)
            elif topic == c.TRAJECTORY.name:
                tr = _sample(msg, c.decode_trajectory)
                if len(tr):
                    trajs[tr.t_ns] = tr
            elif topic == c.MPC_REFERENCE.name:
                r = c.decode_reference(msg)
                mpc_ref.append((r.t_ns * 1e-9, r.x_ref_m, r.y_m, r.tau_s))
            elif topic == c.CONTROL_CMD.name:
                cmd = _sample(msg, c.decode_command)
                cmds.append((cmd.t_ns * 1e-9, cmd.force_n))
            elif topic == c.PERCEPTION.name:
                o = _sample(msg, c.decode_perception)
                a = o.objects[o.objects["role"] == c.Role.A]
                if a.size:
                    track_a[o.t_ns] = (int(a["id"][0]), float(a["x"][0]), float(a["vx"][0]))
            elif topic == c.DRIVER.name:
                d = _sample(msg, c.decode_driver)
                driver.append((d.t_ns * 1e-9, d.steer_wheel_rad, d.set_speed_mps, int(d.left), int(d.right)))
        except c.Refused:
            continue
    order = np.argsort(truth_t, kind="stable")
    t = np.asarray(truth_t)[order]
    rows = [rows[i] for i in order]
    ego = np.array([r[r["id"] == 0][0] for r in rows]) if rows else np.zeros(0)
    ids = sorted({int(i) for r in rows for i in r["id"] if i != 0})
    others = {}
    for vid in ids:
        sel = [r[r["id"] == vid] for r in rows]
        others[vid] = {k: np.array([s[k][0] if len(s) else np.nan for s in sel])
                       for k in ("x", "y", "vx", "vy", "ax", "lane", "length", "width")}
    # true bumper gap to the lead (nearest ahead in the ego's lane) and the lead's speed
    gap = np.full(len(t), np.nan)
    v_lead = np.full(len(t), np.nan)
    lead_id = np.full(len(t), -1)
    for k, r in enumerate(rows):
        e = r[r["id"] == 0][0]
        o = r[(r["id"] != 0) & (r["lane"] == e["lane"])]
        g = (o["x"] - 0.5 * o["length"]) - (e["x"] + 0.5 * e["length"])
        ahead = o["x"] > e["x"]
        if ahead.any():
            j = np.flatnonzero(ahead)[np.argmin(g[ahead])]
            gap[k], v_lead[k], lead_id[k] = g[j], o["vx"][j], o["id"][j]
    # vehicle a as tracked by lc_perception, on the ground-truth ticks (nan where none)
    ta = np.full((len(t), 3), np.nan)
    for k, tt in enumerate(t):
        got = track_a.get(int(round(tt * 1e9)))
        if got is not None:
            ta[k] = got
    return {"t": t, "ego": ego, "others": others, "gap": gap, "v_lead": v_lead, "lead_id": lead_id,
            "track_a": ta,
            # stable sorts on time only: messages of one tick keep their recorded order
            "states": sorted(states, key=lambda x: x[0]), "maneuver": sorted(mstates, key=lambda x: x[0]), "cmds": sorted(cmds, key=lambda x: x[0]),
            "driver": sorted(driver, key=lambda x: x[0]),
            "advice": sorted(advice, key=lambda x: x[0]), "mpc_ref": sorted(mpc_ref),
            # the plan of every change the driver began (request phase start), by its start time
            "plans": {k * 1e-9: plan_arrays(trajs[k]) for k in sorted(starts) if k in trajs}}


def collapse(seq):
    out = []
    for s in seq:
        if not out or out[-1] != s:
            out.append(s)
    return out


def metrics(s: dict) -> dict:
    t, ego = s["t"], s["ego"]
    if len(t) < 3:
        return {}
    ax = ego["ax"]
    dt = np.diff(t)
    jerk = np.diff(ax) / np.where(dt > 0, dt, np.nan)
    closing = ego["vx"] - s["v_lead"]
    with np.errstate(divide="ignore", invalid="ignore"):
        ttc = np.where(closing > 1e-6, s["gap"] / closing, np.inf)
        tgap = np.where(ego["vx"] > 0.5, s["gap"] / ego["vx"], np.inf)

    def _min(a):
        a = a[np.isfinite(a)]
        return float(a.min()) if a.size else None

    # tracking of vehicle a: speed error against the true lead, and track losses
    ta, same = s["track_a"], s["lead_id"] >= 0
    err = ta[:, 2] - s["v_lead"]
    have = same & np.isfinite(err)
    tracking = {}
    if have.any():
        lead_ids = s["lead_id"]
        switches = 0
        for k in range(1, len(t)):
            if have[k] and have[k - 1] and lead_ids[k] == lead_ids[k - 1] and ta[k, 0] != ta[k - 1, 0]:
                switches += 1
        tracking = {"lead_speed_rms_error_mps": float(np.sqrt(np.mean(err[have] ** 2))),
                    "lead_track_coverage": float(have.sum() / max(1, same.sum())),
                    "lead_track_switches": switches}
    return {"tracking": tracking, "max_speed_mps": float(ego["vx"].max()), "max_accel_mps2": float(ax.max()),
            "min_accel_mps2": float(ax.min()), "max_jerk_mps3": float(np.nanmax(np.abs(jerk))),
            "min_gap_m": _min(s["gap"]), "min_ttc_s": _min(ttc), "min_time_gap_s": _min(tgap),
            "final_lane": int(ego["lane"][-1]), "final_speed_mps": float(ego["vx"][-1]),
            "acc_states": collapse([st for _, st in s["states"]]),
            "maneuver_states": collapse([st for _, st in s["maneuver"]]),
            "first_maneuver_state": next((st for _, st in s["maneuver"] if st != "S8_CRUISE"), None)}


def check_expectations(expect: dict, m: dict, collision) -> dict:
    """Each expectation of the scenario: expected, actual, ok."""
    res = {}
    for key, want in expect.items():
        if key == "no_collision":
            got, ok = collision, (collision is None) == bool(want)
        elif key == "acc_states":
            got = m.get("acc_states")
            ok = got == list(want)
        elif key in ("max_speed_mps", "max_accel_mps2", "max_jerk_mps3"):
            got = m.get(key)
            ok = got is not None and got <= want
        elif key == "min_ttc_s":
            # None: the ego never closed on a lead, so the TTC stayed infinite
            got = m.get(key)
            ok = got is None or got >= want
        elif key in ("min_accel_mps2", "min_gap_m", "min_time_gap_s"):
            got = m.get(key)
            ok = got is not None and got >= want
        elif key == "lane_changes":
            got = len([c for c in m.get("lane_changes", []) if c["end_s"] is not None])
            ok = got == want
        elif key == "lane_change_min_time_gap_s":
            vals = [c["min_time_gap_s"] for c in m.get("lane_changes", []) if c["min_time_gap_s"] is not None]
            got = min(vals) if vals else None
            ok = got is None or got >= want
        elif key == "first_maneuver_state":
            got = m.get(key)
            ok = got == want
        elif key == "maneuver_states_include":
            got = m.get("maneuver_states")
            ok = got is not None and all(w in got for w in want)
        elif key == "final_lane":
            got = m.get(key)
            ok = got == want
        elif key in ("r79_violations", "r171_violations"):     # at most this many changes break the rule
            got = m.get("judges", {}).get(key)
            ok = got is not None and got <= want
        elif key == "no_unthreatened_braking":                 # lc_record.judges.hard_braking
            got = m.get("braking", {}).get("unthreatened_decel_mps2")
            ok = "braking" in m and (got is None) == bool(want)
        else:
            got, ok = None, False
        res[key] = {"expected": want, "actual": got, "ok": bool(ok)}
    return res


def build_summary(sc, series: dict | None, stats_dir: Path, wall_s: float, sim_code, interrupted: bool,
                  recorded: bool, domain: int, proc_codes: dict, bag_error: str | None = None,
                  node_failures: dict | None = None, died: dict | None = None,
                  bag_salvaged: dict | None = None, checked: bool | None = None) -> dict:
    """``node_failures``: optional nodes that died (the run goes on, degraded); ``died``: required nodes that
    did not end cleanly: the run failed, whatever else it shows.  ``checked``: the expectations were checked on a
    series (default: when recorded; the headless engine keeps the series in memory)."""
    nodes = {}
    for f in sorted(stats_dir.glob("*.json")) if stats_dir.exists() else []:
        nodes[f.stem] = json.loads(f.read_text())
    sim = nodes.get("lc_sim", {})
    published: dict[str, int] = {}
    for n in nodes.values():
        for topic, k in n.get("published", {}).items():
            published[topic] = published.get(topic, 0) + k
    rec = nodes.get("lc_recorder", {}).get("recorded", {})
    counts = {t: {"published": k, "recorded": rec.get(t) if recorded else None} for t, k in sorted(published.items())}
    lost = {t: v for t, v in counts.items() if recorded and v["recorded"] != v["published"]}
    m = metrics(series) if series is not None else ({"error": bag_error} if bag_error else {})
    series_ok = series is not None and bool(m)
    if series_ok:
        m["lane_changes"] = lane_change_metrics(series, nodes.get("lc_acc", {}).get("transitions"),
                                                nodes.get("lc_mpc", {}).get("changes"), sc.lane_width_m)
        m["judges"] = totals(m["lane_changes"])
        m["braking"] = hard_braking(series, sc.lane_width_m)
        m["rss"] = judge_run(series, sc.lanes, sc.lane_width_m)   # None without ad-rss (pip install '.[judges]')
    collision = sim.get("collision")
    expectations = check_expectations(sc.expect, m, collision) if series_ok else {}
    if sim_code == 2 or 2 in proc_codes.values():
        code, headline = 2, "bad input"
    elif collision is not None or sim_code == 1:
        code = 1
        headline = (f"COLLISION at t = {collision['t_s']:.2f} s between "
                    f"{'ego' if collision['a'] == 0 else 'vehicle %d' % collision['a']} and vehicle {collision['b']}"
                    if collision else "simulation failed")
    elif interrupted:
        code, headline = 1, "interrupted"
    elif died:
        code = 1
        headline = "node died: " + ", ".join(
            f"{n} (exit {d['exit_code']}" + (f", {d['wall_s']:.1f} s into the run)" if d.get("wall_s") else ")")
            for n, d in sorted(died.items()))
        if bag_salvaged is not None:
            headline += (f"; bag salvaged ({bag_salvaged['messages']} messages)" if "messages" in bag_salvaged
                         else "; bag lost")
    elif sim_code not in (0, None):
        code, headline = (3 if sim_code == 3 else 1), f"simulator exited {sim_code}"
    elif any(not e["ok"] for e in expectations.values()):
        code = 1
        headline = "expectation failed: " + ", ".join(k for k, e in expectations.items() if not e["ok"])
    else:
        code, headline = 0, f"ok, {sim.get('sim_duration_s', 0):.1f} s simulated"
        if sc.expect and not (recorded if checked is None else checked):
            headline += " (expectations not checked: --no-record)"
    rtf = sim.get("real_time_factor")
    if code == 0 and rtf:
        headline += f" at {rtf:.1f}x real time"
    if node_failures:
        headline += " (degraded: " + ", ".join(f"{n} exited {f['exit_code']}" for n, f in node_failures.items()) + ")"
    return {"scenario": sc.name, "scenario_file": sc.path, "profile": sc.profile, "exit_code": code, "headline": headline,
            "interrupted": interrupted, "sim_exit_code": sim_code, "ros_domain_id": domain,
            "sim_duration_s": sim.get("sim_duration_s"), "wall_time_s": wall_s,
            "sim_wall_time_s": sim.get("wall_time_s"), "real_time_factor": rtf,
            "collision": collision, "late_answers": sim.get("late_answers"),
            "recorder_waits": sim.get("recorder_waits"),
            "faults_injected": sim.get("faults"), "latency_ms": sim.get("latency_ms"),
            "traffic": sim.get("traffic"),
            "message_counts": counts, "lost_messages": lost, "metrics": m, "expectations": expectations,
            "acc_transitions": nodes.get("lc_acc", {}).get("transitions"),
            "diagnostics": {n: v.get("diagnostics", {}) for n, v in nodes.items()},
            "cpu_s": {n: v.get("cpu_s") for n, v in nodes.items()},
            "node_exit_codes": proc_codes, "node_failures": node_failures or {}, "nodes_died": died or {},
            "bag_salvaged": bag_salvaged, "series_ok": series_ok,
            "dt_s": sc.dt_s}
