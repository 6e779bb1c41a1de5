"""What the page shows, ROS-free: one JSON frame per tick from the contract's samples.

The live bridge (lc_web.node) and the bag viewer (lc_web.view) both build their frames here, from the samples
the contract's decoders give (``Frames.add(topic, sample)``), so a recording looks exactly as the drive did.
A frame carries every number with the stamp of the sample it came from (``advice.t_ns``...), so what the page
showed can be checked against the bag.

The advice (``arrows``): one arrow per side with a lane, **green** when lc_maneuver advises a change to that
side (level OK), **amber** with the estimated wait when it says wait for that side (WARN), **red** when the
driver signals into an unsafe gap on that side or a change being steered there should be aborted (ERROR),
**off** otherwise; the TTC and TIV (thesis section 3.2) to the target lane's vehicles go with it.
"""
from __future__ import annotations

import math

import numpy as np

from lc_common import contract as c
from lc_common.road import lane_index

#: Table 3.1's states in a driver's words
STATE_WORDS = {
    c.ManeuverState.S1_NORMAL_LC: "Change lanes: the next lane is clear",
    c.ManeuverState.S2_WAIT: "Wait: a car is beside you in the next lane",
    c.ManeuverState.S3_ACCEL_LEAD_B: "Change lanes ahead of the car in the next lane, speeding up to its speed",
    c.ManeuverState.S4_ACCEL_FOLLOW_B: "Change lanes behind the car in the next lane, speeding up to its speed",
    c.ManeuverState.S5_ACCEL_LEAD_B_VDES: "Change lanes ahead of the car in the next lane, up to your set speed",
    c.ManeuverState.S6_DECEL_FOLLOW_B: "Slow down and change lanes behind the car in the next lane",
    c.ManeuverState.S7_ACCEL_LEAD_B_DSTAR: "Change lanes ahead of the car in the next lane, over a longer "
                                            "distance, up to your set speed",
    c.ManeuverState.S8_CRUISE: "Cruising: no slower car ahead to pass",
}
#: what the driver reads when the advice is ERROR, whatever the state
UNSAFE_WORDS = "Unsafe gap on the side you signal: do not change lanes"
ABORT_WORDS = "Do not change lanes now: steer back into your lane"


def words_of(advice: c.Advice) -> str:
    if advice.level == c.AdviceLevel.ERROR:
        return ABORT_WORDS if advice.event == c.ABORT_EVENT else UNSAFE_WORDS
    return STATE_WORDS[advice.state]
PATH_POINTS_MAX = 60


def _num(v: float, nd: int = 2) -> float | None:
    """JSON has no inf or NaN: None stands for unknown."""
    return round(float(v), nd) if v is not None and math.isfinite(v) else None


def _fmt_s(v: float) -> str:
    return f"{v:.1f} s" if math.isfinite(v) else "-"


def arrows(advice: c.Advice | None, ego_lane: int, lanes: int) -> dict:
    """The advice arrow of each side: ``{"left": {"colour", "text", "ttc", "tiv"}, "right": ...}``."""
    out = {}
    for side, name in ((1, "left"), (-1, "right")):
        arrow = {"colour": "off", "text": "", "detail": ""}
        if 0 <= ego_lane + side < lanes and advice is not None and advice.side == side:
            a = advice
            if a.level == c.AdviceLevel.ERROR:
                arrow["colour"] = "red"
                arrow["text"] = "steer back" if a.event == c.ABORT_EVENT else "unsafe gap"
            elif a.level == c.AdviceLevel.OK:
                arrow["colour"] = "green"
                arrow["text"] = "change lanes" + (f" over {a.T:.1f} s" if math.isfinite(a.T) else "")
            else:
                arrow["colour"] = "amber"
                arrow["text"] = "wait" + (f" about {a.wait_s:.0f} s" if math.isfinite(a.wait_s) else "")
            arrow["detail"] = (f"TTC front {_fmt_s(a.ttc_front)} rear {_fmt_s(a.ttc_rear)} | "
                               f"TIV front {_fmt_s(a.tiv_front)} rear {_fmt_s(a.tiv_rear)}")
        out[name] = arrow
    return out


