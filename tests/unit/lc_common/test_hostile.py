"""Hostile input, property-based (issue 15): whatever a faulty publisher sends, every decoder either returns a
sample inside the contract's physical ranges or refuses it (``Refused``, never another exception), and every
session, fed anything the decoders let through (or nothing), answers its tick with outputs that satisfy the
contract again; lc_acc's command stays inside the safety envelope and never accelerates on invalid inputs."""
from __future__ import annotations

import math
import os

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from geometry_msgs.msg import PointStamped, WrenchStamped
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Joy, PointCloud2, PointField
from std_msgs.msg import String
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint

from lc_common import contract as c
from lc_common.params import build
from lc_common.road import RoadParams
from lc_common.vehicle import VehicleParams

ROAD, VEH = RoadParams(), VehicleParams()
TICK_NS = 50_000_000
#: examples per property (a deeper search: HOSTILE_EXAMPLES=2000 python -m pytest tests/unit/lc_common/test_hostile.py)
SETTINGS = settings(max_examples=int(os.environ.get("HOSTILE_EXAMPLES", "150")), deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])

anything = st.floats(allow_nan=True, allow_infinity=True)        # NaN, inf, 1e300, -0.0, subnormals
nasty = st.one_of(anything, st.sampled_from([0.0, -1.0, 1e9, 1e300, -1e300, 2.0 ** 53, 1e6 + 1]))
frames = st.sampled_from([c.MAP, c.BASE_LINK, "", "odom", "map "])
secs = st.integers(-2 ** 31, 2 ** 31 - 1)
nsecs = st.integers(0, 2 ** 32 - 1)
texts = st.one_of(st.text(max_size=12), st.sampled_from(["nan", "inf", "-inf", "1e999", "1e300", "-5", "0", "20.5",
                                                         "left", "right", "start", "hold", "none", "advise",
                                                         str(10 ** 30), "", "S1_NORMAL_LC"]))


def _stamp(h, sec, nsec):
    h.stamp.sec, h.stamp.nanosec = sec, nsec


def _decodes_or_refuses(decode, msg):
    try:
        return decode(msg)
    except c.Refused as exc:
        assert exc.reason and (exc.t_ns is None or 0 <= exc.t_ns <= 2 ** 63)
        return None


def _in(v, lo, hi):
    return lo <= v <= hi


# -- decoders ------------------------------------------------------------------------------
@given(frames, secs, nsecs, st.lists(nasty, min_size=10, max_size=10))
@SETTINGS
def test_odometry_decoder(frame, sec, nsec, v):
    m = Odometry(child_frame_id="base_link")
    m.header.frame_id = frame
    _stamp(m.header, sec, nsec)
    p, q, tw = m.pose.pose.position, m.pose.pose.orientation, m.twist.twist
    p.x, p.y, q.x, q.y, q.z, q.w, tw.linear.x, tw.linear.y, tw.angular.z, p.z = v
    o = _decodes_or_refuses(c.decode_odom, m)
    if o is not None:
        assert frame == c.MAP
        assert _in(o.v_mps, c.V_MIN_MPS, c.V_MAX_MPS) and abs(o.vy_mps) <= c.VY_MAX_MPS
        assert abs(o.x_m) <= c.POS_MAX_M and abs(o.y_m) <= c.POS_MAX_M and math.isfinite(o.yaw_rad)
        assert abs(o.yaw_rate_rps) <= c.YAW_RATE_MAX_RPS


@given(frames, secs, nsecs, st.lists(st.floats(width=32), max_size=4), st.lists(st.integers(-2 ** 31, 2 ** 31 - 1),
                                                                             max_size=4))
@SETTINGS
def test_driver_decoder(frame, sec, nsec, axes, buttons):
    m = Joy(axes=axes, buttons=buttons)
    m.header.frame_id = frame
    _stamp(m.header, sec, nsec)
    d = _decodes_or_refuses(c.decode_driver, m)
    if d is not None:
        assert _in(d.set_speed_mps, 0.0, c.V_MAX_MPS) and abs(d.steer_wheel_rad) <= c.STEER_MAX_RAD


