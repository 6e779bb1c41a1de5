"""The topic table: every topic's name, message type, QoS, frame, publisher, content and rate
(docs/interfaces.md is generated from it: ``python -m lc_common.contract``), and the QoS profiles."""
from __future__ import annotations

from dataclasses import dataclass

from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import AccelStamped, PointStamped, WrenchStamped
from nav_msgs.msg import Odometry, Path
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Joy, PointCloud2
from std_msgs.msg import Header, String
from trajectory_msgs.msg import MultiDOFJointTrajectory

from .samples import AccState, ManeuverState, PERCEPTION_FIELDS, Role, SENSING_FIELDS, TRUTH_FIELDS


# -- QoS ---------------------------------------------------------------------------------
#: Publishers: reliable, deep history, transient-local.  Lock-step sends one sample per tick;
#: the recorder must lose nothing even if its reader is matched by a writer a few ticks after
#: the start (DDS matching is not symmetric in time): transient-local hands it the writer's
#: history on matching.
QOS_PUB = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
#: Subscriptions: transient-local too.  A node reports ready when its readers have matched their
#: writers, but the writer side may match a moment later; a volatile reader would then miss the
#: first ticks (seen: lc_acc missed tick 0 of lc_perception).  A node (re)started mid-run may get a
#: writer's history: in ``latest`` mode the input synchroniser refuses what is stale against the
#: node clock; in lock-step (``exact``) it does not, so such a node replays old ticks first.
#: (A transient-local reader does not match a volatile writer: a publisher on this graph must be
#: transient-local, see docs/interfaces.md.)
QOS_SUB = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=200, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
#: Subscriptions of a node in ``latest`` mode (on a vehicle stack): best effort and volatile, the QoS every
#: publisher matches (reliable or best effort, volatile or transient-local: rclpy's default publisher,
#: SensorDataQoS, and this graph's own).  A lost sample is a late input there, which ``latest`` tolerates.
QOS_SUB_ANY = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.BEST_EFFORT,
                         durability=DurabilityPolicy.VOLATILE)
#: Latched: one sample per writer, delivered to late joiners (readiness, the run's result).
QOS_LATCHED = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
#: Readers of latched topics: many writers (one per node) share one instance of a keyless topic,
#: so the reader history must hold one sample per writer.
QOS_LATCHED_SUB = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)

QOS_TEXT = {
    "data": f"reliable, keep-last {QOS_PUB.depth}, transient-local on the publisher; subscriptions reliable, "
            f"keep-last {QOS_SUB.depth}, transient-local",
    "latched": f"reliable, transient-local, depth {QOS_LATCHED.depth} per writer "
               f"(readers keep {QOS_LATCHED_SUB.depth})",
    "inputs in `latest` mode": f"a controller started with `input_sync: latest` subscribes best effort, volatile, "
                               f"keep-last {QOS_SUB_ANY.depth}: it matches every publisher (rclpy's default, "
                               f"SensorDataQoS, transient-local)",
}


# -- topics ------------------------------------------------------------------------------
@dataclass(frozen=True)
class Topic:
    name: str
    type: str            # ROS type name, e.g. "nav_msgs/msg/Odometry"
    msg: type            # its Python class
    publisher: str
    frame: str
    content: str
    rate: str
    qos: str = "data"    # "data" | "latched"

    @property
    def pub_qos(self) -> QoSProfile:
        return QOS_LATCHED if self.qos == "latched" else QOS_PUB

    @property
    def sub_qos(self) -> QoSProfile:
        return QOS_LATCHED_SUB if self.qos == "latched" else QOS_SUB

    def input_qos(self, mode: str) -> QoSProfile:
        """A controller's subscription: lock-step (``exact``) as the graph publishes; ``latest``: any publisher."""
        return QOS_SUB_ANY if mode == "latest" and self.qos == "data" else self.sub_qos


def _t(name, type_name, msg, publisher, frame, content, rate, qos="data") -> Topic:
    return Topic(name, type_name, msg, publisher, frame, content, rate, qos)


