"""The sweep's statistics: rates with their one-sided Clopper-Pearson bounds, percentiles, failures by kind, the
aggregates of sweep.json."""
from __future__ import annotations

import math

import numpy as np

from lc_common import rules


# -- outputs -----------------------------------------------------------------------------------------
def upper_bound(k: int, n: int, conf: float = 0.95) -> float | None:
    """One-sided Clopper-Pearson upper confidence bound of a rate with k events in n runs."""
    if n == 0:
        return None
    if k >= n:
        return 1.0
    from scipy.stats import beta
    return float(beta.ppf(conf, k + 1, n - k))


def _pct(values) -> dict | None:
    a = np.array([v for v in values if v is not None and math.isfinite(v)], dtype=float)
    if not a.size:
        return None
    return {f"p{q}": float(np.percentile(a, q)) for q in (1, 5, 50, 95, 99)} | {"min": float(a.min()),
                                                                               "max": float(a.max()), "n": int(a.size)}


def kinds_count(rows: list[dict]) -> dict[str, int]:
    """Failures by kind (a run may have several)."""
    kinds: dict[str, int] = {}
    for r in rows:
        for k in filter(None, r["failure_kinds"].split(",")):
            kinds[k] = kinds.get(k, 0) + 1
    return kinds


def _count(values) -> dict:
    out: dict = {}
    for v in values:
        out[str(v)] = out.get(str(v), 0) + 1
    return out


def aggregates(rows: list[dict]) -> dict:
    """The rates over the valid runs (``invalid``: traffic that ran into itself, counted apart)."""
    n_all = len(rows)
    rows = [r for r in rows if not r["invalid"]]
    n = len(rows)
    coll = sum(r["collision"] for r in rows)
    fail = sum(r["failure"] for r in rows)
    kinds = kinds_count(rows)
    rear = sum(1 for r in rows if r["collision"] and r["collision_from"] == "behind")
    states: dict[str, int] = {}
    for r in rows:
        states[str(r["first_maneuver_state"])] = states.get(str(r["first_maneuver_state"]), 0) + 1
    classes = _count(r.get("collision_class") for r in rows if r["collision"])
    own = classes.get("ego_responsible", 0)
    return {"runs": n_all, "valid_runs": n, "invalid_runs": n_all - n,
            # the headline (issue 30): collisions the ego is responsible for by RSS, with the bound; the total beside
            "ego_responsible_collisions": own, "ego_responsible_collision_rate": own / n if n else None,
            "ego_responsible_collision_rate_upper_95": upper_bound(own, n),
            "collisions_by_class": dict(sorted(classes.items())),
            # beside the class: the collisions not the ego's that the careful driver avoids from the start, keeping
            # its initial speed and lane (no takeover): a different speed, not a better response, avoids some of them
            "collisions_avoided_by_steady_careful_driver": sum(
                1 for r in rows if r["collision"] and r.get("collision_class") != "ego_responsible"
                and r.get("careful_driver_steady_avoids")),
            "collisions": coll, "collision_rate": coll / n if n else None,
            "collision_rate_upper_95": upper_bound(coll, n), "collisions_struck_from_behind": rear,
            "failures": fail, "failure_rate": fail / n if n else None, "failure_rate_upper_95": upper_bound(fail, n),
            "failures_by_kind": dict(sorted(kinds.items())), "errors": sum(1 for r in rows if r["error"]),
            "handed_time_gaps": sum(1 for r in rows if r["handed_time_gap"]),
            "advised": sum(r["advised"] for r in rows), "lane_changes_started": sum(r["lc_started"] > 0 for r in rows),
            "lane_changes_completed": sum(r["lc_completed"] > 0 for r in rows),
            "lane_changes_aborted": sum(r["lc_aborted"] > 0 for r in rows),
            "first_maneuver_state": dict(sorted(states.items())),
            "profiles": dict(sorted(_count(r.get("profile") for r in rows).items())),
            "r79_violation_runs": sum(1 for r in rows if r.get("r79_violations")),
            "r171_violation_runs": sum(1 for r in rows if r.get("r171_system")),
            # of them, the runs that braked beyond R171's 2 m/s^2 in R79's manoeuvre (moving over, not before)
            "r171_manoeuvre_decel_runs": sum(1 for r in rows if (r.get("r171_decel_manoeuvre_mps2") or 0.0)
                                             > rules.R171_DECEL_MPS2),
            "unthreatened_braking_runs": sum(1 for r in rows if r.get("unthreatened_decel_mps2") is not None),
            "rss_ego_created_runs": sum(1 for r in rows if r.get("rss_ego_created")),
            "rss_ego_lateral_runs": sum(1 for r in rows if r.get("rss_ego_lateral")),
            "rss_other_created_runs": sum(1 for r in rows if r.get("rss_other_created")),
            "rss_ego_improper_runs": sum(1 for r in rows if r.get("rss_ego_improper")),
            "rss_default_ego_created_runs": sum(1 for r in rows if r.get("rss_default_ego_created")),
            "r171_lateral_runs": sum(1 for r in rows if {"lat_accel", "lat_jerk"} & set(str(r.get("r171_violated") or "").split("|"))),
            "percentiles": {k: _pct(r[k] for r in rows) for k in
                            ("min_gap_m", "min_ttc_s", "min_time_gap_s", "max_accel_mps2", "min_accel_mps2",
                             "max_jerk_mps3", "lc_time_s", "r79_min_margin_m", "lc_min_time_gap_s", "wall_s")}}
