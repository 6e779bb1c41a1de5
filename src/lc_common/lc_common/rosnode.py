"""What every lc_* node shares: QoS, counted publishers, diagnostics, the
lock-step readiness handshake, parameter loading and a uniform ``main()``.

Kept deliberately small: nodes stay thin (messages in, core ``update()``, messages
out) and all the algorithmic code lives in the ROS-free cores.
"""
from __future__ import annotations

import dataclasses
import faulthandler
import json
import math
import os
import signal
import sys
import threading
import time
from pathlib import Path
from typing import Any, Callable

import rclpy
from rclpy.clock import Clock, ClockType
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException
from rclpy.node import Node
from rclpy.qos import QoSProfile

from . import contract
from .contract import QOS_LATCHED, QOS_LATCHED_SUB, QOS_PUB, QOS_SUB, Refused, Topic, stamp_ns  # noqa: F401
from .params import ParamError, _check_scalar, _field_kind, build
from .wiring import DiagBook, Input, InputFeed, Wiring



def dds_profile_path() -> str:
    """The shipped Fast DDS profile that keeps every socket on 127.0.0.1."""
    return str(Path(__file__).with_name("dds") / "fastdds_localhost.xml")


def ros_environment(base: dict[str, str] | None = None) -> dict[str, str]:
    """Environment for a node process: loopback-only DDS unless the user chose a profile."""
    env = dict(os.environ if base is None else base)
    env.setdefault("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp")
    if "FASTRTPS_DEFAULT_PROFILES_FILE" not in env and "FASTDDS_DEFAULT_PROFILES_FILE" not in env:
        env["FASTRTPS_DEFAULT_PROFILES_FILE"] = dds_profile_path()
    # In a venv nothing sets the ament prefix; ament_index needs it (share/ lives in sys.prefix).
    env.setdefault("AMENT_PREFIX_PATH", sys.prefix)
    return env


#: rclpy executors a node can spin with (parameter ``executor``, default events: on thesis_ch2 it
#: ran the graph 1.3-1.7x faster with half the CPU and identical messages; bench/bench_graph.py)
EXECUTORS = ("single", "events")


def make_executor(kind: str):
    """``single``: rclpy's SingleThreadedExecutor; ``events``: rclpy.experimental.EventsExecutor
    (callbacks dispatched from C++ events instead of a Python wait-set rebuild per spin)."""
    if kind == "events":
        from rclpy.experimental import EventsExecutor
        return EventsExecutor()
    return rclpy.executors.SingleThreadedExecutor()


def descriptor(f: dataclasses.Field, name: str) -> ParameterDescriptor:
    """What ROS tools (``ros2 param describe``) show of a dataclass field: its meaning with the unit,
    its range, and read-only (a node reads its parameters once, at start: a change at run time would
    not take effect, so it is refused)."""
    meta = f.metadata
    unit = f" [{meta['unit']}]" if meta.get("unit") else ""
    choices = f" (one of {', '.join(meta['choices'])})" if meta.get("choices") else ""
    d = ParameterDescriptor(name=name, description=f"{meta.get('doc', '')}{unit}{choices}".strip(), read_only=True)
    kind, elem = _field_kind(f)
    kind = elem if kind is list else kind
    lo, hi = meta.get("lo"), meta.get("hi")
    if kind is float and (lo is not None or hi is not None):
        d.floating_point_range = [FloatingPointRange(from_value=float(-math.inf if lo is None else lo),
                                                     to_value=float(math.inf if hi is None else hi), step=0.0)]
    elif kind is int and (lo is not None or hi is not None):
        d.integer_range = [IntegerRange(from_value=int(-2 ** 63 if lo is None else lo),
                                        to_value=int(2 ** 63 - 1 if hi is None else hi), step=1)]
    return d


class CountedPublisher:
    """A publisher that counts what it sent (the recorder-loss test compares counts)."""

    def __init__(self, pub):
        self.pub, self.count = pub, 0

    def publish(self, msg) -> None:
        self.pub.publish(msg)
        self.count += 1

    @property
    def topic(self) -> str:
        return self.pub.topic_name