_ROLES_TEXT = ", ".join(f"{r.value} {r.name.lower()}" for r in Role)
CLOCK = _t("/clock", "rosgraph_msgs/msg/Clock", None, "lc_sim", "-", "simulation time",
           "every tick (`tick_s`, 20 Hz)")
ODOM = _t("/vehicle/odom", "nav_msgs/msg/Odometry", Odometry, "lc_sim (or a real stack)",
          "pose in `map`, twist in `base_link`",
          "position [m], yaw quaternion; twist.linear.x speed along the body axis [m/s], linear.y body lateral "
          "speed [m/s], angular.z yaw rate [rad/s]; header.frame_id must be `map`", "every tick")
DRIVER = _t("/driver/input", "sensor_msgs/msg/Joy", Joy, "lc_sim driver model (or a real wheel)", "`base_link`",
            "axes[0] steering wheel angle [rad] (left positive), axes[1] set speed [m/s]; buttons[0] left indicator, "
            "buttons[1] right indicator, buttons[2] (optional) time-gap button: each press selects the next time "
            "gap", "every tick")
PERSON = _t("/driver/person", "sensor_msgs/msg/Joy", Joy, "lc_web (a person at the page, bringup/drive.py)",
            "`base_link`", "the `/driver/input` layout: what the person's keys or wheel ask for, stamped with the tick "
            "it was sent at; lc_sim (driver `person`) steers the plant with the newest one and puts it on "
            "`/driver/input`, neutral (no steering, indicators off) when none came for 0.2 s",
            "every tick and on every change of the page's input")
SENSING = _t("/sensing/objects", "sensor_msgs/msg/PointCloud2", PointCloud2, "lc_sim sensor (or a real radar/fusion)",
             "`map`", "one point per detected object, fields `id` uint32, `x`, `y` [m], `vx`, `vy` [m/s], `length`, "
             "`width` [m] (float64); noise, dropouts and range limit per scenario `sensor:`", "every tick")
TRUTH = _t("/sim/ground_truth", "sensor_msgs/msg/PointCloud2", PointCloud2, "lc_sim", "`map`",
           "every vehicle incl. the ego (id 0, first row): `id` uint32, `x`, `y`, `vx`, `vy`, `ax`, `length`, `width` "
           "float64, `lane` int32", "every tick + the final state")
VIZ = _t("/viz/scene", "visualization_msgs/msg/MarkerArray", None, "lc_sim", "`map`",
         "lane lines (ns `road`), one cube per vehicle (ns `vehicles`, id = vehicle id, ego blue), speed labels "
         "(ns `labels`)", "`viz_period_s` (10 Hz)")
SIM_RESULT = _t("/sim/result", "std_msgs/msg/String", String, "lc_sim", "-",
                "JSON: scenario, sim duration, wall time, real-time factor, collision, late answers",
                "once, at the end",
                "latched")
PERCEPTION = _t("/perception/objects", "sensor_msgs/msg/PointCloud2", PointCloud2, "lc_perception", "`map`",
                "one point per confirmed track: `id` uint32 (the tracker's own, stable), `x`, `y` [m], `vx`, `vy` "
                "[m/s], `ax` [m/s^2] (0 with the CV model), `length`, `width` [m] float64, `lane` int32 (with "
                "hysteresis), `var_x`, `var_y` [m^2], `var_vx`, `var_vy` [m^2/s^2] float64 (the filter's variances), "
                f"`role` uint8: {_ROLES_TEXT} (`Role`; a by the centre, the side lanes' also counting a car that "
                "merges into them from the lane beyond: D45, `lc_common.road.merging_into`); `is_dense` false = degraded: the tracker's input was "
                "refused or missing this tick, the tracks are predicted, not measured (`ObjectList.degraded`)",
                "every tick")
CONTROL_CMD = _t("/control/cmd", "geometry_msgs/msg/WrenchStamped", WrenchStamped, "lc_acc", "`base_link`",
                 "`wrench.force.x` [N]: the longitudinal force the powertrain and brakes must deliver, eq. 2.1.1 "
                 "solved for c*u: m a + b v with `vehicle.yaml`'s mass m and drag b, so it *includes* the modelled "
                 "drag b v (a plant that applies F/m, or has its own resistance model, reads `/control/accel`); "
                 "the lock-step answer of the tick in `header.stamp`", "every tick")
