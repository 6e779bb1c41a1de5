"""The topic contract of the lc_* graph, in one place.

Everything two nodes must agree on lives here and nowhere else:

* every topic: its name, message type, QoS, frame, publisher, content and rate
  (:data:`TOPICS`; docs/interfaces.md is generated from it: ``python -m lc_common.contract``);
* the PointCloud2 layouts of ``/sensing/objects``, ``/perception/objects`` and
  ``/sim/ground_truth``;
* the enums carried on the wire: :class:`Role`, :class:`AccState`, :class:`ManeuverState`,
  :class:`AdviceLevel`, :class:`Phase`;
* **one encode / decode pair per message**, into typed frozen samples
  (:class:`Odom`, :class:`DriverInput`, :class:`ObjectList`, :class:`Advice`, :class:`Request`,
  :class:`Trajectory`, :class:`Command`, ...).  Decoders validate: a message that breaks the
  contract raises :class:`Refused` with the reason (and the tick's stamp when it is known,
  so a node can still answer that tick).  Floats travel losslessly.

Nodes never read a message field by hand; sessions (the per-tick logic) see samples only.
"""
from __future__ import annotations

import enum
import json
import math
from dataclasses import dataclass, field

import numpy as np
from builtin_interfaces.msg import Duration, Time
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from geometry_msgs.msg import (AccelStamped, Point, PointStamped, Pose, PoseStamped, Quaternion, Transform, Twist,
                               Vector3, WrenchStamped)
from nav_msgs.msg import Odometry, Path
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Joy, PointCloud2, PointField
from std_msgs.msg import Header, String
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint

from . import cloud
from .cloud import FLOAT64, INT32, UINT8, UINT32, CloudError

# -- frames ------------------------------------------------------------------------------
#: x along the road, y to the left; lane k (0 = rightmost) centred at y = (k + 0.5) * lane_width
MAP = "map"
#: the ego's body frame: x forward
BASE_LINK = "base_link"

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


# -- the enums on the wire ---------------------------------------------------------------
class Role(enum.IntEnum):
    """``role`` of a /perception/objects row (thesis Fig. 3.3); "ahead" = centre ahead of the ego's centre."""
    NONE = 0
    A = 1              # vehicle a: nearest ahead in the ego lane
    LEFT_AHEAD = 2     # b candidates: nearest ahead / behind in the lane to the left
    LEFT_BEHIND = 3
    RIGHT_AHEAD = 4    # ... and in the lane to the right
    RIGHT_BEHIND = 5


class AccState(enum.Enum):
    """/acc/state: the vehicle-following states of thesis Fig. 2.6."""
    CRUISE = "CRUISE"
    APPROACH = "APPROACH"
    FOLLOW = "FOLLOW"
    LANE_CHANGE = "LANE_CHANGE"


class ManeuverState(enum.Enum):
    """/maneuver/state: the states of thesis Table 3.1."""
    S1_NORMAL_LC = "S1_NORMAL_LC"
    S2_WAIT = "S2_WAIT"
    S3_ACCEL_LEAD_B = "S3_ACCEL_LEAD_B"
    S4_ACCEL_FOLLOW_B = "S4_ACCEL_FOLLOW_B"
    S5_ACCEL_LEAD_B_VDES = "S5_ACCEL_LEAD_B_VDES"
    S6_DECEL_FOLLOW_B = "S6_DECEL_FOLLOW_B"
    S7_ACCEL_LEAD_B_DSTAR = "S7_ACCEL_LEAD_B_DSTAR"
    S8_CRUISE = "S8_CRUISE"


class AdviceLevel(enum.IntEnum):
    """/maneuver/advice ``level``."""
    OK = 0       # a change is advised
    WARN = 1     # wait
    ERROR = 2    # the driver signals into an unsafe gap


class Phase(enum.Enum):
    """/maneuver/request ``phase``: what lc_planner is asked to do this tick."""
    NONE = "none"        # nothing to plan
    ADVISE = "advise"    # a change is possible: plan it
    START = "start"      # the driver began the change this tick: plan it, that plan is the one driven
    HOLD = "hold"        # the change is being driven: keep the plan of ``start``


SIDES = {1: "left", -1: "right"}
SIDE_OF = {"left": 1, "right": -1}

# -- cloud layouts (order is the byte layout) --------------------------------------------
SENSING_FIELDS = (("id", UINT32), ("x", FLOAT64), ("y", FLOAT64), ("vx", FLOAT64), ("vy", FLOAT64),
                  ("length", FLOAT64), ("width", FLOAT64))
TRUTH_FIELDS = (("id", UINT32), ("x", FLOAT64), ("y", FLOAT64), ("vx", FLOAT64), ("vy", FLOAT64), ("ax", FLOAT64),
                ("length", FLOAT64), ("width", FLOAT64), ("lane", INT32))
PERCEPTION_FIELDS = (("id", UINT32), ("x", FLOAT64), ("y", FLOAT64), ("vx", FLOAT64), ("vy", FLOAT64),
                     ("ax", FLOAT64), ("length", FLOAT64), ("width", FLOAT64), ("lane", INT32),
                     ("var_x", FLOAT64), ("var_y", FLOAT64), ("var_vx", FLOAT64), ("var_vy", FLOAT64),
                     ("role", UINT8))