class LcNode(Node):
    """Base class: parameters into a dataclass, counted publishers, diagnostics, readiness."""

    def __init__(self, name: str, params_cls: type | None = None, **kw):
        super().__init__(name, **kw)
        self._pubs: list[CountedPublisher] = []
        self._ready_inputs: list = []
        self._ready_sent = False
        self.diags = DiagBook()
        self.diag_counts = self.diags.counts
        self.now_ns = 0  # latest simulation time seen in inputs
        self.declare_parameter("stats_dir", "")
        self.executor_kind = self.declare_parameter("executor", "events").value
        if self.executor_kind not in EXECUTORS:
            raise ParamError(name, "executor", self.executor_kind, f"must be one of {sorted(EXECUTORS)}")
        self.params = self._load_params(params_cls) if params_cls else None
        self._diag_pub = self.output(contract.DIAGNOSTICS)
        self._ready_pub = self.output(contract.READY)
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._ready_timer = self.create_timer(0.02, self._check_ready, clock=steady)

    # -- parameters -----------------------------------------------------------------
    def _load_params(self, cls: type, prefix: str = "") -> Any:
        """Declare every field of ``cls`` as parameter ``prefix + name`` with its descriptor, and build ``cls``
        (validated: a wrong value is a ParamError naming the parameter, the value and the allowed range)."""
        values, owner = {}, f"{self.get_name()}.{prefix}".rstrip(".")
        for f in dataclasses.fields(cls):
            default = f.default if f.default is not dataclasses.MISSING else f.default_factory()
            name = prefix + f.name
            try:
                values[f.name] = self.declare_parameter(name, default, descriptor(f, name)).value
            except (InvalidParameterValueException, InvalidParameterTypeException):
                # rclpy refuses a value outside the descriptor's range or of another type: say it our way
                given = self._parameter_overrides[name].value
                kind, elem = _field_kind(f)
                if kind is list:
                    raise ParamError(owner, f.name, given, "must be a list") from None
                _check_scalar(owner, f.name, given, kind, f.metadata)
                raise ParamError(owner, f.name, given, f"must be a {kind.__name__}") from None
        return build(cls, values, owner=owner)

    def load_shared(self, road: bool = False, vehicle: bool = False) -> None:
        """The shared descriptions (``road.*``: bringup/params/road.yaml, ``vehicle.*``: vehicle.yaml)."""
        from .road import RoadParams
        from .vehicle import VehicleParams
        if road:
            self.road = self._load_params(RoadParams, "road.")
        if vehicle:
            self.vehicle = self._load_params(VehicleParams, "vehicle.")

    def refuse_unknown_parameters(self) -> None:
        """A key in the params file that no dataclass declares is an error, not a silent no-op."""
        declared = set(self._parameters)
        for name, value in self._parameter_overrides.items():
            if name not in declared and name != "use_sim_time":
                raise ParamError(self.get_name(), name, value.value, "unknown parameter (misspelt key?)")

    def load_params(self, cls: type, prefix: str) -> Any:
        """A second parameter group, e.g. ``vehicle.`` -> VehicleParams."""
        return self._load_params(cls, prefix)

    # -- publishing -------------------------------------------------------------------
    def publisher(self, msg_type, topic: str, qos: QoSProfile = QOS_PUB) -> CountedPublisher:
        pub = CountedPublisher(self.create_publisher(msg_type, topic, qos))
        self._pubs.append(pub)
        return pub

    def subscription(self, msg_type, topic: str, callback: Callable, qos: QoSProfile = QOS_SUB,
                     required: bool = True):
        """Subscribe; a ``required`` input must be matched before the node reports ready."""
        sub = self.create_subscription(msg_type, topic, self._guard(callback, topic), qos)
        if required:
            self._ready_inputs.append(sub)
        return sub

    def wire(self, w: Wiring) -> None:
        """Put the node together from its package's ``wire()`` (lc_common.wiring): the session, the synchroniser,
        a subscription per input and a publisher per output.  ``step`` then runs the session on each complete
        tick and publishes ``w.encode``'s messages, exactly as the headless engine does without ROS."""
        self.wiring, self.params, self.session, self.sync = w, w.params, w.session, w.sync
        self._feed = InputFeed(w.sync, self.warn, getattr(w.params, "late_warn_s", 0.0))
        self._outputs = {t.name: self.output(t) for t in w.outputs}
        mode = getattr(w.params, "input_sync", "exact")
        for inp in w.inputs:
            self.subscription(inp.topic.msg, inp.topic.name, self._input_cb(inp), inp.topic.input_qos(mode))
        if w.optional:
            self.watch_optional_inputs()
        if w.awaited and self.sync.wait_for:
            self.watch_awaited_inputs()

    def _input_cb(self, inp: Input) -> Callable:
        def cb(msg) -> None:
            tick = self._feed.message(inp, msg, self.get_clock().now().nanoseconds)
            if tick is not None:
                self.step(*tick)
        return cb

    def step(self, t_ns: int, inputs: dict) -> None:
        """One complete tick: the session's step, its diagnostics, its messages."""
        self.now_ns = t_ns
        out = self.session.step(t_ns, **inputs)
        line = self.wiring.describe(out)
        if line:
            self.get_logger().info(line)
        self.report(out.diags)
        for topic, msg in self.wiring.encode(t_ns, out):
            self._outputs[topic.name].publish(msg)

    def listen(self, topic: Topic, decode: Callable, callback: Callable, key: str | None = None,
               required: bool = False):
        """Subscribe to ``topic`` outside the synchroniser: ``callback(sample)`` for each message the contract
        accepts; a refused one is reported on /diagnostics as ``bad_<key>`` with the reason."""
        def cb(msg) -> None:
            try:
                sample = decode(msg)
            except Refused as exc:
                self.warn(f"bad_{key or topic.name}", f"{topic.name} refused: {exc.reason}")
                return
            callback(sample)
        return self.subscription(topic.msg, topic.name, cb, topic.sub_qos, required=required)

    def output(self, topic: Topic) -> CountedPublisher:
        return self.publisher(topic.msg, topic.name, topic.pub_qos)

    def report(self, diags) -> None:
        """Publish a session's diagnostics (``contract.Diag``) of this tick."""
        for d in diags:
            self.warn(d.key, d.message, d.level)

    def _guard(self, callback: Callable, topic: str) -> Callable:
        # No exception escapes a callback: a bug in one message must not stop the car.
        def wrapped(*args):         # a message, or nothing for a timer
            try:
                callback(*args)
            except Exception as exc:  # noqa: BLE001 - reported, counted, node keeps running
                self.warn(f"callback:{topic}", f"{type(exc).__name__}: {exc}", level=2)
        return wrapped

    # -- inputs -----------------------------------------------------------------------
    def expire_optional_inputs(self) -> None:
        """Run ticks whose optional inputs (``self.sync``'s) stopped arriving: checked on a
        steady 50 ms timer, so a dead optional source (lc_mpc) delays one tick, once."""

        lost_before = set(self.sync.exact.lost)
        for t_ns, inputs in self.sync.expire(time.monotonic()):
            for key in self.sync.exact.lost - lost_before:
                self.warn(f"lost:{key}", f"no {key} input for {self.sync.exact.grace_s:g} s: going on without it",
                          level=2)
            lost_before = set(self.sync.exact.lost)
            self.step(t_ns, inputs)

    def watch_awaited_inputs(self) -> None:
        """latest mode with ``wait_for`` keys: a steady 5 ms timer runs the pending step once what it waits for
        came or its wait is over (reported ``late:<key>``)."""
        steady = Clock(clock_type=ClockType.STEADY_TIME)

        def check() -> None:
            gave_up = self.sync.gave_up
            res = self.sync.expire_waits(self.get_clock().now().nanoseconds)
            self._feed.report_gave_up(gave_up)
            if res is not None:
                self.step(res[1], res[2])
        self._wait_timer = self.create_timer(0.005, self._guard(check, "wait"), clock=steady)

    def watch_optional_inputs(self) -> None:
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._expiry_timer = self.create_timer(0.05, self._guard(self.expire_optional_inputs, "expiry"),
                                               clock=steady)

    # -- diagnostics ------------------------------------------------------------------
    def warn(self, key: str, message: str, level: int = 1, values: dict | None = None) -> None:
        """Count a problem and publish it on /diagnostics (at most once per key per sim second)."""
        if not self.diags.add(key, self.now_ns):
            return
        self._diag_pub.publish(contract.encode_diagnostic(self.get_name(), key, message, level, self.now_ns,
                                                          self.diags.counts[key], values))
        # one call site per severity: rclpy's throttled logging raises ValueError when the
        # same line logs at two severities (an emergency after an arbiter warning did)
        if level >= 2:
            self.get_logger().error(f"{key}: {message}", throttle_duration_sec=1.0)
        else:
            self.get_logger().warning(f"{key}: {message}", throttle_duration_sec=1.0)

    # -- lock-step readiness ----------------------------------------------------------
    def _check_ready(self) -> None:
        if self._ready_sent:
            return
        if all(s.get_publisher_count() > 0 for s in self._ready_inputs):
            inputs = tuple(sorted({s.topic_name for s in self._ready_inputs}))
            self._ready_pub.publish(contract.encode_ready(contract.Ready(self.get_name(), inputs)))
            self._ready_sent = True
            self._ready_timer.cancel()

    # -- shutdown ---------------------------------------------------------------------
    def stats_extra(self) -> dict:
        """Node-specific figures for the run summary (its wiring's, or overridden by the node)."""
        w = getattr(self, "wiring", None)
        return w.stats() if w is not None else {}

    def finish(self) -> None:
        """Wait (2 s at most in all) until every sample was acknowledged, then write the counts.

        A reader that has gone (the simulator after a collision) never acknowledges;
        the recorder, which matters, is still there and acknowledges at once.
        """

        deadline = time.monotonic() + 2.0
        for p in self._pubs:
            left = deadline - time.monotonic()
            if left <= 0:
                break
            try:
                p.pub.wait_for_all_acked(rclpy.duration.Duration(seconds=left))
            except Exception:  # noqa: BLE001 - context may already be gone on SIGTERM
                pass
        stats_dir = self.get_parameter("stats_dir").value
        if stats_dir:
            counts: dict[str, int] = {}
            for p in self._pubs:
                counts[p.topic] = counts.get(p.topic, 0) + p.count
            import resource
            ru = resource.getrusage(resource.RUSAGE_SELF)
            out = {"node": self.get_name(), "published": counts, "diagnostics": self.diag_counts,
                   "cpu_s": ru.ru_utime + ru.ru_stime}       # the whole process, start-up included
            out.update(self.stats_extra())
            Path(stats_dir).mkdir(parents=True, exist_ok=True)
            Path(stats_dir, f"{self.get_name()}.json").write_text(json.dumps(out, indent=1))


