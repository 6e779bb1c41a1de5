"""The node graph that bringup starts: which processes, which parameters, which topics.

One entry per node: the module run as ``python -m``, its params file under
bringup/params/, whether it gets the shared vehicle description, and the topics
it publishes (the recorder must hear all of them from t = 0).  lc_perception,
lc_maneuver, lc_planner and lc_mpc join here as their issues land.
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

    @property
    def params_file(self) -> Path:
        return PARAMS_DIR / f"{self.name}.yaml"


SIM = NodeSpec("lc_sim", "lc_sim.node", True,
               ("/clock", "/vehicle/odom", "/driver/input", "/sensing/objects", "/sim/ground_truth",
                "/viz/scene", "/sim/result"))
PERCEPTION = NodeSpec("lc_perception", "lc_perception.node", False, ("/perception/objects",))
ACC = NodeSpec("lc_acc", "lc_acc.node", True, ("/control/cmd", "/acc/state"))
MANEUVER = NodeSpec("lc_maneuver", "lc_maneuver.node", False, ("/maneuver/state", "/maneuver/advice", "/maneuver/request"))
PLANNER = NodeSpec("lc_planner", "lc_planner.node", False, ("/planner/trajectory", "/planner/path"))
RECORDER = NodeSpec("lc_recorder", "lc_bringup.recorder", False, ("/recorder/progress",))

#: lc_mpc is not in the default graph yet: it is not in the lock-step chain, and behind a
#: planner that publishes 200-point trajectories every tick it lags more than the two
#: ticks the arbiter accepts (issue 7's note); start it with `--with-mpc` to try it.
MPC = NodeSpec("lc_mpc", "lc_mpc.node", True, ("/mpc/cmd", "/mpc/prediction"))

#: in start order: upstream first
CONTROLLERS = (PERCEPTION, ACC, MANEUVER, PLANNER)


def all_topics(nodes) -> list[str]:
    out = set(COMMON_TOPICS)
    for n in nodes:
        out.update(n.publishes)
    return sorted(out)