def _field(name, offset, datatype):
    return PointField(name=name, offset=offset, datatype=datatype, count=1)


@st.composite
def clouds(draw, layout):
    """Clouds near the layout (right names, sometimes wrong types or offsets) with hostile geometry and data."""
    names = [n for n, _ in layout] + draw(st.lists(st.sampled_from(["z", "id", "x", "intensity"]), max_size=2))
    fields, offset = [], 0
    for name in draw(st.permutations(names)):
        if draw(st.integers(0, 20)) == 0:
            continue                                           # a field missing
        dt = dict(layout).get(name, 7)
        if draw(st.integers(0, 10)) == 0:
            dt = draw(st.integers(1, 8))                       # a wrong datatype
        fields.append(_field(name, offset if draw(st.integers(0, 10)) else draw(st.integers(0, 80)), dt))
        offset += 8
    n = draw(st.integers(0, 6))
    point_step = offset if draw(st.integers(0, 10)) else draw(st.integers(0, 100))
    width = n if draw(st.integers(0, 10)) else draw(st.sampled_from([0, 1, 7, c.OBJECTS_MAX + 1, 2 ** 32 - 1]))
    height = 1 if draw(st.integers(0, 10)) else draw(st.integers(0, 3))
    row_step = point_step * width if draw(st.integers(0, 10)) else draw(st.integers(0, 2 ** 32 - 1))
    row_step = min(row_step, 2 ** 32 - 1)
    # the rows: plausible numbers with now and then a nasty one, ids now and then repeated
    rows = bytearray()
    for i in range(n):
        rec = bytearray(max(point_step, 0))
        for f in fields:
            if f.offset + 8 > len(rec):
                continue
            if f.name == "id":
                val = np.uint32(draw(st.sampled_from([i + 1, 1, 0, 2 ** 32 - 1]))).tobytes()
            elif f.name in ("length", "width"):
                val = np.float64(draw(st.one_of(st.just(4.5), nasty))).tobytes()
            else:
                val = np.float64(draw(st.one_of(st.floats(-50, 200), nasty))).tobytes()
            size = {1: 1, 2: 1, 3: 2, 4: 2, 5: 4, 6: 4, 7: 4, 8: 8}.get(f.datatype, 8)
            rec[f.offset:f.offset + size] = val[:size]
        rows += rec
    if draw(st.integers(0, 10)) == 0:
        rows = rows[: draw(st.integers(0, len(rows)))]             # truncated data
    m = PointCloud2(height=height, width=width, fields=fields, is_bigendian=draw(st.integers(0, 15)) == 0,
                    point_step=max(point_step, 0), row_step=row_step, data=bytes(rows),
                    is_dense=draw(st.booleans()))
    m.header.frame_id = draw(frames)
    _stamp(m.header, draw(st.integers(0, 100)), draw(st.integers(0, 999_999_999)))
    return m


def _check_rows(objs: np.ndarray):
    assert len(objs) <= c.OBJECTS_MAX
    for name in ("x", "y"):
        assert np.all(np.abs(objs[name]) <= c.POS_MAX_M)
    assert np.all((objs["vx"] >= c.V_MIN_MPS) & (objs["vx"] <= c.V_MAX_MPS))
    assert np.all(np.abs(objs["vy"]) <= c.VY_MAX_MPS)
    assert np.all((objs["length"] > 0) & (objs["length"] <= c.LENGTH_MAX_M))
    assert np.all((objs["width"] > 0) & (objs["width"] <= c.WIDTH_MAX_M))
    assert len(np.unique(objs["id"])) == len(objs)


