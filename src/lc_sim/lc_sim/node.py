"""lc_sim node: the highway plant in lock-step with the controllers.

Each tick (``tick_s``) it publishes /clock, /vehicle/odom, /driver/input,
/sensing/objects and /sim/ground_truth stamped with the sim time, waits until
every answer topic (default /control/cmd) carries a message with that stamp
(bounded by ``ack_timeout_s``; late answers are counted), then integrates the
plant to the next tick with the commanded force held.  With ``realtime`` it
paces ticks to the wall clock instead.

Faults (the scenario's ``faults``): a dropped /sensing/objects message leaves its whole
tick unanswered (every controller waits for the objects), so lc_sim does not wait for
that tick and holds the last force, as an actuator holds its last command; a delayed
/vehicle/odom is sent ``odom_delay_s`` after its tick (--realtime).  Both are counted in
the stats and reported on /diagnostics.  The sensor-to-command latency (tick sent ->
/control/cmd of that stamp back, wall clock) is in the stats too.  Exit 0 at the end, 1 on a collision,
2 on a bad scenario or parameter, 3 when the graph never connected.
"""
from __future__ import annotations

import json
import math
import sys
import time
from dataclasses import dataclass

from builtin_interfaces.msg import Time
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Joy, PointCloud2, PointField
from std_msgs.msg import Header, String
from diagnostic_msgs.msg import DiagnosticStatus
from visualization_msgs.msg import MarkerArray

from lc_common.cloud import encode
from lc_common.params import param
from lc_common.rosnode import (QOS_LATCHED, QOS_LATCHED_SUB, QOS_SUB, READY_TOPIC, LcNode, make_executor, run,
                               stamp_ns, to_stamp)

from . import scenario as scn
from lc_common.vehicle import VehicleParams

from .faults import FaultInjector, latency_stats
from .models import PSI, R, V, VY, X, Y
from .viz import scene_markers
from .world import World


ADVICE = "/maneuver/advice"  # a DiagnosticStatus answer: its stamp is the value stamp_ns


@dataclass(frozen=True)
class SimParams:
    scenario: str = param("thesis_ch2", doc="scenario NAME (bringup/scenarios) or PATH")
    seed: int = param(-1, "", -1, 2**31 - 1, "random seed; -1 takes the scenario's seed")
    lateral_model: str = param("bicycle", choices=("bicycle", "point_mass"), doc="eq. 2.1.3-4 or eq. 2.1.2")
    tick_s: float = param(0.05, "s", 0.01, 1.0, "sensor/controller period; a multiple of the scenario dt_s")
    ack_timeout_s: float = param(2.0, "s", 0.01, 60.0, "wall-clock wait for an answer before counting it late")
    startup_timeout_s: float = param(60.0, "s", 1.0, 600.0, "wall-clock wait for the graph to connect")
    realtime: bool = param(False, doc="pace ticks to the wall clock instead of lock-step")
    expected_nodes: str = param("", doc="comma-separated nodes that must be ready before t = 0")
    answer_topics: str = param("/control/cmd", doc="comma-separated topics awaited every tick: WrenchStamped "
                                                 "force commands (summed) and /maneuver/advice")
    viz_period_s: float = param(0.1, "s", 0.01, 10.0, "period of /viz/scene")
    recorder_max_lag_s: float = param(2.0, "s", 0.1, 60.0,
                                      "sim time the recorder may lag behind before lc_sim waits for it")


