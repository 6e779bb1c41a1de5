"""The topic contract (lc_common.contract): the one home of topic names, the docs generated from it,
one validating codec per message, and the package boundaries it makes possible."""
from __future__ import annotations

import ast
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from harness import REPO
from lc_common import cloud, contract as c

SRC = REPO / "src"
finite = st.floats(allow_nan=False, allow_infinity=False, width=64)
stamps = st.integers(min_value=0, max_value=c.STAMP_MAX_NS)
positions = st.floats(-c.POS_MAX_M, c.POS_MAX_M)
speeds = st.floats(c.V_MIN_MPS, c.V_MAX_MPS)


# -- one home ------------------------------------------------------------------------------
def _modules():
    for f in sorted(SRC.glob("lc_*/lc_*/**/*.py")):
        yield f, ast.parse(f.read_text(encoding="utf-8"), str(f))


def test_topic_names_are_written_only_in_the_contract():
    names = {t.name for t in c.TOPICS} | {c.ROSOUT, c.PARAMETER_EVENTS}
    found = []
    for f, tree in _modules():
        if f.parent.name == "contract" and f.parent.parent.name == "lc_common":
            continue
        for n in ast.walk(tree):
            if isinstance(n, ast.Constant) and isinstance(n.value, str) and n.value in names:
                found.append(f"{f.relative_to(REPO)}:{n.lineno}: {n.value}")
    assert not found, "topic names outside lc_common/contract/:\n" + "\n".join(found)


def test_docs_interfaces_holds_the_generated_table_and_qos():
    doc = (REPO / "docs" / "interfaces.md").read_text(encoding="utf-8")
    assert c.markdown_table() in doc, "docs/interfaces.md: regenerate the table with python -m lc_common.contract"
    assert c.markdown_qos() in doc
    # the table has a row for every topic and no other
    rows = [line.split("|")[1].strip().strip("`") for line in doc.splitlines() if line.startswith("| `/")]
    assert sorted(rows) == sorted(t.name for t in c.TOPICS)


def test_the_qos_the_docs_state_is_the_qos_the_nodes_use():
    from rclpy.qos import DurabilityPolicy, ReliabilityPolicy
    assert c.ODOM.sub_qos.durability == DurabilityPolicy.TRANSIENT_LOCAL
    assert c.ODOM.sub_qos.reliability == ReliabilityPolicy.RELIABLE
    assert "transient-local" in c.QOS_TEXT["data"].split("subscriptions")[1]
    assert c.READY.pub_qos.depth == 1 and c.READY.qos == "latched"


# -- package boundaries ----------------------------------------------------------------------
def _imports():
    """(module name, imported module name) for every import in src, lazy ones included."""
    for f, tree in _modules():
        pkg = f.parent.name
        mod = f"{pkg}.{f.stem}" if f.stem != "__init__" else pkg
        for n in ast.walk(tree):
            if isinstance(n, ast.Import):
                for a in n.names:
                    yield mod, a.name
            elif isinstance(n, ast.ImportFrom):
                if n.level:
                    base = pkg if n.level == 1 else None
                    yield mod, f"{base}.{n.module}" if n.module else base
                    if not n.module:   # from . import x
                        for a in n.names:
                            yield mod, f"{base}.{a.name}"
                else:
                    yield mod, n.module
                    for a in n.names:
                        yield mod, f"{n.module}.{a.name}"


def test_no_package_imports_another_packages_node_or_tracker():
    bad = []
    for mod, imp in _imports():
        src_pkg, dst_pkg = mod.split(".")[0], (imp or "").split(".")[0]
        if not dst_pkg.startswith("lc_") or dst_pkg in (src_pkg, "lc_common") or src_pkg in ("lc_bringup", "lc_run", "lc_record", "lc_sweep"):
            continue
        part = imp.split(".")[1] if "." in imp else ""
        if part in ("node", "tracker", "session", "platoon"):
            bad.append(f"{mod} imports {imp}")
    assert not bad, bad


def test_lc_sim_uses_only_the_public_acc_core_and_no_controller_node():
    used = {imp for mod, imp in _imports() if mod.startswith("lc_sim.") and (imp or "").startswith("lc_acc")}
    assert used <= {"lc_acc.core", "lc_acc.core.AccCore", "lc_acc.core.AccInput", "lc_acc.core.AccParams",
                    "lc_acc.core.AccState"}, used
    # and nothing under lc_sim writes into a core's internals
    for f, tree in _modules():
        if f.parent.name == "lc_sim":
            for n in ast.walk(tree):
                if isinstance(n, ast.Assign):
                    for t in n.targets:
                        assert not (isinstance(t, ast.Attribute) and t.attr in ("h", "a_prev", "state")), \
                            f"{f.name}:{n.lineno} writes .{t.attr}"


