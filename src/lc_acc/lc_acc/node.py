"""lc_acc node: messages in, ``AccCore.update()``, one force command out.

Inputs (exact-stamp synchronised): /vehicle/odom, the object list
(``objects_topic``, /sensing/objects until lc_perception lands) and /driver/input;
/mpc/cmd is used while in LANE_CHANGE.  Outputs: /control/cmd (WrenchStamped,
force.x in N, stamped with the inputs' time: the lock-step answer) and /acc/state.
"""
from __future__ import annotations

import math
import sys
from dataclasses import dataclass

from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Joy, PointCloud2
from std_msgs.msg import Header, String

from lc_common.cloud import SENSING_FIELDS, CloudError, decode
from lc_common.params import param
from lc_common.rosnode import LcNode, run, stamp_ns
from lc_common.sync import StampSync
from lc_common.vehicle import VehicleParams

from .core import AccCore, AccInput, AccParams


@dataclass(frozen=True)
class AccNodeParams:
    objects_topic: str = param("/sensing/objects", doc="object list the lead is selected from")
    period_s: float = param(0.05, "s", 0.005, 1.0, "control period (the simulator's tick_s)")
    input_sync: str = param("exact", choices=("exact", "latest"),
                            doc="exact: step when odom, objects and driver of one stamp are in (lock-step); "
                                "latest: step on each object list with the newest odom and driver input")
    stale_s: float = param(0.2, "s", 0.01, 5.0, "inputs older than this (against the node clock) are refused")


class AccNode(LcNode):
    def __init__(self):
        super().__init__("lc_acc", AccNodeParams)
        self.acc_params = self.load_params(AccParams, "acc.")
        self.vehicle = self.load_params(VehicleParams, "vehicle.")
        self.core = AccCore(self.acc_params, self.vehicle, self.params.period_s)
        self.sync = StampSync(("odom", "objects", "driver"))
        self.latest: dict[str, tuple[int, object]] = {}
        self.pub_cmd = self.publisher(WrenchStamped, "/control/cmd")
        self.pub_state = self.publisher(String, "/acc/state")
        self.subscription(Odometry, "/vehicle/odom", self.on_odom)
        self.subscription(PointCloud2, self.params.objects_topic, self.on_objects)
        self.subscription(Joy, "/driver/input", self.on_driver)
        self.subscription(WrenchStamped, "/mpc/cmd", self.on_mpc, required=False)
        self.mpc: tuple[int, float] | None = None
        self.last_force = 0.0
        self.transitions: list[dict] = []

    # -- inputs: validate, then hand to the synchroniser ----------------------------------
    def _add(self, key: str, stamp, value) -> None:
        t_ns = stamp_ns(stamp)
        now = self.get_clock().now().nanoseconds
        if now > 0 and now - t_ns > self.params.stale_s * 1e9:
            self.warn(f"stale:{key}", f"{key} is {(now - t_ns) * 1e-9:.3f} s old (limit {self.params.stale_s} s)")
            return
        if self.params.input_sync == "latest":
            self._add_latest(key, t_ns, value)
            return
        try:
            tick = self.sync.add(key, t_ns, value)
        except ValueError as exc:
            self.warn(f"out_of_order:{key}", str(exc))
            return
        if tick is not None:
            self.step(*tick)

    def _add_latest(self, key: str, t_ns: int, value) -> None:
        """Real-stack mode: every object list triggers a step with the newest other inputs."""
        last = self.latest.get(key)
        if last is not None and t_ns < last[0]:
            self.warn(f"out_of_order:{key}", f"{key} stamped {t_ns} ns is older than the previous one")
            return
        self.latest[key] = (t_ns, value)
        if key != "objects":
            return
        inputs = {"objects": value}
        for k in ("odom", "driver"):
            got = self.latest.get(k)
            if got is None or (t_ns - got[0]) * 1e-9 > self.params.stale_s:
                self.warn(f"stale:{k}", f"no {k} within {self.params.stale_s} s of the object list")
                inputs[k] = None
            else:
                inputs[k] = got[1]
        self.step(t_ns, inputs)

    def on_odom(self, msg: Odometry) -> None:
        vals = (msg.pose.pose.position.x, msg.pose.pose.position.y, msg.twist.twist.linear.x)
        if not all(math.isfinite(v) for v in vals) or vals[2] < -0.5:
            self.warn("bad_odom", f"odometry refused (x, y, v = {vals})")
            self._add("odom", msg.header.stamp, None)
            return
        self._add("odom", msg.header.stamp, vals)

    def on_objects(self, msg: PointCloud2) -> None:
        try:
            if msg.header.frame_id != "map":
                raise CloudError(f"frame '{msg.header.frame_id}', expected 'map'")
            objs = decode(msg, SENSING_FIELDS)
            if (objs["length"] <= 0).any() or (objs["vx"] < -0.5).any():
                raise CloudError("negative length or speed")
        except CloudError as exc:
            self.warn("bad_objects", f"object list refused: {exc}")
            objs = None
        self._add("objects", msg.header.stamp, objs)

    def on_driver(self, msg: Joy) -> None:
        if len(msg.axes) < 2 or len(msg.buttons) < 2 or not math.isfinite(msg.axes[1]) or msg.axes[1] < 0:
            self.warn("bad_driver_input", f"driver input refused (axes {list(msg.axes)}, buttons {list(msg.buttons)})")
            self._add("driver", msg.header.stamp, None)
            return
        self._add("driver", msg.header.stamp, (float(msg.axes[1]), bool(msg.buttons[0]), bool(msg.buttons[1]),
                                               len(msg.buttons) > 2 and bool(msg.buttons[2])))

    def on_mpc(self, msg: WrenchStamped) -> None:
        if math.isfinite(msg.wrench.force.x):
            self.mpc = (stamp_ns(msg.header.stamp), msg.wrench.force.x)
        else:
            self.warn("bad_mpc_cmd", "non-finite /mpc/cmd ignored")

    # -- one control step -------------------------------------------------------------------
    def step(self, t_ns: int, inputs: dict) -> None:
        self.now_ns = t_ns
        odom, driver = inputs["odom"], inputs["driver"]
        if odom is None or driver is None:
            force = self.last_force  # hold the last command; the reason is on /diagnostics
        else:
            mpc_force, mpc_age = (None, math.inf) if self.mpc is None else (self.mpc[1], (t_ns - self.mpc[0]) * 1e-9)
            out = self.core.update(AccInput(t_ns * 1e-9, odom[0], odom[1], odom[2], driver[0], inputs["objects"],
                                            driver[1], driver[2], driver[3], mpc_force, mpc_age))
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
