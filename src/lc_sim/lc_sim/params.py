"""lc_sim's parameters (bringup/params/lc_sim.yaml), ROS-free: the launcher validates them before anything starts."""
from __future__ import annotations

from dataclasses import dataclass

from lc_common import contract as c
from lc_common.params import param


@dataclass(frozen=True)
class SimParams:
    scenario: str = param("thesis_ch2", doc="scenario NAME (bringup/scenarios) or PATH")
    seed: int = param(-1, "", -1, 2**31 - 1, "random seed; -1 takes the scenario's seed")
    lateral_model: str = param("bicycle", choices=("bicycle", "point_mass"), doc="eq. 2.1.3-4 or eq. 2.1.2")
    tick_s: float = param(0.05, "s", 0.01, 1.0, "sensor/controller period; a multiple of the scenario dt_s")
    ack_timeout_s: float = param(2.0, "s", 0.01, 60.0, "wall-clock wait for an answer before counting it late")
    startup_timeout_s: float = param(60.0, "s", 1.0, 600.0, "wall-clock wait for the graph to connect")
    realtime: bool = param(False, doc="pace ticks to the wall clock instead of lock-step")
    pace: bool = param(False, doc="lock-step, and never ahead of the wall clock: each tick lasts at least tick_s "
                                  "(bringup/drive.py: a person drives, the bag replays exactly)")
    expected_nodes: str = param("", doc="comma-separated nodes that must be ready before t = 0")
    answer_topics: str = param(c.CONTROL_CMD.name, doc="comma-separated topics awaited every tick: WrenchStamped "
                                                 "force commands (summed) and /maneuver/advice")
    viz_period_s: float = param(0.1, "s", 0.01, 10.0, "period of /viz/scene")
    work_dir: str = param("", doc="where a SUMO scenario's network, SUMO's logs and its SSM output go "
                                  "(run_highway: <run>/sumo); empty: a temporary directory")
    sumo_gui: bool = param(False, doc="SUMO traffic in sumo-gui (needs a display) instead of libsumo")
    recorder_max_lag_s: float = param(2.0, "s", 0.1, 60.0,
                                      "sim time the recorder may lag behind before lc_sim waits for it")
