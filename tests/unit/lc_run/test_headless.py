"""The headless engine (issue 16, lc_run.headless): the controllers' wiring stepped in one process.

Its equality with the node graph, bit for bit, is asserted after every graph run of the catalogue
(conftest.assert_headless_equals_graph in test_events, test_catalogue, test_graph and test_sumo).  Here:
its in-process transport against the real codecs, its command line, its bag and report, and the pieces
it is built from."""
from __future__ import annotations

import math
import subprocess
import tempfile
from pathlib import Path
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lc_common import cloud, contract as c
from lc_common.params import ParamError
from lc_common.wiring import DiagBook, ParamFiles

from harness import REPO, commands_and_truth

RUN_HEADLESS = REPO / "bringup" / "run_headless.py"


def headless(*args, timeout=300):
    return subprocess.run([sys.executable, str(RUN_HEADLESS), *args], capture_output=True, text=True,
                          timeout=timeout, cwd=REPO)


def test_two_headless_runs_are_identical_and_a_seed_changes_the_noise():
    from lc_run.headless import Engine
    runs = []
    for seed in (-1, -1, 7):
        eng = Engine("cut_in", seed=seed)
        eng.run()
        runs.append(commands_and_truth((t, m) for t, _, m in eng.kept))
    assert runs[0] == runs[1]
    assert runs[0][0] != runs[2][0]            # cut_in's sensor is noisy: another seed, other forces


# -- the in-process transport is the codecs' round trip -----------------------------------------------
finite = st.floats(-200.0, 200.0, allow_nan=False)
anyfloat = st.one_of(finite, st.just(math.nan), st.just(math.inf), st.floats(-1e7, 1e7, allow_nan=False))


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.floats(-1.0, 130.0), anyfloat, anyfloat, anyfloat, anyfloat, anyfloat, anyfloat),
                max_size=8), st.integers(0, 10 ** 12), st.booleans())
def test_plan_through_equals_decoding_the_encoded_plan(points, t_ns, sort):
    """Times before 0, beyond 120 s or falling, values beyond the contract's ranges or not finite: the same
    refusal with the same reason; else the same arrays to the bit (the times through the Duration's ns)."""
    cols = np.array(points, dtype=float).reshape(-1, 7)
    if sort:
        cols = cols[np.argsort(cols[:, 0], kind="stable")]
    tr = c.Trajectory(t_ns, *(np.ascontiguousarray(cols[:, i]) for i in range(7)))
    try:
        want = c.decode_trajectory(c.encode_plan(tr))
    except c.Refused as exc:
        want = exc
    got = c.pass_sample(c.TRAJECTORY, tr).value
    if isinstance(want, c.Refused):
        assert isinstance(got, c.Refused) and str(got) == str(want) and got.t_ns == want.t_ns
    else:
        for k in ("t", "x", "y", "vx", "vy", "ax", "ay"):
            assert getattr(got, k).tobytes() == getattr(want, k).tobytes()


rows_strategy = st.lists(st.tuples(st.integers(0, 20), anyfloat, finite, st.floats(-5, 60), st.floats(-3, 3),
                                   st.floats(0.0, 50.0), st.floats(0.0, 6.0)), max_size=6)


@settings(max_examples=200, deadline=None)
@given(rows_strategy, st.sampled_from([c.SENSING.name, c.TRUTH.name, c.PERCEPTION.name]), st.booleans())
def test_objects_through_equals_decoding_the_encoded_cloud(rows, topic, degraded):
    layout = c.LAYOUTS[topic]
    arr = np.zeros(len(rows), dtype=cloud.dtype_of(layout))
    for i, (vid, x, y, vx, vy, length, width) in enumerate(rows):
        arr[i]["id"], arr[i]["x"], arr[i]["y"], arr[i]["vx"], arr[i]["vy"] = vid, x, y, vx, vy
        arr[i]["length"], arr[i]["width"] = length, width
    ol = c.ObjectList(123, arr, degraded)
    try:
        want = c.decode_objects(c.encode_objects(123, arr, degraded), layout)
    except c.Refused as exc:
        want = exc
    got = c.pass_sample(c.BY_NAME[topic], ol).value
    if isinstance(want, c.Refused):
        assert isinstance(got, c.Refused) and str(got) == str(want)
    else:
        assert got.objects.dtype == want.objects.dtype and got.objects.tobytes() == want.objects.tobytes()
        assert got.degraded == want.degraded and got.t_ns == want.t_ns