SENSING_DTYPE = cloud.dtype_of(SENSING_FIELDS)
TRUTH_DTYPE = cloud.dtype_of(TRUTH_FIELDS)
PERCEPTION_DTYPE = cloud.dtype_of(PERCEPTION_FIELDS)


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
#: a person's input older than this is no input: neutral (lc_sim, and lc_web for a page that went quiet)
PERSON_STALE_S = 0.2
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


# -- errors and stamps -------------------------------------------------------------------
class Refused(ValueError):
    """A message that breaks the contract.  ``t_ns``: the tick it belongs to, when that much could be read
    (the node may still answer that tick without it), else None."""

    def __init__(self, reason: str, t_ns: int | None = None):
        super().__init__(reason)
        self.reason, self.t_ns = reason, t_ns


#: the latest stamp a message can carry: builtin_interfaces/Time's sec is an int32 (year 2038)
STAMP_MAX_NS = (2 ** 31 - 1) * 1_000_000_000 + 999_999_999


def stamp_ns(stamp) -> int:
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def _t_of(stamp) -> int:
    """A message's stamp [ns], refused (without a tick) when no clock can show it: before 1970 or a nanosec
    field of a second or more."""
    if stamp.sec < 0 or not 0 <= stamp.nanosec < 1_000_000_000:
        raise Refused(f"stamp {stamp.sec} s {stamp.nanosec} ns is not a time (sec >= 0, nanosec < 1e9)")
    return stamp_ns(stamp)


def to_stamp(t_ns: int) -> Time:
    t_ns = int(t_ns)
    if not 0 <= t_ns <= STAMP_MAX_NS:
        raise ValueError(f"stamp {t_ns} ns is outside [0, {STAMP_MAX_NS}] (builtin_interfaces/Time)")
    s = Time()
    s.sec, s.nanosec = divmod(t_ns, 1_000_000_000)
    return s


def header(t_ns: int, frame: str) -> Header:
    return Header(stamp=to_stamp(t_ns), frame_id=frame)


def _finite(reason: str, *values: float, t_ns: int | None = None) -> None:
    if not all(math.isfinite(v) for v in values):
        raise Refused(f"{reason} holds a non-finite value {values}", t_ns)


@dataclass(frozen=True)
class Diag:
    """One /diagnostics event a session reports: its key (one status per key per simulated second), the
    message and the level (1 warn, 2 error).  The node publishes it (LcNode.warn)."""
    key: str
    message: str
    level: int = 1


def encode_diagnostic(node: str, key: str, message: str, level: int, t_ns: int, count: int,
                      values: dict | None = None):
    """One /diagnostics event (a DiagnosticArray): status ``<node>: <key>`` with the running ``count`` among its
    values."""
    from diagnostic_msgs.msg import DiagnosticArray
    arr = DiagnosticArray()
    arr.header.stamp = to_stamp(min(max(t_ns, 0), STAMP_MAX_NS))
    kv = {"count": str(count)} | {k: str(v) for k, v in (values or {}).items()}
    arr.status = [DiagnosticStatus(level=bytes([level]), name=f"{node}: {key}", message=message, hardware_id=node,
                                   values=[KeyValue(key=k, value=v) for k, v in kv.items()])]
    return arr


# -- numbers in DiagnosticStatus values --------------------------------------------------
def num(x: float | None) -> str:
    """A number as a KeyValue string, losslessly (the shortest round-trip repr: float(num(x)) == x); None as inf."""
    if x is None:
        return "inf"
    return repr(float(x))


def _num_of(values: dict, key: str, t_ns: int | None, default: str | None = None) -> float:
    raw = values.get(key, default)
    if raw is None:
        raise Refused(f"value `{key}` is missing", t_ns)
    try:
        return float(raw)
    except ValueError:
        raise Refused(f"value `{key}` = {raw!r} is not a number", t_ns) from None


def _stamp_of(values: dict) -> int:
    try:
        t_ns = int(values["stamp_ns"])
    except (KeyError, ValueError):
        raise Refused("no valid `stamp_ns` value") from None
    if not 0 <= t_ns <= STAMP_MAX_NS:
        raise Refused(f"`stamp_ns` {t_ns} is outside [0, {STAMP_MAX_NS}] (builtin_interfaces/Time)")
    return t_ns


def _kv(values: dict) -> list:
    return [KeyValue(key=k, value=v) for k, v in values.items()]


# -- physical ranges (plausibility, docs/safety.md) --------------------------------------
# A message inside the contract's types can still be nonsense: a car is not 1e300 m away, not 0 m long
# and does not drive at 1e9 m/s.  Every decoder refuses values outside these ranges.
V_MIN_MPS = -0.5         # a highway vehicle does not reverse: a speed below this is refused
V_MAX_MPS = 100.0        # 360 km/h: speeds along the road (odometry, objects, set speed, plans)
VY_MAX_MPS = 20.0        # lateral speed, |vy|
POS_MAX_M = 1.0e6        # |x|, |y| in `map` (1000 km)
YAW_RATE_MAX_RPS = 5.0   # |yaw rate|
STEER_MAX_RAD = 20.0     # |steering wheel angle| (three turns each way)
LENGTH_MAX_M = 40.0      # object length in (0, 40] m
WIDTH_MAX_M = 5.0        # object width in (0, 5] m
ACCEL_MAX_MPS2 = 20.0    # |acceleration| of an object or a plan point (2 g)
FORCE_MAX_N = 1.0e6      # |force| of a command (a 40 t truck at 2.5 g)
OBJECTS_MAX = 4096       # points per object cloud; more is refused (lc_perception tracks the nearest `max_objects`)
PLAN_POINTS_MAX = 10000  # points per trajectory
PLAN_T_MAX_S = 120.0     # a plan's duration and a request's T
PLAN_T_MIN_S = 0.1       # ... a request's T at least (a shorter lane change is no request)