@pytest.mark.parametrize("topic", [c.SENSING, c.PERCEPTION, c.TRUTH], ids=lambda t: t.name)
@given(data=st.data())
@SETTINGS
def test_object_list_decoder(topic, data):
    layout = c.LAYOUTS[topic.name]
    m = data.draw(clouds(layout))
    o = _decodes_or_refuses(lambda msg: c.decode_objects(msg, layout), m)
    if o is not None:
        assert m.header.frame_id == c.MAP and not m.is_bigendian
        _check_rows(o.objects)
        assert o.degraded == (layout is c.PERCEPTION_FIELDS and not m.is_dense)


@given(frames, secs, nsecs, nasty)
@SETTINGS
def test_command_decoder(frame, sec, nsec, force):
    m = WrenchStamped()
    m.header.frame_id = frame
    _stamp(m.header, sec, nsec)
    m.wrench.force.x = force
    cmd = _decodes_or_refuses(c.decode_command, m)
    if cmd is not None:
        assert cmd.force_n is None or abs(cmd.force_n) <= c.FORCE_MAX_N


keys = st.sampled_from(["stamp_ns", "phase", "side", "v0", "v_ef", "T", "d", "obstacle_id", "state", "event",
                        "ttc_front", "wait_s", "reason", "x"])


@given(st.dictionaries(keys, texts, max_size=10), st.binary(max_size=2))
@SETTINGS
def test_request_and_advice_decoders(values, level):
    m = DiagnosticStatus(values=[KeyValue(key=k, value=v) for k, v in values.items()])
    m.level = level[:1] or b"\0"
    r = _decodes_or_refuses(c.decode_request, m)
    if r is not None:
        assert 0 <= r.t_ns <= c.STAMP_MAX_NS
        if r.phase is not c.Phase.NONE:
            assert r.side in (-1, 1) and _in(r.v_ef, 0, c.V_MAX_MPS) and _in(r.T, 0, c.PLAN_T_MAX_S)
            assert abs(r.d) <= c.POS_MAX_M and (r.v0 is None or _in(r.v0, c.V_MIN_MPS, c.V_MAX_MPS))
            assert c.decode_request(c.encode_request(r)) == r
    a = _decodes_or_refuses(c.decode_advice, m)
    if a is not None:
        assert not any(math.isnan(getattr(a, k)) for k in ("v_ef", "d", "T", "wait_s"))
        assert a.advised_v_ef is None or _in(a.advised_v_ef, 0, c.V_MAX_MPS)
        assert c.decode_advice(c.encode_advice(a)) == a


@st.composite
def trajectories(draw):
    from geometry_msgs.msg import Transform, Twist
    m = MultiDOFJointTrajectory(joint_names=["ego"])
    m.header.frame_id = draw(frames)
    for k in range(draw(st.integers(0, 6))):
        pt = MultiDOFJointTrajectoryPoint()
        v = [draw(st.one_of(st.floats(-10, 100), nasty)) for _ in range(6)]
        tf, vel, acc = Transform(), Twist(), Twist()
        tf.translation.x, tf.translation.y, vel.linear.x, vel.linear.y, acc.linear.x, acc.linear.y = v
        pt.transforms, pt.velocities, pt.accelerations = [tf], [vel], [acc]
        if draw(st.integers(0, 12)) == 0:
            pt.velocities = []
        pt.time_from_start.sec = draw(st.one_of(st.integers(0, 10), secs))
        pt.time_from_start.nanosec = draw(st.one_of(st.integers(0, 999_999_999), nsecs))
        m.points.append(pt)
    return m


@given(trajectories())
@SETTINGS
def test_trajectory_decoder(m):
    tr = _decodes_or_refuses(c.decode_trajectory, m)
    if tr is not None:
        assert len(tr) <= c.PLAN_POINTS_MAX
        for k, lim in (("x", c.POS_MAX_M), ("y", c.POS_MAX_M), ("vx", c.V_MAX_MPS), ("vy", c.VY_MAX_MPS),
                       ("ax", c.ACCEL_MAX_MPS2), ("ay", c.ACCEL_MAX_MPS2)):
            assert np.all(np.abs(getattr(tr, k)) <= lim)
        assert np.all(np.diff(tr.t) >= 0) and (len(tr) == 0 or 0 <= tr.t[0] <= tr.t[-1] <= c.PLAN_T_MAX_S)