def test_no_import_cycle_between_modules():
    mods = {f"{f.parent.name}.{f.stem}" for f, _ in _modules() if f.stem != "__init__"}
    graph: dict[str, set[str]] = {m: set() for m in mods}
    for mod, imp in _imports():
        if mod in graph:
            for cand in (imp, (imp or "").rsplit(".", 1)[0]):
                if cand in mods and cand != mod:
                    graph[mod].add(cand)
    state: dict[str, int] = {}

    def visit(m, path):
        state[m] = 1
        for n in graph[m]:
            if state.get(n) == 1:
                raise AssertionError("import cycle: " + " -> ".join(path + [m, n]))
            if n not in state:
                visit(n, path + [m])
        state[m] = 2
    for m in sorted(graph):
        if m not in state:
            visit(m, [])


# -- codecs ------------------------------------------------------------------------------
@given(stamps, positions, positions, st.floats(-3.0, 3.0), speeds, st.floats(-c.VY_MAX_MPS, c.VY_MAX_MPS),
       st.floats(-c.YAW_RATE_MAX_RPS, c.YAW_RATE_MAX_RPS))
@settings(max_examples=200, deadline=None)
def test_odometry_round_trips(t_ns, x, y, yaw, v, vy, r):
    o = c.decode_odom(c.encode_odom(c.Odom(t_ns, x, y, yaw, v, vy, r)))
    assert (o.t_ns, o.x_m, o.y_m, o.v_mps, o.vy_mps, o.yaw_rate_rps) == (t_ns, x, y, v, vy, r)
    assert o.yaw_rad == pytest.approx(yaw, abs=1e-12)


@pytest.mark.parametrize("change, words", [
    (lambda m: setattr(m.pose.pose.position, "x", math.nan), "non-finite"),
    (lambda m: setattr(m.twist.twist.linear, "x", -3.0), "speed [m/s] -3.0 is outside"),
    (lambda m: setattr(m.header, "frame_id", "odom"), "frame 'odom'"),
    (lambda m: setattr(m.pose.pose.position, "x", 1e300), "position x [m] 1e+300 is outside"),   # issue 15
    (lambda m: setattr(m.twist.twist.linear, "x", 1e9), "speed [m/s] 1000000000.0 is outside"),
    (lambda m: setattr(m.twist.twist.angular, "z", 7.0), "yaw rate"),
    (lambda m: setattr(m.pose.pose.orientation, "w", 0.0), "quaternion norm"),
])
def test_odometry_refusals_name_the_reason_and_keep_the_tick(change, words):
    msg = c.encode_odom(c.Odom(5_000_000, 1.0, 2.0, 0.0, 20.0))
    change(msg)
    with pytest.raises(c.Refused) as exc:
        c.decode_odom(msg)
    assert words in exc.value.reason and exc.value.t_ns == 5_000_000


@given(stamps, st.sampled_from(list(c.AdviceLevel)), st.sampled_from(list(c.ManeuverState)),
       st.sampled_from([-1, 0, 1]), st.one_of(st.floats(0.0, c.V_MAX_MPS), st.just(math.inf)),
       st.lists(st.one_of(finite, st.just(math.inf)), min_size=7, max_size=7), st.text(max_size=20))
@settings(max_examples=200, deadline=None)
def test_advice_round_trips_losslessly(t_ns, level, state, side, v_ef, nums, reason):
    a = c.Advice(t_ns, level, state, "E3", side, v_ef, *nums, reason=reason)
    assert c.decode_advice(c.encode_advice(a)) == a


@given(stamps, st.sampled_from([c.Phase.ADVISE, c.Phase.START, c.Phase.HOLD]), st.sampled_from([-1, 1]),
       st.one_of(st.none(), speeds), st.floats(0.0, c.V_MAX_MPS), st.floats(c.PLAN_T_MIN_S, c.PLAN_T_MAX_S), positions,
       st.integers(-1, 2 ** 31))
@settings(max_examples=200, deadline=None)
def test_request_round_trips_losslessly(t_ns, phase, side, v0, v_ef, T, d, b):
    r = c.Request(t_ns, phase, side, v0, v_ef, T, d, b)
    assert c.decode_request(c.encode_request(r)) == r