def _within(reason: str, value: float, lo: float, hi: float, t_ns: int | None) -> None:
    if not lo <= value <= hi:
        raise Refused(f"{reason} {value!r} is outside [{lo:g}, {hi:g}]", t_ns)


# -- /vehicle/odom -----------------------------------------------------------------------


@dataclass(frozen=True)
class Odom:
    t_ns: int
    x_m: float
    y_m: float
    yaw_rad: float
    v_mps: float          # along the body axis
    vy_mps: float = 0.0   # body lateral
    yaw_rate_rps: float = 0.0


def encode_odom(o: Odom) -> Odometry:
    msg = Odometry(header=header(o.t_ns, MAP), child_frame_id=BASE_LINK)
    msg.pose.pose.position.x, msg.pose.pose.position.y = float(o.x_m), float(o.y_m)
    msg.pose.pose.orientation.z, msg.pose.pose.orientation.w = math.sin(o.yaw_rad / 2), math.cos(o.yaw_rad / 2)
    msg.twist.twist.linear.x, msg.twist.twist.linear.y = float(o.v_mps), float(o.vy_mps)
    msg.twist.twist.angular.z = float(o.yaw_rate_rps)
    return msg


def decode_odom(msg: Odometry) -> Odom:
    t_ns = _t_of(msg.header.stamp)
    if msg.header.frame_id != MAP:
        raise Refused(f"odometry in frame '{msg.header.frame_id}', expected '{MAP}'", t_ns)
    p, q, tw = msg.pose.pose.position, msg.pose.pose.orientation, msg.twist.twist
    vals = (p.x, p.y, tw.linear.x, tw.linear.y, tw.angular.z, q.z, q.w)
    _finite("odometry", *vals, q.x, q.y, t_ns=t_ns)
    _within("odometry speed [m/s]", tw.linear.x, V_MIN_MPS, V_MAX_MPS, t_ns)
    _within("odometry lateral speed [m/s]", tw.linear.y, -VY_MAX_MPS, VY_MAX_MPS, t_ns)
    _within("odometry yaw rate [rad/s]", tw.angular.z, -YAW_RATE_MAX_RPS, YAW_RATE_MAX_RPS, t_ns)
    for name, val in (("x", p.x), ("y", p.y)):
        _within(f"odometry position {name} [m]", val, -POS_MAX_M, POS_MAX_M, t_ns)
    _within("odometry orientation: quaternion norm", math.hypot(q.x, q.y, q.z, q.w), 0.99, 1.01, t_ns)
    return Odom(t_ns, p.x, p.y, 2.0 * math.atan2(q.z, q.w), tw.linear.x, tw.linear.y, tw.angular.z)


# -- /driver/input -----------------------------------------------------------------------
@dataclass(frozen=True)
class DriverInput:
    t_ns: int
    steer_wheel_rad: float
    set_speed_mps: float
    left: bool
    right: bool
    gap_button: bool = False


def encode_driver(d: DriverInput) -> Joy:
    return Joy(header=header(d.t_ns, BASE_LINK), axes=[float(d.steer_wheel_rad), float(d.set_speed_mps)],
               buttons=[int(d.left), int(d.right)] + ([1] if d.gap_button else []))


def decode_driver(msg: Joy) -> DriverInput:
    t_ns = _t_of(msg.header.stamp)
    if len(msg.axes) < 2 or len(msg.buttons) < 2:
        raise Refused(f"driver input needs 2 axes and 2 buttons (axes {list(msg.axes)}, buttons {list(msg.buttons)})",
                      t_ns)
    steer, v_set = msg.axes[0], msg.axes[1]
    _finite("driver input", steer, v_set, t_ns=t_ns)
    _within("driver input: set speed [m/s]", v_set, 0.0, V_MAX_MPS, t_ns)
    _within("driver input: steering wheel angle [rad]", steer, -STEER_MAX_RAD, STEER_MAX_RAD, t_ns)
    return DriverInput(t_ns, steer, v_set, bool(msg.buttons[0]), bool(msg.buttons[1]),
                       len(msg.buttons) > 2 and bool(msg.buttons[2]))


# -- object lists (PointCloud2) ----------------------------------------------------------
@dataclass(frozen=True)
class ObjectList:
    """The rows of an object-list cloud (a structured array of the topic's layout), in ``map``.
    ``degraded`` (/perception/objects only, ``is_dense`` false on the wire): the tracker's input was refused or
    missing this tick, the tracks are predicted, not measured; a controller must not accelerate on it."""
    t_ns: int
    objects: np.ndarray = field(compare=False)
    degraded: bool = False


def encode_objects(t_ns: int, objects: np.ndarray, degraded: bool = False) -> PointCloud2:
    msg = cloud.encode(PointCloud2, PointField, header(t_ns, MAP), objects)
    msg.is_dense = not degraded
    return msg


def _in_range(objs: np.ndarray, name: str, lo: float, hi: float, t_ns: int, open_lo: bool = False) -> None:
    col = objs[name]
    bad = ((col <= lo) if open_lo else (col < lo)) | (col > hi)
    if bad.any():
        raise Refused(f"object list: `{name}` {col[bad][0].item()!r} of object {objs['id'][bad][0]} is outside "
                      f"{'(' if open_lo else '['}{lo:g}, {hi:g}]", t_ns)