class SimNode(LcNode):
    def __init__(self):
        super().__init__("lc_sim", SimParams)
        p = self.params
        self.vehicle = self.load_params(VehicleParams, "vehicle.")
        self.sc = scn.load(p.scenario)
        seed = self.sc.seed if p.seed < 0 else p.seed
        self.world = World(self.sc, self.vehicle, p.lateral_model, seed)
        self.faults = FaultInjector(self.sc.faults, seed)
        self.skip_answers = False
        self.sent_wall: dict[int, float] = {}
        self.latency_s: list[float] = []
        ratio = p.tick_s / self.sc.dt_s
        if abs(ratio - round(ratio)) > 1e-6:
            raise scn.ScenarioError(self.sc.path, "dt_s", f"tick_s {p.tick_s} is not a multiple of dt_s {self.sc.dt_s}")
        self.steps_per_tick = int(round(ratio))
        self.pub_clock = self.publisher(Clock, "/clock")
        self.pub_odom = self.publisher(Odometry, "/vehicle/odom")
        self.pub_joy = self.publisher(Joy, "/driver/input")
        self.pub_obj = self.publisher(PointCloud2, "/sensing/objects")
        self.pub_truth = self.publisher(PointCloud2, "/sim/ground_truth")
        self.pub_viz = self.publisher(MarkerArray, "/viz/scene")
        self.pub_result = self.publisher(String, "/sim/result", QOS_LATCHED)
        self.ready_nodes: dict[str, list[str]] = {}
        self.create_subscription(String, READY_TOPIC, self._on_ready, QOS_LATCHED_SUB)
        self.answers = {t: {"stamp": -1, "force": 0.0, "late": 0, "missing": 0}
                        for t in filter(None, (s.strip() for s in p.answer_topics.split(",")))}
        self.answer_subs = [self.subscription(DiagnosticStatus if t == ADVICE else WrenchStamped, t,
                                              self._answer_cb(t), required=False) for t in self.answers]
        if ADVICE not in self.answers:
            self.subscription(DiagnosticStatus, ADVICE, self._on_advice, required=False)
        self.recorder_ns = -1
        self.recorder_waits = 0
        self.create_subscription(Header, "/recorder/progress", self._on_progress, QOS_SUB)
        self.force_n = 0.0
        self.wall_start = 0.0
        self.wall_total = 0.0

    # -- inputs -------------------------------------------------------------------------
    def _on_ready(self, msg: String) -> None:
        info = json.loads(msg.data)
        self.ready_nodes[info["node"]] = info.get("inputs", [])

    def _on_progress(self, msg: Header) -> None:
        self.recorder_ns = max(self.recorder_ns, stamp_ns(msg.stamp))

    def wait_recorder(self, executor, t_ns: int) -> None:
        """Back-pressure: never run more than recorder_max_lag_s ahead of the bag (loses nothing)."""
        if "lc_recorder" not in self.ready_nodes:
            return
        lag_ns = int(self.params.recorder_max_lag_s * 1e9)
        if t_ns - self.recorder_ns <= lag_ns:
            return
        self.recorder_waits += 1
        deadline = time.perf_counter() + self.params.ack_timeout_s
        while t_ns - self.recorder_ns > lag_ns and time.perf_counter() < deadline and not self.stop_requested():
            executor.spin_once(timeout_sec=0.01)

    def _answer_cb(self, topic: str):
        def cb(msg) -> None:
            if topic == ADVICE:
                values = {kv.key: kv.value for kv in msg.values}
                try:
                    self.answers[topic]["stamp"] = int(values.get("stamp_ns", "-1"))
                except ValueError:
                    self.warn("bad_advice", "advice without a valid stamp_ns")
                self._on_advice(msg)
                return
            f = msg.wrench.force.x
            if not math.isfinite(f):
                self.warn(f"nan_cmd:{topic}", "non-finite force command ignored")
                return
            a = self.answers[topic]
            a["stamp"], a["force"] = stamp_ns(msg.header.stamp), f
            sent = self.sent_wall.pop(a["stamp"], None)
            if sent is not None and topic == "/control/cmd":
                self.latency_s.append(time.perf_counter() - sent)
        return cb

    def _on_advice(self, msg: DiagnosticStatus) -> None:
        values = {kv.key: kv.value for kv in msg.values}
        side = {"left": 1, "right": -1}.get(values.get("side", ""), 0)
        try:
            T = float(values.get("T", "nan"))
        except ValueError:
            T = float("nan")
        self.world.driver.on_advice(self.world.t, msg.level == DiagnosticStatus.OK, side, T)

    # -- outputs ------------------------------------------------------------------------
    def publish_tick(self) -> None:
        w = self.world
        t_ns = int(round(w.t * 1e9))
        self.now_ns = t_ns
        stamp = to_stamp(Time, t_ns)
        clock = Clock()
        clock.clock = stamp
        self.pub_clock.publish(clock)
        hdr = Header(stamp=stamp, frame_id="map")
        odom = Odometry(header=hdr, child_frame_id="base_link")
        odom.pose.pose.position.x, odom.pose.pose.position.y = float(w.s[X]), float(w.s[Y])
        odom.pose.pose.orientation.z, odom.pose.pose.orientation.w = math.sin(w.s[PSI] / 2), math.cos(w.s[PSI] / 2)
        odom.twist.twist.linear.x, odom.twist.twist.linear.y = float(w.s[V]), float(w.s[VY])
        odom.twist.twist.angular.z = float(w.s[R])
        if not w.done and self.faults.delay_odom(odom, time.perf_counter()):
            self.warn("fault:odom_delayed", f"/vehicle/odom sent {self.sc.faults.odom_delay_s * 1e3:g} ms after "
                      "its tick (injected)")
        else:
            self.pub_odom.publish(odom)
        d = w.drv
        self.pub_joy.publish(Joy(header=Header(stamp=stamp, frame_id="base_link"),
                                 axes=[float(d.steer_wheel_rad), float(d.set_speed_mps)],
                                 buttons=[int(d.left), int(d.right)]))
        dets = w.detections(self.sc.sensor)
        self.skip_answers = not w.done and self.faults.drop_objects()
        if self.skip_answers:
            self.warn("fault:objects_dropped", "/sensing/objects not sent this tick (injected): no controller "
                      "answers it, the last force is held")
        else:
            self.pub_obj.publish(encode(PointCloud2, PointField, hdr, dets))
        self.sent_wall[t_ns] = time.perf_counter()
        if len(self.sent_wall) > 100:
            self.sent_wall.pop(min(self.sent_wall))
        truth = w.ground_truth()
        self.pub_truth.publish(encode(PointCloud2, PointField, hdr, truth))
        viz_every = max(1, int(round(self.params.viz_period_s / self.params.tick_s)))
        if (w.k // self.steps_per_tick) % viz_every == 0:
            self.pub_viz.publish(scene_markers(stamp, self.sc, truth, w.s[PSI]))

    # -- lock-step ----------------------------------------------------------------------
    def graph_ready(self) -> bool:
        expected = [n for n in self.params.expected_nodes.split(",") if n.strip()]
        if any(n.strip() not in self.ready_nodes for n in expected):
            return False
        for pub in (self.pub_clock, self.pub_odom, self.pub_joy, self.pub_obj, self.pub_truth, self.pub_viz):
            wanted = sum(pub.topic in inputs for inputs in self.ready_nodes.values())
            if pub.pub.get_subscription_count() < wanted:
                return False
        return all(s.get_publisher_count() > 0 for s in self.answer_subs)

    def flush_deferred(self, everything: bool = False) -> float:
        """Send the delayed odometry that is due; returns the wall time of the next one."""
        for msg in self.faults.due(time.perf_counter(), everything):
            self.pub_odom.publish(msg)
        return self.faults.next_due_s

    def spin_until(self, executor, deadline: float, done=lambda: False) -> None:
        """Spin until ``deadline`` (wall) or ``done()``, sending delayed messages when due."""
        while not done() and time.perf_counter() < deadline and not self.stop_requested():
            nxt = self.flush_deferred()
            executor.spin_once(timeout_sec=max(0.0, min(0.05, min(deadline, nxt) - time.perf_counter())))

    def wait_answers(self, executor, t_ns: int, deadline: float) -> None:
        if self.skip_answers:   # a dropped frame: nobody answers this tick; hold the last force
            return
        pending = [t for t, a in self.answers.items() if a["stamp"] != t_ns]

        def answered() -> bool:
            pending[:] = [t for t in pending if self.answers[t]["stamp"] != t_ns]
            return not pending
        self.spin_until(executor, deadline, answered)
        for t in pending:
            self.answers[t]["late"] += 1
        self.force_n = sum(a["force"] for t, a in self.answers.items() if t != ADVICE)

    def stats_extra(self) -> dict:
        w = self.world
        return {"scenario": self.sc.name, "sim_duration_s": w.t, "wall_time_s": self.wall_total,
                "real_time_factor": (w.t / self.wall_total) if self.wall_total > 0 else None,
                "collision": None if w.collision is None else vars(w.collision),
                "late_answers": {t: a["late"] for t, a in self.answers.items()},
                "steps": w.k, "tick_s": self.params.tick_s, "failure": w.failure, "recorder_waits": self.recorder_waits,
                "faults": dict(self.faults.counts), "latency_ms": latency_stats(self.latency_s)}


def loop(node: SimNode) -> int:
    executor = make_executor(node.executor_kind)
    executor.add_node(node)
    p, w = node.params, node.world
    deadline = time.perf_counter() + p.startup_timeout_s
    while not node.graph_ready():
        if time.perf_counter() > deadline or node.stop_requested():
            missing = [n for n in p.expected_nodes.split(",") if n and n not in node.ready_nodes]
            print(f"lc_sim: graph did not connect within {p.startup_timeout_s} s (not ready: {missing})",
                  file=sys.stderr)
            return 3
        executor.spin_once(timeout_sec=0.01)
    node.wall_start = time.perf_counter()
    print(f"lc_sim: graph connected ({', '.join(sorted(node.ready_nodes))} ready), t = 0", flush=True)
    while not w.done and not node.stop_requested():
        node.wait_recorder(executor, int(round(w.t * 1e9)))
        node.publish_tick()
        t_ns = node.now_ns
        if p.realtime:
            tick_deadline = node.wall_start + w.t + p.tick_s
            node.wait_answers(executor, t_ns, min(tick_deadline, time.perf_counter() + p.ack_timeout_s))
            node.spin_until(executor, tick_deadline)
        else:
            node.wait_answers(executor, t_ns, time.perf_counter() + p.ack_timeout_s)
        for _ in range(node.steps_per_tick):
            w.step(node.force_n)
            if w.done:
                break
    node.wall_total = time.perf_counter() - node.wall_start
    node.flush_deferred(everything=True)
    node.publish_tick()  # the final state, so the bag shows where the run ended
    result = String()
    result.data = json.dumps(node.stats_extra())
    node.pub_result.publish(result)
    executor.remove_node(node)
    if w.collision is not None:
        print(f"lc_sim: {w.collision}", file=sys.stderr)
        return 1
    if w.failure is not None:
        print(f"lc_sim: {w.failure}", file=sys.stderr)
        return 1
    return 0


def main() -> None:
    try:
        sys.exit(run(SimNode, loop))
    except scn.ScenarioError as exc:
        print(f"lc_sim: bad scenario: {exc}", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main()
