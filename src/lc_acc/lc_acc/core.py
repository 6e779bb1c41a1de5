"""ACC core and longitudinal arbiter: one ``update()`` per control period, no messaging.

Per step: select the lead, compute the events of Table 2.3, advance the FSM, run
the controller of the state (section 2.2), never above the cruise command (so the
ego never exceeds the set speed), apply the comfort limits (acceleration, jerk),
and convert to the single net force the plant applies.  In LANE_CHANGE the MPC's
force is forwarded while it is fresh; otherwise the arbiter falls back to its own
laws, following the nearer of the leads in the current and the target lane.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from lc_common.contract import Role
from lc_common.lanechange import LaneChangeWatch
from lc_common.road import RoadParams, lane_index
from lc_common.indicators import ttc_s
from lc_common.params import param
from lc_common.vehicle import VehicleParams

from .controllers import (CruisePI, accel_to_force, approach_accel, ctg_accel, force_to_accel,
                          jerk_limit_mps3, rate_limit)
from .fsm import AccFsm, AccState, events


@dataclass(frozen=True)
class AccParams:
    time_gap_s: float = param(1.5, "s", 0.8, 2.2, "h of eq. 2.2.4, the driver's time gap (one of the options)")
    time_gap_options_s: list = param([1.0, 1.5, 2.2], "s", 0.8, 2.2, "selectable time gaps, cycled by buttons[2]")
    ctg_lambda: float = param(0.4, "1/s", 0.01, 5.0, "lambda of eq. 2.2.7, spacing error decay rate")
    cruise_omega: float = param(0.5, "rad/s", 0.05, 5.0, "cruise PI bandwidth (Kp = 2w, Ki = w^2)")
    approach_omega: float = param(0.3, "rad/s", 0.05, 5.0, "transitional PD bandwidth (Kp = w^2, Kd = 2w)")
    d_max_time_s: float = param(3.0, "s", 0.5, 10.0, "T of d_max = T * V_x (Table 2.2)")
    d_tol_m: float = param(10.0, "m", 0.0, 100.0, "d_tol of d_set+ = L_des + d_tol")
    v_tol_mps: float = param(0.4, "m/s", 0.01, 5.0, "V_tol of event E3")
    a_max_mps2: float = param(2.0, "m/s^2", 0.1, 5.0, "comfort acceleration bound (ISO 15622)")
    a_min_mps2: float = param(-3.5, "m/s^2", -10.0, -0.1, "comfort deceleration bound (ISO 15622)")
    jerk_high_speed_mps3: float = param(2.5, "m/s^3", 0.1, 50.0, "jerk bound above 20 m/s (ISO 15622)")
    jerk_low_speed_mps3: float = param(5.0, "m/s^3", 0.1, 50.0, "jerk bound below 5 m/s (ISO 15622)")
    emergency_ttc_s: float = param(1.5, "s", 0.1, 10.0, "TTC to the lead below which emergency braking is allowed")
    emergency_a_min_mps2: float = param(-8.0, "m/s^2", -12.0, -0.1, "deceleration bound in emergency mode")
    mpc_timeout_periods: int = param(2, "", 1, 100, "MPC command older than this many periods is stale")
    lc_time_gap_s: float = param(0.8, "s", 0.5, 2.2,
                                 "time gap the fallback keeps to the leads during a lane change (ISO 15622 minimum)")
    envelope_a_max_mps2: float = param(3.0, "m/s^2", 0.1, 10.0,
                                       "safety envelope: no command from any source (the ACC laws, /mpc/cmd, a "
                                       "fallback) asks more acceleration than this (lc_mpc's own bound is 0.3 g)")
    envelope_jerk_mps3: float = param(10.0, "m/s^3", 0.1, 100.0,
                                      "safety envelope: a forwarded /mpc/cmd whose acceleration steps by more than "
                                      "this per period is refused (twice lc_mpc's ISO 15622 jerk bound)")

    degraded_hold_s: float = param(1.0, "s", 0.0, 10.0,
                                   "bad or missing object data or driver input: the ego never accelerates and "
                                   "holds at least its braking this long, then brakes gently (docs/interfaces.md)")
    degraded_a_mps2: float = param(-1.0, "m/s^2", -3.5, -0.1, "the gentle braking after degraded_hold_s, and what "
                                   "the last command decays to without odometry")
    degraded_speed_fraction: float = param(0.8, "", 0.0, 1.0, "the gentle braking ends at this fraction of the "
                                           "speed the ego had when its data went bad; then it holds")

    governor_gain_per_s: float = param(1.7, "1/s", 0.1, 20.0,
                                       "D9 for lc_mpc too (D39): its acceleration is at most this gain times the "
                                       "speed left to the set speed (max(v_des, v_Ef): E3 may lead b above v_des); "
                                       "1.7 = lc_mpc's jerk bound / its acceleration bound, so the bound's own "
                                       "jerk (gain x a) stays within lc_mpc's")
    governor_jerk_mps3: float = param(5.0, "m/s^3", 0.1, 50.0, "the governor's bound falls at most this fast "
                                      "(lc_mpc's jerk bound)")
    governor_cap_rate_mps2: float = param(2.0, "m/s^2", 0.1, 10.0,
                                          "the governor's cap moves at most this fast (when the follower that raised "
                                          "it is gone, it comes down at this rate, not as a step)")
    governor_follower_ttc_s: float = param(4.0, "s", 0.0, 20.0,
                                           "... or the speed of a faster vehicle closing from behind in the ego's "
                                           "lanes or the target lane within this TTC (never held in its way)")
    floor_time_gap_s: float = param(0.5, "s", 0.0, 2.0,
                                    "time-gap floor below every source (D40): the constant-time-gap law (eq. "
                                    "2.2.7) at this h bounds every command against each lead in the ego's path "
                                    "(the lanes it covers, and the target lane in a change), down to the "
                                    "emergency bound; 0 = off")
    cut_in_horizon_s: float = param(1.0, "s", 0.0, 5.0,
                                    "a vehicle ahead whose body is in the ego's lane, or will be within this time "
                                    "at its lateral speed, is a lead (a cut-in, D43) before its centre crosses "
                                    "the line; 0 = the lane of its centre only (the thesis's lead)")
    cut_in_overlap_m: float = param(0.3, "m", 0.05, 2.0, "... by at least this much of its width")
    floor_jerk_mps3: float = param(25.0, "m/s^3", 1.0, 100.0, "how fast braking beyond the comfort bound builds up "
                                   "when the floor needs it (an emergency brake's build-up, about 0.3 s to -8 m/s^2)")
    floor_lambda_per_s: float = param(1.0, "1/s", 0.05, 10.0, "lambda of the floor's law: the spacing error to "
                                      "the floor decays at this rate, so a time gap above the floor stays above it")

    resistance_observer_s: float = param(0.0, "s", 0.0, 10.0,
                                         "time constant of the resistance observer; 0 = off (the plant is eq. "
                                         "2.1.1 with vehicle.yaml, as lc_sim's). On: what eq. 2.1.1 does not "
                                         "explain (other drag, grade, a mass error) is estimated from the measured "
                                         "speed and added to the force, so the ego shows the acceleration asked "
                                         "(run_stack: 0.3 s)")
    resistance_max_n: float = param(6000.0, "N", 0.0, 1.0e5, "bound of the resistance estimate (|.|)")
    resistance_rate_mps3: float = param(0.5, "m/s^3", 0.01, 10.0, "the estimate moves the acceleration by at most "
                                        "this per second (it adds at most this to the jerk)")

    def check(self) -> None:
        if self.envelope_a_max_mps2 < self.a_max_mps2:
            raise ValueError("envelope_a_max_mps2: must not be below a_max_mps2")
        if self.a_min_mps2 < self.emergency_a_min_mps2:
            raise ValueError("emergency_a_min_mps2: must not be weaker than a_min_mps2")
        if not any(abs(self.time_gap_s - h) < 1e-9 for h in self.time_gap_options_s):
            raise ValueError("time_gap_s: must be one of time_gap_options_s")
        if len(self.time_gap_options_s) < 3:
            raise ValueError("time_gap_options_s: at least three selectable time gaps")


@dataclass(frozen=True)
class Lead:
    id: int
    gap_m: float      # bumper to bumper
    v_mps: float


def select_lead(objects: np.ndarray, x_ego: float, ego_length_m: float, lane: int, lane_width_m: float) -> Lead | None:
    """The nearest vehicle ahead (rear bumper ahead of the ego's front bumper) in ``lane``."""
    if objects.size == 0:
        return None
    lanes = np.floor(objects["y"] / lane_width_m).astype(int)
    gap = (objects["x"] - 0.5 * objects["length"]) - (x_ego + 0.5 * ego_length_m)
    # a vehicle alongside (gap < 0 but its front ahead of our front) still blocks the lane
    ahead = (lanes == lane) & (objects["x"] + 0.5 * objects["length"] > x_ego + 0.5 * ego_length_m)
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
                  horizon_s: float, overlap_m: float) -> Lead | None:
    """D43: the nearest vehicle ahead whose body overlaps ``lane`` by at least ``overlap_m`` now, or will at its
    lateral speed within ``horizon_s`` (a cut-in seen coming, not only once its centre is over the line)."""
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
    cand = into & (objects["x"] + 0.5 * objects["length"] > x_ego + 0.5 * ego_length_m)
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