def decode_objects(msg: PointCloud2, layout) -> ObjectList:
    """Validated rows of ``layout`` (one of LAYOUTS): frame map, consistent cloud geometry, at most
    OBJECTS_MAX points, the fields with their types, finite floats within the physical ranges above, unique
    ids; /perception/objects: variances >= 0, known roles, and the degraded flag (``is_dense`` false)."""
    t_ns = _t_of(msg.header.stamp)
    if msg.header.frame_id != MAP:
        raise Refused(f"object list in frame '{msg.header.frame_id}', expected '{MAP}'", t_ns)
    n = int(msg.width) * int(msg.height)
    if n > OBJECTS_MAX:
        raise Refused(f"object list: {n} points, more than {OBJECTS_MAX}", t_ns)
    try:
        objs = cloud.decode(msg, layout)
    except CloudError as exc:
        raise Refused(f"object list: {exc}", t_ns) from None
    _check_objects(objs, layout, t_ns)
    return ObjectList(t_ns, objs, layout is PERCEPTION_FIELDS and not msg.is_dense)


def objects_through(ol: ObjectList, layout) -> ObjectList:
    """``decode_objects(encode_objects(ol.t_ns, ol.objects, ol.degraded), layout)`` without the message: the same
    rows, the same refusals (tests/test_contract.py checks the two agree).  The headless engine's transport."""
    objs = ol.objects
    if objs.dtype != cloud.dtype_of(layout):
        return decode_objects(encode_objects(ol.t_ns, objs, ol.degraded), layout)
    if objs.shape[0] > OBJECTS_MAX:
        raise Refused(f"object list: {objs.shape[0]} points, more than {OBJECTS_MAX}", ol.t_ns)
    objs = objs.copy()
    try:
        cloud.check_finite(objs)
    except CloudError as exc:
        raise Refused(f"object list: {exc}", ol.t_ns) from None
    _check_objects(objs, layout, ol.t_ns)
    return ObjectList(ol.t_ns, objs, layout is PERCEPTION_FIELDS and ol.degraded)


def _check_objects(objs: np.ndarray, layout, t_ns: int) -> None:
    if objs.size:
        for name in ("x", "y"):
            _in_range(objs, name, -POS_MAX_M, POS_MAX_M, t_ns)
        _in_range(objs, "vx", V_MIN_MPS, V_MAX_MPS, t_ns)
        _in_range(objs, "vy", -VY_MAX_MPS, VY_MAX_MPS, t_ns)
        _in_range(objs, "length", 0.0, LENGTH_MAX_M, t_ns, open_lo=True)
        _in_range(objs, "width", 0.0, WIDTH_MAX_M, t_ns, open_lo=True)
        if "ax" in objs.dtype.names:
            _in_range(objs, "ax", -ACCEL_MAX_MPS2, ACCEL_MAX_MPS2, t_ns)
        ids, counts = np.unique(objs["id"], return_counts=True)
        if (counts > 1).any():
            raise Refused(f"object list: id {ids[counts > 1][0]} appears {counts[counts > 1][0]} times", t_ns)
    if layout is PERCEPTION_FIELDS and objs.size:
        for name in ("var_x", "var_y", "var_vx", "var_vy"):
            _in_range(objs, name, 0.0, math.inf, t_ns)
        _in_range(objs, "role", 0, max(Role), t_ns)


# -- /control/cmd, /mpc/cmd --------------------------------------------------------------
@dataclass(frozen=True)
class Command:
    """A longitudinal force command; ``force_n`` None = no command this tick (lc_mpc's lock-step answer only)."""
    t_ns: int
    force_n: float | None


def encode_command(c: Command) -> WrenchStamped:
    msg = WrenchStamped(header=header(c.t_ns, BASE_LINK if c.force_n is not None else ""))
    msg.wrench.force.x = float(c.force_n) if c.force_n is not None else 0.0
    return msg


def decode_command(msg: WrenchStamped) -> Command:
    t_ns = _t_of(msg.header.stamp)
    if msg.header.frame_id == "":
        return Command(t_ns, None)
    if msg.header.frame_id != BASE_LINK or not math.isfinite(msg.wrench.force.x):
        raise Refused(f"force command refused (frame '{msg.header.frame_id}', force {msg.wrench.force.x})", t_ns)
    _within("force command [N]", msg.wrench.force.x, -FORCE_MAX_N, FORCE_MAX_N, t_ns)
    return Command(t_ns, float(msg.wrench.force.x))


# -- /control/accel ---------------------------------------------------------------------
@dataclass(frozen=True)
class AccelCommand:
    t_ns: int
    accel_mps2: float


def encode_accel(a: AccelCommand) -> AccelStamped:
    msg = AccelStamped(header=header(a.t_ns, BASE_LINK))
    msg.accel.linear.x = float(a.accel_mps2)
    return msg


def decode_accel(msg: AccelStamped) -> AccelCommand:
    t_ns = _t_of(msg.header.stamp)
    if msg.header.frame_id != BASE_LINK:
        raise Refused(f"acceleration command in frame '{msg.header.frame_id}', expected '{BASE_LINK}'", t_ns)
    _finite("acceleration command", msg.accel.linear.x, t_ns=t_ns)
    _within("acceleration command [m/s^2]", msg.accel.linear.x, -ACCEL_MAX_MPS2, ACCEL_MAX_MPS2, t_ns)
    return AccelCommand(t_ns, msg.accel.linear.x)


