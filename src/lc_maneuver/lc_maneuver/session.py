"""lc_maneuver's tick, ROS-free: the decision, the driver's advice and the planner's request.

Besides the decision of chapter 3 (``ManeuverCore``) a tick has a second, small state machine:
whether the change the driver is steering is the one the system advised.

``Commitment`` (an Enum FSM, one ``update()`` per tick, transitions logged with their event):

* FREE: the decision is made afresh every tick (phase ``advise`` or ``none``).
* COMMITTED: the driver began (indicator rising edge, lc_common.lanechange) a change the system
  advised on that side: that decision is held (phase ``start`` on the tick it began, then ``hold``)
  until the change ends or is aborted, so the plan driven is the plan of the start.
* HELD_OVER: a change just ended or was aborted with the indicator still on: that indicator is not a
  new intention, so it is not taken as signalling (no ERROR advice) until the driver releases it.
"""
from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field, replace

import numpy as np

from lc_common.contract import (ABORT_EVENT, Advice, AdviceLevel, Diag, DriverInput, ManeuverState, ObjectList, Odom,
                                Phase, Request, Role)
from lc_common.lanechange import LaneChangeWatch
from lc_common.road import RoadParams, lane_index
from lc_common.vehicle import VehicleParams

from .advice import AdviceFilter
from .fsm import Car, Decision, ManeuverCore, ManeuverParams, Situation


class Commitment(enum.Enum):
    FREE = "FREE"
    COMMITTED = "COMMITTED"
    HELD_OVER = "HELD_OVER"


class CommitEvent(enum.Enum):
    STARTED = "started"                        # the driver began the change advised on that side
    ENDED_SIGNALLING = "ended_signalling"      # the change ended or was aborted, an indicator still on
    ENDED = "ended"                            # the change ended or was aborted, no indicator on
    INDICATOR_OFF = "indicator_off"            # no indicator on (nothing else happened)
    TICK = "tick"                              # nothing of the above


#: state x event -> next state (an event missing from a row leaves the state as it is)
COMMIT_TABLE = {
    Commitment.FREE: {CommitEvent.STARTED: Commitment.COMMITTED, CommitEvent.ENDED_SIGNALLING: Commitment.HELD_OVER},
    Commitment.COMMITTED: {CommitEvent.ENDED_SIGNALLING: Commitment.HELD_OVER, CommitEvent.ENDED: Commitment.FREE},
    Commitment.HELD_OVER: {CommitEvent.STARTED: Commitment.COMMITTED, CommitEvent.ENDED: Commitment.FREE,
                           CommitEvent.INDICATOR_OFF: Commitment.FREE},
}


class CommitMachine:
    def __init__(self) -> None:
        self.state = Commitment.FREE
        self.log: list[tuple[float, str, str]] = []   # (t_s, event, new state) of every transition

    def peek(self, event: CommitEvent) -> Commitment:
        return COMMIT_TABLE[self.state].get(event, self.state)

    def update(self, event: CommitEvent, t_s: float = 0.0) -> Commitment:
        new = self.peek(event)
        if new is not self.state:
            self.log.append((t_s, event.value, new.value))
        self.state = new
        return new


def _car(objs: np.ndarray, role: Role) -> Car | None:
    r = objs[objs["role"] == role]
    if r.size == 0:
        return None
    r = r[0]
    return Car(float(r["x"]), float(r["vx"]), float(r["length"]), float(r["width"]), float(r["y"]), int(r["id"]),
               float(r["ax"]), float(r["var_x"]), float(r["var_vx"]))


def situation(objs: np.ndarray, odom: Odom, v_des: float, a_mps2: float = 0.0) -> Situation:
    return Situation(odom.x_m, odom.y_m, odom.v_mps, v_des, _car(objs, Role.A),
                     left=(_car(objs, Role.LEFT_AHEAD), _car(objs, Role.LEFT_BEHIND)),
                     right=(_car(objs, Role.RIGHT_AHEAD), _car(objs, Role.RIGHT_BEHIND)), a_mps2=a_mps2)


