"""The in-process transport of the headless engine: a sample handed on as the subscriber's decode of its
encoded message would give it, without building the message."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import cloud
from ..cloud import CloudError
from .samples import (Advice, _ADVICE_NUMBERS, AdviceLevel, BASE_LINK, _check_advice_numbers, _check_objects,
                      _check_request_numbers, _checked_plan, Command, _driver_of, DriverInput, _force_of,
                      ManeuverState, ObjectList, OBJECTS_MAX, _objects_ok, Odom, _odom_of, PERCEPTION_FIELDS, Phase,
                      PLAN_POINTS_MAX, Refused, Request, STAMP_MAX_NS, Trajectory)
from .topics import (ADVICE, CONTROL_CMD, DRIVER, LAYOUTS, MPC_CMD, ODOM, PERCEPTION, REQUEST, SENSING, TRAJECTORY,
                     TRUTH, Topic)
from .codecs import (decode_advice, decode_command, decode_driver, decode_objects, decode_odom, decode_request,
                     decode_trajectory, encode_advice, encode_command, encode_driver, encode_objects, encode_odom,
                     encode_plan, encode_request)


def objects_through(ol: ObjectList, layout) -> ObjectList:
    """``decode_objects(encode_objects(ol.t_ns, ol.objects, ol.degraded), layout)`` without the message: the same
    rows, the same refusals (tests/unit/lc_common/test_contract.py checks the two agree).  The headless engine's transport."""
    objs = ol.objects
    if objs.dtype != cloud.dtype_of(layout):
        return decode_objects(encode_objects(ol.t_ns, objs, ol.degraded), layout)
    if objs.shape[0] > OBJECTS_MAX:
        raise Refused(f"object list: {objs.shape[0]} points, more than {OBJECTS_MAX}", ol.t_ns)
    objs = objs.copy()
    if not _objects_ok(objs, layout):      # the full checks give the reason (they refuse what _objects_ok does)
        try:
            cloud.check_finite(objs)
        except CloudError as exc:
            raise Refused(f"object list: {exc}", ol.t_ns) from None
        _check_objects(objs, layout, ol.t_ns)
    return ObjectList(ol.t_ns, objs, layout is PERCEPTION_FIELDS and ol.degraded)


def plan_through(tr: Trajectory) -> Trajectory:
    """``decode_trajectory(encode_plan(tr))`` without the message: the times to the nanosecond of the Duration,
    the same values, the same refusals (tests/unit/lc_common/test_contract.py checks the two agree).  The headless engine's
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


# -- in-process transport (the headless engine) --------------------------------------------
@dataclass(frozen=True)
class Passed:
    """A sample handed on in-process instead of its message: what every subscriber's decode of the encoded
    message returns (the sample, or the contract's Refused).  Only for the topics of ``pass_sample``."""
    value: object


def odom_through(o: Odom) -> Odom:
    """``decode_odom(encode_odom(o))`` without the message: the yaw through its quaternion (z = sin(yaw/2),
    w = cos(yaw/2), back as 2 atan2(z, w)), the same checks in the same order.  A stamp the message cannot carry
    goes through the codec (which raises as it does)."""
    t_ns = o.t_ns
    if not 0 <= t_ns <= STAMP_MAX_NS:
        return decode_odom(encode_odom(o))
    return _odom_of(t_ns, float(o.x_m), float(o.y_m), 0.0, 0.0, math.sin(o.yaw_rad / 2), math.cos(o.yaw_rad / 2),
                    float(o.v_mps), float(o.vy_mps), float(o.yaw_rate_rps))


#: the largest magnitude a float32 holds: a Joy axis beyond it is stored as an infinity
_F32_MAX = float(np.finfo(np.float32).max)


def driver_through(d: DriverInput) -> DriverInput:
    """``decode_driver(encode_driver(d))`` without the message: the two axes rounded to float32 as Joy stores
    them, the same checks.  A value a float32 does not hold, or a stamp the message cannot carry, goes through
    the codec."""
    steer, v_set = float(d.steer_wheel_rad), float(d.set_speed_mps)
    if not (0 <= d.t_ns <= STAMP_MAX_NS and abs(steer) <= _F32_MAX and abs(v_set) <= _F32_MAX):
        return decode_driver(encode_driver(d))
    return _driver_of(d.t_ns, float(np.float32(steer)), float(np.float32(v_set)), bool(int(d.left)),
                      bool(int(d.right)), bool(d.gap_button))


def command_through(cmd: Command) -> Command:
    """``decode_command(encode_command(cmd))`` without the message (a stamp it cannot carry: the codec)."""
    if not 0 <= cmd.t_ns <= STAMP_MAX_NS:
        return decode_command(encode_command(cmd))
    if cmd.force_n is None:
        return Command(cmd.t_ns, None)
    return _force_of(cmd.t_ns, BASE_LINK, float(cmd.force_n))


def _number(x) -> float:
    """A number as it comes back from a KeyValue: ``float(num(x))`` (the shortest repr round-trips exactly)."""
    return math.inf if x is None else float(x)


def advice_through(a: Advice) -> Advice:
    """``decode_advice(encode_advice(a))`` without the message; anything but a typed advice with a known level,
    state and side, a stamp a message can carry and string texts goes through the codec."""
    if not (isinstance(a.level, AdviceLevel) and isinstance(a.state, ManeuverState) and a.side in (1, -1, 0)
            and 0 <= a.t_ns <= STAMP_MAX_NS and isinstance(a.event, str) and isinstance(a.reason, str)):
        return decode_advice(encode_advice(a))
    nums = {k: _number(getattr(a, k)) for k in _ADVICE_NUMBERS}
    _check_advice_numbers(nums, a.t_ns)
    return Advice(a.t_ns, a.level, a.state, a.event, a.side, reason=a.reason, **nums)


def request_through(r: Request) -> Request:
    """``decode_request(encode_request(r))`` without the message (anything unusual: the codec)."""
    if not (isinstance(r.phase, Phase) and 0 <= r.t_ns <= STAMP_MAX_NS):
        return decode_request(encode_request(r))
    if r.phase is Phase.NONE:
        return Request(r.t_ns, r.phase)
    if r.side not in (1, -1) or not isinstance(r.obstacle_id, int):
        return decode_request(encode_request(r))
    t_ns, v0 = r.t_ns, None if r.v0 is None else float(r.v0)
    v_ef, T, d = float(r.v_ef), float(r.T), float(r.d)
    _check_request_numbers(t_ns, v0, v_ef, T, d)
    return Request(t_ns, r.phase, r.side, v0, v_ef, T, d, int(r.obstacle_id))


def pass_sample(topic: Topic, sample) -> Passed:
    """``decoder(topic)(encode(sample))`` for the topics of ``PASSABLE`` (an object list, a trajectory, the
    odometry, the driver's input, a force command, the advice, the planner's request), computed without building
    the message."""
    try:
        return Passed(_THROUGH[topic.name](sample) if topic.name in _THROUGH else
                      objects_through(sample, LAYOUTS[topic.name]))
    except Refused as exc:
        return Passed(exc)


_THROUGH = {TRAJECTORY.name: plan_through, ODOM.name: odom_through, DRIVER.name: driver_through,
            CONTROL_CMD.name: command_through, MPC_CMD.name: command_through, ADVICE.name: advice_through,
            REQUEST.name: request_through}
PASSABLE = (TRAJECTORY.name, SENSING.name, PERCEPTION.name, TRUTH.name, ODOM.name, DRIVER.name, CONTROL_CMD.name,
            MPC_CMD.name, ADVICE.name, REQUEST.name)