# -- /acc/status -------------------------------------------------------------------------
ACC_STATUS_NAME = "lc_acc/status"
ACC_SOURCES = ("cruise", "approach", "follow", "mpc", "mpc_return", "fallback", "governor", "floor", "degraded",
               "no_odometry")


@dataclass(frozen=True)
class AccStatus:
    t_ns: int
    state: AccState
    source: str
    accel_mps2: float
    time_gap_s: float
    lead_id: int = -1
    gap_m: float = math.inf
    v_mps: float = math.nan


def encode_acc_status(s: AccStatus) -> DiagnosticStatus:
    vals = {"stamp_ns": str(s.t_ns), "state": s.state.value, "source": s.source, "accel": num(s.accel_mps2),
            "time_gap": num(s.time_gap_s), "lead_id": str(int(s.lead_id)), "gap": num(s.gap_m), "v": num(s.v_mps)}
    return DiagnosticStatus(name=ACC_STATUS_NAME, hardware_id="lc_acc", message=s.state.value, values=_kv(vals))


def decode_acc_status(msg: DiagnosticStatus) -> AccStatus:
    v = {kv.key: kv.value for kv in msg.values}
    t_ns = _stamp_of(v)
    try:
        state = AccState(v.get("state"))
        lead = int(v.get("lead_id", "-1"))
    except ValueError:
        raise Refused(f"acc status with state {v.get('state')!r} / lead_id {v.get('lead_id')!r}", t_ns) from None
    if v.get("source") not in ACC_SOURCES:
        raise Refused(f"acc status source {v.get('source')!r}", t_ns)
    nums = [_num_of(v, k, t_ns, d) for k, d in (("accel", None), ("time_gap", None), ("gap", "inf"), ("v", "nan"))]
    return AccStatus(t_ns, state, v["source"], nums[0], nums[1], lead, nums[2], nums[3])


# -- /acc/state, /maneuver/state ---------------------------------------------------------
def encode_state(state: enum.Enum) -> String:
    return String(data=state.value)


def decode_state(msg: String, enum_cls: type[enum.Enum]) -> enum.Enum:
    try:
        return enum_cls(msg.data)
    except ValueError:
        raise Refused(f"unknown {enum_cls.__name__} {msg.data!r}") from None


# -- /maneuver/advice --------------------------------------------------------------------
ADVICE_NAME = "lc_maneuver/advice"
ADVICE_MESSAGES = {AdviceLevel.OK: "lane change possible", AdviceLevel.WARN: "wait",
                   AdviceLevel.ERROR: "unsafe gap on the signalled side"}
#: /maneuver/advice ``event`` (level ERROR) while a change is being steered: a vehicle entered the target lane or
#: its gap closed, going back to the original lane is safer (lc_maneuver.fsm.ManeuverCore.abort_check)
ABORT_EVENT = "abort"
_ADVICE_NUMBERS = ("v_ef", "d", "T", "ttc_front", "ttc_rear", "tiv_front", "tiv_rear", "wait_s")


@dataclass(frozen=True)
class Advice:
    """What the driver is told this tick.  Numbers: inf where unknown (None is encoded as inf)."""
    t_ns: int
    level: AdviceLevel
    state: ManeuverState
    event: str = ""
    side: int = 0                    # +1 left, -1 right, 0 none
    v_ef: float = math.inf
    d: float = math.inf
    T: float = math.inf
    ttc_front: float = math.inf
    ttc_rear: float = math.inf
    tiv_front: float = math.inf
    tiv_rear: float = math.inf
    wait_s: float = math.inf
    reason: str = ""

    @property
    def advised_v_ef(self) -> float | None:
        """v_Ef of an advised change (level OK with a finite v_Ef), else None: what lc_acc uses."""
        return self.v_ef if self.level == AdviceLevel.OK and math.isfinite(self.v_ef) else None


def encode_advice(a: Advice) -> DiagnosticStatus:
    vals = {"stamp_ns": str(a.t_ns), "state": a.state.value, "event": a.event, "side": SIDES.get(a.side, "")}
    vals.update({k: num(getattr(a, k)) for k in _ADVICE_NUMBERS[:3]})
    vals.update({k: num(getattr(a, k)) for k in _ADVICE_NUMBERS[3:]})
    vals["reason"] = a.reason
    return DiagnosticStatus(level=bytes([int(a.level)]), name=ADVICE_NAME, message=ADVICE_MESSAGES[a.level],
                            hardware_id="lc_maneuver", values=_kv(vals))


def decode_advice(msg: DiagnosticStatus) -> Advice:
    v = {kv.key: kv.value for kv in msg.values}
    t_ns = _stamp_of(v)
    try:
        level = AdviceLevel(msg.level[0] if isinstance(msg.level, bytes) else int(msg.level))
        state = ManeuverState(v.get("state", ManeuverState.S2_WAIT.value))
    except (ValueError, IndexError):
        raise Refused(f"advice with level {msg.level!r} / state {v.get('state')!r}", t_ns) from None
    side = v.get("side", "")
    if side not in ("", "left", "right"):
        raise Refused(f"advice side {side!r}", t_ns)
    nums = {k: _num_of(v, k, t_ns, "inf") for k in _ADVICE_NUMBERS}
    if any(math.isnan(x) for x in nums.values()):
        raise Refused("advice holds NaN", t_ns)
    if math.isfinite(nums["v_ef"]):
        _within("advice v_ef [m/s]", nums["v_ef"], 0.0, V_MAX_MPS, t_ns)
    return Advice(t_ns, level, state, v.get("event", ""), SIDE_OF.get(side, 0), reason=v.get("reason", ""), **nums)