#: any float a message field might carry, edges and non-finite ones included
wild = st.one_of(st.floats(width=64), st.sampled_from([0.0, -0.0, 3.4028235e38, 3.4028236e38, 1e39, -1e39, 100.0,
                                                       math.nextafter(100.0, 200.0), 20.0, -20.0, 5.0, 1.0e6]))
stamps = st.one_of(st.integers(0, c.STAMP_MAX_NS), st.sampled_from([-1, c.STAMP_MAX_NS + 1, 0, 50_000_000]))


def _through_equals_codec(topic, sample, decode, encode):
    """pass_sample's value is exactly decode(encode(sample)): the same fields bit for bit, or the same refusal
    (an encode that raises, a stamp no message can carry, raises from both)."""
    try:
        msg = encode(sample)
    except Exception as exc:                   # noqa: BLE001 - encode refuses it (a stamp no Time holds, a level)
        with pytest.raises(type(exc)):
            c.pass_sample(topic, sample)
        return
    try:
        want = decode(msg)
    except c.Refused as exc:
        want = exc
    got = c.pass_sample(topic, sample).value
    if isinstance(want, c.Refused):
        assert isinstance(got, c.Refused) and str(got) == str(want) and got.t_ns == want.t_ns
    else:
        assert repr(got) == repr(want) and type(got) is type(want)


@settings(max_examples=500, deadline=None)
@given(stamps, wild, wild, wild, wild, wild, wild)
def test_odometry_through_equals_decoding_the_encoded_message(t_ns, x, y, yaw, v, vy, r):
    _through_equals_codec(c.ODOM, c.Odom(t_ns, x, y, yaw, v, vy, r), c.decode_odom, c.encode_odom)


@settings(max_examples=500, deadline=None)
@given(stamps, wild, wild, st.booleans(), st.booleans(), st.booleans())
def test_driver_input_through_equals_decoding_the_encoded_message(t_ns, steer, v_set, left, right, gap):
    _through_equals_codec(c.DRIVER, c.DriverInput(t_ns, steer, v_set, left, right, gap), c.decode_driver,
                          c.encode_driver)


@settings(max_examples=300, deadline=None)
@given(stamps, st.one_of(st.none(), wild), st.sampled_from([c.CONTROL_CMD, c.MPC_CMD]))
def test_command_through_equals_decoding_the_encoded_message(t_ns, force, topic):
    _through_equals_codec(topic, c.Command(t_ns, force), c.decode_command, c.encode_command)


numbers = st.one_of(st.none(), wild)


@settings(max_examples=500, deadline=None)
@given(stamps, st.sampled_from(list(c.AdviceLevel) + [7]), st.sampled_from(list(c.ManeuverState)),
       st.sampled_from(["", "E3", c.ABORT_EVENT]), st.sampled_from([1, -1, 0, 2]), numbers, numbers, numbers, numbers,
       numbers, st.text(max_size=5))
def test_advice_through_equals_decoding_the_encoded_message(t_ns, level, state, event, side, v_ef, d, T, ttc, wait,
                                                            reason):
    _through_equals_codec(c.ADVICE, c.Advice(t_ns, level, state, event, side, v_ef, d, T, ttc, 2.0, 0.7, math.inf,
                                             wait, reason), c.decode_advice, c.encode_advice)


@settings(max_examples=500, deadline=None)
@given(stamps, st.sampled_from(list(c.Phase)), st.sampled_from([1, -1]), numbers, wild, wild, wild,
       st.integers(-1, 50))
