"""lc_maneuver node: the decision of every tick, the driver's advice, the planner's request.

Inputs (exact-stamp synchronised): /perception/objects (roles a and the b candidates),
/vehicle/odom, /driver/input (set speed, indicators).  From the indicator's rising edge
to the end of the change (lc_common.lanechange, the rule lc_acc's E4/E14 use on the
same inputs) the decision advised when the driver began is held (committed).  Outputs
every tick: /maneuver/state (String), /maneuver/advice (DiagnosticStatus) and
/maneuver/request for lc_planner, whose ``phase`` says what to do: ``none`` (no change
possible), ``advise`` (plan it), ``start`` (the driver began it: plan it, this plan is
the one driven) or ``hold`` (keep the plan of the start) (docs/interfaces.md).
"""
from __future__ import annotations

import math
import sys
from dataclasses import dataclass

import numpy as np
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Joy, PointCloud2
from std_msgs.msg import String

from lc_common.lanechange import LaneChangeWatch, lateral_tol_param
from lc_common.params import param
from lc_common.rosnode import LcNode, run, stamp_ns
from lc_common.sync import SyncParams
from lc_perception.tracker import (PERCEPTION_FIELDS, ROLE_A, ROLE_LEFT_AHEAD, ROLE_LEFT_BEHIND,
                                   ROLE_RIGHT_AHEAD, ROLE_RIGHT_BEHIND)

from .advice import ERROR, OK, WARN, AdviceFilter
from .fsm import Car, Decision, ManeuverCore, ManeuverParams, Situation, State


@dataclass(frozen=True)
class ManeuverNodeParams(SyncParams):
    advise_after_s: float = param(0.3, "s", 0.0, 5.0, "a change is advised after it held this long")
    withdraw_after_s: float = param(0.3, "s", 0.0, 5.0, "advice is withdrawn after no change held this long")
    lc_lateral_tol_m: float = lateral_tol_param()


def _car(objs: np.ndarray, role: int) -> Car | None:
    r = objs[objs["role"] == role]
    if r.size == 0:
        return None
    r = r[0]
    return Car(float(r["x"]), float(r["vx"]), float(r["length"]), float(r["width"]), float(r["y"]), int(r["id"]))


def situation(objs: np.ndarray, odom: tuple, v_des: float) -> Situation:
    return Situation(odom[0], odom[1], odom[2], v_des, _car(objs, ROLE_A),
                     left=(_car(objs, ROLE_LEFT_AHEAD), _car(objs, ROLE_LEFT_BEHIND)),
                     right=(_car(objs, ROLE_RIGHT_AHEAD), _car(objs, ROLE_RIGHT_BEHIND)))


def _f(x) -> str:
    return "inf" if x is None or (isinstance(x, float) and math.isinf(x)) else f"{x:.3f}"