def lead_from_roles(objects: np.ndarray, x_ego: float, ego_length_m: float) -> Lead | None:
    """Vehicle a as lc_perception marked it (so the ACC does not redo the selection)."""
    a = objects[objects["role"] == Role.A]
    if a.size == 0:
        return None
    gap = (a["x"][0] - 0.5 * a["length"][0]) - (x_ego + 0.5 * ego_length_m)
    return Lead(int(a["id"][0]), float(max(gap, 0.0)), float(a["vx"][0]))


@dataclass
class AccInput:
    t_s: float
    x_m: float
    y_m: float
    v_mps: float
    set_speed_mps: float
    objects: np.ndarray | None      # None: no valid object data this step
    left: bool = False
    right: bool = False
    gap_button: bool = False
    mpc_force_n: float | None = None
    mpc_age_s: float = math.inf
    lc_speed_mps: float | None = None   # the maneuver's v_Ef while a change is advised
    degraded: bool = False          # the objects are predicted, not measured, or the driver input is old


@dataclass
class AccOutput:
    state: AccState
    event: str | None
    a_des_mps2: float
    force_n: float
    source: str                      # cruise | approach | follow | mpc | mpc_return | fallback | governor | floor | degraded
    lead: Lead | None
    emergency: bool
    warnings: list = field(default_factory=list)