# -- /maneuver/request -------------------------------------------------------------------
REQUEST_NAME = "lane_change_request"


@dataclass(frozen=True)
class Request:
    """The planner's input of one tick; with ``phase`` NONE the other fields are unused."""
    t_ns: int
    phase: Phase
    side: int = 0                     # +1 left, -1 right
    v0: float | None = None           # None: the odometry speed
    v_ef: float = math.nan
    T: float = math.nan
    d: float = math.nan
    obstacle_id: int = -1             # lc_perception track id of vehicle b, -1 for none


def encode_request(r: Request) -> DiagnosticStatus:
    vals = {"stamp_ns": str(r.t_ns), "phase": r.phase.value}
    if r.phase is not Phase.NONE:
        vals.update({"side": SIDES[r.side]})
        if r.v0 is not None:
            vals["v0"] = num(r.v0)
        vals.update({"v_ef": num(r.v_ef), "T": num(r.T), "d": num(r.d), "obstacle_id": str(int(r.obstacle_id))})
    return DiagnosticStatus(name=REQUEST_NAME, values=_kv(vals))


def decode_request(msg: DiagnosticStatus) -> Request:
    v = {kv.key: kv.value for kv in msg.values}
    t_ns = _stamp_of(v)
    try:
        phase = Phase(v.get("phase", Phase.ADVISE.value))
    except ValueError:
        raise Refused(f"unknown request phase {v.get('phase')!r}", t_ns) from None
    if phase is Phase.NONE:
        return Request(t_ns, phase)
    side = v.get("side")
    if side not in SIDE_OF:
        raise Refused(f"request side {side!r} (left or right)", t_ns)
    v0 = _num_of(v, "v0", t_ns) if "v0" in v else None
    v_ef, T, d = (_num_of(v, k, t_ns) for k in ("v_ef", "T", "d"))
    _finite("request", v_ef, T, d, *(() if v0 is None else (v0,)), t_ns=t_ns)
    _within("request v_ef [m/s]", v_ef, 0.0, V_MAX_MPS, t_ns)
    _within("request T [s]", T, PLAN_T_MIN_S, PLAN_T_MAX_S, t_ns)
    _within("request d [m]", d, -POS_MAX_M, POS_MAX_M, t_ns)
    if v0 is not None:
        _within("request v0 [m/s]", v0, V_MIN_MPS, V_MAX_MPS, t_ns)
    try:
        b = int(v.get("obstacle_id", "-1"))
    except ValueError:
        raise Refused(f"request obstacle_id {v.get('obstacle_id')!r}", t_ns) from None
    return Request(t_ns, phase, SIDE_OF[side], v0, v_ef, T, d, b)


# -- /planner/trajectory, /planner/path --------------------------------------------------
@dataclass(frozen=True)
class Trajectory:
    """A planned lane change in ``map``: per point the time from the start [s], position [m], velocity [m/s]
    and acceleration [m/s^2]; no points = no plan this tick."""
    t_ns: int
    t: np.ndarray = field(compare=False)
    x: np.ndarray = field(compare=False)
    y: np.ndarray = field(compare=False)
    vx: np.ndarray = field(compare=False)
    vy: np.ndarray = field(compare=False)
    ax: np.ndarray = field(compare=False)
    ay: np.ndarray = field(compare=False)

    @classmethod
    def empty(cls, t_ns: int) -> "Trajectory":
        z = np.zeros(0)
        return cls(t_ns, z, z, z, z, z, z, z)

    def __len__(self) -> int:
        return len(self.t)

    def restamped(self, t_ns: int) -> "Trajectory":
        return Trajectory(t_ns, self.t, self.x, self.y, self.vx, self.vy, self.ax, self.ay)


def _yaw_quaternion(vx: float, vy: float) -> Quaternion:
    yaw = math.atan2(vy, vx)
    return Quaternion(z=math.sin(yaw / 2), w=math.cos(yaw / 2))


def encode_plan(tr: Trajectory) -> MultiDOFJointTrajectory:
    """/planner/trajectory: per point the position and heading = atan2(vy, vx), velocity, acceleration and
    time from the start (Duration, to the nanosecond)."""
    msg = MultiDOFJointTrajectory(header=header(tr.t_ns, MAP), joint_names=["ego"])
    t, x, y, vx, vy, ax, ay = (a.tolist() for a in (tr.t, tr.x, tr.y, tr.vx, tr.vy, tr.ax, tr.ay))
    pts = []
    for k in range(len(t)):
        sec = int(t[k])
        pts.append(MultiDOFJointTrajectoryPoint(
            transforms=[Transform(translation=Vector3(x=x[k], y=y[k]), rotation=_yaw_quaternion(vx[k], vy[k]))],
            velocities=[Twist(linear=Vector3(x=vx[k], y=vy[k]))],
            accelerations=[Twist(linear=Vector3(x=ax[k], y=ay[k]))],
            time_from_start=Duration(sec=sec, nanosec=int(round((t[k] - sec) * 1e9)))))
    msg.points = pts
    return msg


