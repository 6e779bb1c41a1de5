"""The vehicle-following state machine of thesis section 2.3 (Fig. 2.6, Tables 2.2-2.3).

States CRUISE, APPROACH, FOLLOW, LANE_CHANGE.  Events, on the bumper gap e to the
lead (the nearest vehicle ahead in the ego's lane) and the speeds V_x (ego), V_p
(lead):

* E1: e <= d_max and V_x > V_p                      (enter area B: approach)
* E2: e > d_max and V_x <= V_p, or no lead at all   (back to cruise)
* E3: d_set- <= e <= d_set+ and |V_x - V_p| < V_tol (area C: follow; AND, D5; d_set-, D37)
* E4: lane change commanded (rising edge of an indicator towards an existing lane)
* E14: lane change finished: |y - y_target| < tol   (thesis Table 3.2's E14)

with d_max = T * V_x (T = 3 s) and d_set+- = h * V_x +- d_tol (eq. 2.2.4 on bumper gaps).
``update()`` checks the global exits first (E4, then E14 or E2), then one branch per
state, and returns the event that caused a transition (or None).

E14 hands over to the state the new lane's events call for (D36): FOLLOW on E3, APPROACH
on E1 or with the lead inside d_set+ (too close to cruise), else CRUISE (section 2.4:
"back to cruise control states", its target lane being empty).  lc_mpc ends a change
behind b at v_Ef = v_b, in area C or closer (down to the 0.5 s TIV lc_maneuver plans
with); Fig. 2.6 has no edge from CRUISE to FOLLOW and E1 needs V_x > V_p, so back in
CRUISE the ego would first speed up towards b until it is faster than b.

Below d_set- the ego is not in area C (Table 2.2: the band of "tolerance for oscillation"
around d_set) but too close - a cut-in, a short hand-back.  Section 2.2.4's transitional
controller is there for that case; the CTG law given a 20 m spacing error asks for an
opening speed lambda * delta of 8 m/s and brakes at the comfort bound to far below the
lead's speed (D37).
"""
from __future__ import annotations

from dataclasses import dataclass

from lc_common.contract import AccState  # the states are part of the topic contract (/acc/state)

__all__ = ["AccFsm", "AccState", "AccTransitions", "Events", "events"]


@dataclass(frozen=True)
class Events:
    e1: bool = False
    e2: bool = False
    e3: bool = False
    e4: bool = False
    e14: bool = False
    near: bool = False     # the lead inside d_set+ (area C or closer)


def events(gap_m: float | None, v_ego: float, v_lead: float | None, h_s: float, t_dmax_s: float,
           d_tol_m: float, v_tol_mps: float, lc_command: bool, lc_done: bool) -> Events:
    """Table 2.3's events (plus E14) from the current measurements."""
    if gap_m is None or v_lead is None:
        return Events(e2=True, e4=lc_command, e14=lc_done)
    d_max = t_dmax_s * v_ego
    d_set_plus, d_set_minus = h_s * v_ego + d_tol_m, h_s * v_ego - d_tol_m
    return Events(
        e1=gap_m <= d_max and v_ego > v_lead,
        e2=gap_m > d_max and v_ego <= v_lead,
        e3=d_set_minus <= gap_m <= d_set_plus and abs(v_ego - v_lead) < v_tol_mps,
        e4=lc_command,
        e14=lc_done,
        near=gap_m <= d_set_plus,
    )


class AccFsm:
    def __init__(self, state: AccState = AccState.CRUISE) -> None:
        self.state = state

    def update(self, ev: Events) -> str | None:
        """Advance one step; returns the name of the event that fired a transition."""
        s = self.state
        # global exits first
        if ev.e4 and s is not AccState.LANE_CHANGE:
            self.state = AccState.LANE_CHANGE
            return "E4"
        if s is AccState.LANE_CHANGE:
            if ev.e14:
                self.state = (AccState.FOLLOW if ev.e3 else AccState.APPROACH if ev.e1 or ev.near
                              else AccState.CRUISE)
                return "E14"
            return None
        if ev.e2 and s is not AccState.CRUISE:
            self.state = AccState.CRUISE
            return "E2"
        # one branch per state
        if s is AccState.CRUISE:
            if ev.e1:
                self.state = AccState.APPROACH
                return "E1"
        elif s is AccState.APPROACH:
            if ev.e3:
                self.state = AccState.FOLLOW
                return "E3"
        return None


class AccTransitions:
    """The FSM stage of lc_acc's pipeline: the lane-change watch (E4 on the indicator's rising edge towards an
    existing lane, E14 once the ego is in the target lane and lc_mpc has released it: its settle phase first,
    without an MPC at once), Table 2.3's events on the lead, and the machine.  ``target_lane``: the lane of the
    change in progress (None outside one)."""

    def __init__(self, watch, state: AccState = AccState.CRUISE):
        self.watch, self.fsm = watch, AccFsm(state)
        self.target_lane: int | None = None
        self._lc_over = False

    def update(self, left: bool, right: bool, y_m: float, mpc_active: bool, lead, v_mps: float, h_s: float,
               p, warnings: list, t_s: float | None = None) -> tuple[AccState, str | None]:
        lc = self.watch.update(left, right, y_m, t_s)
        if lc is not None and lc.kind == "ignored":
            warnings.append(f"{lc.reason}: ignored")
        lc_cmd = lc is not None and lc.kind == "start"
        if lc is not None and lc.kind in ("end", "abort"):
            self._lc_over = True
        lc_done = self._lc_over and not mpc_active
        if lc_cmd:
            self.target_lane, self._lc_over = lc.target_lane, False
        ev = events(lead.gap_m if lead else None, v_mps, lead.v_mps if lead else None, h_s,
                    p.d_max_time_s, p.d_tol_m, p.v_tol_mps, lc_cmd, lc_done)
        event = self.fsm.update(ev)
        if event == "E14":
            self.target_lane, self._lc_over = None, False
        return self.fsm.state, event
