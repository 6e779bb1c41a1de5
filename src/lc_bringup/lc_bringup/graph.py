"""The node graph that bringup starts: which processes, which parameters, which topics.

One entry per node: the module run as ``python -m``, its params file under
bringup/params/, whether it gets the shared vehicle description, and the topics
it publishes (the recorder must hear all of them from t = 0).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[3]
PARAMS_DIR = REPO / "bringup" / "params"
VEHICLE_PARAMS = PARAMS_DIR / "vehicle.yaml"

COMMON_TOPICS = ("/diagnostics", "/lockstep/ready", "/rosout")


@dataclass(frozen=True)
class NodeSpec:
    name: str
    module: str
    vehicle: bool
    publishes: tuple[str, ...]
    optional: bool = False     # the graph goes on without it if it dies (reported in the summary)
    subscribes: tuple[str, ...] = ()  # its inputs (with the shipped params): what replay --through feeds it

    @property
    def params_file(self) -> Path:
        return PARAMS_DIR / f"{self.name}.yaml"


SIM = NodeSpec("lc_sim", "lc_sim.node", True,
               ("/clock", "/vehicle/odom", "/driver/input", "/sensing/objects", "/sim/ground_truth",
                "/viz/scene", "/sim/result"))
PERCEPTION = NodeSpec("lc_perception", "lc_perception.node", False, ("/perception/objects",),
                      subscribes=("/clock", "/vehicle/odom", "/sensing/objects"))
ACC = NodeSpec("lc_acc", "lc_acc.node", True, ("/control/cmd", "/acc/state"),
               subscribes=("/clock", "/vehicle/odom", "/perception/objects", "/sensing/objects", "/driver/input",
                           "/maneuver/advice", "/mpc/cmd"))
MANEUVER = NodeSpec("lc_maneuver", "lc_maneuver.node", False, ("/maneuver/state", "/maneuver/advice", "/maneuver/request"),
                    subscribes=("/clock", "/vehicle/odom", "/perception/objects", "/driver/input"))
PLANNER = NodeSpec("lc_planner", "lc_planner.node", False, ("/planner/trajectory", "/planner/path"),
                   subscribes=("/clock", "/vehicle/odom", "/perception/objects", "/maneuver/request"))
RECORDER = NodeSpec("lc_recorder", "lc_bringup.recorder", False, ("/recorder/progress",))

#: optional: if it dies, lc_acc stops waiting for /mpc/cmd and its fallback law drives
MPC = NodeSpec("lc_mpc", "lc_mpc.node", True, ("/mpc/cmd", "/mpc/prediction", "/mpc/reference"), optional=True,
               subscribes=("/clock", "/vehicle/odom", "/perception/objects", "/driver/input", "/planner/trajectory"))

#: in start order: upstream first.  The lock-step chain of one tick:
#: lc_sim -> lc_perception -> lc_maneuver -> lc_planner -> lc_mpc -> lc_acc -> lc_sim
CONTROLLERS = (PERCEPTION, MANEUVER, PLANNER, MPC, ACC)
BY_NAME = {n.name: n for n in CONTROLLERS}


def all_topics(nodes) -> list[str]:
    out = set(COMMON_TOPICS)
    for n in nodes:
        out.update(n.publishes)
    return sorted(out)