def run(make_node: Callable[[], LcNode], loop: Callable[[LcNode], int] | None = None) -> int:
    """Uniform ``main()``: build the node, spin until SIGINT/SIGTERM, flush, exit cleanly.

    A ParamError stops the node with exit code 2 and the parameter named on stderr.
    ``loop(node)`` replaces plain spinning (the simulator drives its own lock-step loop)
    and returns the exit code.
    """
    for key, value in ros_environment().items():
        os.environ.setdefault(key, value)
    rclpy.init(args=sys.argv, signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    stop = {"flag": False}

    def on_signal(signum, frame):  # noqa: ARG001
        stop["flag"] = True

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    node = None
    code = 0
    try:
        node = make_node()
        node.refuse_unknown_parameters()
        node.stop_requested = lambda: stop["flag"]
        node.request_stop = lambda: stop.__setitem__("flag", True)     # the node ends itself (lc_web: quit)
        if loop is not None:
            code = loop(node)
        else:
            executor = make_executor(node.executor_kind)
            executor.add_node(node)
            while not stop["flag"] and rclpy.ok():
                executor.spin_once(timeout_sec=0.05)
            executor.remove_node(node)
    except ParamError as exc:
        print(f"{exc}", file=sys.stderr)
        code = 2
    finally:
        if node is not None:
            node.finish()
            _teardown_watchdog(code)
            node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
        faulthandler.cancel_dump_traceback_later()
        # the work is done: a late SIGINT (the launcher stopping a node that is already ending on its own, as
        # lc_web does when the page quits) must not turn the clean exit into death by signal
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
    return code


#: after a node's work is done (stats written, every sample acknowledged), DDS teardown may take this long
TEARDOWN_TIMEOUT_S = 5.0


def _teardown_watchdog(code: int) -> None:
    """destroy_node / rclpy.shutdown has been seen to hang in DDS (about once in a few hundred node shutdowns:
    the node was killed 15 s after the launcher's SIGINT, and the run failed).  By then the node's work is done,
    so if the teardown hangs, the Python stacks go to the node's log and the process ends with its own exit
    code: nothing is lost, and the log says where it hung."""
    faulthandler.dump_traceback_later(TEARDOWN_TIMEOUT_S, exit=False)

    def guard() -> None:
        time.sleep(TEARDOWN_TIMEOUT_S + 1.0)
        print(f"{sys.argv[0]}: DDS teardown did not finish within {TEARDOWN_TIMEOUT_S + 1.0:g} s; exiting "
              f"with {code} (the node's work was done)", file=sys.stderr, flush=True)
        os._exit(code)
    threading.Thread(target=guard, daemon=True).start()
