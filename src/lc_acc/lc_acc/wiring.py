"""lc_acc put together, ROS-free (lc_common.wiring): messages in, ``AccSession.step()``, one force command out.
The ROS node (node.py) and the headless engine both run ``wire``'s result."""
from __future__ import annotations

from dataclasses import dataclass

from lc_common import contract as c
from lc_common.params import param
from lc_common.road import RoadParams
from lc_common.sync import SyncParams
from lc_common.vehicle import VehicleParams
from lc_common.wiring import EVERY, Input, Outputs, Wiring

from .core import AccParams
from .session import AccSession

NAME = "lc_acc"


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


def wire(load) -> Wiring:
    """``load(cls, prefix)``: the node's parameters (ROS parameters, or lc_common.wiring.ParamFiles)."""
    n = load(AccNodeParams, "")
    session = AccSession(load(AccParams, "acc."), load(VehicleParams, "vehicle."), load(RoadParams, "road."),
                         n.tick_s)
    keys = ("odom", "objects", "driver") + (("advice",) if n.use_maneuver else ()) + (("mpc",) if n.use_mpc else ())
    # lc_mpc is optional: if it dies, the arbiter's fallback takes over after one grace period;
    # in latest mode lc_mpc answers the same object list: wait for that answer (one command per tick)
    mpc = ("mpc",) if n.use_mpc else ()
    sync = n.input_sync_for(keys, "objects", optional=mpc, wait_for=mpc, wait_s=n.mpc_wait_s)
    objects = c.BY_NAME[n.objects_topic]
    inputs = (Input("odom", c.ODOM), Input("objects", objects), Input("driver", c.DRIVER))
    if n.use_maneuver:
        inputs += (Input("advice", c.ADVICE),)
    if n.use_mpc:
        inputs += (Input("mpc", c.MPC_CMD),)

    def encode(t_ns: int, out, how: Outputs = EVERY) -> list:
        msgs = [(c.CONTROL_CMD, how.emit(c.CONTROL_CMD, c.Command(t_ns, out.force_n), c.encode_command))]
        if how.wanted(c.CONTROL_ACCEL):
            msgs.append((c.CONTROL_ACCEL, c.encode_accel(c.AccelCommand(t_ns, out.status.accel_mps2))))
        msgs.append((c.ACC_STATE, c.encode_state(out.state)))
        if how.wanted(c.ACC_STATUS):
            msgs.append((c.ACC_STATUS, c.encode_acc_status(out.status)))
        return msgs

    def describe(out) -> str | None:
        tr = out.transition
        return f"t={tr['t_s']:.2f}s {tr['event']} -> {out.state.value}" if tr else None

    return Wiring(NAME, n, session, sync, inputs, (c.CONTROL_CMD, c.CONTROL_ACCEL, c.ACC_STATE, c.ACC_STATUS),
                  encode, stats=lambda: {"transitions": session.transitions, "sync_dropped": sync.dropped},
                  describe=describe, optional=mpc, awaited=n.use_mpc)
