"""lc_acc node: messages in, ``AccSession.step()``, one force command out.

subscriptions -> contract decode -> synchroniser -> session -> encode -> publish.  Inputs
(exact-stamp synchronised): /vehicle/odom, the object list (``objects_topic``), /driver/input,
and with ``use_maneuver`` /maneuver/advice, with ``use_mpc`` /mpc/cmd (lc_mpc answers every
tick, frame_id "" when it has no command), whose force is forwarded while in LANE_CHANGE.
Outputs: /control/cmd (WrenchStamped, force.x in N, stamped with the inputs' time: the
lock-step answer), /control/accel (the same command as an acceleration), /acc/state and
/acc/status (the state with the tick's stamp).
"""
from __future__ import annotations

import sys
from dataclasses import dataclass

from lc_common import contract as c
from lc_common.params import param
from lc_common.rosnode import LcNode, run
from lc_common.sync import SyncParams

from .core import AccParams
from .session import AccSession


@dataclass(frozen=True)
class AccNodeParams(SyncParams):
    objects_topic: str = param(c.SENSING.name, choices=(c.SENSING.name, c.PERCEPTION.name),
                               doc="object list the lead is selected from: the raw detections, or lc_perception's "
                                   "tracks (vehicle a from their roles; bringup/params/lc_acc.yaml)")
    tick_s: float = param(0.05, "s", 0.005, 1.0, "control period (the simulator's tick_s)")
    use_maneuver: bool = param(False, doc="also synchronise on /maneuver/advice: in LANE_CHANGE without a fresh "
                                          "MPC command, cruise towards the maneuver's v_Ef when it is above v_des")
    use_mpc: bool = param(False, doc="also synchronise on /mpc/cmd (lc_mpc in the graph): in LANE_CHANGE its "
                                     "force is forwarded, without one the fallback law is in charge")
    mpc_wait_s: float = param(0.03, "s", 0.0, 0.5, "latest mode: wait this long for lc_mpc's answer to the same "
                                                   "object list (one command per tick), then go on without it")


class AccNode(LcNode):
    def __init__(self):
        super().__init__("lc_acc", AccNodeParams)
        n = self.params
        self.load_shared(road=True, vehicle=True)
        self.session = AccSession(self.load_params(AccParams, "acc."), self.vehicle, self.road, n.tick_s)
        keys = ("odom", "objects", "driver") + (("advice",) if n.use_maneuver else ()) + (("mpc",) if n.use_mpc else ())
        # lc_mpc is optional: if it dies, the arbiter's fallback takes over after one grace period
        # in latest mode lc_mpc answers the same object list: wait for that answer (one command per tick)
        self.sync = n.input_sync_for(keys, "objects", optional=("mpc",) if n.use_mpc else (),
                                     wait_for=("mpc",) if n.use_mpc else (), wait_s=n.mpc_wait_s)
        if n.use_mpc:
            self.watch_optional_inputs()
            if self.sync.wait_for:
                self.watch_awaited_inputs()
        self.pub_cmd = self.output(c.CONTROL_CMD)
        self.pub_accel = self.output(c.CONTROL_ACCEL)
        self.pub_state = self.output(c.ACC_STATE)
        self.pub_status = self.output(c.ACC_STATUS)
        objects = c.BY_NAME[n.objects_topic]
        self.input("odom", c.ODOM, c.decode_odom)
        self.input("objects", objects, lambda m: c.decode_objects(m, c.LAYOUTS[objects.name]))
        self.input("driver", c.DRIVER, c.decode_driver)
        if n.use_maneuver:
            self.input("advice", c.ADVICE, c.decode_advice)
        if n.use_mpc:
            self.input("mpc", c.MPC_CMD, c.decode_command)

    def step(self, t_ns: int, inputs: dict) -> None:
        self.now_ns = t_ns
        out = self.session.step(t_ns, **inputs)
        if out.transition:
            self.get_logger().info(f"t={t_ns * 1e-9:.2f}s {out.transition['event']} -> {out.state.value}")
        self.report(out.diags)
        self.pub_cmd.publish(c.encode_command(c.Command(t_ns, out.force_n)))
        self.pub_accel.publish(c.encode_accel(c.AccelCommand(t_ns, out.status.accel_mps2)))
        self.pub_state.publish(c.encode_state(out.state))
        self.pub_status.publish(c.encode_acc_status(out.status))

    def stats_extra(self) -> dict:
        return {"transitions": self.session.transitions, "sync_dropped": self.sync.dropped}


def main() -> None:
    sys.exit(run(AccNode))


if __name__ == "__main__":
    main()
