"""One validating encode / decode per message, into the typed samples of :mod:`lc_common.contract.samples`.
A message that breaks the contract raises :class:`Refused` with the reason (and the tick's stamp when it is
known, so a node can still answer that tick).  Floats travel losslessly."""
from __future__ import annotations

import enum
import json
import math

import numpy as np
from builtin_interfaces.msg import Duration, Time
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from geometry_msgs.msg import (AccelStamped, Point, PointStamped, Pose, PoseStamped, Quaternion, Transform, Twist,
                               Vector3, WrenchStamped)
from nav_msgs.msg import Odometry, Path
from sensor_msgs.msg import Joy, PointCloud2, PointField
from std_msgs.msg import Header, String
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint

from .. import cloud
from ..cloud import CloudError
from .samples import (ACC_SOURCES, ACC_STATUS_NAME, ACCEL_MAX_MPS2, AccelCommand, AccState, AccStatus, Advice,
                      ADVICE_MESSAGES, ADVICE_NAME, _ADVICE_NUMBERS, AdviceLevel, BASE_LINK, _check_advice_numbers,
                      _check_objects, _check_request_numbers, _checked_plan, Command, _driver_of, DriverInput,
                      _finite, _force_of, ManeuverState, MAP, MpcReference, num, ObjectList, OBJECTS_MAX, Odom,
                      _odom_of, PERCEPTION_FIELDS, Phase, PLAN_POINTS_MAX, POS_MAX_M, Prediction, Ready, Refused,
                      Request, REQUEST_NAME, SENSING_FIELDS, SIDE_OF, SIDES, STAMP_MAX_NS, Trajectory, TRUTH_FIELDS,
                      _within)
from .topics import (ACC_STATUS, ADVICE, CONTROL_ACCEL, CONTROL_CMD, DRIVER, MPC_CMD, MPC_PREDICTION, MPC_REFERENCE,
                     ODOM, PERCEPTION, PERSON, REQUEST, SENSING, TRAJECTORY, TRUTH, Topic)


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
    return _odom_of(t_ns, p.x, p.y, q.x, q.y, q.z, q.w, tw.linear.x, tw.linear.y, tw.angular.z)


def encode_driver(d: DriverInput) -> Joy:
    return Joy(header=header(d.t_ns, BASE_LINK), axes=[float(d.steer_wheel_rad), float(d.set_speed_mps)],
               buttons=[int(d.left), int(d.right)] + ([1] if d.gap_button else []))


def decode_driver(msg: Joy) -> DriverInput:
    t_ns = _t_of(msg.header.stamp)
    if len(msg.axes) < 2 or len(msg.buttons) < 2:
        raise Refused(f"driver input needs 2 axes and 2 buttons (axes {list(msg.axes)}, buttons {list(msg.buttons)})",
                      t_ns)
    return _driver_of(t_ns, msg.axes[0], msg.axes[1], bool(msg.buttons[0]), bool(msg.buttons[1]),
                      len(msg.buttons) > 2 and bool(msg.buttons[2]))


def encode_objects(t_ns: int, objects: np.ndarray, degraded: bool = False) -> PointCloud2:
    msg = cloud.encode(PointCloud2, PointField, header(t_ns, MAP), objects)
    msg.is_dense = not degraded
    return msg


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


def encode_command(c: Command) -> WrenchStamped:
    msg = WrenchStamped(header=header(c.t_ns, BASE_LINK if c.force_n is not None else ""))
    msg.wrench.force.x = float(c.force_n) if c.force_n is not None else 0.0
    return msg


def decode_command(msg: WrenchStamped) -> Command:
    return _force_of(_t_of(msg.header.stamp), msg.header.frame_id, msg.wrench.force.x)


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
    _check_advice_numbers(nums, t_ns)
    return Advice(t_ns, level, state, v.get("event", ""), SIDE_OF.get(side, 0), reason=v.get("reason", ""), **nums)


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
    _check_request_numbers(t_ns, v0, v_ef, T, d)
    try:
        b = int(v.get("obstacle_id", "-1"))
    except ValueError:
        raise Refused(f"request obstacle_id {v.get('obstacle_id')!r}", t_ns) from None
    return Request(t_ns, phase, SIDE_OF[side], v0, v_ef, T, d, b)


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


# -- /mpc/prediction, /mpc/reference -----------------------------------------------------
def encode_prediction(t_ns: int, x_m, y_m: float) -> Path:
    hdr = header(t_ns, MAP)
    y = float(y_m)
    return Path(header=hdr, poses=[PoseStamped(header=hdr, pose=Pose(position=Point(x=x, y=y),
                                                                      orientation=Quaternion(w=1.0)))
                                   for x in np.asarray(x_m, dtype=float).tolist()])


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


def encode_reference(r: MpcReference) -> PointStamped:
    msg = PointStamped(header=header(r.t_ns, MAP))
    msg.point.x, msg.point.y, msg.point.z = float(r.x_ref_m), float(r.y_m), float(r.tau_s)
    return msg


def decode_reference(msg: PointStamped) -> MpcReference:
    t_ns = _t_of(msg.header.stamp)
    _finite("mpc reference", msg.point.x, msg.point.y, msg.point.z, t_ns=t_ns)
    return MpcReference(t_ns, msg.point.x, msg.point.y, msg.point.z)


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
