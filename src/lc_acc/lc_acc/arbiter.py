"""The longitudinal arbiter's stages (docs/acc.md): who is in charge during a lane change and what bounds every
source from below.

* :class:`MpcGate`: lc_mpc's force is forwarded only while it is fresh, no emergency overrides it, and it stays
  inside the safety envelope (acceleration range and step);
* :func:`fallback_law`: without a fresh /mpc/cmd in LANE_CHANGE, the ACC's own law against the nearer lead of
  the current and the target lane (D28);
* :class:`Governor`: no controller takes the ego above the set speed, nor holds it below a faster vehicle closing
  from behind (D39);
* :func:`time_gap_floor`: the constant-time-gap law at the floor's h bounds every source against each lead in
  the path (D40);
* :class:`Degraded`: bad or missing data never makes the ego faster (docs/interfaces.md, "Degraded inputs").

Each keeps only its own memory; none reads a message or a clock.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lc_common.indicators import ttc_s
from lc_common.road import RoadParams
from lc_common.vehicle import VehicleParams

from .controllers import ctg_accel, force_to_accel
from .leads import Lead, covered_lanes, select_follower


class MpcGate:
    """lc_mpc's command in LANE_CHANGE: its acceleration if it may be forwarded this tick, else None (with the
    reason among the warnings).  Its step is measured from lc_mpc's last accepted command (the governor or the
    floor may have applied less: the minimum of two continuous commands is continuous), else from what was
    applied."""

    def __init__(self, p, vehicle: VehicleParams, dt: float):
        self.p, self.vehicle, self.dt = p, vehicle, dt
        self.last_a: float | None = None         # the acceleration of /mpc/cmd accepted last tick (None: not)

    def reset(self) -> None:
        self.last_a = None

    def accept(self, force_n: float | None, age_s: float, v: float, emergency: bool, a_prev: float,
               warnings: list) -> float | None:
        p = self.p
        fresh = force_n is not None and age_s <= p.mpc_timeout_periods * self.dt + 1e-9
        if fresh and emergency:
            # the MPC's gap constraint is soft: below the emergency TTC the arbiter's own law brakes
            warnings.append("emergency TTC in LANE_CHANGE: own law overrides /mpc/cmd")
            fresh = False
        a_mpc = None
        if fresh:
            a_mpc = force_to_accel(self.vehicle, force_n, v)
            step = abs(a_mpc - (a_prev if self.last_a is None else self.last_a))
            if not p.emergency_a_min_mps2 <= a_mpc <= p.envelope_a_max_mps2 or \
                    step > p.envelope_jerk_mps3 * self.dt + 1e-9:
                # outside the envelope: a forged or broken command is not forwarded, and the limiter's memory
                # (a_prev) never takes it; the fallback law goes on from the acceleration applied last
                warnings.append(f"/mpc/cmd refused: {force_n:.6g} N is {a_mpc:.3g} m/s^2, a step of "
                                f"{step:.3g} m/s^2 (envelope "
                                f"[{p.emergency_a_min_mps2:g}, {p.envelope_a_max_mps2:g}] m/s^2, "
                                f"{p.envelope_jerk_mps3:g} m/s^3)")
                a_mpc = None
        self.last_a = a_mpc
        return a_mpc


def fallback_law(path: list, v: float, a_cruise: float, h_s: float, p, emergency: bool) -> tuple[float, bool]:
    """The ACC's own law in LANE_CHANGE: the cruise command, bounded by eq. 2.2.7 at ``h_s`` against each lead in
    the path; and whether any of them is within the emergency TTC."""
    a = a_cruise
    for ld in filter(None, path):
        # the short time gap lets the ego reach the planned v_Ef (e.g. to lead a faster b,
        # E3) while never closing on a lead below 0.8 s; the driver's h returns after E14 (D28)
        a = min(a, ctg_accel(ld.gap_m, v, ld.v_mps, h_s, p.ctg_lambda))
        emergency = emergency or ttc_s(ld.gap_m, v, ld.v_mps) < p.emergency_ttc_s
    return a, emergency


class Governor:
    """D39: lc_mpc's acceleration is at most ``governor_gain_per_s`` times the speed left to a cap: the set speed
    (max(v_des, v_Ef), as the cruise law's v_ref), or the speed of a faster vehicle closing from behind in the
    ego's lanes or the target lane (lc_mpc's D33 keeps it ahead).  The cap moves at a bounded rate."""

    def __init__(self, p, vehicle: VehicleParams, road: RoadParams, dt: float):
        self.p, self.vehicle, self.road, self.dt = p, vehicle, road, dt
        self.cap: float | None = None            # the speed cap, moving at a bounded rate
        self.follower_cap = False                # ... raised to a faster follower's speed

    def reset(self) -> None:
        self.cap, self.follower_cap = None, False

    def bound(self, objs: np.ndarray | None, x_m: float, y_m: float, v: float, v_ref: float,
              target_lane: int | None, a_prev: float) -> float:
        p, road = self.p, self.road
        target = v_ref
        lanes = set(covered_lanes(y_m, self.vehicle.width_m, road.lane_width_m, road.lanes))
        if target_lane is not None:
            lanes.add(target_lane)
        closing = False
        for ln in sorted(lanes) if objs is not None else ():
            f = select_follower(objs, x_m, self.vehicle.length_m, ln, road.lane_width_m)
            # a faster follower closing within the TTC (out again at 1.5 times it: no chattering)
            limit = p.governor_follower_ttc_s * (1.5 if self.follower_cap else 1.0)
            if f is not None and f.v_mps > v and ttc_s(f.gap_m, f.v_mps, v) < limit:
                target, closing = max(target, f.v_mps), True
        self.follower_cap = closing
        # the cap moves at most governor_cap_rate_mps2 (it starts at the speed: no braking step at the start)
        prev = max(target, v) if self.cap is None else self.cap
        step = p.governor_cap_rate_mps2 * self.dt
        cap = self.cap = min(max(target, prev - step), prev + step)
        # continuous in v, so it adds no step: the speed approaches the cap as exp(-gain t), the bound's jerk
        # gain x a <= lc_mpc's 5 m/s^3; a falling cap (a follower gone) is followed at most that fast too
        return max(p.governor_gain_per_s * (cap - v), a_prev - p.governor_jerk_mps3 * self.dt)


def time_gap_floor(path: list[Lead | None], v: float, p) -> tuple[float, bool]:
    """D40: the least of eq. 2.2.7 at h_floor + margin against each lead in the path (inf: none, or the floor
    off), and whether a lead is already closer than the floor itself.  eq. 2.2.7 gives delta' = -lambda delta: a
    time gap above the law's h stays above it as long as the braking is physically there (down to the emergency
    bound).  The braking builds up at a finite jerk, and the gap closes meanwhile: the law aims ``floor_margin_s``
    above the floor, so that build-up is spent above it (issue 30's class 4)."""
    floor, below = math.inf, False
    if p.floor_time_gap_s > 0:
        h = p.floor_time_gap_s + p.floor_margin_s
        for ld in filter(None, path):
            floor = min(floor, ctg_accel(ld.gap_m, v, ld.v_mps, h, p.floor_lambda_per_s))
            below = below or ld.gap_m < p.floor_time_gap_s * v
    return floor, below


@dataclass(frozen=True)
class Blind:
    t_s: float        # when the data went bad
    v_mps: float      # the speed then
    a_mps2: float     # the braking then (<= 0)


class Degraded:
    """Bad or missing object data or driver input: never accelerate; keep at least the braking of the moment the
    data went bad; after ``degraded_hold_s`` brake at least ``degraded_a_mps2`` down to
    ``degraded_speed_fraction`` of the speed of that moment; then hold."""

    def __init__(self, p):
        self.p = p
        self.blind: Blind | None = None          # since when the data is bad, and what the ego did then

    def clear(self) -> None:
        self.blind = None

    def since(self, t_s: float, v: float, a_prev: float) -> Blind:
        if self.blind is None:
            self.blind = Blind(t_s, v, min(a_prev, 0.0))
        return self.blind

    def accel(self, t_s: float, v: float, a_law: float, a_prev: float) -> float:
        p = self.p
        b = self.since(t_s, v, a_prev)
        a = min(a_law, 0.0)
        if v > p.degraded_speed_fraction * b.v_mps:
            a = min(a, b.a_mps2)
            if t_s - b.t_s >= p.degraded_hold_s - 1e-9:
                a = min(a, p.degraded_a_mps2)
        return a
