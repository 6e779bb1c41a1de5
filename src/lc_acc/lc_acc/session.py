"""lc_acc's tick, ROS-free: the synchronised inputs of one tick in, the one force command out."""
from __future__ import annotations

from dataclasses import dataclass, field

from lc_common.contract import Advice, AccState, AccStatus, Command, Diag, DriverInput, ObjectList, Odom
from lc_common.road import RoadParams
from lc_common.vehicle import VehicleParams

from .core import AccCore, AccInput, AccParams


@dataclass
class AccTick:
    force_n: float
    state: AccState
    transition: dict | None = None       # {"t_s", "event", "state"} when the state machine moved
    diags: list[Diag] = field(default_factory=list)
    status: AccStatus | None = None      # /acc/status: the state with the tick's stamp, the acceleration asked


class AccSession:
    def __init__(self, p: AccParams, vehicle: VehicleParams, road: RoadParams, tick_s: float):
        self.core = AccCore(p, vehicle, tick_s, road)
        self.last_driver: DriverInput | None = None
        self.transitions: list[dict] = []

    def step(self, t_ns: int, odom: Odom | None, objects: ObjectList | None, driver: DriverInput | None,
             advice: Advice | None = None, mpc: Command | None = None) -> AccTick:
        """Degraded inputs (docs/interfaces.md): without valid odometry the last command decays to a gentle
        brake (``AccCore.without_odometry``); without valid driver input the last one is used, and with it, or
        without valid object data (refused, missing, or flagged degraded by lc_perception), the ego never
        accelerates: it holds, then brakes gently (``AccCore``).  Every such tick is reported on /diagnostics.
        ``mpc``: lc_mpc's command of this tick (forwarded in LANE_CHANGE); ``advice``: the maneuver's advice
        (its v_Ef while a change is advised)."""
        diags = [Diag(f"missing:{k}", f"no valid {k} for the step at {t_ns * 1e-9:.3f} s")
                 for k, v in (("odom", odom), ("driver", driver)) if v is None]
        if odom is None:
            force = self.core.without_odometry(t_ns * 1e-9)
            diags.append(Diag("degraded:odom", "no valid odometry: the last command decays to a gentle brake"))
            status = AccStatus(t_ns, self.core.fsm.state, "no_odometry", self.core.a_prev, self.core.h)
            return AccTick(force, self.core.fsm.state, None, diags, status)
        blind = objects is None or objects.degraded or driver is None
        if driver is None:
            driver = self.last_driver or DriverInput(t_ns, 0.0, odom.v_mps, False, False)
        self.last_driver = driver
        mpc_force = None if mpc is None else mpc.force_n
        mpc_age = (t_ns - mpc.t_ns) * 1e-9 if mpc_force is not None else float("inf")
        out = self.core.update(AccInput(t_ns * 1e-9, odom.x_m, odom.y_m, odom.v_mps, driver.set_speed_mps,
                                        None if objects is None else objects.objects, driver.left, driver.right,
                                        driver.gap_button, mpc_force, mpc_age,
                                        None if advice is None else advice.advised_v_ef, blind))
        transition = None
        if out.event:
            transition = {"t_s": t_ns * 1e-9, "event": out.event, "state": out.state.value}
            self.transitions.append(transition)
        diags += [Diag("arbiter", w) for w in out.warnings]
        if out.source == "degraded":
            what = "object data" if objects is None else "tracks (predicted)" if objects.degraded else "driver input"
            diags.append(Diag("degraded", f"degraded {what}: the ego does not accelerate; it holds, then brakes "
                                          f"gently"))
        if out.emergency:
            diags.append(Diag("emergency", "TTC below the emergency threshold: emergency deceleration allowed", 2))
        lead = out.lead
        status = AccStatus(t_ns, out.state, out.source, out.a_des_mps2, self.core.h, lead.id if lead else -1,
                           lead.gap_m if lead else float("inf"), odom.v_mps)
        return AccTick(out.force_n, self.core.fsm.state, transition, diags, status)