def encode_path(tr: Trajectory) -> Path:
    """/planner/path: the trajectory's poses, for display."""
    hdr = header(tr.t_ns, MAP)
    x, y, vx, vy = (a.tolist() for a in (tr.x, tr.y, tr.vx, tr.vy))
    return Path(header=hdr, poses=[PoseStamped(header=hdr, pose=Pose(position=Point(x=x[k], y=y[k]),
                                                                      orientation=_yaw_quaternion(vx[k], vy[k])))
                                   for k in range(len(x))])


def encode_trajectory(tr: Trajectory) -> tuple[MultiDOFJointTrajectory, Path]:
    """The trajectory and its poses for display (/planner/path)."""
    return encode_plan(tr), encode_path(tr)


def decode_trajectory(msg: MultiDOFJointTrajectory) -> Trajectory:
    t_ns = _t_of(msg.header.stamp)
    if msg.header.frame_id != MAP:
        raise Refused(f"trajectory in frame '{msg.header.frame_id}', expected '{MAP}'", t_ns)
    pts = msg.points
    if not pts:
        return Trajectory.empty(t_ns)
    if len(pts) > PLAN_POINTS_MAX:
        raise Refused(f"trajectory of {len(pts)} points, more than {PLAN_POINTS_MAX}", t_ns)
    if any(not (p.transforms and p.velocities and p.accelerations) for p in pts):
        raise Refused("a trajectory point without its transform, velocity or acceleration", t_ns)
    t = np.array([p.time_from_start.sec + p.time_from_start.nanosec * 1e-9 for p in pts])
    cols = np.array([(p.transforms[0].translation.x, p.transforms[0].translation.y,
                      p.velocities[0].linear.x, p.velocities[0].linear.y,
                      p.accelerations[0].linear.x, p.accelerations[0].linear.y) for p in pts])
    return _checked_plan(t_ns, t, cols)


def plan_through(tr: Trajectory) -> Trajectory:
    """``decode_trajectory(encode_plan(tr))`` without the message: the times to the nanosecond of the Duration,
    the same values, the same refusals (tests/test_contract.py checks the two agree).  The headless engine's
    transport."""
    n = len(tr)
    if n == 0:
        return Trajectory.empty(tr.t_ns)
    if n > PLAN_POINTS_MAX:
        raise Refused(f"trajectory of {n} points, more than {PLAN_POINTS_MAX}", tr.t_ns)
    t = tr.t.tolist()
    if not all(math.isfinite(v) and v >= 0 for v in t):     # encode_plan cannot write these (Duration)
        return decode_trajectory(encode_plan(tr))
    secs = [int(v) for v in t]
    t = np.array([sec + int(round((v - sec) * 1e9)) * 1e-9 for v, sec in zip(t, secs)])
    cols = np.column_stack([np.asarray(a, dtype=float) for a in (tr.x, tr.y, tr.vx, tr.vy, tr.ax, tr.ay)])
    return _checked_plan(tr.t_ns, t, cols)


def _checked_plan(t_ns: int, t: np.ndarray, cols: np.ndarray) -> Trajectory:
    if not (np.all(np.isfinite(cols)) and np.all(np.isfinite(t))):
        raise Refused("the trajectory holds a non-finite value", t_ns)
    if t[0] < 0 or t[-1] > PLAN_T_MAX_S or (np.diff(t) < 0).any():
        raise Refused(f"trajectory times must rise from >= 0 to <= {PLAN_T_MAX_S:g} s", t_ns)
    limits = (POS_MAX_M, POS_MAX_M, V_MAX_MPS, VY_MAX_MPS, ACCEL_MAX_MPS2, ACCEL_MAX_MPS2)
    over = np.abs(cols) > np.array(limits)
    if over.any():
        k, i = np.argwhere(over)[0]
        name = ("x", "y", "vx", "vy", "ax", "ay")[i]
        raise Refused(f"trajectory point {k}: {name} {cols[k, i]!r} is outside +-{limits[i]:g}", t_ns)
    return Trajectory(t_ns, t, *(np.ascontiguousarray(cols[:, i]) for i in range(6)))


# -- /mpc/prediction, /mpc/reference -----------------------------------------------------
def encode_prediction(t_ns: int, x_m, y_m: float) -> Path:
    hdr = header(t_ns, MAP)
    y = float(y_m)
    return Path(header=hdr, poses=[PoseStamped(header=hdr, pose=Pose(position=Point(x=x, y=y),
                                                                      orientation=Quaternion(w=1.0)))
                                   for x in np.asarray(x_m, dtype=float).tolist()])


@dataclass(frozen=True)
class Prediction:
    """lc_mpc's predicted positions over its horizon (``map``); empty = none."""
    t_ns: int
    x: np.ndarray = field(compare=False)
    y: np.ndarray = field(compare=False)


def decode_prediction(msg: Path) -> Prediction:
    t_ns = _t_of(msg.header.stamp)
    if msg.header.frame_id != MAP:
        raise Refused(f"prediction in frame '{msg.header.frame_id}', expected '{MAP}'", t_ns)
    if len(msg.poses) > PLAN_POINTS_MAX:
        raise Refused(f"prediction of {len(msg.poses)} poses, more than {PLAN_POINTS_MAX}", t_ns)
    xy = np.array([(p.pose.position.x, p.pose.position.y) for p in msg.poses], dtype=float).reshape(-1, 2)
    if not np.all(np.isfinite(xy)) or (np.abs(xy) > POS_MAX_M).any():
        raise Refused(f"prediction positions must be finite and within +-{POS_MAX_M:g} m", t_ns)
    return Prediction(t_ns, np.ascontiguousarray(xy[:, 0]), np.ascontiguousarray(xy[:, 1]))