def test_request_through_equals_decoding_the_encoded_message(t_ns, phase, side, v0, v_ef, T, d, b):
    _through_equals_codec(c.REQUEST, c.Request(t_ns, phase, side, v0, v_ef, T, d, b), c.decode_request,
                          c.encode_request)


def test_the_planners_polynomials_are_numpys_bit_for_bit():
    from numpy.polynomial import polynomial as P
    from lc_planner.polynomials import polyval_derivs
    rng = np.random.default_rng(0)
    for _ in range(500):
        coeffs = rng.normal(0, 10, int(rng.integers(1, 9))) * 10.0 ** rng.integers(-6, 4)
        t = rng.uniform(-5, 20, int(rng.integers(1, 60)))
        want, cc = np.empty((4, len(t))), coeffs.copy()
        for k in range(4):
            want[k] = P.polyval(t, cc)
            cc = P.polyder(cc) if len(cc) > 1 else np.zeros(1)
        assert polyval_derivs(coeffs, t).tobytes() == want.tobytes()


# -- parameters and diagnostics without ROS ----------------------------------------------------------
def test_param_files_read_nested_keys_take_overrides_and_refuse_unknown_names(tmp_path):
    from lc_acc.core import AccParams
    f = tmp_path / "p.yaml"
    f.write_text("lc_acc:\n  ros__parameters:\n    tick_s: 0.1\n    acc: {time_gap_s: 1.0, ctg_lambda: 0.5}\n")
    pf = ParamFiles("lc_acc", [f], {"acc.time_gap_s": 2.2})
    acc = pf.load(AccParams, "acc.")
    assert (acc.time_gap_s, acc.ctg_lambda) == (2.2, 0.5)
    with pytest.raises(ParamError, match="tick_s"):
        pf.check_unknown()                      # nobody took tick_s
    with pytest.raises(ParamError, match="ctg_lambda"):
        ParamFiles("lc_acc", [f], {"acc.ctg_lambda": -1.0}).load(AccParams, "acc.")


def test_diagnostics_are_counted_every_time_and_published_once_per_key_per_simulated_second():
    book = DiagBook()
    sent = [book.add("k", t) for t in (0, 500_000_000, 999_999_999, 1_000_000_000, 1_200_000_000, 300)]
    assert sent == [True, False, False, True, False, True]     # the last: the clock went back
    assert book.counts == {"k": 6}


def test_run_9_of_the_random_2lane_sweep_steers_back_at_walking_pace_without_a_collision(tmp_path):
    """steer_back_slow (random_2lane run 9 of 10,000): advised while lc_acc brakes at the emergency bound for a,
    aborted, steered back at 2-3 m/s.  Before D44 the bicycle model blew up there and the ego hit b.  With D54
    the braking beyond the comfort bound ends once a is no longer closed on, and the ego stays above 14 m/s; with
    the comfort-jerk release of before (release_jerk_mps3: 0) it falls below 5 m/s, D44's kinematic regime: both
    without a collision and back in lane 0."""
    from harness import params_with
    from lc_run.headless import Engine
    before = params_with(tmp_path / "before", "lc_acc.yaml", "release_jerk_mps3: 25.0", "release_jerk_mps3: 0.0")
    for pd, slowest in ((None, (14.0, 30.0)), (before, (0.0, 5.0))):
        e = Engine("steer_back_slow", params_dir=pd)
        e.run()
        s = e.series()
        assert e.world.collision is None and e.world.failure is None
        assert slowest[0] < s["ego"]["vx"].min() < slowest[1]
        assert s["ego"]["lane"][-1] == 0 and abs(s["ego"]["y"][-1] - 1.85) < 0.1
        expectations = e.summary(Path(tempfile.mkdtemp()) / "stats", 0.0)["expectations"]
        # the file's D54 expectation holds only with D54; every other one with both
        assert expectations.pop("no_unthreatened_braking")["ok"] == (pd is None)
        assert all(v["ok"] for v in expectations.values()), expectations