CONTROL_ACCEL = _t("/control/accel", "geometry_msgs/msg/AccelStamped", AccelStamped, "lc_acc", "`base_link`",
                   "`accel.linear.x` [m/s^2]: the acceleration `/control/cmd` asks for (the same tick, the same "
                   "bounds), for a vehicle whose own longitudinal controller takes an acceleration", "every tick")
ACC_STATE = _t("/acc/state", "std_msgs/msg/String", String, "lc_acc", "-",
               " | ".join(f"`{s.value}`" for s in AccState) + " (Fig. 2.6)", "every tick")
ACC_STATUS = _t("/acc/status", "diagnostic_msgs/msg/DiagnosticStatus", DiagnosticStatus, "lc_acc", "-",
                "the ACC state with the tick's stamp (to align a recording; `/maneuver/advice` carries the maneuver "
                "state the same way), name `lc_acc/status`; values: `stamp_ns`, `state` (`AccState`), `source` "
                "(cruise, approach, follow, mpc, fallback, degraded), `accel` [m/s^2], `time_gap` [s] (the "
                "driver's), `lead_id` (-1 none), `gap` [m], `v` [m/s] (`AccStatus`)", "every tick")
MPC_CMD = _t("/mpc/cmd", "geometry_msgs/msg/WrenchStamped", WrenchStamped, "lc_mpc", "`base_link`",
             "force.x [N] while lc_mpc tracks a lane change (from the indicator's rising edge until it releases the "
             "ego on the plan's end state); `header.frame_id` empty = no command this tick (the lock-step answer "
             "only). lc_acc (`use_mpc`) synchronises on it and forwards the force in LANE_CHANGE (not below the "
             "emergency TTC); its E14 waits for the release. /mpc/cmd is an optional input: if it stops (lc_mpc "
             "died), lc_acc waits 0.3 s (wall clock) once, reports `lost:mpc` on `/diagnostics` and goes on with its "
             "fallback; run_highway keeps the graph running and marks the run degraded (`node_failures` in "
             "summary.json)", "every tick")
MPC_PREDICTION = _t("/mpc/prediction", "nav_msgs/msg/Path", Path, "lc_mpc", "`map`",
                    "the predicted positions over the horizon", "with a command")
MPC_REFERENCE = _t("/mpc/reference", "geometry_msgs/msg/PointStamped", PointStamped, "lc_mpc", "`map`",
                   "`point.x` the look-up reference position now [m] (section 5.2, translated for a late start (D30) "
                   "and for a driver slower than the plan's pace (D35)), `point.y` the driver's lateral position [m], "
                   "`point.z` the plan time tau [s]", "with a command")
MANEUVER_STATE = _t("/maneuver/state", "std_msgs/msg/String", String, "lc_maneuver", "-",
                    ", ".join(f"`{s.value}`" for s in ManeuverState) + " (Table 3.1)", "every tick")
ADVICE = _t("/maneuver/advice", "diagnostic_msgs/msg/DiagnosticStatus", DiagnosticStatus, "lc_maneuver", "-",
            "level OK = change advised (after 0.3 s of a stable decision, withdrawn after 0.3 s without), WARN = wait, "
            "ERROR = the driver signals into an unsafe gap, or (event `abort`) a car entered the target lane during "
            "the change: steer back (D41); values: `stamp_ns` (the tick, the lock-step answer), "
            "`state`, `event`, `side` (`left`/`right`), `v_ef` [m/s], `d` [m], `T` [s], `ttc_front`, `ttc_rear`, "
            "`tiv_front`, `tiv_rear` [s] to the target-lane vehicles, `wait_s` (estimated time until the change "
            "opens, `inf` unknown), `reason`; numbers as Python's shortest round-trip repr (lossless). lc_sim's "
            "driver acts on level OK + side after its reaction time; lc_acc (with `use_maneuver`) uses `v_ef` "
            "during the change (`Advice`)", "every tick")