class SpeedRate:
    """The ego's acceleration from its odometry: the speed's change over the last ``window_s`` (the ticks within
    it; 0 until two are), so one noisy tick does not make it."""

    def __init__(self, window_s: float = 0.25):
        self.window_s = window_s
        self.hist: list[tuple[float, float]] = []

    def update(self, t_s: float, v_mps: float) -> float:
        if self.hist and t_s <= self.hist[-1][0]:
            self.hist.clear()                     # time went back (a replay restarted): start again
        self.hist.append((t_s, v_mps))
        while len(self.hist) > 2 and t_s - self.hist[1][0] >= self.window_s - 1e-9:
            self.hist.pop(0)
        (t0, v0), (t1, v1) = self.hist[0], self.hist[-1]
        return (v1 - v0) / (t1 - t0) if t1 > t0 else 0.0


def _inf(x: float | None) -> float:
    return math.inf if x is None else float(x)


@dataclass
class ManeuverTick:
    state: ManeuverState
    advice: Advice
    request: Request
    transition: dict | None = None        # {"t_s", "event", "state", "reason"} when the decision's state changed
    diags: list[Diag] = field(default_factory=list)


class ManeuverSession:
    def __init__(self, p: ManeuverParams, road: RoadParams, vehicle: VehicleParams, advise_after_s: float,
                 withdraw_after_s: float):
        self.core = ManeuverCore(p, road, vehicle)
        self.filter = AdviceFilter(advise_after_s, withdraw_after_s)
        self.road = road
        self.watch = LaneChangeWatch.of(road)
        self.commit = CommitMachine()
        self.committed: Decision | None = None      # the decision held while COMMITTED
        self.planned_ids: frozenset = frozenset()   # the target lane's vehicles when the change began
        self.aborting: Decision | None = None       # the abort advised during the committed change (sticky)
        self.last_state: ManeuverState | None = None
        self.transitions: list[dict] = []
        self.rate = SpeedRate()
        self.a_mps2 = 0.0

    def step(self, t_ns: int, objects: ObjectList | None, odom: Odom | None,
             driver: DriverInput | None) -> ManeuverTick:
        try:
            return self._step(t_ns, objects, odom, driver)
        except Exception as exc:  # noqa: BLE001 - answer the tick anyway: lock-step must not stall
            dec = Decision(ManeuverState.S2_WAIT, "internal_error", reason=str(exc))
            return self._tick(t_ns, dec, AdviceLevel.WARN, Phase.NONE, None,
                              [Diag("internal_error", f"{type(exc).__name__}: {exc}", 2)])

    def _step(self, t_ns, objects, odom, driver) -> ManeuverTick:
        t = t_ns * 1e-9
        if odom is not None:
            self.a_mps2 = self.rate.update(t, odom.v_mps)
        lc = self.watch.update(driver.left, driver.right, odom.y_m, t) if odom is not None and driver is not None else None
        signalling = driver is not None and (driver.left or driver.right)
        if lc is not None and lc.kind in ("end", "abort"):
            event = CommitEvent.ENDED_SIGNALLING if signalling else CommitEvent.ENDED
        elif driver is not None and not signalling:
            event = CommitEvent.INDICATOR_OFF
        else:
            event = CommitEvent.TICK
        if self.commit.peek(event) is not Commitment.COMMITTED:
            self.committed, self.aborting = None, None
        if objects is None or objects.degraded or odom is None or driver is None:
            # degraded objects are predicted, not measured: no gap is advised on them (docs/interfaces.md)
            missing = [k for k, v in (("objects", objects), ("odom", odom), ("driver", driver)) if v is None]
            why = [f"no valid {', '.join(missing)}"] if missing else []
            dec = Decision(ManeuverState.S2_WAIT, "bad_input",
                           reason="; ".join(why + (["degraded objects (predicted tracks)"]
                                                   if objects is not None and objects.degraded else [])))
            self.filter.withdraw()        # no change is advised on data the decision cannot rest on
            signalled_side, signalled, unsafe_start = 0, None, False
        else:
            sit = situation(objects.objects, odom, driver.set_speed_mps, self.a_mps2)
            held = self.filter.advised_side
            dec = self.committed if self.watch.active and self.committed is not None else self.core.decide(sit, held)
            held_over = self.commit.peek(event) is Commitment.HELD_OVER
            signalled_side = 0 if held_over else (1 if driver.left else (-1 if driver.right else 0))
            if not signalled_side and self.watch.active and not self.watch.signalled:
                signalled_side = self.watch.side      # a change steered without the indicator (issue 31)
            signalled = None
            if signalled_side:
                signalled = dec if dec.side == signalled_side else \
                    self.core.decide_side(sit, signalled_side, held == signalled_side)
            if lc is not None and lc.kind == "start" and signalled is not None and signalled.advised:
                event, self.committed = CommitEvent.STARTED, signalled   # the change the driver began
                side_cars = sit.left if signalled.side > 0 else sit.right
                self.planned_ids = frozenset(c.id for c in side_cars if c is not None)
            elif (self.committed is not None and self.aborting is None and self.watch.active
                  and lane_index(odom.y_m, self.road.lane_width_m, self.road.lanes) == self.watch.origin_lane):
                self.aborting = self.core.abort_check(sit, self.committed.side, self.planned_ids)
            # D41: a change begun into a gap that is not advised (the advice withdrawn during the driver's reaction,
            # or ignored): while the centre is still in its lane, the ERROR says steer back, as an abort does
            unsafe_start = (self.committed is None and self.watch.active and signalled is not None
                            and not signalled.advised
                            and lane_index(odom.y_m, self.road.lane_width_m, self.road.lanes) == self.watch.origin_lane)
        state = self.commit.update(event, t)
        if event is CommitEvent.STARTED:
            phase = Phase.START
        elif state is Commitment.COMMITTED:
            phase = Phase.HOLD
        else:
            phase = Phase.ADVISE if dec.advised else Phase.NONE
        level = AdviceLevel(self.filter.update(t, dec, signalled_side, signalled))
        if self.committed is not None:
            level = AdviceLevel.ERROR if self.aborting is not None else AdviceLevel.OK

        transition = None
        if dec.state != self.last_state:
            transition = {"t_s": t, "event": dec.event, "state": dec.state.value, "reason": dec.reason}
            self.transitions.append({k: transition[k] for k in ("t_s", "event", "state")})
            self.last_state = dec.state
        # an abort is shown to the driver; the plan of the start is still the one driven until they steer back
        shown = self.aborting or self.committed or dec
        if self.committed is None and level is AdviceLevel.ERROR and unsafe_start:
            how = "signalled" if self.watch.signalled else "steered without the indicator"
            shown = replace(shown, event=ABORT_EVENT, side=signalled.side,
                            reason=f"abort: the change {how} is not advised ({signalled.reason}): steer back")
        elif self.watch.active and not self.watch.signalled:
            shown = replace(shown, reason=f"{shown.reason} (the change is not signalled)".lstrip())
        return self._tick(t_ns, shown, level, phase, odom, [], transition, plan=self.committed or dec)

    def _tick(self, t_ns: int, shown: Decision, level: AdviceLevel, phase: Phase, odom: Odom | None,
              diags: list, transition: dict | None = None, plan: Decision | None = None) -> ManeuverTick:
        side = self.filter.advised_side if level == AdviceLevel.OK else shown.side
        advice = Advice(t_ns, level, shown.state, shown.event, side, _inf(shown.v_ef), _inf(shown.d), _inf(shown.T),
                        _inf(shown.ttc_front), _inf(shown.ttc_rear), _inf(shown.tiv_front), _inf(shown.tiv_rear),
                        _inf(shown.wait_s), shown.reason)
        # every tick (lc_planner answers every tick, in lock-step); the plan's values only when one is wanted
        # (a tick without odometry in a change being driven still says `hold`: lc_planner keeps the plan)
        plan = plan or shown
        if plan.advised and phase is not Phase.NONE and (odom is not None or phase is Phase.HOLD):
            request = Request(t_ns, phase, plan.side, odom.v_mps if odom is not None else None, _inf(plan.v_ef),
                              _inf(plan.T), _inf(plan.d), plan.b.id if plan.b is not None else -1)
        else:
            request = Request(t_ns, Phase.NONE)
        return ManeuverTick(shown.state, advice, request, transition, diags)
