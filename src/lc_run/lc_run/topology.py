"""The node graph that bringup starts: which processes, which parameters, which topics.

One entry per node: the module run as ``python -m``, its params file under bringup/params/,
which shared descriptions it reads (``road.yaml``, ``vehicle.yaml``), and the topics it
publishes (the recorder must hear all of them from t = 0) and reads (what replay --through
feeds it).  Topic names come from the contract (lc_common.contract).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from lc_common import contract as c

REPO = Path(__file__).resolve().parents[3]
PARAMS_DIR = REPO / "bringup" / "params"
ROAD_PARAMS = PARAMS_DIR / "road.yaml"
VEHICLE_PARAMS = PARAMS_DIR / "vehicle.yaml"

COMMON_TOPICS = (c.DIAGNOSTICS.name, c.READY.name, c.ROSOUT)


def names(*topics: c.Topic) -> tuple[str, ...]:
    return tuple(t.name for t in topics)


@dataclass(frozen=True)
class NodeSpec:
    name: str
    module: str
    shared: tuple[str, ...]            # the shared descriptions it reads: "road", "vehicle"
    publishes: tuple[str, ...]
    optional: bool = False     # the graph goes on without it if it dies (reported in the summary)
    subscribes: tuple[str, ...] = ()  # its inputs (with the shipped params): what replay --through feeds it
    needs: tuple[tuple[str, ...], ...] = ()  # inputs it cannot run without: one topic of each group

    @property
    def params_file(self) -> Path:
        return PARAMS_DIR / f"{self.name}.yaml"

    @property
    def wiring(self) -> str:
        """The ROS-free module that puts a controller together (``wire(load)``, lc_common.wiring): the node runs
        it, and so does the headless engine."""
        return self.module.rsplit(".", 1)[0] + ".wiring"


SIM = NodeSpec("lc_sim", "lc_sim.node", ("vehicle",),
               names(c.CLOCK, c.ODOM, c.DRIVER, c.SENSING, c.TRUTH, c.VIZ, c.SIM_RESULT))
PERCEPTION = NodeSpec("lc_perception", "lc_perception.node", ("road",), names(c.PERCEPTION),
                      subscribes=names(c.CLOCK, c.ODOM, c.SENSING),
                      needs=(names(c.CLOCK), names(c.ODOM), names(c.SENSING)))
ACC = NodeSpec("lc_acc", "lc_acc.node", ("road", "vehicle"), names(c.CONTROL_CMD, c.CONTROL_ACCEL, c.ACC_STATE,
                                                                  c.ACC_STATUS),
               subscribes=names(c.CLOCK, c.ODOM, c.PERCEPTION, c.SENSING, c.DRIVER, c.ADVICE, c.MPC_CMD),
               needs=(names(c.CLOCK), names(c.ODOM), names(c.PERCEPTION, c.SENSING), names(c.DRIVER)))
MANEUVER = NodeSpec("lc_maneuver", "lc_maneuver.node", ("road", "vehicle"),
                    names(c.MANEUVER_STATE, c.ADVICE, c.REQUEST),
                    subscribes=names(c.CLOCK, c.ODOM, c.PERCEPTION, c.DRIVER),
                    needs=(names(c.CLOCK), names(c.ODOM), names(c.PERCEPTION), names(c.DRIVER)))
PLANNER = NodeSpec("lc_planner", "lc_planner.node", ("road", "vehicle"), names(c.TRAJECTORY, c.PLANNER_PATH),
                   subscribes=names(c.CLOCK, c.ODOM, c.PERCEPTION, c.REQUEST),
                   needs=(names(c.CLOCK), names(c.ODOM), names(c.PERCEPTION), names(c.REQUEST)))
RECORDER = NodeSpec("lc_recorder", "lc_record.recorder", (), names(c.RECORDER_PROGRESS))

#: optional: if it dies, lc_acc stops waiting for /mpc/cmd and its fallback law drives
MPC = NodeSpec("lc_mpc", "lc_mpc.node", ("road", "vehicle"), names(c.MPC_CMD, c.MPC_PREDICTION, c.MPC_REFERENCE),
               optional=True, subscribes=names(c.CLOCK, c.ODOM, c.PERCEPTION, c.DRIVER, c.TRAJECTORY),
               needs=(names(c.CLOCK), names(c.ODOM), names(c.PERCEPTION), names(c.DRIVER), names(c.TRAJECTORY)))

#: bringup/drive.py only: the page's bridge (a person drives); not a controller, not in the headless engine
WEB = NodeSpec("lc_web", "lc_web.node", ("road",), names(c.PERSON),
               subscribes=names(c.ODOM, c.DRIVER, c.TRUTH, c.ADVICE, c.ACC_STATUS, c.TRAJECTORY, c.MPC_PREDICTION))

#: in start order: upstream first.  The lock-step chain of one tick:
#: lc_sim -> lc_perception -> lc_maneuver -> lc_planner -> lc_mpc -> lc_acc -> lc_sim
CONTROLLERS = (PERCEPTION, MANEUVER, PLANNER, MPC, ACC)
BY_NAME = {n.name: n for n in CONTROLLERS}


def all_topics(nodes) -> list[str]:
    out = set(COMMON_TOPICS)
    for n in nodes:
        out.update(n.publishes)
    return sorted(out)
