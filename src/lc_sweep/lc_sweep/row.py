"""The sweep's row: one run's figures, built in one place from the headless engine's run (its series, its nodes'
stats, its collision) and judged by :mod:`.failures`."""
from __future__ import annotations

import copy
import json
import time

from lc_record.judges import hard_braking, totals
from lc_record.lanechanges import lane_change_metrics
from lc_record.rss import judge_run
from lc_record.summary import metrics

from .failures import R171_SYSTEM, failure_kinds, handed_gap, invalid, limits, margin


# -- one run (in a Ray worker) -------------------------------------------------------------------
def probe(doc: dict) -> dict:
    """Vehicle b of the thesis's possibility map (Fig. 3.1/3.2): the first vehicle in the lane left of the ego
    (else right) at t = 0, relative to the ego: speed and position."""
    ego = doc["ego"]
    for side in (1, -1):
        for v in doc.get("vehicles", []):
            if v["lane"] == ego["lane"] + side:
                return {"b_rel_v_mps": v["v_mps"] - ego["v_mps"], "b_rel_x_m": v["x_m"] - ego.get("x_m", 0.0),
                        "b_side": "left" if side == 1 else "right"}
    return {"b_rel_v_mps": None, "b_rel_x_m": None, "b_side": None}


def _param_value(v):
    return json.dumps(v, sort_keys=True) if isinstance(v, (dict, list)) else v


def outcome(eng) -> dict:
    """The figures of a finished headless run (``lc_run.headless.Engine``) for its row: summary.json's metrics,
    the lane changes, the advice and the collision, without writing anything."""
    from lc_run.headless import entry_time_gap
    s = eng.series()
    m = metrics(s)
    stats = eng.node_stats()
    lcs = lane_change_metrics(s, stats["lc_acc"].get("transitions"), stats.get("lc_mpc", {}).get("changes"),
                              eng.sc.lane_width_m)
    done = [c for c in lcs if c["end_s"] is not None and c["to_lane"] != c["from_lane"]]
    advised = [t for t, level, _ in s["advice"] if level == "OK"]
    judged = totals(lcs)
    r171_system = sorted({v for c in lcs for v in c["judges"]["r171"]["violated"] if v in R171_SYSTEM})
    in_manoeuvre = [d for c in lcs if (d := c["judges"]["r171"]["decel_manoeuvre_mps2"]) is not None]
    nb = [c[k] for c in lcs for k in ("min_ttc_s", "min_time_gap_s")]
    rss = judge_run(s, eng.sc.lanes, eng.sc.lane_width_m) or {}
    braking = hard_braking(s, eng.sc.lane_width_m)
    hw, df = rss.get("highway", {}), rss.get("default", {})
    col = eng.world.collision
    other = None if col is None or col.a != 0 else int(col.b)
    # RSS on the collision: did the ego create a danger with the vehicle it hit, or not answer one properly?
    with_it = [e for e in hw.get("episodes", []) if e["vehicle"] == other]
    rss_ego_responsible = (None if other is None or not hw else
                           any(e["created_by"] == "ego" or e["ego_proper"] is False for e in with_it))
    return {**eng.collision_figures(), "time_gap_at_entry_s": entry_time_gap(s),
            "min_gap_m": m.get("min_gap_m"), "min_ttc_s": m.get("min_ttc_s"),
            "min_time_gap_s": m.get("min_time_gap_s"), "max_accel_mps2": m.get("max_accel_mps2"),
            "min_accel_mps2": m.get("min_accel_mps2"), "max_jerk_mps3": m.get("max_jerk_mps3"),
            "advised": bool(advised), "first_advice_s": advised[0] if advised else None,
            "lc_started": len(lcs), "lc_completed": len(done),
            "lc_aborted": sum(1 for c in lcs if c["end_s"] is not None and c["to_lane"] == c["from_lane"]),
            "lc_time_s": done[0]["duration_s"] if done else None,
            "first_maneuver_state": m.get("first_maneuver_state"),
            "maneuver_states": "|".join(m.get("maneuver_states", [])), "final_lane": m.get("final_lane"),
            "r79_violations": judged["r79_violations"], "r79_min_margin_m": judged["r79_min_margin_m"],
            "r171_violated": "|".join(judged["r171_violated"]), "r171_system": "|".join(r171_system),
            "r171_decel_manoeuvre_mps2": max(in_manoeuvre) if in_manoeuvre else None,
            "lc_min_ttc_s": _least(nb[0::2]), "lc_min_time_gap_s": _least(nb[1::2]),
            "rss_ego_created": hw.get("ego_created"), "rss_ego_lateral": hw.get("ego_lateral"),
            "rss_other_created": hw.get("other_created"),
            "rss_ego_improper": hw.get("ego_improper"), "rss_default_ego_created": df.get("ego_created"),
            "rss_ego_responsible": rss_ego_responsible,
            "unthreatened_decel_mps2": braking["unthreatened_decel_mps2"], "hard_brake_s": braking["hard_s"],
            **_seen(eng, stats),
            "sim_s": eng.world.t, "error": eng.world.failure}


