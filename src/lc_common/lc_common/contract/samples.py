"""The contract's ROS-free half: frames, the enums on the wire, the cloud layouts, the physical ranges and the
typed samples every session sees (no rclpy, no message package: a session imports this alone).

The encode / decode of each sample is in :mod:`lc_common.contract.codecs`; the topic table in
:mod:`lc_common.contract.topics`.
"""
from __future__ import annotations

import enum
import functools
import math
import sys
from dataclasses import dataclass, field

import numpy as np

from .. import cloud
from ..cloud import FLOAT64, INT32, UINT32, UINT8

#: every public name is part of the contract (lc_common.contract re-exports them)
__all__ = ["MAP", "BASE_LINK", "Role", "AccState", "ManeuverState", "AdviceLevel", "Phase", "SIDES", "SIDE_OF",
           "SENSING_FIELDS", "TRUTH_FIELDS", "PERCEPTION_FIELDS", "SENSING_DTYPE", "TRUTH_DTYPE", "PERCEPTION_DTYPE",
           "PERSON_STALE_S", "Refused", "STAMP_MAX_NS", "Diag", "num", "V_MIN_MPS", "V_MAX_MPS", "VY_MAX_MPS",
           "POS_MAX_M", "YAW_RATE_MAX_RPS", "STEER_MAX_RAD", "LENGTH_MAX_M", "WIDTH_MAX_M", "ACCEL_MAX_MPS2",
           "FORCE_MAX_N", "OBJECTS_MAX", "PLAN_POINTS_MAX", "PLAN_T_MAX_S", "PLAN_T_MIN_S", "Odom", "DriverInput",
           "ObjectList", "Command", "AccelCommand", "ACC_STATUS_NAME", "ACC_SOURCES", "AccStatus", "ADVICE_NAME",
           "ADVICE_MESSAGES", "ABORT_EVENT", "Advice", "REQUEST_NAME", "Request", "Trajectory", "Prediction",
           "MpcReference", "Ready"]


# -- frames ------------------------------------------------------------------------------
#: x along the road, y to the left; lane k (0 = rightmost) centred at y = (k + 0.5) * lane_width
MAP = "map"
#: the ego's body frame: x forward
BASE_LINK = "base_link"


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
#: a person's input older than this is no input: neutral (lc_sim, and lc_web for a page that went quiet)
PERSON_STALE_S = 0.2


# -- errors and stamps -------------------------------------------------------------------
class Refused(ValueError):
    """A message that breaks the contract.  ``t_ns``: the tick it belongs to, when that much could be read
    (the node may still answer that tick without it), else None."""

    def __init__(self, reason: str, t_ns: int | None = None):
        super().__init__(reason)
        self.reason, self.t_ns = reason, t_ns


#: the latest stamp a message can carry: builtin_interfaces/Time's sec is an int32 (year 2038)
STAMP_MAX_NS = (2 ** 31 - 1) * 1_000_000_000 + 999_999_999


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


# -- numbers in DiagnosticStatus values --------------------------------------------------
def num(x: float | None) -> str:
    """A number as a KeyValue string, losslessly (the shortest round-trip repr: float(num(x)) == x); None as inf."""
    if x is None:
        return "inf"
    return repr(float(x))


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


# -- /driver/input -----------------------------------------------------------------------
@dataclass(frozen=True)
class DriverInput:
    t_ns: int
    steer_wheel_rad: float
    set_speed_mps: float
    left: bool
    right: bool
    gap_button: bool = False


# -- object lists (PointCloud2) ----------------------------------------------------------
@dataclass(frozen=True)
class ObjectList:
    """The rows of an object-list cloud (a structured array of the topic's layout), in ``map``.
    ``degraded`` (/perception/objects only, ``is_dense`` false on the wire): the tracker's input was refused or
    missing this tick, the tracks are predicted, not measured; a controller must not accelerate on it."""
    t_ns: int
    objects: np.ndarray = field(compare=False)
    degraded: bool = False


def _in_range(objs: np.ndarray, name: str, lo: float, hi: float, t_ns: int, open_lo: bool = False) -> None:
    col = objs[name]
    bad = ((col <= lo) if open_lo else (col < lo)) | (col > hi)
    if bad.any():
        raise Refused(f"object list: `{name}` {col[bad][0].item()!r} of object {objs['id'][bad][0]} is outside "
                      f"{'(' if open_lo else '['}{lo:g}, {hi:g}]", t_ns)


@functools.cache
def _row_bounds(layout) -> tuple[tuple[int, float, float], ...]:
    """(column, lo, hi) per ranged field of ``layout`` for :func:`_objects_ok`: the ranges of _check_objects, an
    open bound moved to the next float inward and an infinite one to the largest finite float (so a NaN or an
    infinity fails too, as check_finite refuses them)."""
    ranges = {"x": (-POS_MAX_M, POS_MAX_M), "y": (-POS_MAX_M, POS_MAX_M), "vx": (V_MIN_MPS, V_MAX_MPS),
              "vy": (-VY_MAX_MPS, VY_MAX_MPS), "length": (math.nextafter(0.0, 1.0), LENGTH_MAX_M),
              "width": (math.nextafter(0.0, 1.0), WIDTH_MAX_M), "ax": (-ACCEL_MAX_MPS2, ACCEL_MAX_MPS2)}
    if layout is PERCEPTION_FIELDS:
        ranges |= {k: (0.0, sys.float_info.max) for k in ("var_x", "var_y", "var_vx", "var_vy")}
        ranges["role"] = (0, int(max(Role)))
    names = [name for name, _ in layout]
    assert names[0] == "id"                                  # _objects_ok reads the id as a row's first value
    floats = {name for name, kind in layout if kind == FLOAT64}
    assert floats <= set(ranges), floats - set(ranges)      # every float field has a range: finite is implied
    return tuple((names.index(k), lo, hi) for k, (lo, hi) in ranges.items() if k in names)