REQUEST = _t("/maneuver/request", "diagnostic_msgs/msg/DiagnosticStatus", DiagnosticStatus, "lc_maneuver", "-",
             "the planner's input, name `lane_change_request`; values: `stamp_ns` (the tick's stamp, for lock-step), "
             "`phase`: `none` (nothing to plan; no other values), `advise` (a change is possible: plan it), `start` "
             "(the driver began the change this tick: plan it, that plan is the one driven), `hold` (the change is "
             "being driven: keep the plan of `start`); `side` (`left`/`right`), `v0` [m/s] (optional, default the "
             "odometry speed), `v_ef` [m/s], `T` [s], `d` [m], `obstacle_id` (lc_perception track id of vehicle b, "
             "-1 for none); numbers lossless. Without `phase` a request counts as `advise` (`Request`)", "every tick")
TRAJECTORY = _t("/planner/trajectory", "trajectory_msgs/msg/MultiDOFJointTrajectory", MultiDOFJointTrajectory,
                "lc_planner", "`map`",
                "joint `ego`; per point: `transforms[0]` position (x in map = ego x at the request + x(t); y) and "
                "heading, `velocities[0].linear` x, y [m/s], `accelerations[0].linear` x, y [m/s^2], "
                "`time_from_start` (`publish_points`, default 51); empty `points` when nothing is requested (`phase` "
                "none) or no plan exists (reason on `/diagnostics`, key `no_plan`) (`Trajectory`)",
                "per request (every tick)")
PLANNER_PATH = _t("/planner/path", "nav_msgs/msg/Path", Path, "lc_planner", "`map`",
                  "the same trajectory's poses, for display", "per request")
DIAGNOSTICS = _t("/diagnostics", "diagnostic_msgs/msg/DiagnosticArray", None, "every node", "-",
                 "refused inputs, fallbacks, emergencies: one status per event key, at most one per key per simulated "
                 "second; `values` carry the running `count`", "on events")
RECORDER_PROGRESS = _t("/recorder/progress", "std_msgs/msg/Header", Header, "lc_recorder", "-",
                       "`stamp`: the newest `/clock` time written to the bag; lc_sim waits when it is more than "
                       "`recorder_max_lag_s` ahead, so the recorder never loses a sample to a full writer history",
                       "every 10 ticks")
READY = _t("/lockstep/ready", "std_msgs/msg/String", String, "every node", "-",
           'JSON `{"node": name, "inputs": [topics]}` once the node\'s required inputs are matched; lc_sim starts '
           "t = 0 when every expected node is ready and its publishers are matched by every ready node that reads "
           "them", "once per node", "latched")
ROSOUT = "/rosout"                      # ROS's own: every node's log
PARAMETER_EVENTS = "/parameter_events"  # ROS's own: parameter changes (not recorded)

TOPICS: tuple[Topic, ...] = (CLOCK, ODOM, DRIVER, PERSON, SENSING, TRUTH, VIZ, SIM_RESULT, PERCEPTION, CONTROL_CMD,
                             CONTROL_ACCEL, ACC_STATE, ACC_STATUS, MPC_CMD, MPC_PREDICTION, MPC_REFERENCE, MANEUVER_STATE, ADVICE, REQUEST, TRAJECTORY,
                             PLANNER_PATH, DIAGNOSTICS, RECORDER_PROGRESS, READY)
BY_NAME = {t.name: t for t in TOPICS}
#: the object layout of each object-list topic
LAYOUTS = {SENSING.name: SENSING_FIELDS, PERCEPTION.name: PERCEPTION_FIELDS, TRUTH.name: TRUTH_FIELDS}


def _import_lazy_types() -> None:
    """Message classes imported only by the nodes that use them (rosgraph, visualization, DiagnosticArray)."""
    from diagnostic_msgs.msg import DiagnosticArray
    from rosgraph_msgs.msg import Clock
    from visualization_msgs.msg import MarkerArray
    for topic, cls in ((CLOCK, Clock), (VIZ, MarkerArray), (DIAGNOSTICS, DiagnosticArray)):
        object.__setattr__(topic, "msg", cls)


_import_lazy_types()
