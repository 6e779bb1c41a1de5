"""lc_planner node: a lane-change request in, a time-parameterised trajectory out.

subscriptions -> contract decode -> synchroniser -> ``PlannerSession.step`` -> encode ->
publish.  Inputs (exact-stamp synchronised in lock-step): /maneuver/request (its tick in the
value ``stamp_ns``), /vehicle/odom and /perception/objects (vehicle b's state and its
variances).  Outputs, one per request (every tick in lock-step): /planner/trajectory and
/planner/path (for display); an empty trajectory when nothing is requested or no plan exists.
"""
from __future__ import annotations

import sys

from lc_common import contract as c
from lc_common.rosnode import LcNode, run

from .session import PlannerParams, PlannerSession


class PlannerNode(LcNode):
    def __init__(self):
        super().__init__("lc_planner", PlannerParams)
        self.load_shared(road=True, vehicle=True)
        self.session = PlannerSession(self.params, self.road, self.vehicle)
        self.sync = self.params.input_sync_for(("request", "odom", "objects"), "request")
        self.pub_traj = self.output(c.TRAJECTORY)
        self.pub_path = self.output(c.PLANNER_PATH)
        self.input("request", c.REQUEST, c.decode_request)
        self.input("odom", c.ODOM, c.decode_odom)
        self.input("objects", c.PERCEPTION, lambda m: c.decode_objects(m, c.PERCEPTION_FIELDS))

    def step(self, t_ns: int, inputs: dict) -> None:
        self.now_ns = t_ns
        out = self.session.step(t_ns, **inputs)
        self.report(out.diags)
        traj, path = c.encode_trajectory(out.trajectory)
        self.pub_traj.publish(traj)
        self.pub_path.publish(path)

    def stats_extra(self) -> dict:
        return {"plans": self.session.plans}


def main() -> None:
    sys.exit(run(PlannerNode))


if __name__ == "__main__":
    main()