def test_a_request_without_phase_is_advise_and_none_carries_nothing():
    msg = c.encode_request(c.Request(7, c.Phase.ADVISE, 1, None, 25.0, 5.0, 120.0))
    msg.values = [kv for kv in msg.values if kv.key != "phase"]
    assert c.decode_request(msg).phase is c.Phase.ADVISE
    assert [kv.key for kv in c.encode_request(c.Request(7, c.Phase.NONE)).values] == ["stamp_ns", "phase"]


@pytest.mark.parametrize("values, t_ns, words", [
    ({"stamp_ns": str(10 ** 30), "phase": "none"}, None, "outside"),     # killed lc_planner once (issue 15)
    ({"stamp_ns": "soon"}, None, "stamp_ns"),
    ({"stamp_ns": "5", "phase": "maybe"}, 5, "phase"),
    ({"stamp_ns": "5", "phase": "start", "side": "up", "v_ef": "1", "T": "1", "d": "1"}, 5, "side"),
    ({"stamp_ns": "5", "phase": "start", "side": "left", "v_ef": "nan", "T": "1", "d": "1"}, 5, "non-finite"),
    ({"stamp_ns": "5", "phase": "start", "side": "left", "T": "1", "d": "1"}, 5, "v_ef"),
    ({"stamp_ns": "5", "phase": "start", "side": "left", "v_ef": "1e9", "T": "1", "d": "1"}, 5, "v_ef [m/s]"),
    ({"stamp_ns": "5", "phase": "start", "side": "left", "v_ef": "20", "T": "-1", "d": "1"}, 5, "T [s]"),
])
def test_bad_requests_are_refused_with_the_tick_when_it_is_known(values, t_ns, words):
    from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
    msg = DiagnosticStatus(values=[KeyValue(key=k, value=v) for k, v in values.items()])
    with pytest.raises(c.Refused) as exc:
        c.decode_request(msg)
    assert exc.value.t_ns == t_ns and words in exc.value.reason


def test_trajectory_round_trips_and_an_empty_one_is_no_plan():
    t = np.linspace(0.0, 4.0, 51)
    tr = c.Trajectory(3_000_000_000, t, 100.0 + 25.0 * t, 1.85 + 0.9 * t, np.full(51, 25.0), np.full(51, 0.9),
                      np.zeros(51), np.zeros(51))
    msg, path = c.encode_trajectory(tr)
    back = c.decode_trajectory(msg)
    assert back.t_ns == tr.t_ns and len(path.poses) == 51
    for k in ("x", "y", "vx", "vy", "ax", "ay"):
        assert np.array_equal(getattr(back, k), getattr(tr, k)), k
    assert np.allclose(back.t, t, atol=1e-9)           # time_from_start has nanosecond resolution
    assert len(c.decode_trajectory(c.encode_trajectory(c.Trajectory.empty(5))[0])) == 0
    msg.points[3].velocities = []
    with pytest.raises(c.Refused, match="without"):
        c.decode_trajectory(msg)


def test_command_no_command_and_refusals():
    assert c.decode_command(c.encode_command(c.Command(9, 1234.5))) == c.Command(9, 1234.5)
    assert c.decode_command(c.encode_command(c.Command(9, None))) == c.Command(9, None)
    msg = c.encode_command(c.Command(9, 1.0))
    msg.header.frame_id = "map"
    with pytest.raises(c.Refused):
        c.decode_command(msg)
    with pytest.raises(c.Refused, match=r"force command \[N\] 10000000.0 is outside"):   # issue 15's forgery
        c.decode_command(c.encode_command(c.Command(9, 1.0e7)))


def test_object_lists_are_checked_against_their_layout():
    rows = np.zeros(2, dtype=c.SENSING_DTYPE)
    rows["id"], rows["length"], rows["width"], rows["vx"] = [1, 2], 4.8, 1.8, 20.0
    msg = c.encode_objects(11, rows)
    assert c.decode_objects(msg, c.SENSING_FIELDS).objects.tobytes() == rows.tobytes()
    with pytest.raises(c.Refused, match="field 'ax' is missing"):
        c.decode_objects(msg, c.TRUTH_FIELDS)


def sensing_rows(n=2):
    rows = np.zeros(n, dtype=c.SENSING_DTYPE)
    rows["id"], rows["x"], rows["length"], rows["width"], rows["vx"] = np.arange(1, n + 1), 50.0, 4.8, 1.8, 20.0
    return rows


