"""lc_sim's lock-step, ROS-free: the tick loop (LockStep) and its bookkeeping (AnswerBook:
which answer topics have answered this tick, the force they command, the late answers,
and the sensor-to-command latency).

A tick is answered when every answer topic carries a message stamped with it.  A force
topic (WrenchStamped) answers with its stamp and force; /maneuver/advice (a
DiagnosticStatus, no header) with the ``stamp_ns`` among its values.  The plant is then
integrated with the sum of the forces.  A topic that has not answered by the deadline is
counted late and its last force is held.
"""
from __future__ import annotations

import math
import time

from lc_common.contract import CONTROL_CMD

from .faults import latency_stats


class AnswerBook:
    def __init__(self, topics: list[str], advice_topic: str, latency_topic: str = CONTROL_CMD.name,
                 keep_sent: int = 100):
        self.advice_topic, self.latency_topic, self.keep_sent = advice_topic, latency_topic, keep_sent
        self.stamp = {t: -1 for t in topics}
        self.force = {t: 0.0 for t in topics if t != advice_topic}
        self.late = {t: 0 for t in topics}
        self.sent_wall: dict[int, float] = {}
        self.latency_s: list[float] = []

    @property
    def topics(self) -> list[str]:
        return list(self.stamp)

    def sent(self, t_ns: int, wall_s: float) -> None:
        """Tick t_ns went out at wall_s (for the latency of its command)."""
        self.sent_wall[t_ns] = wall_s
        if len(self.sent_wall) > self.keep_sent:
            self.sent_wall.pop(min(self.sent_wall))

    def on_force(self, topic: str, t_ns: int, force_n: float, wall_s: float) -> bool:
        """A force command; False (and nothing recorded) for a non-finite force."""
        if not math.isfinite(force_n):
            return False
        self.stamp[topic], self.force[topic] = t_ns, force_n
        sent = self.sent_wall.pop(t_ns, None) if topic == self.latency_topic else None
        if sent is not None:
            self.latency_s.append(wall_s - sent)
        return True

    def on_advice(self, stamp_value: str) -> bool:
        """The advice's ``stamp_ns`` value; False for one that is not a whole number."""
        try:
            self.stamp[self.advice_topic] = int(stamp_value)
        except ValueError:
            return False
        return True

    def pending(self, t_ns: int) -> list[str]:
        return [t for t, s in self.stamp.items() if s != t_ns]

    def close(self, pending: list[str]) -> float:
        """End of the tick's wait: the topics still pending are late; the force to hold."""
        for t in pending:
            self.late[t] += 1
        return sum(self.force.values())

    def latency_ms(self) -> dict:
        return latency_stats(self.latency_s)


class LockStep:
    """lc_sim's tick loop, given the node for its I/O and an executor to spin it.

    Per tick: wait for the recorder if it lags (back-pressure, loses nothing), publish the
    tick, wait until every answer topic has answered it (``ack_timeout_s``; under
    ``realtime`` also the end of the tick; with ``pace`` then at least until ``tick_s`` after it
    went out), integrate the plant over the tick with the force held.  A tick whose /sensing/objects was dropped (fault) is not waited for.

    The node provides: ``params`` (SimParams), ``world``, ``faults``, ``answers`` (an
    AnswerBook), ``ready_nodes``, ``recorder_ns``, ``skip_answers``, ``graph_ready()``,
    ``publish_tick()`` (sets ``now_ns``), ``publish_odom(msg)``, ``stop_requested()``.
    """

    def __init__(self, node, executor):
        self.node, self.executor, self.p = node, executor, node.params
        self.force_n = 0.0
        self.recorder_waits = 0
        self.wall_start = self.wall_total = 0.0

    def connect(self) -> list[str] | None:
        """Spin until the graph is ready; None when it is, else the nodes not ready at the deadline."""
        deadline = time.perf_counter() + self.p.startup_timeout_s
        while not self.node.graph_ready():
            if time.perf_counter() > deadline or self.node.stop_requested():
                return [n for n in self.p.expected_nodes.split(",") if n and n not in self.node.ready_nodes]
            self.executor.spin_once(timeout_sec=0.01)
        return None

    def wait_recorder(self, t_ns: int) -> None:
        """Never run more than recorder_max_lag_s of sim time ahead of the bag."""
        if "lc_recorder" not in self.node.ready_nodes:
            return
        lag_ns = int(self.p.recorder_max_lag_s * 1e9)
        if t_ns - self.node.recorder_ns <= lag_ns:
            return
        self.recorder_waits += 1
        deadline = time.perf_counter() + self.p.ack_timeout_s
        node = self.node
        while t_ns - node.recorder_ns > lag_ns and time.perf_counter() < deadline and not node.stop_requested():
            self.executor.spin_once(timeout_sec=0.01)

    def flush_deferred(self, everything: bool = False) -> float:
        """Send the delayed odometry that is due; the wall time of the next one."""
        for msg in self.node.faults.due(time.perf_counter(), everything):
            self.node.publish_odom(msg)
        return self.node.faults.next_due_s

    def spin_until(self, deadline: float, done=lambda: False) -> None:
        """Spin until ``deadline`` (wall) or ``done()``, sending delayed messages when due."""
        while not done() and time.perf_counter() < deadline and not self.node.stop_requested():
            nxt = self.flush_deferred()
            self.executor.spin_once(timeout_sec=max(0.0, min(0.05, min(deadline, nxt) - time.perf_counter())))

    def wait_answers(self, t_ns: int, deadline: float) -> None:
        if self.node.skip_answers:      # a dropped frame: nobody answers this tick; hold the last force
            return
        book = self.node.answers
        self.spin_until(deadline, lambda: not book.pending(t_ns))
        self.force_n = book.close(book.pending(t_ns))

    def run(self) -> None:
        """From t = 0 to the scenario's end (or a stop request), then the final state once more."""
        w, p = self.node.world, self.p
        self.wall_start = time.perf_counter()
        while not w.done and not self.node.stop_requested():
            self.wait_recorder(int(round(w.t * 1e9)))
            sent = time.perf_counter()
            self.node.publish_tick()
            t_ns = self.node.now_ns
            if p.realtime:
                tick_deadline = self.wall_start + w.t + p.tick_s
                self.wait_answers(t_ns, min(tick_deadline, time.perf_counter() + p.ack_timeout_s))
                self.spin_until(tick_deadline)
            else:
                self.wait_answers(t_ns, time.perf_counter() + p.ack_timeout_s)
                if p.pace:      # every answer, and at least tick_s of wall time (a slow tick is not made up)
                    self.spin_until(sent + p.tick_s)
            for _ in range(self.node.steps_per_tick):
                w.step(self.force_n)
                if w.done:
                    break
        self.wall_total = time.perf_counter() - self.wall_start
        self.flush_deferred(everything=True)
        self.node.publish_tick()        # the final state, so the bag shows where the run ended
