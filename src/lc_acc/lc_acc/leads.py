"""Stage 1 of lc_acc's pipeline: the leads in the ego's path (thesis section 2.2's vehicle a, with D34's
straddling, D43's cut-ins, D48's passing and the target lane during a change), and the followers the governor
looks at.

All functions take the object rows (a structured array of a contract layout) and the ego's position; none
keeps state.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lc_common.contract import Role
from lc_common.road import RoadParams, lane_index


@dataclass(frozen=True)
class Lead:
    id: int
    gap_m: float      # bumper to bumper
    v_mps: float


@dataclass(frozen=True)
class Passing:
    """D48: the ego's speed ``v_mps``, the deceleration ``brake_mps2`` (< 0) it could fall back with, and its lateral
    position and width (a vehicle whose body already overlaps the ego's laterally is never passed)."""
    v_mps: float
    brake_mps2: float
    y_m: float
    width_m: float


def passes(objects: np.ndarray, x_ego: float, ego_length_m: float, how: Passing | None) -> np.ndarray:
    """D48: which of ``objects`` the ego clears sooner by driving on past them than by braking to stay behind
    them.  With g the gap from the ego's front to a vehicle's rear (< 0: alongside) and dv the ego's closing
    speed, braking at ``b = -brake_mps2`` keeps the ego behind it only if ``dv^2 <= 2 b g``; otherwise its front
    is ahead of the vehicle's rear until ``g - dv t + b t^2 / 2 = 0``, ``t_back = (dv + sqrt(dv^2 - 2 b g)) / b``.
    Driving on at the present speeds its rear clears the vehicle's front after ``t_pass = (front - ego_rear) /
    dv``.  A vehicle beside the ego's path (no lateral overlap of the bodies yet) that braking cannot stay behind
    and that is cleared sooner by driving on is passed, as a careful driver does (R157): braking for it holds the
    ego beside it, where it strikes the ego's side.  One still ahead is passed only if ``t_pass`` is also shorter
    than the time its side needs to reach the ego's at its lateral speed (else braking at least slows the
    impact)."""
    if how is None or objects.size == 0:
        return np.zeros(objects.shape, bool)
    rear = x_ego - 0.5 * ego_length_m
    g = objects["x"] - 0.5 * objects["length"] - (x_ego + 0.5 * ego_length_m)
    d_pass = objects["x"] + 0.5 * objects["length"] - rear
    dv = how.v_mps - objects["vx"]
    b = -how.brake_mps2
    disc = dv * dv - 2.0 * b * g                        # > 0: braking cannot keep the ego behind it
    side = np.abs(objects["y"] - how.y_m) - 0.5 * (objects["width"] + how.width_m)   # between the bodies
    closing = -objects["vy"] * np.sign(objects["y"] - how.y_m) if "vy" in objects.dtype.names else 0.0 * side
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):   # hostile inputs: 1e308 speeds
        t_pass = np.where(dv > 0.0, d_pass / dv, np.inf)
        t_back = (dv + np.sqrt(np.maximum(disc, 0.0))) / b
        t_side = np.where(closing > 0.0, side / closing, np.inf)
    # ahead of the ego, it is passed only if the ego is by before it can reach the ego's side; alongside, braking
    # only holds the ego beside it for longer
    return (side > 0.0) & (disc > 0.0) & (dv > 0.0) & (t_pass < t_back) & ((g < 0.0) | (t_pass < t_side))


def select_lead(objects: np.ndarray, x_ego: float, ego_length_m: float, lane: int, lane_width_m: float,
                passing: Passing | None = None) -> Lead | None:
    """The nearest vehicle ahead (rear bumper ahead of the ego's front bumper) in ``lane``; with ``passing``, not
    one beside the ego's path that it clears sooner by driving on (``passes``, D48)."""
    if objects.size == 0:
        return None
    lanes = np.floor(objects["y"] / lane_width_m).astype(int)
    gap = (objects["x"] - 0.5 * objects["length"]) - (x_ego + 0.5 * ego_length_m)
    # a vehicle alongside (gap < 0 but its front ahead of our front) still blocks the lane
    ahead = (lanes == lane) & (objects["x"] + 0.5 * objects["length"] > x_ego + 0.5 * ego_length_m) & \
        ~passes(objects, x_ego, ego_length_m, passing)
    if not ahead.any():
        return None
    j = np.flatnonzero(ahead)[np.argmin(gap[ahead])]
    return Lead(int(objects["id"][j]), float(max(gap[j], 0.0)), float(objects["vx"][j]))


def select_follower(objects: np.ndarray, x_ego: float, ego_length_m: float, lane: int,
                    lane_width_m: float) -> Lead | None:
    """The nearest vehicle behind (front bumper behind the ego's rear bumper) in ``lane``: gap, speed."""
    if objects.size == 0:
        return None
    lanes = np.floor(objects["y"] / lane_width_m).astype(int)
    gap = (x_ego - 0.5 * ego_length_m) - (objects["x"] + 0.5 * objects["length"])
    behind = (lanes == lane) & (gap >= 0.0)
    if not behind.any():
        return None
    j = np.flatnonzero(behind)[np.argmin(gap[behind])]
    return Lead(int(objects["id"][j]), float(gap[j]), float(objects["vx"][j]))


