"""lc_acc node: messages in, ``AccCore.update()``, one force command out.

Inputs (exact-stamp synchronised): /vehicle/odom, the object list
(``objects_topic``), /driver/input, and with ``use_maneuver`` /maneuver/advice, with
``use_mpc`` /mpc/cmd (lc_mpc answers every tick, frame_id "" when it has no command),
whose force is forwarded while in LANE_CHANGE.  Outputs: /control/cmd (WrenchStamped,
force.x in N, stamped with the inputs' time: the lock-step answer) and /acc/state.
"""
from __future__ import annotations

import math
import sys
from dataclasses import dataclass

from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Joy, PointCloud2
from std_msgs.msg import Header, String

from lc_common.cloud import SENSING_FIELDS, UINT8
from lc_common.params import param
from lc_common.rosnode import LcNode, run, stamp_ns
from lc_common.sync import SyncParams
from lc_common.vehicle import VehicleParams

from .core import AccCore, AccInput, AccParams


@dataclass(frozen=True)
class AccNodeParams(SyncParams):
    objects_topic: str = param("/sensing/objects", doc="object list the lead is selected from")
    period_s: float = param(0.05, "s", 0.005, 1.0, "control period (the simulator's tick_s)")
    use_maneuver: bool = param(False, doc="also synchronise on /maneuver/advice: in LANE_CHANGE without a fresh "
                                          "MPC command, cruise towards the maneuver's v_Ef when it is above v_des")
    use_mpc: bool = param(False, doc="also synchronise on /mpc/cmd (lc_mpc in the graph): in LANE_CHANGE its "
                                     "force is forwarded, without one the fallback law is in charge")