@pytest.mark.parametrize("field, value, words", [
    ("length", 0.0, "`length` 0.0 of object 2 is outside (0, 40]"),
    ("width", 7.0, "`width` 7.0 of object 2 is outside (0, 5]"),
    ("x", 1e300, "`x` 1e+300 of object 2 is outside"),            # issue 15
    ("vx", 1e9, "`vx` 1000000000.0 of object 2 is outside"),
    ("vx", -3.0, "`vx` -3.0"),
    ("vy", 30.0, "`vy` 30.0"),
    ("id", 1, "id 1 appears 2 times"),                            # issue 15: duplicate ids
])
def test_implausible_objects_are_refused_with_the_field_and_the_object(field, value, words):
    rows = sensing_rows()
    rows[field][1] = value
    with pytest.raises(c.Refused) as exc:
        c.decode_objects(c.encode_objects(11, rows), c.SENSING_FIELDS)
    assert words in exc.value.reason and exc.value.t_ns == 11


@pytest.mark.parametrize("change, words", [
    (lambda m: setattr(m, "row_step", m.row_step + 1), "row_step"),            # issue 15: inconsistent row_step
    (lambda m: setattr(m, "data", bytes(m.data) + b"\0"), "data holds"),
    (lambda m: setattr(m, "height", 2), "data holds"),
    (lambda m: setattr(m, "width", c.OBJECTS_MAX + 1), "more than 4096"),
    (lambda m: setattr(m.header, "frame_id", "base_link"), "frame 'base_link'"),
])
def test_inconsistent_cloud_geometry_is_refused(change, words):
    msg = c.encode_objects(11, sensing_rows())
    change(msg)
    with pytest.raises(c.Refused) as exc:
        c.decode_objects(msg, c.SENSING_FIELDS)
    assert words in exc.value.reason


def test_the_degraded_flag_travels_on_perception_objects_only():
    rows = np.zeros(1, dtype=c.PERCEPTION_DTYPE)
    rows["id"], rows["length"], rows["width"] = 1, 4.8, 1.8
    for degraded in (False, True):
        msg = c.encode_objects(5, rows, degraded)
        assert msg.is_dense is (not degraded)
        assert c.decode_objects(msg, c.PERCEPTION_FIELDS).degraded is degraded
    # a sensor's own is_dense (no invalid points) is not a tracker's degraded flag
    msg = c.encode_objects(5, sensing_rows())
    msg.is_dense = False
    assert c.decode_objects(msg, c.SENSING_FIELDS).degraded is False
    rows["role"] = 9
    with pytest.raises(c.Refused, match="`role` 9"):
        c.decode_objects(c.encode_objects(5, rows), c.PERCEPTION_FIELDS)
    rows["role"], rows["var_x"] = 0, -1.0
    with pytest.raises(c.Refused, match="`var_x` -1.0"):
        c.decode_objects(c.encode_objects(5, rows), c.PERCEPTION_FIELDS)


def test_readiness_messages_that_are_not_json_are_refused():
    from std_msgs.msg import String
    assert c.decode_ready(c.encode_ready(c.Ready("lc_acc", ("/a", "/b")))) == c.Ready("lc_acc", ("/a", "/b"))
    for bad in ("{not json", "[1, 2]", '{"node": 3}', '{"node": "x", "inputs": "all"}'):
        with pytest.raises(c.Refused):
            c.decode_ready(String(data=bad))


def test_stamps_a_message_cannot_carry_never_reach_one():
    for bad in (c.STAMP_MAX_NS + 1, 2 ** 63, -1):
        with pytest.raises(ValueError):
            c.to_stamp(bad)
    assert c.stamp_ns(c.to_stamp(c.STAMP_MAX_NS)) == c.STAMP_MAX_NS


def test_states_round_trip_and_unknown_ones_are_refused():
    from std_msgs.msg import String
    for state in list(c.AccState) + list(c.ManeuverState):
        assert c.decode_state(c.encode_state(state), type(state)) is state
    with pytest.raises(c.Refused, match="unknown AccState"):
        c.decode_state(String(data="CRUSE"), c.AccState)


def test_acceleration_command_and_acc_status_round_trip_and_refuse():
    from geometry_msgs.msg import AccelStamped
    assert c.decode_accel(c.encode_accel(c.AccelCommand(7, -1.25))) == c.AccelCommand(7, -1.25)
    bad = c.encode_accel(c.AccelCommand(7, 30.0))
    with pytest.raises(c.Refused, match=r"acceleration command \[m/s\^2\] 30.0 is outside"):
        c.decode_accel(bad)
    with pytest.raises(c.Refused, match="frame 'map'"):
        c.decode_accel(AccelStamped(header=c.header(7, c.MAP)))
    s = c.AccStatus(9, c.AccState.FOLLOW, "follow", -0.5, 1.5, 3, 22.5, 20.0)
    assert c.decode_acc_status(c.encode_acc_status(s)) == s
    msg = c.encode_acc_status(s)
    msg.values[2].value = "warp"
    with pytest.raises(c.Refused, match="source 'warp'"):
        c.decode_acc_status(msg)


