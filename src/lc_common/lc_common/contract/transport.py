"""The in-process transport of the headless engine: a sample handed on as the subscriber's decode of its
encoded message would give it, without building the message."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import cloud
from ..cloud import CloudError
from .samples import (OBJECTS_MAX, ObjectList, PERCEPTION_FIELDS, PLAN_POINTS_MAX, Refused, Trajectory,
                      _check_objects, _checked_plan)
from .topics import LAYOUTS, PERCEPTION, SENSING, TRAJECTORY, TRUTH, Topic
from .codecs import decode_objects, decode_trajectory, encode_objects, encode_plan


def objects_through(ol: ObjectList, layout) -> ObjectList:
    """``decode_objects(encode_objects(ol.t_ns, ol.objects, ol.degraded), layout)`` without the message: the same
    rows, the same refusals (tests/unit/lc_common/test_contract.py checks the two agree).  The headless engine's transport."""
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