def careful_driver_avoids(doc: dict, controller: str = "cc_takeover") -> bool | None:
    """The same scenario with R157's careful driver on the pedals: does it end without the ego colliding?
    ``cc_takeover`` (the classification's): the system drives, and the driver steers, until the careful
    driver first perceives a risk; from then on its response (docs/regulation.md).  ``cc_driver``: the careful
    driver from the start, keeping its lane and its initial speed.  None when the scenario is already one of
    them."""
    from lc_sim import scenario as scn
    from lc_run.headless import Engine
    if doc.get("ego", {}).get("controller", "stack") != "stack":
        return None
    cc = copy.deepcopy(doc)
    cc["ego"]["controller"] = controller
    eng = Engine(scn.parse(cc, cc["name"]))
    eng.run()
    col = eng.world.collision
    return col is None or col.a != 0


def collision_class(row: dict) -> str | None:
    """A collision of the ego, classified (issue 30): ``ego_responsible`` (RSS, highway set: the ego created the
    danger with the vehicle it hit, or did not answer it properly), else ``preventable`` (R157's careful driver,
    taking over the pedals where it perceives the risk, avoids it on the same scenario), else ``unavoidable``."""
    if not row.get("collision"):
        return None
    if row.get("rss_ego_responsible"):
        return "ego_responsible"
    return "preventable" if row.get("careful_driver_avoids") else "unavoidable"


def _seen(eng, stats: dict) -> dict:
    """When the driver began to steer the first change (its onset, the driver model's) and when the system
    saw it start (lc_acc's E4), and the delay between the two (issue 31; negative: the indicator came first)."""
    onsets = getattr(eng.world.driver, "steer_started", [])
    e4 = [tr["t_s"] for tr in stats["lc_acc"].get("transitions", []) if tr["event"] == "E4"]
    onset = onsets[0] if onsets else None
    seen = next((t for t in e4 if onset is None or t >= onset - 1.5), None)
    return {"steer_onset_s": onset, "lc_seen_s": seen,
            "lc_seen_delay_s": None if onset is None or seen is None else seen - onset}


def _least(values) -> float | None:
    vals = [v for v in values if v is not None]
    return min(vals) if vals else None


def run_one(index: int, doc: dict, drawn: dict, failure: dict) -> dict:
    """One sampled scenario through the headless engine: its row.  Never raises: a run that cannot run is a
    row with ``error`` (a failure of kind error)."""
    t0 = time.perf_counter()
    row = {"run": index, "name": doc["name"], "seed": doc.get("seed", 0), "profile": doc.get("profile", "regulation")}
    row.update({f"p.{k}": _param_value(v) for k, v in drawn.items()})
    row.update(probe(doc))
    out = {"collision": False, "traffic_collision": False, "time_gap_at_entry_s": None, "collision_t_s": None, "collision_with": None, "collision_from": None,
           "min_gap_m": None, "min_ttc_s": None, "min_time_gap_s": None, "max_accel_mps2": None,
           "min_accel_mps2": None, "max_jerk_mps3": None, "advised": False, "first_advice_s": None,
           "lc_started": 0, "lc_completed": 0, "lc_aborted": 0, "lc_time_s": None,
           "first_maneuver_state": None, "maneuver_states": "", "final_lane": None, "r79_violations": 0,
           "r79_min_margin_m": None, "r171_violated": "", "r171_system": "", "r171_decel_manoeuvre_mps2": None, "lc_min_ttc_s": None,
           "lc_min_time_gap_s": None, "rss_ego_created": None, "rss_ego_lateral": None, "rss_other_created": None, "rss_ego_improper": None,
           "rss_default_ego_created": None, "rss_ego_responsible": None,
           "unthreatened_decel_mps2": None, "hard_brake_s": None, "steer_onset_s": None, "lc_seen_s": None,
           "lc_seen_delay_s": None, "sim_s": None, "error": None}
    try:
        from lc_sim import scenario as scn
        from lc_run.headless import Engine
        eng = Engine(scn.parse(copy.deepcopy(doc), doc["name"]))
        eng.run()
        out.update(outcome(eng))
    except Exception as exc:  # noqa: BLE001 - a run that cannot run is a row, never the end of the sweep
        out["error"] = f"{type(exc).__name__}: {exc}"
    row.update(out)
    row["careful_driver_avoids"] = row["careful_driver_steady_avoids"] = None
    if row["collision"] and not row.get("error"):
        try:
            row["careful_driver_avoids"] = careful_driver_avoids(doc, "cc_takeover")
            row["careful_driver_steady_avoids"] = careful_driver_avoids(doc, "cc_driver")
        except Exception as exc:  # noqa: BLE001 - the baseline failing is said, the row stays
            row["error"] = f"careful driver: {type(exc).__name__}: {exc}"
    row["collision_class"] = collision_class(row)
    kinds = [] if invalid(row) else failure_kinds(row, failure)
    lim = limits(failure)
    row["handed_time_gap"] = bool(row["min_time_gap_s"] is not None and row["min_time_gap_s"] < lim["min_time_gap_s"]
                                  and handed_gap(row, lim["min_time_gap_s"]))
    row["invalid"] = invalid(row)
    row["failure"] = bool(kinds)
    row["failure_kinds"] = ",".join(kinds)
    row["margin"] = margin(row, failure)
    row["wall_s"] = time.perf_counter() - t0
    return row