@given(texts, st.lists(nasty, min_size=3, max_size=3))
@SETTINGS
def test_text_and_point_decoders(text, xyz):
    for decode in (c.decode_ready, lambda m: c.decode_state(m, c.AccState),
                   lambda m: c.decode_state(m, c.ManeuverState)):
        _decodes_or_refuses(decode, String(data=text))
    p = PointStamped()
    p.point.x, p.point.y, p.point.z = xyz
    r = _decodes_or_refuses(c.decode_reference, p)
    assert r is None or all(math.isfinite(v) for v in (r.x_ref_m, r.y_m, r.tau_s))


# -- sessions: what the decoders let through, or nothing -----------------------------------
def _plausible_rows(draw, n, x_ego, dtype):
    rows = np.zeros(n, dtype=dtype)
    rows["id"] = draw(st.permutations(range(1, 40)))[:n]
    rows["x"] = [x_ego + draw(st.floats(-80, 150)) for _ in range(n)]
    rows["y"] = [draw(st.floats(-2.0, 13.0)) for _ in range(n)]
    rows["vx"] = [draw(st.floats(c.V_MIN_MPS, 45.0)) for _ in range(n)]
    rows["vy"] = [draw(st.floats(-2.0, 2.0)) for _ in range(n)]
    rows["length"] = [draw(st.floats(0.5, c.LENGTH_MAX_M)) for _ in range(n)]
    rows["width"] = [draw(st.floats(0.5, c.WIDTH_MAX_M)) for _ in range(n)]
    if "role" in dtype.names:
        rows["lane"] = np.clip(np.floor(rows["y"] / ROAD.lane_width_m), 0, ROAD.lanes - 1)
        rows["role"] = [draw(st.integers(0, 5)) for _ in range(n)]
        for k in ("var_x", "var_y", "var_vx", "var_vy"):
            rows[k] = 0.1
    return rows


@st.composite
def ticks(draw, dtype, n_max=25):
    """A run of ticks: (t_ns, odom or None, objects or None (some degraded), driver or None), with the ego's
    speed, set speed and indicators anywhere in range, jumping between ticks."""
    out, x = [], 0.0
    for k in range(draw(st.integers(1, n_max))):
        t = k * TICK_NS
        v = draw(st.floats(c.V_MIN_MPS, 45.0))
        x += max(v, 0.0) * 0.05
        odom = c.Odom(t, x, draw(st.floats(-1.0, 12.0)), draw(st.floats(-0.3, 0.3)), v) \
            if draw(st.integers(0, 6)) else None
        objs = c.ObjectList(t, _plausible_rows(draw, draw(st.integers(0, 6)), x, dtype),
                            degraded=draw(st.integers(0, 8)) == 0) if draw(st.integers(0, 6)) else None
        left, right = draw(st.booleans()), draw(st.booleans())
        driver = c.DriverInput(t, draw(st.floats(-1, 1)), draw(st.floats(0.0, c.V_MAX_MPS)), left, right) \
            if draw(st.integers(0, 6)) else None
        out.append((t, odom, objs, driver))
    return out


@given(ticks(c.SENSING_DTYPE, 40))
@SETTINGS
def test_perception_session_output_always_meets_the_contract(run):
    from lc_perception.session import PerceptionSession
    from lc_perception.tracker import TrackerParams
    s = PerceptionSession(build(TrackerParams, {}), ROAD)
    last_objs = last_odom = None
    for t, odom, objs, _ in run:
        out = s.step(t, odom, objs)
        assert out.objects is not None
        back = c.decode_objects(c.encode_objects(t, out.objects, out.degraded), c.PERCEPTION_FIELDS)
        last_objs = t if objs is not None else last_objs
        last_odom = t if odom is not None else last_odom
        # degraded when either input is older than coast_s (0.1 s)
        stale = [last is None or t - last > 100_000_000 for last in (last_objs, last_odom)]
        assert back.degraded == any(stale)