@dataclass(frozen=True)
class MpcReference:
    t_ns: int
    x_ref_m: float       # the look-up reference position now
    y_m: float           # the driver's lateral position
    tau_s: float         # the plan time


def encode_reference(r: MpcReference) -> PointStamped:
    msg = PointStamped(header=header(r.t_ns, MAP))
    msg.point.x, msg.point.y, msg.point.z = float(r.x_ref_m), float(r.y_m), float(r.tau_s)
    return msg


def decode_reference(msg: PointStamped) -> MpcReference:
    t_ns = _t_of(msg.header.stamp)
    _finite("mpc reference", msg.point.x, msg.point.y, msg.point.z, t_ns=t_ns)
    return MpcReference(t_ns, msg.point.x, msg.point.y, msg.point.z)


# -- /lockstep/ready ---------------------------------------------------------------------
@dataclass(frozen=True)
class Ready:
    node: str
    inputs: tuple[str, ...]


def encode_ready(r: Ready) -> String:
    return String(data=json.dumps({"node": r.node, "inputs": sorted(r.inputs)}))


def decode_sim_result(msg: String) -> dict:
    """/sim/result: lc_sim's figures of the run (a JSON object)."""
    try:
        info = json.loads(msg.data)
    except ValueError:
        raise Refused("sim result is not JSON") from None
    if not isinstance(info, dict):
        raise Refused("sim result is not a JSON object")
    return info


def decode_ready(msg: String) -> Ready:
    try:
        info = json.loads(msg.data)
    except ValueError:
        raise Refused("readiness message is not JSON") from None
    if not isinstance(info, dict) or not isinstance(info.get("node"), str):
        raise Refused("readiness message without a node name")
    inputs = info.get("inputs", [])
    if not isinstance(inputs, list) or not all(isinstance(i, str) for i in inputs):
        raise Refused("readiness message: inputs must be a list of topic names")
    return Ready(info["node"], tuple(inputs))


# -- /recorder/progress -----------------------------------------------------------------
def encode_progress(t_ns: int) -> Header:
    return header(t_ns, "lc_recorder")


def decode_progress(msg: Header) -> int:
    """The newest /clock time the recorder has written [ns]."""
    return stamp_ns(msg.stamp)


# -- in-process transport (the headless engine) --------------------------------------------
@dataclass(frozen=True)
class Passed:
    """A sample handed on in-process instead of its message: what every subscriber's decode of the encoded
    message returns (the sample, or the contract's Refused).  Only for the topics of ``pass_sample``."""
    value: object


def pass_sample(topic: Topic, sample) -> Passed:
    """``decoder(topic)(encode(sample))`` for a /planner/trajectory (a Trajectory) or an object list (an
    ObjectList), computed without building the message."""
    try:
        if topic.name == TRAJECTORY.name:
            return Passed(plan_through(sample))
        return Passed(objects_through(sample, LAYOUTS[topic.name]))
    except Refused as exc:
        return Passed(exc)


PASSABLE = (TRAJECTORY.name, SENSING.name, PERCEPTION.name, TRUTH.name)


# -- one decoder per input topic ----------------------------------------------------------
def decode_sensing(msg: PointCloud2) -> ObjectList:
    return decode_objects(msg, SENSING_FIELDS)


def decode_perception(msg: PointCloud2) -> ObjectList:
    return decode_objects(msg, PERCEPTION_FIELDS)


def decode_truth(msg: PointCloud2) -> ObjectList:
    return decode_objects(msg, TRUTH_FIELDS)


_DECODERS = {ODOM.name: decode_odom, DRIVER.name: decode_driver, PERSON.name: decode_driver,
             MPC_PREDICTION.name: decode_prediction, SENSING.name: decode_sensing,
             PERCEPTION.name: decode_perception, TRUTH.name: decode_truth, ADVICE.name: decode_advice,
             REQUEST.name: decode_request, TRAJECTORY.name: decode_trajectory, MPC_CMD.name: decode_command,
             CONTROL_CMD.name: decode_command, CONTROL_ACCEL.name: decode_accel, ACC_STATUS.name: decode_acc_status,
             MPC_REFERENCE.name: decode_reference}


def decoder(topic: Topic):
    """The contract's validating decode of ``topic``'s messages into its sample (raises Refused)."""
    return _DECODERS[topic.name]


# -- docs/interfaces.md ------------------------------------------------------------------
def markdown_table() -> str:
    """The topic table of docs/interfaces.md (tests/test_contract.py checks the file holds exactly this)."""
    rows = ["| topic | type | publisher | frame | content and units | rate | QoS |",
            "|---|---|---|---|---|---|---|"]
    for t in TOPICS:
        short = t.type.replace("/msg/", "/")
        rows.append(f"| `{t.name}` | {short} | {t.publisher} | {t.frame} | {t.content} | {t.rate} | {t.qos} |")
    return "\n".join(rows) + "\n"


def markdown_qos() -> str:
    return "".join(f"- **{k}**: {v}.\n" for k, v in QOS_TEXT.items())


if __name__ == "__main__":
    print(markdown_qos())
    print(markdown_table(), end="")