@pytest.mark.parametrize("T", [0.0, 0.05, 1e-274])
def test_a_request_for_a_lane_change_shorter_than_0_1_s_is_refused(T):
    """No lane change lasts under 0.1 s; T = 1e-274 made lc_planner's quintic divide by zero (hypothesis)."""
    msg = c.encode_request(c.Request(1, c.Phase.START, 1, 25.0, 26.0, T, 100.0, -1))
    with pytest.raises(c.Refused, match=r"request T \[s\]"):
        c.decode_request(msg)


def test_the_mpc_prediction_round_trips_and_refuses_a_wrong_frame_or_a_non_finite_position():
    msg = c.encode_prediction(50_000_000, [10.0, 11.5, 13.25], 1.85)
    p = c.decode_prediction(msg)
    assert p.t_ns == 50_000_000 and p.x.tolist() == [10.0, 11.5, 13.25] and p.y.tolist() == [1.85] * 3
    assert len(c.decode_prediction(c.encode_prediction(0, [], 0.0)).x) == 0
    msg.header.frame_id = "base_link"
    with pytest.raises(c.Refused, match="frame 'base_link'"):
        c.decode_prediction(msg)
    bad = c.encode_prediction(0, [1.0, float("nan")], 0.0)
    with pytest.raises(c.Refused, match="finite"):
        c.decode_prediction(bad)


def test_the_sim_result_is_a_json_object_or_refused():
    from std_msgs.msg import String
    assert c.decode_sim_result(String(data='{"collision": null, "steps": 3}')) == {"collision": None, "steps": 3}
    for bad, words in (("not json", "not JSON"), ("[1, 2]", "not a JSON object")):
        with pytest.raises(c.Refused, match=words):
            c.decode_sim_result(String(data=bad))


def _edges(lo, hi):
    """Values at, just inside and just outside a range, and the non-finite ones."""
    return st.sampled_from([lo, hi, math.nextafter(lo, -math.inf), math.nextafter(hi, math.inf),
                            math.nextafter(lo, math.inf), math.nextafter(hi, -math.inf), 0.5 * (lo + hi),
                            math.nan, math.inf, -math.inf])


_FIELD_EDGES = {"x": _edges(-c.POS_MAX_M, c.POS_MAX_M), "y": _edges(-c.POS_MAX_M, c.POS_MAX_M),
                "vx": _edges(c.V_MIN_MPS, c.V_MAX_MPS), "vy": _edges(-c.VY_MAX_MPS, c.VY_MAX_MPS),
                "ax": _edges(-c.ACCEL_MAX_MPS2, c.ACCEL_MAX_MPS2), "length": _edges(0.0, c.LENGTH_MAX_M),
                "width": _edges(0.0, c.WIDTH_MAX_M), **{k: _edges(0.0, 1e300) for k in ("var_x", "var_y", "var_vx",
                                                                                         "var_vy")},
                "role": st.integers(0, 9), "id": st.integers(0, 2), "lane": st.integers(-3, 3)}


@settings(max_examples=400, deadline=None)
@given(st.sampled_from([c.SENSING_FIELDS, c.TRUTH_FIELDS, c.PERCEPTION_FIELDS]), st.data())
def test_the_transports_fast_check_accepts_exactly_what_the_full_checks_accept(layout, data):
    """contract.samples._objects_ok (the in-process transport's fast path) against check_finite + _check_objects
    on rows at and around every range's edges, with NaN, infinities, unknown roles and repeated ids."""
    from lc_common.contract.samples import _check_objects, _objects_ok
    n = data.draw(st.integers(0, 4))
    arr = np.zeros(n, dtype=cloud.dtype_of(layout))
    for i in range(n):
        for name, _ in layout:
            arr[i][name] = data.draw(_FIELD_EDGES[name]) if data.draw(st.booleans()) else \
                {"length": 4.8, "width": 1.8, "id": i}.get(name, 0)
    try:
        cloud.check_finite(arr)
        _check_objects(arr, layout, 0)
        accepted = True
    except (cloud.CloudError, c.Refused):
        accepted = False
    assert _objects_ok(arr, layout) == accepted