class ManeuverNode(LcNode):
    def __init__(self):
        super().__init__("lc_maneuver", ManeuverNodeParams)
        self.core = ManeuverCore(self.load_params(ManeuverParams, "maneuver."))
        self.filter = AdviceFilter(self.params.advise_after_s, self.params.withdraw_after_s)
        self.sync = self.params.input_sync_for(("objects", "odom", "driver"), "objects")
        self.pub_state = self.publisher(String, "/maneuver/state")
        self.pub_advice = self.publisher(DiagnosticStatus, "/maneuver/advice")
        self.pub_request = self.publisher(DiagnosticStatus, "/maneuver/request")
        self.subscription(PointCloud2, "/perception/objects", self.on_objects)
        self.subscription(Odometry, "/vehicle/odom", self.on_odom)
        self.subscription(Joy, "/driver/input", self.on_driver)
        mp = self.core.p
        self.watch = LaneChangeWatch(mp.lane_width_m, mp.lanes, self.params.lc_lateral_tol_m)
        self.committed: Decision | None = None
        self.phase = "none"
        self.held_over = False
        self.transitions: list[dict] = []
        self.last_state: State | None = None


    def on_objects(self, msg: PointCloud2) -> None:
        objs = self.decode_objects(msg, PERCEPTION_FIELDS)
        self.feed("objects", stamp_ns(msg.header.stamp), objs)

    def on_odom(self, msg: Odometry) -> None:
        v = (msg.pose.pose.position.x, msg.pose.pose.position.y, msg.twist.twist.linear.x)
        self.feed("odom", stamp_ns(msg.header.stamp), v if all(map(math.isfinite, v)) else None)

    def on_driver(self, msg: Joy) -> None:
        ok = len(msg.axes) >= 2 and len(msg.buttons) >= 2 and math.isfinite(msg.axes[1])
        self.feed("driver", stamp_ns(msg.header.stamp), (msg.axes[1], msg.buttons[0], msg.buttons[1]) if ok else None)

    def step(self, t_ns: int, inputs: dict) -> None:
        try:
            self._step(t_ns, inputs)
        except Exception as exc:  # noqa: BLE001 - answer the tick anyway: lock-step must not stall
            self.warn("internal_error", f"{type(exc).__name__}: {exc}", level=2)
            self.publish(t_ns, Decision(State.S2_WAIT, "internal_error", reason=str(exc)), WARN, None)

    def _step(self, t_ns: int, inputs: dict) -> None:
        self.now_ns = t_ns
        objs, odom, drv = inputs["objects"], inputs["odom"], inputs["driver"]
        t = t_ns * 1e-9
        lc = self.watch.update(bool(drv[1]), bool(drv[2]), odom[1]) if odom is not None and drv is not None else None
        if lc is not None and lc.kind in ("end", "abort"):
            self.committed = None
            # the indicator of the change just finished is often still on: not a new intention
            self.held_over = bool(drv[1] or drv[2])
        if drv is not None and not (drv[1] or drv[2]):
            self.held_over = False
        if objs is None or odom is None or drv is None:
            missing = [k for k in ("objects", "odom", "driver") if inputs[k] is None]
            dec = Decision(State.S2_WAIT, "bad_input", reason=f"no valid {', '.join(missing)}")
            signalled_side, signalled = 0, None
            self.phase = "hold" if self.committed is not None else "none"
        else:
            sit = situation(objs, odom, float(drv[0]))
            if self.watch.active and self.committed is not None:
                dec = self.committed       # hold the plan of the change being driven (E14 ends it)
                self.phase = "hold"
            else:
                dec = self.core.decide(sit)
                self.phase = "advise" if dec.advised else "none"
            signalled_side = 0 if self.held_over else (1 if drv[1] else (-1 if drv[2] else 0))
            signalled = (dec if dec.side == signalled_side else self.core.decide_side(sit, signalled_side)) \
                if signalled_side else None
            if lc is not None and lc.kind == "start" and signalled is not None and signalled.advised:
                self.committed, self.phase = signalled, "start"   # the change the driver began
        level = self.filter.update(t, dec, signalled_side, signalled)
        if self.committed is not None:
            level = OK
        if dec.state != self.last_state:
            self.get_logger().info(f"t={t:.2f}s {dec.event} -> {dec.state.value} ({dec.reason})")
            self.transitions.append({"t_s": t, "event": dec.event, "state": dec.state.value})
            self.last_state = dec.state
        self.publish(t_ns, self.committed or dec, level, odom)

    def publish(self, t_ns: int, shown: Decision, level: int, odom) -> None:
        self.pub_state.publish(String(data=shown.state.value))
        side = {1: "left", -1: "right", 0: ""}[self.filter.advised_side if level == OK else shown.side]
        vals = {"stamp_ns": str(t_ns), "state": shown.state.value, "event": shown.event, "side": side,
                "v_ef": _f(shown.v_ef), "d": _f(shown.d), "T": _f(shown.T),
                "ttc_front": _f(shown.ttc_front), "ttc_rear": _f(shown.ttc_rear),
                "tiv_front": _f(shown.tiv_front), "tiv_rear": _f(shown.tiv_rear), "wait_s": _f(shown.wait_s),
                "reason": shown.reason}
        msg = {OK: "lane change possible", WARN: "wait", ERROR: "unsafe gap on the signalled side"}[level]
        self.pub_advice.publish(DiagnosticStatus(level=bytes([level]), name="lc_maneuver/advice", message=msg,
                                                 hardware_id="lc_maneuver",
                                                 values=[KeyValue(key=k, value=v) for k, v in vals.items()]))
        # every tick (lc_planner answers every tick, in lock-step); the plan's values only when one is wanted
        phase = self.phase if shown.advised and odom is not None and self.phase != "none" else "none"
        req = {"stamp_ns": str(t_ns), "phase": phase}
        if phase != "none":
            req.update({"side": {1: "left", -1: "right"}[shown.side], "v0": _f(odom[2]),
                        "v_ef": _f(shown.v_ef), "T": _f(shown.T), "d": _f(shown.d),
                        "obstacle_id": str(shown.b.id if shown.b is not None else -1)})
        self.pub_request.publish(DiagnosticStatus(name="lane_change_request",
                                                  values=[KeyValue(key=k, value=v) for k, v in req.items()]))

    def stats_extra(self) -> dict:
        return {"transitions": self.transitions}


def main() -> None:
    sys.exit(run(ManeuverNode))


if __name__ == "__main__":
    main()