def select_cut_in(objects: np.ndarray, x_ego: float, ego_length_m: float, lane: int, lane_width_m: float,
                  horizon_s: float, overlap_m: float, passing: Passing | None = None) -> Lead | None:
    """D43: the nearest vehicle ahead whose body overlaps ``lane`` by at least ``overlap_m`` now, or will at its
    lateral speed within ``horizon_s`` (a cut-in seen coming, not only once its centre is over the line); with
    ``passing``, not one beside the ego's path that it clears sooner by driving on (``passes``, D48)."""
    if objects.size == 0 or horizon_s <= 0.0:
        return None
    lo, hi = lane * lane_width_m, (lane + 1) * lane_width_m
    half, y = 0.5 * objects["width"], objects["y"]

    def overlap(yc):
        return np.minimum(yc + half, hi) - np.maximum(yc - half, lo)
    # any vehicle whose body is in the lane counts, whatever lane its centre is in: the tracker's lane of a cutter
    # switches with hysteresis, and a lead that vanished between the two would let the ego cruise at it
    into = np.maximum(overlap(y), overlap(y + objects["vy"] * horizon_s)) >= overlap_m
    gap = (objects["x"] - 0.5 * objects["length"]) - (x_ego + 0.5 * ego_length_m)
    cand = into & (objects["x"] + 0.5 * objects["length"] > x_ego + 0.5 * ego_length_m) & \
        ~passes(objects, x_ego, ego_length_m, passing)
    if not cand.any():
        return None
    j = np.flatnonzero(cand)[np.argmin(gap[cand])]
    return Lead(int(objects["id"][j]), float(max(gap[j], 0.0)), float(objects["vx"][j]))


def covered_lanes(y_m: float, width_m: float, lane_width_m: float, lanes: int) -> range:
    """The lanes the ego's body overlaps (one when it is inside a lane, two when it straddles a line)."""
    return range(lane_index(y_m - 0.5 * width_m, lane_width_m, lanes),
                 lane_index(y_m + 0.5 * width_m, lane_width_m, lanes) + 1)


def nearest(*leads: Lead | None) -> Lead | None:
    have = [ld for ld in leads if ld is not None]
    return min(have, key=lambda ld: ld.gap_m) if have else None


def lead_from_roles(objects: np.ndarray, x_ego: float, ego_length_m: float,
                    passing: Passing | None = None) -> Lead | None:
    """Vehicle a as lc_perception marked it (so the ACC does not redo the selection); with ``passing``, not when
    it is beside the ego's path and the ego clears it sooner by driving on (``passes``, D48)."""
    a = objects[objects["role"] == Role.A]
    if a.size == 0 or passes(a[:1], x_ego, ego_length_m, passing)[0]:
        return None
    gap = (a["x"][0] - 0.5 * a["length"][0]) - (x_ego + 0.5 * ego_length_m)
    return Lead(int(a["id"][0]), float(max(gap, 0.0)), float(a["vx"][0]))


def path_lead(objs: np.ndarray, x_m: float, y_m: float, lane: int, ego_length_m: float, ego_width_m: float,
              road: RoadParams, cut_in_horizon_s: float, cut_in_overlap_m: float,
              passing: Passing | None = None) -> Lead | None:
    """The lead the ACC's laws follow: vehicle a (lc_perception's role, else the nearest ahead in the ego's lane),
    the nearer of it and the vehicle ahead in the other lane while the ego straddles a line (D34), and a cut-in
    seen coming (D43); with ``passing``, none of them beside the ego's path that it clears sooner by driving on
    (``passes``, D48)."""
    if "role" not in objs.dtype.names:
        lead = select_lead(objs, x_m, ego_length_m, lane, road.lane_width_m, passing)
    else:
        lead = lead_from_roles(objs, x_m, ego_length_m, passing)
        if lead is None and (objs["role"] == Role.A).any():
            # vehicle a is being passed: the next vehicle ahead in the lane is the lead
            lead = select_lead(objs, x_m, ego_length_m, lane, road.lane_width_m, passing)
    # D34: straddling a line (an abort, a drift) the vehicle ahead in the other lane is in
    # the path too; by the centre's lane alone the ACC would "lose" it and cruise at it
    for other in covered_lanes(y_m, ego_width_m, road.lane_width_m, road.lanes):
        if other != lane:
            lead = nearest(lead, select_lead(objs, x_m, ego_length_m, other, road.lane_width_m, passing))
    if "vy" in objs.dtype.names:
        lead = nearest(lead, select_cut_in(objs, x_m, ego_length_m, lane, road.lane_width_m,
                                           cut_in_horizon_s, cut_in_overlap_m, passing))
    return lead


def path_leads(objs: np.ndarray | None, x_m: float, lane: int, lead: Lead | None, target_lane: int | None,
               ego_length_m: float, lane_width_m: float) -> list[Lead | None]:
    """The leads in the ego's path: its lead, and during a change (``target_lane`` not None) the nearest vehicle
    ahead in the target lane."""
    path = [lead]
    if objs is not None and target_lane is not None and target_lane != lane:
        path.append(select_lead(objs, x_m, ego_length_m, target_lane, lane_width_m))
    return path
