"""lc_sim node: the highway plant in lock-step with the controllers (lc_sim.lockstep).

Each tick (``tick_s``) it publishes /clock, /vehicle/odom, /driver/input, /sensing/objects
and /sim/ground_truth stamped with the sim time, waits until every answer topic (default
/control/cmd) has answered that stamp, then integrates the plant over the tick with the
commanded force held.  With ``realtime`` it paces ticks to the wall clock instead.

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
import sys
import time
from dataclasses import replace

from rosgraph_msgs.msg import Clock
from std_msgs.msg import String

from lc_common import contract as c
from lc_common.rosnode import LcNode, make_executor, run

from . import scenario as scn
from .faults import FaultInjector
from .lockstep import AnswerBook, LockStep
from .messages import driver_input, odometry
from .models import PSI
from .params import SimParams
from .viz import scene_markers
from .world import World

ADVICE = c.ADVICE.name  # a DiagnosticStatus answer: its stamp is the value stamp_ns


class SimNode(LcNode):
    def __init__(self):
        super().__init__("lc_sim", SimParams)
        p = self.params
        self.load_shared(vehicle=True)
        self.sc = scn.load(p.scenario)
        seed = self.sc.seed if p.seed < 0 else p.seed
        self.world = World(self.sc, self.vehicle, p.lateral_model, seed, p.tick_s, p.work_dir, p.sumo_gui)
        self.faults = FaultInjector(self.sc.faults, seed)
        self.skip_answers = False
        ratio = p.tick_s / self.sc.dt_s
        if abs(ratio - round(ratio)) > 1e-6:
            raise scn.ScenarioError(self.sc.path, "dt_s", f"tick_s {p.tick_s} is not a multiple of dt_s {self.sc.dt_s}")
        self.steps_per_tick = int(round(ratio))
        self.pub_clock = self.output(c.CLOCK)
        self.pub_odom = self.output(c.ODOM)
        self.pub_joy = self.output(c.DRIVER)
        self.pub_obj = self.output(c.SENSING)
        self.pub_truth = self.output(c.TRUTH)
        self.pub_viz = self.output(c.VIZ)
        self.pub_result = self.output(c.SIM_RESULT)
        self.ready_nodes: dict[str, list[str]] = {}
        self.listen(c.READY, c.decode_ready, self._on_ready, "ready")
        self.answers = AnswerBook([t for t in (s.strip() for s in p.answer_topics.split(",")) if t], ADVICE)
        self.answer_subs = [self.listen(c.ADVICE, c.decode_advice, self._on_advice, "advice") if t == ADVICE else
                            self.listen(c.BY_NAME.get(t) or replace(c.CONTROL_CMD, name=t), c.decode_command,
                                        self._force_cb(t), f"cmd:{t}") for t in self.answers.topics]
        if ADVICE not in self.answers.topics:
            self.listen(c.ADVICE, c.decode_advice, self._on_advice, "advice")
        self.recorder_ns = -1
        self.listen(c.RECORDER_PROGRESS, c.decode_progress, self._on_progress, "progress")
        self.lockstep: LockStep | None = None

    # -- inputs -------------------------------------------------------------------------
    def _on_ready(self, r: c.Ready) -> None:
        self.ready_nodes[r.node] = list(r.inputs)

    def _on_progress(self, t_ns: int) -> None:
        self.recorder_ns = max(self.recorder_ns, t_ns)

    def _force_cb(self, topic: str):
        def cb(cmd: c.Command) -> None:
            # no command (lc_mpc outside a change) answers the tick too, with no force
            self.answers.on_force(topic, cmd.t_ns, 0.0 if cmd.force_n is None else cmd.force_n, time.perf_counter())
        return cb

    def _on_advice(self, advice: c.Advice) -> None:
        self.world.driver.on_advice(self.world.t, advice.level == c.AdviceLevel.OK, advice.side, advice.T,
                                    advice.event == c.ABORT_EVENT)
        if ADVICE in self.answers.stamp:
            self.answers.on_advice(str(advice.t_ns))

    # -- outputs ------------------------------------------------------------------------
    def publish_tick(self) -> None:
        w = self.world
        t_ns = int(round(w.t * 1e9))
        self.now_ns = t_ns
        stamp = c.to_stamp(t_ns)
        self.pub_clock.publish(Clock(clock=stamp))
        odom = odometry(t_ns, w.s)
        if not w.done and self.faults.delay_odom(odom, time.perf_counter()):
            self.warn("fault:odom_delayed", f"/vehicle/odom sent {self.sc.faults.odom_delay_s * 1e3:g} ms after "
                      "its tick (injected)")
        else:
            self.publish_odom(odom)
        d = w.drv
        self.pub_joy.publish(driver_input(t_ns, d))
        dets = w.detections(self.sc.sensor)
        self.skip_answers = not w.done and self.faults.drop_objects()
        if self.skip_answers:
            self.warn("fault:objects_dropped", "/sensing/objects not sent this tick (injected): no controller "
                      "answers it, the last force is held")
        else:
            self.pub_obj.publish(c.encode_objects(t_ns, dets))
        self.answers.sent(t_ns, time.perf_counter())
        truth = w.ground_truth()
        self.pub_truth.publish(c.encode_objects(t_ns, truth))
        viz_every = max(1, int(round(self.params.viz_period_s / self.params.tick_s)))
        if (w.k // self.steps_per_tick) % viz_every == 0:
            self.pub_viz.publish(scene_markers(stamp, self.sc, truth, w.s[PSI]))

    def publish_odom(self, odom) -> None:
        self.pub_odom.publish(odom)

    # -- lock-step (lc_sim.lockstep drives it) ------------------------------------------
    def graph_ready(self) -> bool:
        expected = [n for n in self.params.expected_nodes.split(",") if n.strip()]
        if any(n.strip() not in self.ready_nodes for n in expected):
            return False
        for pub in (self.pub_clock, self.pub_odom, self.pub_joy, self.pub_obj, self.pub_truth, self.pub_viz):
            wanted = sum(pub.topic in inputs for inputs in self.ready_nodes.values())
            if pub.pub.get_subscription_count() < wanted:
                return False
        return all(s.get_publisher_count() > 0 for s in self.answer_subs)

    def stats_extra(self) -> dict:
        w, ls = self.world, self.lockstep
        wall = ls.wall_total if ls else 0.0
        return {"scenario": self.sc.name, "sim_duration_s": w.t, "wall_time_s": wall,
                "real_time_factor": (w.t / wall) if wall > 0 else None,
                "collision": None if w.collision is None else vars(w.collision),
                "late_answers": dict(self.answers.late),
                "steps": w.k, "tick_s": self.params.tick_s, "failure": w.failure,
                "recorder_waits": ls.recorder_waits if ls else 0,
                "faults": dict(self.faults.counts), "latency_ms": self.answers.latency_ms(),
                "traffic": w.traffic_stats()}


def loop(node: SimNode) -> int:
    executor = make_executor(node.executor_kind)
    executor.add_node(node)
    node.lockstep = ls = LockStep(node, executor)
    missing = ls.connect()
    if missing is not None:
        print(f"lc_sim: graph did not connect within {node.params.startup_timeout_s} s (not ready: {missing})",
              file=sys.stderr)
        return 3
    print(f"lc_sim: graph connected ({', '.join(sorted(node.ready_nodes))} ready), t = 0", flush=True)
    ls.run()
    node.world.close()          # SUMO writes its SSM output
    node.pub_result.publish(String(data=json.dumps(node.stats_extra())))
    executor.remove_node(node)
    w = node.world
    for what in (w.collision, w.failure):
        if what is not None:
            print(f"lc_sim: {what}", file=sys.stderr)
            return 1
    return 0


def main() -> None:
    try:
        sys.exit(run(SimNode, loop))
    except scn.ScenarioError as exc:
        print(f"lc_sim: bad scenario: {exc}", file=sys.stderr)
        sys.exit(2)
    except RuntimeError as exc:
        from .sumo import SumoError
        if not isinstance(exc, SumoError):
            raise
        print(f"lc_sim: SUMO: {exc}", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main()