class AccCore:
    """``state``: where the machine starts (CRUISE; FOLLOW for a vehicle of a formed platoon)."""

    def __init__(self, p: AccParams, vehicle: VehicleParams, tick_s: float, road: RoadParams = RoadParams(),
                 state: AccState = AccState.CRUISE):
        self.p, self.vehicle, self.road, self.dt = p, vehicle, road, tick_s
        self.fsm = AccFsm(state)
        self.pi = CruisePI(p.cruise_omega)
        self.a_prev = 0.0
        self.h = p.time_gap_s
        self.target_lane: int | None = None
        # E4 / E14 by the rule lc_maneuver and lc_mpc use on the same inputs (lc_common.lanechange)
        self.watch = LaneChangeWatch.of(road)
        self._lc_over = False
        self._gap_btn_prev = False
        self.blind: Blind | None = None          # since when the data is bad, and what the ego did then
        self.last_speed: tuple[float, float] | None = None  # (t_s, v_mps): measured, or dead-reckoned without odometry
        self.resistance_n = 0.0                  # the observer's estimate (0 when it is off)
        self._applied: tuple[float, float, float] | None = None   # (t_s, v_mps, force_n) of the last command
        self._mpc_a: float | None = None         # the acceleration of /mpc/cmd accepted last tick (None: not)
        self._last_source = ""
        self._lc_v_ef: float | None = None       # the advised v_Ef of the change in progress
        self._cap: float | None = None           # the governor's speed cap (D39), moving at a bounded rate
        self._follower_cap = False               # ... raised to a faster follower's speed

    def lane_of(self, y_m: float) -> int:
        return lane_index(y_m, self.road.lane_width_m, self.road.lanes)

    def observe(self, t_s: float, v_mps: float) -> None:
        """The resistance observer: over the last period the command was ``force`` and the speed went from v0 to
        v; eq. 2.1.1 explains m (v - v0)/dt = c force - b v0 - r: the rest r is low-pass filtered (time constant
        ``resistance_observer_s``) into ``resistance_n``."""
        p, veh = self.p, self.vehicle
        if p.resistance_observer_s <= 0 or self._applied is None:
            return
        t0, v0, force = self._applied
        dt = t_s - t0
        if not 0 < dt <= 3 * self.dt + 1e-9:         # no measurement over a gap: keep the estimate
            return
        r = veh.transmission_c * force - veh.damping_n_s_per_m * v0 - veh.mass_kg * (v_mps - v0) / dt
        step = dt / (p.resistance_observer_s + dt) * (r - self.resistance_n)
        limit = veh.mass_kg * p.resistance_rate_mps3 * dt
        self.resistance_n += min(max(step, -limit), limit)
        self.resistance_n = min(max(self.resistance_n, -p.resistance_max_n), p.resistance_max_n)

    def force_of(self, a_mps2: float, v_mps: float) -> float:
        """The force that gives the ego ``a_mps2``: eq. 2.1.1 solved for the input, plus the observed resistance."""
        return accel_to_force(self.vehicle, a_mps2, v_mps) + self.resistance_n / self.vehicle.transmission_c

    def update(self, inp: AccInput) -> AccOutput:
        p, warnings, road, ego_length = self.p, [], self.road, self.vehicle.length_m
        self.observe(inp.t_s, inp.v_mps)
        if inp.gap_button and not self._gap_btn_prev:
            opts = p.time_gap_options_s
            i = min(range(len(opts)), key=lambda k: abs(opts[k] - self.h))
            self.h = opts[(i + 1) % len(opts)]
        self._gap_btn_prev = inp.gap_button
        lane = self.lane_of(inp.y_m)
        have_objects = inp.objects is not None
        objs = inp.objects if have_objects else np.zeros(0, dtype=[("x", "f8")])
        if not have_objects:
            lead = None
        else:
            lead = (lead_from_roles(objs, inp.x_m, ego_length) if "role" in objs.dtype.names
                    else select_lead(objs, inp.x_m, ego_length, lane, road.lane_width_m))
            # D34: straddling a line (an abort, a drift) the vehicle ahead in the other lane is in
            # the path too; by the centre's lane alone the ACC would "lose" it and cruise at it
            for other in covered_lanes(inp.y_m, self.vehicle.width_m, road.lane_width_m, road.lanes):
                if other != lane:
                    lead = nearest(lead, select_lead(objs, inp.x_m, ego_length, other, road.lane_width_m))
            if "vy" in objs.dtype.names:
                lead = nearest(lead, select_cut_in(objs, inp.x_m, ego_length, lane, road.lane_width_m,
                                                   p.cut_in_horizon_s, p.cut_in_overlap_m))
        lc = self.watch.update(inp.left, inp.right, inp.y_m)
        if lc is not None and lc.kind == "ignored":
            warnings.append(f"{lc.reason}: ignored")
        lc_cmd = lc is not None and lc.kind == "start"
        if lc is not None and lc.kind in ("end", "abort"):
            self._lc_over = True
        # E14 once the ego is in the lane and the MPC has released it (it settles the ego on the
        # plan's end state first: lc_mpc's settle phase; without an MPC at once)
        lc_done = self._lc_over and inp.mpc_force_n is None
        if lc_cmd:
            self.target_lane, self._lc_over = lc.target_lane, False
        ev = events(lead.gap_m if lead else None, inp.v_mps, lead.v_mps if lead else None, self.h,
                    p.d_max_time_s, p.d_tol_m, p.v_tol_mps, lc_cmd, lc_done)
        event = self.fsm.update(ev)
        state = self.fsm.state
        if event == "E14":
            self.target_lane, self._lc_over = None, False

        v = inp.v_mps
        ttc = ttc_s(lead.gap_m, v, lead.v_mps) if lead else math.inf
        emergency = ttc < p.emergency_ttc_s
        lo = p.emergency_a_min_mps2 if emergency else p.a_min_mps2
        v_ref = inp.set_speed_mps
        if state is AccState.LANE_CHANGE:
            # the change was planned to end at v_Ef (Table 3.3); E3 lets it exceed v_des by up to v_T (D28). The
            # advice of the change holds it until E14 (lc_maneuver's advice ends with the lateral end, lc_mpc
            # settles the ego on v_Ef after it: D32)
            if inp.lc_speed_mps is not None:
                self._lc_v_ef = inp.lc_speed_mps
            if self._lc_v_ef is not None:
                v_ref = max(v_ref, self._lc_v_ef)
        else:
            self._lc_v_ef = None
        a_cruise = self.pi.update(v_ref, v, self.dt, self.a_prev, lo, p.a_max_mps2)
        a, source = a_cruise, "cruise"
        # the leads in the ego's path: its lane(s), and in a change the target lane
        path = [lead]
        if state is AccState.LANE_CHANGE and have_objects and self.target_lane is not None and self.target_lane != lane:
            path.append(select_lead(objs, inp.x_m, ego_length, self.target_lane, road.lane_width_m))
        if state is AccState.APPROACH and lead:
            a, source = min(a_cruise, approach_accel(lead.gap_m, v, lead.v_mps, self.h, p.approach_omega)), "approach"
        elif state is AccState.FOLLOW and lead:
            a, source = min(a_cruise, ctg_accel(lead.gap_m, v, lead.v_mps, self.h, p.ctg_lambda)), "follow"
        elif state is AccState.LANE_CHANGE:
            fresh = inp.mpc_force_n is not None and inp.mpc_age_s <= p.mpc_timeout_periods * self.dt + 1e-9
            if fresh and emergency:
                # the MPC's gap constraint is soft: below the emergency TTC the arbiter's own law brakes
                warnings.append("emergency TTC in LANE_CHANGE: own law overrides /mpc/cmd")
                fresh = False
            if fresh:
                a_mpc = force_to_accel(self.vehicle, inp.mpc_force_n, v)
                # its step from lc_mpc's last accepted command (the governor or the floor may have applied less:
                # the minimum of two continuous commands is continuous), else from what was applied
                step = abs(a_mpc - (self.a_prev if self._mpc_a is None else self._mpc_a))
                if not p.emergency_a_min_mps2 <= a_mpc <= p.envelope_a_max_mps2 or \
                        step > p.envelope_jerk_mps3 * self.dt + 1e-9:
                    # outside the envelope: a forged or broken command is not forwarded, and the limiter's memory
                    # (a_prev) never takes it; the fallback law goes on from the acceleration applied last
                    warnings.append(f"/mpc/cmd refused: {inp.mpc_force_n:.6g} N is {a_mpc:.3g} m/s^2, a step of "
                                    f"{step:.3g} m/s^2 (envelope "
                                    f"[{p.emergency_a_min_mps2:g}, {p.envelope_a_max_mps2:g}] m/s^2, "
                                    f"{p.envelope_jerk_mps3:g} m/s^3)")
                    fresh = False
            self._mpc_a = a_mpc if fresh else None
            if fresh:
                a, source = a_mpc, "mpc"
            else:
                # own laws, against the nearer lead of the current and the target lane
                a, source = a_cruise, "fallback"
                for ld in filter(None, path):
                    # the short time gap lets the ego reach the planned v_Ef (e.g. to lead a faster b,
                    # E3) while never closing on a lead below 0.8 s; the driver's h returns after E14 (D28)
                    a = min(a, ctg_accel(ld.gap_m, v, ld.v_mps, min(self.h, p.lc_time_gap_s), p.ctg_lambda))
                    emergency = emergency or ttc_s(ld.gap_m, v, ld.v_mps) < p.emergency_ttc_s
                if not any(w.startswith("/mpc/cmd refused") for w in warnings):
                    warnings.append("no fresh /mpc/cmd in LANE_CHANGE: own following/cruise law in charge")
        if state is not AccState.LANE_CHANGE:
            self._mpc_a, self._cap, self._follower_cap = None, None, False
        if source == "mpc":
            # D39: no controller takes the ego above the set speed (max(v_des, v_Ef), as the cruise law's v_ref),
            # nor holds it below a faster vehicle closing from behind in its path (lc_mpc's D33 keeps it ahead)
            target = v_ref
            lanes = set(covered_lanes(inp.y_m, self.vehicle.width_m, road.lane_width_m, road.lanes))
            if self.target_lane is not None:
                lanes.add(self.target_lane)
            closing = False
            for ln in sorted(lanes) if have_objects else ():
                f = select_follower(objs, inp.x_m, ego_length, ln, road.lane_width_m)
                # a faster follower closing within the TTC (out again at 1.5 times it: no chattering)
                limit = p.governor_follower_ttc_s * (1.5 if self._follower_cap else 1.0)
                if f is not None and f.v_mps > v and ttc_s(f.gap_m, f.v_mps, v) < limit:
                    target, closing = max(target, f.v_mps), True
            self._follower_cap = closing
            # the cap moves at most governor_cap_rate_mps2 (it starts at the speed: no braking step at the start)
            prev = max(target, v) if self._cap is None else self._cap
            step = p.governor_cap_rate_mps2 * self.dt
            cap = self._cap = min(max(target, prev - step), prev + step)
            # continuous in v, so it adds no step: the speed approaches the cap as exp(-gain t), the bound's jerk
            # gain x a <= lc_mpc's 5 m/s^3; a falling cap (a follower gone) is followed at most that fast too
            bound = max(p.governor_gain_per_s * (cap - v), self.a_prev - p.governor_jerk_mps3 * self.dt)
            if bound < a:
                a, source = bound, "governor"
        floor, below = math.inf, False
        if p.floor_time_gap_s > 0:
            for ld in filter(None, path):
                a_floor = ctg_accel(ld.gap_m, v, ld.v_mps, p.floor_time_gap_s, p.floor_lambda_per_s)
                floor = min(floor, a_floor)
                below = below or ld.gap_m < p.floor_time_gap_s * v
                if a_floor < a:
                    # D40: eq. 2.2.7 at h_floor gives delta' = -lambda delta: a time gap above the floor stays
                    # above it as long as the braking is physically there (down to the emergency bound)
                    a, source = a_floor, "floor"
            if source == "floor":
                warnings.append(f"time-gap floor: braking at {a:.3g} m/s^2 to keep {p.floor_time_gap_s:g} s")
        if source == "mpc" and self._last_source == "floor" and \
                abs(a - self.a_prev) > p.envelope_jerk_mps3 * self.dt + 1e-9:
            # back from the floor's braking: lc_mpc's command is continuous with its own
            # last one, not with what was applied; the ACC's jerk limiter takes the ego back to it
            source = "mpc_return"
        blind = not have_objects or inp.degraded
        if blind:
            a, source = self._degraded_accel(inp.t_s, v, a), "degraded"
        else:
            self.blind = None
        if source == "mpc":
            # forwarded as it is: the MPC enforces its own force, force-rate and speed
            # constraints (eq. 5.1.14-5.1.15); the arbiter only chooses who is in charge
            # (plus the observed resistance its model does not know: 0 with the observer off)
            force = inp.mpc_force_n + self.resistance_n / self.vehicle.transmission_c
        elif source == "governor":
            # the lower of lc_mpc's command and a bound continuous in v: continuous itself, jerk <= max of theirs
            force = self.force_of(a, v)
        else:
            # the floor needs more than the comfort bound to keep the time gap from falling below it: braking may
            # then go to the emergency bound.  A gap already below it (a driver who changed into one) is opened
            # within the comfort bound (and the emergency TTC's): the floor is kept, not restored by force
            floored = floor < p.a_min_mps2 and a < p.a_min_mps2 and not below
            lo = p.emergency_a_min_mps2 if emergency or floored else p.a_min_mps2
            a = min(max(a, lo), p.a_max_mps2)
            j = jerk_limit_mps3(v, p.jerk_low_speed_mps3, p.jerk_high_speed_mps3) * self.dt
            if p.resistance_observer_s > 0:
                j = max(j - p.resistance_rate_mps3 * self.dt, 0.5 * j)   # the observer may add its rate
            if floored and a < self.a_prev:
                a = max(a, self.a_prev - p.floor_jerk_mps3 * self.dt)    # braking builds up as fast as brakes do
            elif emergency and a < self.a_prev:
                a = max(a, self.a_prev - 4.0 * j)  # braking may build up faster, but not as a step
            else:
                a = rate_limit(a, self.a_prev, j)
            if source == "degraded":
                a = min(a, 0.0)  # blind: stop accelerating now; comfort (jerk) comes second
            force = self.force_of(a, v)
        self.a_prev = a
        self._last_source = source if source != "mpc_return" else "floor"
        self.last_speed = (inp.t_s, v)
        self._applied = (inp.t_s, v, force)
        return AccOutput(state, event, a, force, source, lead, emergency, warnings)

    # -- degraded data (docs/interfaces.md, "Degraded inputs") -----------------------
    def _degraded_accel(self, t_s: float, v: float, a_law: float) -> float:
        """Bad or missing object data or driver input: never accelerate; keep at least the braking of the moment
        the data went bad; after ``degraded_hold_s`` brake at least ``degraded_a_mps2`` down to
        ``degraded_speed_fraction`` of the speed of that moment; then hold."""
        p = self.p
        if self.blind is None:
            self.blind = Blind(t_s, v, min(self.a_prev, 0.0))
        b = self.blind
        a = min(a_law, 0.0)
        if v > p.degraded_speed_fraction * b.v_mps:
            a = min(a, b.a_mps2)
            if t_s - b.t_s >= p.degraded_hold_s - 1e-9:
                a = min(a, p.degraded_a_mps2)
        return a

    def without_odometry(self, t_s: float) -> float:
        """The force of a step without valid odometry: the last command decays (jerk-limited) to the gentle
        braking ``degraded_a_mps2`` (harder braking is kept) on the speed dead-reckoned from the last odometry,
        until that estimate is down to ``degraded_speed_fraction`` of it; then the ego holds.  No odometry yet:
        no force."""
        p = self.p
        if self.last_speed is None:
            return 0.0
        t_prev, v_prev = self.last_speed
        if self.blind is None:
            self.blind = Blind(t_prev, v_prev, min(self.a_prev, 0.0))
        v = max(v_prev + self.a_prev * max(t_s - t_prev, 0.0), 0.0)
        j = jerk_limit_mps3(v, p.jerk_low_speed_mps3, p.jerk_high_speed_mps3) * self.dt
        if v > p.degraded_speed_fraction * self.blind.v_mps:
            a = min(self.a_prev, max(p.degraded_a_mps2, self.a_prev - j), 0.0)
        else:
            a = min(self.a_prev + j, 0.0)
        self.a_prev, self.last_speed, self._applied = a, (t_s, v), None
        return self.force_of(a, v)


@dataclass(frozen=True)
class Blind:
    t_s: float        # when the data went bad
    v_mps: float      # the speed then
    a_mps2: float     # the braking then (<= 0)
