"""ACC core and longitudinal arbiter: one ``update()`` per control period, no messaging.

``AccCore.update`` is a pipeline of named stages, each in its own module with its own tests:

1. **leads** (:mod:`.leads`): vehicle a, the vehicle ahead in the other lane while straddling (D34), cut-ins (D43),
   none beside the ego that it clears sooner by driving on (D48), the target lane's lead during a change, and the
   next lane's while the ego moves toward it before a change is seen (D49, the floor's only);
2. **FSM** (:mod:`.fsm`): Table 2.3's events, E4 / E14, Fig. 2.6's machine;
3. **the state's law** (:mod:`.controllers`, section 2.2): cruise PI, transitional, constant time gap, never above
   the cruise command (so the ego never exceeds the set speed); in LANE_CHANGE lc_mpc's force while its gate
   (:class:`.arbiter.MpcGate`: fresh, no emergency, inside the envelope) lets it through, else the fallback law
   against the nearer lead of the current and the target lane;
4. **the arbiter's bounds** (:mod:`.arbiter`): the governor (D39), the time-gap floor (D40, aimed 0.05 s above
   its 0.5 s), degraded input;
5. **the limiter** (:mod:`.limiter`): comfort and emergency bounds, jerk;
6. **the force**: eq. 2.1.1 solved for the input, plus the observed resistance.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from lc_common import rules
from lc_common.indicators import ttc_s
from lc_common.lanechange import LaneChangeWatch
from lc_common.params import param
from lc_common.road import RoadParams, lane_centre, lane_index
from lc_common.vehicle import VehicleParams

from .arbiter import Blind, Degraded, Governor, MpcGate, fallback_law, time_gap_floor
from .controllers import CruisePI, accel_to_force, approach_accel, ctg_accel, jerk_limit_mps3
from .fsm import AccState, AccTransitions
from .leads import (Lead, Passing, covered_lanes, lead_from_roles, nearest, path_lead, path_leads, select_cut_in,
                    select_follower, select_lead)
from .limiter import limit_accel

__all__ = ["AccCore", "AccInput", "AccOutput", "AccParams", "AccState", "Blind", "Lead", "covered_lanes",
           "lead_from_roles", "nearest", "select_cut_in", "select_follower", "select_lead"]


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
    pass_alongside: bool = param(True, "", doc="D48: a vehicle beside the ego's path (no lateral overlap yet) that "
                                 "braking at the emergency bound cannot stay behind is not a lead when driving "
                                 "on clears it sooner (and, while it is ahead, before its side can reach the "
                                 "ego's): a slower car moving over beside the ego is passed, as R157's careful "
                                 "driver does; false = the thesis's and D43's lead, braked for wherever it is")
    drift_vy_mps: float = param(0.3, "m/s", 0.0, 3.0, "issue 31: while the ego moves toward the next lane this "
                                "fast (off its lane centre toward it) and no change is seen yet, the vehicle ahead "
                                "there is in the time-gap floor's path; 0 = off")
    drift_comfort_only: bool = param(False, "", doc="D49: true = the floor brakes for that vehicle only down to "
                                     "the comfort bound (a_min_mps2), as for a target-lane vehicle before the ego "
                                     "has left its lane (issue 30's class 5); false = down to the emergency bound: "
                                     "on unsignalled_unsafe the comfort bound lets the ego in at 0.17 s instead "
                                     "of 0.97 s (docs/thesis-deviations.md, D49)")
    advised_brake_bound: bool = param(False, "", doc="D51 (regulation): while a change is advised and braking at "
                                      "lc_common.rules.ADVISED_BRAKE_MPS2 keeps the ego ADVISED_TIME_GAP_S behind "
                                      "its lead, the approach and following laws brake no harder than that, so the "
                                      "change starts within R171 6.2.4.3's 2 m/s^2; false = the thesis's laws")
    floor_jerk_mps3: float = param(25.0, "m/s^3", 1.0, 100.0, "how fast braking beyond the comfort bound builds up "
                                   "when the floor needs it (an emergency brake's build-up, about 0.3 s to -8 m/s^2)")
    release_jerk_mps3: float = param(0.0, "m/s^3", 0.0, 100.0, "D54: braking beyond the comfort bound is released "
                                     "this fast, up to the bound, once the law asks for less (as it built up; "
                                     "shipped 25); 0 = at the comfort jerk, as before D54 and in the ACC-driven "
                                     "traffic, which held -8 m/s^2 for 1-2 s after the threat had gone (issue 30's "
                                     "class 5)")
    floor_lambda_per_s: float = param(1.0, "1/s", 0.05, 10.0, "lambda of the floor's law: the spacing error to "
                                      "the floor decays at this rate, so a time gap above the floor stays above it")
    floor_margin_s: float = param(0.05, "s", 0.0, 0.5, "the floor's law aims this far above floor_time_gap_s, so "
                                  "the jerk-limited build-up of its braking is spent above the floor (issue 30's "
                                  "class 4: 0 undershot it by up to 1.6 %)")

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
    """One ``update()`` per control period: a pipeline of named stages (each a function or a small class of its
    own, unit-tested alone), no messaging.  ``state``: where the machine starts (CRUISE; FOLLOW for a vehicle of a
    formed platoon)."""

    def __init__(self, p: AccParams, vehicle: VehicleParams, tick_s: float, road: RoadParams = RoadParams(),
                 state: AccState = AccState.CRUISE):
        self.p, self.vehicle, self.road, self.dt = p, vehicle, road, tick_s
        # E4 / E14 by the rule lc_maneuver and lc_mpc use on the same inputs (lc_common.lanechange)
        self.transitions = AccTransitions(LaneChangeWatch.of(road), state)
        self.fsm = self.transitions.fsm
        self.pi = CruisePI(p.cruise_omega)
        self.gate, self.governor = MpcGate(p, vehicle, tick_s), Governor(p, vehicle, road, tick_s)
        self.degraded = Degraded(p)
        self.a_prev = 0.0
        self.h = p.time_gap_s
        self._gap_btn_prev = False
        self.last_speed: tuple[float, float] | None = None  # (t_s, v_mps): measured, or dead-reckoned without odometry
        self.resistance_n = 0.0                  # the observer's estimate (0 when it is off)
        self._applied: tuple[float, float, float] | None = None   # (t_s, v_mps, force_n) of the last command
        self._last_source = ""
        self._y_last: tuple[float, float] | None = None   # (t_s, y_m) of the previous tick: the ego's lateral speed
        self._lc_v_ef: float | None = None       # the advised v_Ef of the change in progress

    @property
    def target_lane(self) -> int | None:
        return self.transitions.target_lane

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
        p, v, objs, warnings = self.p, inp.v_mps, inp.objects, []
        self.observe(inp.t_s, v)
        self._gap_button(inp.gap_button)
        lane = self.lane_of(inp.y_m)
        # 1. the leads (vehicle a, D34's straddling, D43's cut-ins)
        lead = None if objs is None else path_lead(objs, inp.x_m, inp.y_m, lane, self.vehicle.length_m,
                                                   self.vehicle.width_m, self.road, p.cut_in_horizon_s,
                                                   p.cut_in_overlap_m,
                                                   Passing(v, p.emergency_a_min_mps2, inp.y_m, self.vehicle.width_m)
                                                   if p.pass_alongside else None)
        # 2. the FSM (Fig. 2.6 with E4 / E14)
        state, event = self.transitions.update(inp.left, inp.right, inp.y_m, inp.mpc_force_n is not None, lead, v,
                                               self.h, p, warnings, inp.t_s)
        emergency = lead is not None and ttc_s(lead.gap_m, v, lead.v_mps) < p.emergency_ttc_s
        v_ref = self._speed_reference(state, inp)
        a_cruise = self.pi.update(v_ref, v, self.dt, self.a_prev,
                                  p.emergency_a_min_mps2 if emergency else p.a_min_mps2, p.a_max_mps2)
        target = self.target_lane if state is AccState.LANE_CHANGE else None
        path = path_leads(objs, inp.x_m, lane, lead, target, self.vehicle.length_m, self.road.lane_width_m)
        drift = self._drift_lane(inp, lane)
        # issue 31 (D49): moving toward the next lane with no change seen yet (no indicator, or before the lateral
        # motion counts as one), the vehicle ahead there is the floor's too
        drift_lead = None if drift is None or target is not None or objs is None else \
            select_lead(objs, inp.x_m, self.vehicle.length_m, drift, self.road.lane_width_m)
        # 3. the state's law (in LANE_CHANGE: lc_mpc through its gate, else the fallback)
        a, source, emergency = self._law(state, inp, lead, path, a_cruise, emergency, warnings)
        # 4. the arbiter's bounds below every source: the governor (D39), the time-gap floor (D40)
        if source == "mpc":
            bound = self.governor.bound(objs, inp.x_m, inp.y_m, v, v_ref, self.target_lane, self.a_prev)
            if bound < a:
                a, source = bound, "governor"
        floor, below = time_gap_floor(path, v, p)
        # a gap the ego is making by steering in is restored (down to the emergency bound), not "handed over"
        drift_floor = time_gap_floor([drift_lead], v, p)[0]
        floor = min(floor, max(drift_floor, p.a_min_mps2) if p.drift_comfort_only else drift_floor)
        if floor < a:
            a, source = floor, "floor"
            warnings.append(f"time-gap floor: braking at {a:.3g} m/s^2 to keep {p.floor_time_gap_s:g} s")
        if source == "mpc" and self._last_source == "floor" and \
                abs(a - self.a_prev) > p.envelope_jerk_mps3 * self.dt + 1e-9:
            # back from the floor's braking: lc_mpc's command is continuous with its own
            # last one, not with what was applied; the ACC's jerk limiter takes the ego back to it
            source = "mpc_return"
        # ... and degraded input: never faster
        if objs is None or inp.degraded:
            a, source = self.degraded.accel(inp.t_s, v, a, self.a_prev), "degraded"
        else:
            self.degraded.clear()
        # 5. the limiter and 6. the force
        a, force = self._force(a, source, v, inp.mpc_force_n, emergency,
                               floored=floor < p.a_min_mps2 and a < p.a_min_mps2 and not below)
        self.a_prev = a
        self._last_source = source if source != "mpc_return" else "floor"
        self.last_speed = (inp.t_s, v)
        self._applied = (inp.t_s, v, force)
        return AccOutput(state, event, a, force, source, lead, emergency, warnings)

    def _drift_lane(self, inp: AccInput, lane: int) -> int | None:
        """The lane the ego is moving toward (``drift_vy_mps`` or faster, off its lane centre toward it), else
        None.  Lane keeping wanders at a few cm/s; a lane change's lateral speed passes 0.3 m/s about 0.6 s after
        the driver starts to steer, about 0.7 s before the lateral motion is taken as a change (D47)."""
        last, self._y_last = self._y_last, (inp.t_s, inp.y_m)
        if self.p.drift_vy_mps <= 0 or last is None or not 0 < inp.t_s - last[0] <= 3 * self.dt + 1e-9:
            return None
        vy = (inp.y_m - last[1]) / (inp.t_s - last[0])
        side = 1 if vy > 0 else -1
        off = (inp.y_m - lane_centre(lane, self.road.lane_width_m)) * side
        target = lane + side
        if abs(vy) >= self.p.drift_vy_mps and off > 0 and 0 <= target < self.road.lanes:
            return target
        return None

    def _gap_button(self, pressed: bool) -> None:
        """The time-gap button's rising edge selects the next of ``time_gap_options_s``."""
        if pressed and not self._gap_btn_prev:
            opts = self.p.time_gap_options_s
            i = min(range(len(opts)), key=lambda k: abs(opts[k] - self.h))
            self.h = opts[(i + 1) % len(opts)]
        self._gap_btn_prev = pressed

    def _speed_reference(self, state: AccState, inp: AccInput) -> float:
        """The cruise law's v_ref: the set speed; in a change the planned v_Ef when higher (Table 3.3): E3 lets it
        exceed v_des by up to v_T (D28).  The change's advice holds it until E14 (lc_maneuver's advice ends with
        the lateral end, lc_mpc settles the ego on v_Ef after it: D32)."""
        v_ref = inp.set_speed_mps
        if state is AccState.LANE_CHANGE:
            if inp.lc_speed_mps is not None:
                self._lc_v_ef = inp.lc_speed_mps
            if self._lc_v_ef is not None:
                v_ref = max(v_ref, self._lc_v_ef)
        else:
            self._lc_v_ef = None
        return v_ref

    def _law(self, state: AccState, inp: AccInput, lead: Lead | None, path: list, a_cruise: float,
             emergency: bool, warnings: list) -> tuple[float, str, bool]:
        """Section 2.2's law of the state, never above the cruise command (so never above the set speed); in
        LANE_CHANGE lc_mpc's command when its gate lets it through, else the fallback law (D28)."""
        p, v = self.p, inp.v_mps
        if state is not AccState.LANE_CHANGE:
            self.gate.reset()
            self.governor.reset()
            if state is AccState.APPROACH and lead:
                a = approach_accel(lead.gap_m, v, lead.v_mps, self.h, p.approach_omega)
                return min(a_cruise, self._advised_bound(a, inp, lead, emergency)), "approach", emergency
            if state is AccState.FOLLOW and lead:
                a = ctg_accel(lead.gap_m, v, lead.v_mps, self.h, p.ctg_lambda)
                return min(a_cruise, self._advised_bound(a, inp, lead, emergency)), "follow", emergency
            return a_cruise, "cruise", emergency
        a_mpc = self.gate.accept(inp.mpc_force_n, inp.mpc_age_s, v, emergency, self.a_prev, warnings)
        if a_mpc is not None:
            return a_mpc, "mpc", emergency
        a, emergency = fallback_law(path, v, a_cruise, min(self.h, p.lc_time_gap_s), p, emergency)
        if not any(w.startswith("/mpc/cmd refused") for w in warnings):
            warnings.append("no fresh /mpc/cmd in LANE_CHANGE: own following/cruise law in charge")
        return a, "fallback", emergency

    def _advised_bound(self, a: float, inp: AccInput, lead: Lead, emergency: bool) -> float:
        """D51: while a change is advised (``inp.lc_speed_mps``), the law brakes at most ADVISED_BRAKE_MPS2 when that
        keeps the ego ADVISED_TIME_GAP_S behind the lead (rules.brake_need_mps2), so the change the driver starts
        begins within R171 6.2.4.3's 2 m/s^2; never in an emergency, and the floor below stays as it is."""
        if not self.p.advised_brake_bound or inp.lc_speed_mps is None or emergency:
            return a
        need = rules.brake_need_mps2(lead.gap_m, inp.v_mps, lead.v_mps, rules.ADVISED_TIME_GAP_S)
        return max(a, -rules.ADVISED_BRAKE_MPS2) if need <= rules.ADVISED_BRAKE_MPS2 else a

    def _force(self, a: float, source: str, v: float, mpc_force_n: float | None, emergency: bool,
               floored: bool) -> tuple[float, float]:
        """The applied acceleration and the one force the plant applies.  lc_mpc's is forwarded as it is: the MPC
        enforces its own force, force-rate and speed constraints (eq. 5.1.14-5.1.15), the arbiter only chooses who
        is in charge (plus the observed resistance its model does not know: 0 with the observer off).  The
        governor's bound is continuous itself (jerk <= max of theirs).  Every other source goes through the
        limiter; ``floored``: the floor needs more than the comfort bound to keep the time gap from falling below
        it, so braking may go to the emergency bound (a gap already below it, a driver who changed into one, is
        opened within the comfort bound and the emergency TTC's: the floor is kept, not restored by force)."""
        if source == "mpc":
            return a, mpc_force_n + self.resistance_n / self.vehicle.transmission_c
        if source != "governor":
            a = limit_accel(a, self.a_prev, v, self.p, self.dt, emergency, floored, source == "degraded")
        return a, self.force_of(a, v)

    def without_odometry(self, t_s: float) -> float:
        """The force of a step without valid odometry: the last command decays (jerk-limited) to the gentle
        braking ``degraded_a_mps2`` (harder braking is kept) on the speed dead-reckoned from the last odometry,
        until that estimate is down to ``degraded_speed_fraction`` of it; then the ego holds.  No odometry yet:
        no force."""
        p = self.p
        if self.last_speed is None:
            return 0.0
        t_prev, v_prev = self.last_speed
        blind = self.degraded.since(t_prev, v_prev, self.a_prev)
        v = max(v_prev + self.a_prev * max(t_s - t_prev, 0.0), 0.0)
        j = jerk_limit_mps3(v, p.jerk_low_speed_mps3, p.jerk_high_speed_mps3) * self.dt
        if v > p.degraded_speed_fraction * blind.v_mps:
            a = min(self.a_prev, max(p.degraded_a_mps2, self.a_prev - j), 0.0)
        else:
            a = min(self.a_prev + j, 0.0)
        self.a_prev, self.last_speed, self._applied = a, (t_s, v), None
        return self.force_of(a, v)
