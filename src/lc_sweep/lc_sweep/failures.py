"""What makes a sweep run a failure, and of which kind: the defaults, lc_acc's safety envelope and a family's
own ``failure:`` limits; a time gap the ego was handed (a cut-in) counted apart; the robustness margin the
search minimises."""
from __future__ import annotations

import functools


#: what makes a run a failure unless the family says otherwise (``failure:``): a collision always does
DEFAULT_FAILURE = {"min_ttc_s": 1.0, "min_time_gap_s": 0.5}


@functools.cache
def envelope() -> dict:
    """The safety envelope's bounds, from lc_acc's params file (its one source): no command asks more than
    ``acc.envelope_a_max_mps2`` nor brakes harder than ``acc.emergency_a_min_mps2``."""
    from lc_acc.core import AccParams
    from lc_common.params import build, load_yaml
    from lc_run import topology
    acc = build(AccParams, load_yaml(str(topology.ACC.params_file), topology.ACC.name).get("acc", {}))
    return {"max_accel_mps2": acc.envelope_a_max_mps2, "min_accel_mps2": acc.emergency_a_min_mps2}


def limits(failure: dict) -> dict:
    """What makes a run a failure: the defaults, the envelope's bounds, and the family's own ``failure:``."""
    return {**DEFAULT_FAILURE, **envelope(), **failure}


#: R171's bounds on what the system does (the advice's rear vehicle, the speed control during the change); the
#: lateral ones (acceleration, jerk) measure the driver's steering here and are columns, not failures
R171_SYSTEM = ("rear_decel", "decel")


#: a time gap the ego was handed (a cut-in) and did not let shrink by more than this is not its failure
HANDED_TOLERANCE_S = 0.02


def handed_gap(row: dict, threshold_s: float) -> bool:
    """The least time gap below the threshold is the one a vehicle entering ahead left the ego (at most
    HANDED_TOLERANCE_S less than at its entry): physics, not the ego's control (counted apart: ``handed_time_gap``)."""
    entry = row.get("time_gap_at_entry_s")
    return entry is not None and entry < threshold_s and row["min_time_gap_s"] >= entry - HANDED_TOLERANCE_S


def failure_kinds(row: dict, failure: dict) -> list[str]:
    kinds = []
    if row["collision"]:
        kinds.append("collision")
    lim = limits(failure)
    if row["min_ttc_s"] is not None and row["min_ttc_s"] < lim["min_ttc_s"]:
        kinds.append("ttc")
    if row["min_time_gap_s"] is not None and row["min_time_gap_s"] < lim["min_time_gap_s"]:
        if not handed_gap(row, lim["min_time_gap_s"]):
            kinds.append("time_gap")
    if (row["max_accel_mps2"] is not None and row["max_accel_mps2"] > lim["max_accel_mps2"]) or \
            (row["min_accel_mps2"] is not None and row["min_accel_mps2"] < lim["min_accel_mps2"]):
        kinds.append("bound")
    # every neighbour of a lane change (the car behind in the target lane, one alongside), not only the lead
    if (row.get("lc_min_ttc_s") is not None and row["lc_min_ttc_s"] < lim["min_ttc_s"]) or \
            (row.get("lc_min_time_gap_s") is not None and row["lc_min_time_gap_s"] < lim["min_time_gap_s"]):
        kinds.append("neighbour")
    if row.get("r79_violations"):
        kinds.append("r79")
    if row.get("r171_system"):
        kinds.append("r171")
    # RSS (highway set): a dangerous situation the ego's lateral move created (its lane change); the ego
    # closing on a slower car inside the RSS distance is the column rss_ego_created, not a failure: that is the
    # ACC's gap policy (ISO 15622), which RSS's b_min of 6 m/s^2 after 0.5 s judges stricter
    if row.get("rss_ego_lateral"):
        kinds.append("rss")
    # ISO 15622: braking beyond its 3.5 m/s^2 that no vehicle in the ego's path called for (lc_record.judges.
    # hard_braking; issue 30, class 5): the car behind is the one at risk
    if row.get("unthreatened_decel_mps2") is not None:
        kinds.append("braking")
    if row.get("error"):
        kinds.append("error")
    return kinds


def invalid(row: dict) -> bool:
    """A run that ended on two traffic vehicles colliding (scripts that ran into each other): it says nothing
    about the ego; counted apart, outside the rates."""
    return bool(row.get("traffic_collision")) and not row["collision"]


def margin(row: dict, failure: dict) -> float:
    """Robustness: the smallest relative distance to a failure threshold (< 0: a failure), for the search."""
    if row["collision"] or row.get("error"):
        return -1.0
    lim = limits(failure)
    ms = [10.0]
    if row["min_ttc_s"] is not None:
        ms.append(row["min_ttc_s"] / lim["min_ttc_s"] - 1.0)
    if row["min_time_gap_s"] is not None:
        ms.append(row["min_time_gap_s"] / lim["min_time_gap_s"] - 1.0)
    return float(min(ms))