def _objects_ok(objs: np.ndarray, layout) -> bool:
    """True when :func:`_check_objects` (and the finiteness check before it) would accept ``objs``: every ranged
    field within its range, the ids unique.  The fast path of the in-process transport; on False the full checks
    run and give the reason."""
    bounds = _row_bounds(layout)
    rows = objs.tolist()
    for row in rows:
        for i, lo, hi in bounds:
            if not lo <= row[i] <= hi:
                return False
    return len({row[0] for row in rows}) == len(rows)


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


# -- /control/accel ---------------------------------------------------------------------
@dataclass(frozen=True)
class AccelCommand:
    t_ns: int
    accel_mps2: float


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


@dataclass(frozen=True)
class Prediction:
    """lc_mpc's predicted positions over its horizon (``map``); empty = none."""
    t_ns: int
    x: np.ndarray = field(compare=False)
    y: np.ndarray = field(compare=False)


@dataclass(frozen=True)
class MpcReference:
    t_ns: int
    x_ref_m: float       # the look-up reference position now
    y_m: float           # the driver's lateral position
    tau_s: float         # the plan time


# -- /lockstep/ready ---------------------------------------------------------------------
@dataclass(frozen=True)
class Ready:
    node: str
    inputs: tuple[str, ...]


# -- the checks of a message's numbers, shared by the codecs and the in-process transport ------
def _odom_of(t_ns: int, x: float, y: float, qx: float, qy: float, qz: float, qw: float, vx: float, vy: float,
             wz: float) -> Odom:
    """/vehicle/odom's numbers checked (finite, physical, a unit quaternion) into its sample."""
    _finite("odometry", x, y, vx, vy, wz, qz, qw, qx, qy, t_ns=t_ns)
    _within("odometry speed [m/s]", vx, V_MIN_MPS, V_MAX_MPS, t_ns)
    _within("odometry lateral speed [m/s]", vy, -VY_MAX_MPS, VY_MAX_MPS, t_ns)
    _within("odometry yaw rate [rad/s]", wz, -YAW_RATE_MAX_RPS, YAW_RATE_MAX_RPS, t_ns)
    for name, val in (("x", x), ("y", y)):
        _within(f"odometry position {name} [m]", val, -POS_MAX_M, POS_MAX_M, t_ns)
    _within("odometry orientation: quaternion norm", math.hypot(qx, qy, qz, qw), 0.99, 1.01, t_ns)
    return Odom(t_ns, x, y, 2.0 * math.atan2(qz, qw), vx, vy, wz)


def _driver_of(t_ns: int, steer: float, v_set: float, left: bool, right: bool, gap: bool) -> DriverInput:
    """/driver/input's numbers checked into its sample."""
    _finite("driver input", steer, v_set, t_ns=t_ns)
    _within("driver input: set speed [m/s]", v_set, 0.0, V_MAX_MPS, t_ns)
    _within("driver input: steering wheel angle [rad]", steer, -STEER_MAX_RAD, STEER_MAX_RAD, t_ns)
    return DriverInput(t_ns, steer, v_set, left, right, gap)


def _force_of(t_ns: int, frame: str, force: float) -> Command:
    """A force command's frame and number checked into its sample (frame "": no command this tick)."""
    if frame == "":
        return Command(t_ns, None)
    if frame != BASE_LINK or not math.isfinite(force):
        raise Refused(f"force command refused (frame '{frame}', force {force})", t_ns)
    _within("force command [N]", force, -FORCE_MAX_N, FORCE_MAX_N, t_ns)
    return Command(t_ns, float(force))


def _check_advice_numbers(nums: dict, t_ns: int) -> None:
    if any(math.isnan(x) for x in nums.values()):
        raise Refused("advice holds NaN", t_ns)
    if math.isfinite(nums["v_ef"]):
        _within("advice v_ef [m/s]", nums["v_ef"], 0.0, V_MAX_MPS, t_ns)


def _check_request_numbers(t_ns: int, v0: float | None, v_ef: float, T: float, d: float) -> None:
    _finite("request", v_ef, T, d, *(() if v0 is None else (v0,)), t_ns=t_ns)
    _within("request v_ef [m/s]", v_ef, 0.0, V_MAX_MPS, t_ns)
    _within("request T [s]", T, PLAN_T_MIN_S, PLAN_T_MAX_S, t_ns)
    _within("request d [m]", d, -POS_MAX_M, POS_MAX_M, t_ns)
    if v0 is not None:
        _within("request v0 [m/s]", v0, V_MIN_MPS, V_MAX_MPS, t_ns)