def _path(x: np.ndarray, y: np.ndarray) -> list:
    n = len(x)
    if n == 0:
        return []
    idx = np.unique(np.linspace(0, n - 1, min(n, PATH_POINTS_MAX)).round().astype(int))
    return [[round(float(x[i]), 2), round(float(y[i]), 3)] for i in idx]


#: the topics a frame is built from, with their decoders (lc_web.node subscribes to them, lc_web.view reads them)
TOPICS = (c.ODOM, c.DRIVER, c.TRUTH, c.ADVICE, c.ACC_STATUS, c.TRAJECTORY, c.MPC_PREDICTION)


class Frames:
    """The newest sample of each topic, and the frame they make."""

    def __init__(self, lanes: int, lane_width_m: float, tick_s: float):
        self.lanes, self.w, self.tick_ns = lanes, lane_width_m, int(round(tick_s * 1e9))
        self.latest: dict[str, object] = {}

    def add(self, topic: c.Topic, sample) -> None:
        self.latest[topic.name] = sample

    def _fresh(self, topic: c.Topic, t_ns: int):
        """The newest sample of ``topic`` if it is of this tick or the one before (else it is old news)."""
        s = self.latest.get(topic.name)
        return s if s is not None and t_ns - s.t_ns <= self.tick_ns else None

    def frame(self) -> dict | None:
        """The frame of the newest ground truth (None before the first)."""
        truth: c.ObjectList | None = self.latest.get(c.TRUTH.name)
        if truth is None:
            return None
        t_ns = truth.t_ns
        objs = truth.objects
        ego = objs[0]
        odom: c.Odom | None = self.latest.get(c.ODOM.name)
        v = float(odom.v_mps) if odom is not None else float(math.hypot(ego["vx"], ego["vy"]))
        psi = float(odom.yaw_rad) if odom is not None else 0.0
        lane = lane_index(float(ego["y"]), self.w, self.lanes)
        vehicles = [{"id": int(o["id"]), "x": round(float(o["x"]), 2), "y": round(float(o["y"]), 3),
                     "v": round(float(o["vx"]), 2), "length": float(o["length"]), "width": float(o["width"])}
                    for o in objs[1:]]
        drv: c.DriverInput | None = self.latest.get(c.DRIVER.name)
        acc: c.AccStatus | None = self.latest.get(c.ACC_STATUS.name)
        advice: c.Advice | None = self.latest.get(c.ADVICE.name)
        plan: c.Trajectory | None = self._fresh(c.TRAJECTORY, t_ns)
        pred: c.Prediction | None = self._fresh(c.MPC_PREDICTION, t_ns)
        gap = acc.gap_m if acc is not None else math.inf
        frame = {
            "t_ns": t_ns, "t": round(t_ns * 1e-9, 3),
            "road": {"lanes": self.lanes, "lane_width_m": self.w},
            "ego": {"x": round(float(ego["x"]), 2), "y": round(float(ego["y"]), 3), "psi": round(psi, 4),
                    "v": round(v, 2), "length": float(ego["length"]), "width": float(ego["width"]), "lane": lane},
            "vehicles": vehicles,
            "plan": _path(plan.x, plan.y) if plan is not None and len(plan) else [],
            "prediction": _path(pred.x, pred.y) if pred is not None else [],
            "cluster": {
                "v_kmh": round(v * 3.6, 1),
                "set_kmh": round(drv.set_speed_mps * 3.6, 1) if drv is not None else None,
                "acc_state": acc.state.value if acc is not None else "",
                "acc_source": acc.source if acc is not None else "",
                "time_gap_s": _num(acc.time_gap_s, 1) if acc is not None else None,
                "lead_gap_m": _num(gap, 1),
                "lead_time_gap_s": _num(gap / v, 2) if v > 0.5 else None,
            },
            "driver": None if drv is None else {"t_ns": drv.t_ns, "steer_rad": round(drv.steer_wheel_rad, 3),
                                                "left": drv.left, "right": drv.right},
            "advice": None,
            "arrows": arrows(advice, lane, self.lanes),
        }
        if advice is not None:
            frame["advice"] = {"t_ns": advice.t_ns, "level": advice.level.name, "state": advice.state.value,
                               "words": words_of(advice), "event": advice.event,
                               "side": c.SIDES.get(advice.side, ""), "reason": advice.reason}
        return frame