class AccNode(LcNode):
    def __init__(self):
        super().__init__("lc_acc", AccNodeParams)
        self.acc_params = self.load_params(AccParams, "acc.")
        self.vehicle = self.load_params(VehicleParams, "vehicle.")
        self.core = AccCore(self.acc_params, self.vehicle, self.params.period_s)
        keys = (("odom", "objects", "driver") + (("advice",) if self.params.use_maneuver else ())
                + (("mpc",) if self.params.use_mpc else ()))
        # lc_mpc is optional: if it dies, the arbiter's fallback takes over after one grace period
        self.sync = self.params.input_sync_for(keys, "objects", optional=("mpc",) if self.params.use_mpc else ())
        if self.params.use_mpc:
            self.watch_optional_inputs()
        if self.params.use_maneuver:
            self.subscription(DiagnosticStatus, "/maneuver/advice", self.on_advice)
        self.pub_cmd = self.publisher(WrenchStamped, "/control/cmd")
        self.pub_state = self.publisher(String, "/acc/state")
        self.subscription(Odometry, "/vehicle/odom", self.on_odom)
        self.subscription(PointCloud2, self.params.objects_topic, self.on_objects)
        self.subscription(Joy, "/driver/input", self.on_driver)
        if self.params.use_mpc:
            self.subscription(WrenchStamped, "/mpc/cmd", self.on_mpc)
        self.last_force = 0.0
        self.transitions: list[dict] = []

    # -- inputs: validate, then hand to the synchroniser ----------------------------------
    def on_odom(self, msg: Odometry) -> None:
        vals = (msg.pose.pose.position.x, msg.pose.pose.position.y, msg.twist.twist.linear.x)
        if not all(math.isfinite(v) for v in vals) or vals[2] < -0.5:
            self.warn("bad_odom", f"odometry refused (x, y, v = {vals})")
            self.feed("odom", stamp_ns(msg.header.stamp), None)
            return
        self.feed("odom", stamp_ns(msg.header.stamp), vals)

    def on_objects(self, msg: PointCloud2) -> None:
        fields = SENSING_FIELDS + ((("role", UINT8),) if any(f.name == "role" for f in msg.fields) else ())
        objs = self.decode_objects(msg, fields)
        if objs is not None and ((objs["length"] <= 0).any() or (objs["vx"] < -0.5).any()):
            self.warn("bad_objects", "object list refused: negative length or speed")
            objs = None
        self.feed("objects", stamp_ns(msg.header.stamp), objs)

    def on_driver(self, msg: Joy) -> None:
        if len(msg.axes) < 2 or len(msg.buttons) < 2 or not math.isfinite(msg.axes[1]) or msg.axes[1] < 0:
            self.warn("bad_driver_input", f"driver input refused (axes {list(msg.axes)}, buttons {list(msg.buttons)})")
            self.feed("driver", stamp_ns(msg.header.stamp), None)
            return
        self.feed("driver", stamp_ns(msg.header.stamp), (float(msg.axes[1]), bool(msg.buttons[0]), bool(msg.buttons[1]),
                                               len(msg.buttons) > 2 and bool(msg.buttons[2])))

    def on_advice(self, msg: DiagnosticStatus) -> None:
        v = {kv.key: kv.value for kv in msg.values}
        try:
            stamp = int(v["stamp_ns"])
            v_ef = float(v.get("v_ef", "inf"))
        except (KeyError, ValueError):
            self.warn("bad_advice", "maneuver advice without stamp_ns or v_ef")
            return
        advised = msg.level == DiagnosticStatus.OK and math.isfinite(v_ef)
        self.feed("advice", stamp, v_ef if advised else None)

    def on_mpc(self, msg: WrenchStamped) -> None:
        t_ns = stamp_ns(msg.header.stamp)
        if msg.header.frame_id == "":
            self.feed("mpc", t_ns, None)           # lc_mpc has no command this tick
        elif msg.header.frame_id != "base_link" or not math.isfinite(msg.wrench.force.x):
            self.warn("bad_mpc_cmd", f"/mpc/cmd refused (frame '{msg.header.frame_id}', "
                                     f"force {msg.wrench.force.x})", level=2)
            self.feed("mpc", t_ns, None)
        else:
            self.feed("mpc", t_ns, (t_ns, float(msg.wrench.force.x)))

    # -- one control step -------------------------------------------------------------------
    def step(self, t_ns: int, inputs: dict) -> None:
        self.now_ns = t_ns
        for k in ("odom", "driver"):
            if inputs[k] is None:
                self.warn(f"missing:{k}", f"no valid {k} for the step at {t_ns * 1e-9:.3f} s")
        odom, driver = inputs["odom"], inputs["driver"]
        if odom is None or driver is None:
            force = self.last_force  # hold the last command; the reason is on /diagnostics
        else:
            mpc = inputs.get("mpc")
            mpc_force, mpc_age = (None, math.inf) if mpc is None else (mpc[1], (t_ns - mpc[0]) * 1e-9)
            out = self.core.update(AccInput(t_ns * 1e-9, odom[0], odom[1], odom[2], driver[0], inputs["objects"],
                                            driver[1], driver[2], driver[3], mpc_force, mpc_age,
                                            inputs.get("advice")))
            if out.event:
                self.get_logger().info(f"t={t_ns * 1e-9:.2f}s {out.event} -> {out.state.value}")
                self.transitions.append({"t_s": t_ns * 1e-9, "event": out.event, "state": out.state.value})
            for w in out.warnings:
                self.warn("arbiter", w)
            if out.emergency:
                self.warn("emergency", "TTC below the emergency threshold: emergency deceleration allowed", level=2)
            force = out.force_n
        self.last_force = force
        hdr = Header(frame_id="base_link")
        hdr.stamp.sec, hdr.stamp.nanosec = divmod(t_ns, 1_000_000_000)
        cmd = WrenchStamped(header=hdr)
        cmd.wrench.force.x = float(force)
        self.pub_cmd.publish(cmd)
        self.pub_state.publish(String(data=self.core.fsm.state.value))

    def stats_extra(self) -> dict:
        return {"transitions": self.transitions, "sync_dropped": self.sync.dropped}


def main() -> None:
    sys.exit(run(AccNode))


if __name__ == "__main__":
    main()