@given(ticks(c.PERCEPTION_DTYPE, 40), st.lists(st.one_of(st.none(), st.floats(-c.FORCE_MAX_N, c.FORCE_MAX_N)),
                                               min_size=40, max_size=40))
@SETTINGS
def test_acc_session_command_stays_in_the_envelope(run, mpc_forces):
    """Every command is at most the envelope's acceleration and at least the emergency braking; on invalid
    objects or driver input it never accelerates; a forwarded /mpc/cmd outside the envelope never leaves."""
    from lc_acc.controllers import force_to_accel
    from lc_acc.core import AccParams
    from lc_acc.session import AccSession
    p = build(AccParams, {})
    s = AccSession(p, VEH, ROAD, 0.05)
    for (t, odom, objs, driver), f in zip(run, mpc_forces):
        out = s.step(t, odom, objs, driver, None, None if f is None else c.Command(t, f))
        assert math.isfinite(out.force_n)
        if odom is None:
            continue
        a = force_to_accel(VEH, out.force_n, odom.v_mps)
        assert p.emergency_a_min_mps2 - 1e-6 <= a <= p.envelope_a_max_mps2 + 1e-6, (a, out)
        if objs is None or objs.degraded or driver is None:
            assert a <= 1e-9, (a, objs, driver)


@given(ticks(c.PERCEPTION_DTYPE, 30))
@SETTINGS
def test_maneuver_session_answers_every_tick_within_the_contract(run):
    from lc_maneuver.fsm import ManeuverParams
    from lc_maneuver.session import ManeuverSession
    s = ManeuverSession(build(ManeuverParams, {}), ROAD, VEH, 0.3, 0.3)
    for t, odom, objs, driver in run:
        out = s.step(t, objs, odom, driver)
        assert "internal_error" not in {d.key for d in out.diags}, out.diags
        assert c.decode_advice(c.encode_advice(out.advice)).t_ns == t
        assert c.decode_request(c.encode_request(out.request)) == out.request
        if objs is None or objs.degraded:
            assert out.advice.level != c.AdviceLevel.OK or out.request.phase is c.Phase.HOLD


@given(ticks(c.PERCEPTION_DTYPE, 12), st.data())
@SETTINGS
def test_planner_and_mpc_sessions_answer_every_tick_within_the_contract(run, data):
    from lc_mpc.core import LookupParams, MpcParams, SettleParams
    from lc_mpc.session import MpcSession
    from lc_planner.session import PlannerParams, PlannerSession
    planner = PlannerSession(build(PlannerParams, {}), ROAD, VEH)
    mpc = MpcSession(build(MpcParams, {}), VEH, ROAD, build(LookupParams, {}), build(SettleParams, {}))
    for t, odom, objs, driver in run:
        phase = data.draw(st.sampled_from(list(c.Phase)))
        req = None if not data.draw(st.integers(0, 6)) else c.Request(
            t, phase, data.draw(st.sampled_from([-1, 1])), None, data.draw(st.floats(0.0, 45.0)),
            data.draw(st.floats(c.PLAN_T_MIN_S, c.PLAN_T_MAX_S)), data.draw(st.floats(-500.0, 500.0)),
            data.draw(st.integers(-1, 40))) if phase is not c.Phase.NONE else c.Request(t, phase)
        plan = planner.step(t, req, odom, objs)
        msg, _ = c.encode_trajectory(plan.trajectory)
        tr = c.decode_trajectory(msg)                         # lc_planner's output meets the contract
        out = mpc.step(t, odom, objs, driver, tr)
        assert "internal_error" not in {d.key for d in out.diags}, out.diags
        assert out.force_n is None or abs(out.force_n) <= c.FORCE_MAX_N
