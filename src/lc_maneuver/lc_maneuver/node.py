"""lc_maneuver node: the decision of every tick, the driver's advice, the planner's request.

subscriptions -> contract decode -> synchroniser -> ``ManeuverSession.step`` -> encode ->
publish.  Inputs (exact-stamp synchronised): /perception/objects (roles a and the b
candidates), /vehicle/odom, /driver/input (set speed, indicators).  Outputs every tick:
/maneuver/state, /maneuver/advice and /maneuver/request for lc_planner, whose ``phase`` says
what to do (lc_common.contract.Phase; the session's Commitment machine decides it).
"""
from __future__ import annotations

import sys
from dataclasses import dataclass

from lc_common import contract as c
from lc_common.params import param
from lc_common.rosnode import LcNode, run
from lc_common.sync import SyncParams

from .fsm import ManeuverParams
from .session import ManeuverSession


@dataclass(frozen=True)
class ManeuverNodeParams(SyncParams):
    advise_after_s: float = param(0.3, "s", 0.0, 5.0, "a change is advised after it held this long")
    withdraw_after_s: float = param(0.3, "s", 0.0, 5.0, "advice is withdrawn after no change held this long")


class ManeuverNode(LcNode):
    def __init__(self):
        super().__init__("lc_maneuver", ManeuverNodeParams)
        n = self.params
        self.load_shared(road=True, vehicle=True)
        self.session = ManeuverSession(self.load_params(ManeuverParams, "maneuver."), self.road, self.vehicle,
                                       n.advise_after_s, n.withdraw_after_s)
        self.sync = n.input_sync_for(("objects", "odom", "driver"), "objects")
        self.pub_state = self.output(c.MANEUVER_STATE)
        self.pub_advice = self.output(c.ADVICE)
        self.pub_request = self.output(c.REQUEST)
        self.input("objects", c.PERCEPTION, lambda m: c.decode_objects(m, c.PERCEPTION_FIELDS))
        self.input("odom", c.ODOM, c.decode_odom)
        self.input("driver", c.DRIVER, c.decode_driver)

    def step(self, t_ns: int, inputs: dict) -> None:
        self.now_ns = t_ns
        out = self.session.step(t_ns, **inputs)
        if out.transition:
            tr = out.transition
            self.get_logger().info(f"t={tr['t_s']:.2f}s {tr['event']} -> {tr['state']} ({tr['reason']})")
        self.report(out.diags)
        self.pub_state.publish(c.encode_state(out.state))
        self.pub_advice.publish(c.encode_advice(out.advice))
        self.pub_request.publish(c.encode_request(out.request))

    def stats_extra(self) -> dict:
        return {"transitions": self.session.transitions, "commitment": self.session.commit.log}


def main() -> None:
    sys.exit(run(ManeuverNode))


if __name__ == "__main__":
    main()
