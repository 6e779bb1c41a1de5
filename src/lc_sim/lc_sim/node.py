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

from std_msgs.msg import String

from lc_common import contract as c
from lc_common.rosnode import LcNode, make_executor, run

from . import scenario as scn
from .faults import FaultInjector
from .lockstep import AnswerBook, LockStep
from .params import SimParams
from .tick import advise_driver, run_stats, tick_messages, viz_due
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
        self.pubs = {t.name: self.output(t) for t in (c.CLOCK, c.ODOM, c.DRIVER, c.SENSING, c.TRUTH, c.VIZ)}
        self.pub_result = self.output(c.SIM_RESULT)
        self.ready_nodes: dict[str, list[str]] = {}
        self.listen(c.READY, c.decode_ready, self._on_ready, "ready")
        self.answers = AnswerBook([t for t in (s.strip() for s in p.answer_topics.split(",")) if t], ADVICE)
        self.answer_subs = [self.listen(c.ADVICE, c.decode_advice, self._on_advice, "advice") if t == ADVICE else
                            self.listen(c.BY_NAME.get(t) or replace(c.CONTROL_CMD, name=t), c.decode_command,
                                        self._force_cb(t), f"cmd:{t}") for t in self.answers.topics]
        if ADVICE not in self.answers.topics:
            self.listen(c.ADVICE, c.decode_advice, self._on_advice, "advice")
        if self.sc.driver.person:     # bringup/drive.py: a person steers (lc_sim.person)
            self.listen(c.PERSON, c.decode_driver, lambda d: self.world.driver.hands(self.world.t, d), "person")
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
        advise_driver(self.world, advice)
        if ADVICE in self.answers.stamp:
            self.answers.on_advice(str(advice.t_ns))

    # -- outputs ------------------------------------------------------------------------
    def publish_tick(self) -> None:
        w, p = self.world, self.params
        tick = tick_messages(w, self.sc, self.faults, time.perf_counter(),
                             viz_due(w, self.steps_per_tick, p.tick_s, p.viz_period_s))
        self.now_ns = tick.t_ns
        self.skip_answers = tick.skip_answers
        self.report(tick.diags)
        for topic, msg in tick.messages:
            self.pubs[topic.name].publish(msg)
            if topic is c.SENSING:
                self.answers.sent(tick.t_ns, time.perf_counter())

    def publish_odom(self, odom) -> None:
        self.pubs[c.ODOM.name].publish(odom)

    # -- lock-step (lc_sim.lockstep drives it) ------------------------------------------
    def graph_ready(self) -> bool:
        expected = [n for n in self.params.expected_nodes.split(",") if n.strip()]
        if any(n.strip() not in self.ready_nodes for n in expected):
            return False
        for pub in self.pubs.values():
            wanted = sum(pub.topic in inputs for inputs in self.ready_nodes.values())
            if pub.pub.get_subscription_count() < wanted:
                return False
        return all(s.get_publisher_count() > 0 for s in self.answer_subs)

    def stats_extra(self) -> dict:
        ls = self.lockstep
        return run_stats(self.world, self.sc, self.params.tick_s, ls.wall_total if ls else 0.0, self.answers.late,
                         ls.recorder_waits if ls else 0, self.faults, self.answers.latency_ms())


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
