"""lc_recorder node: records every topic of the graph into a rosbag2/MCAP directory.

It discovers topics continuously (every ``discovery_period_s``), subscribes to each
with a QoS compatible with its publishers (transient-local when they latch),
takes the serialized CDR bytes as they come (no deserialisation on the hot path)
and writes them with the message's own header stamp as log time when it has one,
else with the newest simulation time seen.  It reports ready only when every
``topics`` entry is subscribed and matched, so the simulator does not start before
the recorder can hear it; on SIGINT it drains what is still arriving, then closes
the bag (metadata.yaml last).
"""
from __future__ import annotations

import struct
import sys
import time
from dataclasses import dataclass

import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from lc_common.params import param
from lc_common import contract as c
from lc_common.rosnode import LcNode, make_executor, run

from .bag import BagWriter, msg_class, stamped_first

PROGRESS_EVERY = 10  # /clock messages between two progress reports
DRAIN_QUIET_S = 0.5
DRAIN_MAX_S = 10.0


@dataclass(frozen=True)
class RecorderParams:
    bag_dir: str = param("", doc="rosbag2 directory to create (must not exist)")
    topics: str = param("", doc="comma-separated topics that must be recorded from t = 0")
    exclude: str = param(c.PARAMETER_EVENTS, doc="comma-separated topics never recorded")
    discovery_period_s: float = param(0.05, "s", 0.005, 5.0, "wall-clock period of topic discovery")


class RecorderNode(LcNode):
    def __init__(self):
        super().__init__("lc_recorder", RecorderParams)
        p = self.params
        if not p.bag_dir:
            from lc_common.params import ParamError
            raise ParamError("lc_recorder", "bag_dir", p.bag_dir, "must name the bag directory")
        self.bag = BagWriter(p.bag_dir)
        self.expected = {t.strip() for t in p.topics.split(",") if t.strip()}
        self.excluded = {t.strip() for t in p.exclude.split(",") if t.strip()}
        self.subs: dict[str, object] = {}
        self.sim_ns = 0
        self.last_rx = time.perf_counter()
        self.pub_progress = self.output(c.RECORDER_PROGRESS)
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(p.discovery_period_s, self.discover, clock=steady)
        self.discover()

    def discover(self) -> None:
        for name, types in self.get_topic_names_and_types():
            if name in self.subs or name in self.excluded or not types:
                continue
            infos = self.get_publishers_info_by_topic(name)
            if not infos:
                continue
            latched = any(i.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for i in infos)
            type_name = types[0]
            try:
                cls = msg_class(type_name)
            except (ImportError, AttributeError, ValueError):
                self.warn(f"unknown_type:{name}", f"cannot record {name}: type {type_name} not installed")
                self.excluded.add(name)
                continue
            qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000 if not latched else 100,
                             reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)
            self.bag.add_topic(name, type_name, latched)
            sub = self.create_subscription(cls, name, self._writer(name, stamped_first(type_name)), qos, raw=True)
            self.subs[name] = sub
            if name in self.expected:
                self._ready_inputs.append(sub)

    def _writer(self, name: str, stamped: bool):
        def cb(data: bytes) -> None:
            self.last_rx = time.perf_counter()
            if stamped and len(data) >= 12:
                sec, nsec = struct.unpack_from("<iI", data, 4)  # after the 4-byte CDR encapsulation
                t = sec * 1_000_000_000 + nsec
            else:
                t = self.sim_ns
            self.bag.write(name, t, data)
            if name == c.CLOCK.name:
                self.sim_ns = max(self.sim_ns, t)
                if self.bag.topics[name]["count"] % PROGRESS_EVERY == 0:
                    # back-pressure for lc_sim: how far the bag has got, in sim time
                    self.pub_progress.publish(c.encode_progress(t))
        return cb

    def _check_ready(self) -> None:
        if not self.expected.issubset(self.subs):
            return
        super()._check_ready()

    def stats_extra(self) -> dict:
        return {"recorded": self.bag.counts(), "bag_dir": str(self.bag.dir)}

    def finish(self) -> None:
        self.bag.close()
        super().finish()


def loop(node: RecorderNode) -> int:
    executor = make_executor(node.executor_kind)
    executor.add_node(node)
    while not node.stop_requested() and rclpy.ok():
        executor.spin_once(timeout_sec=0.05)
    # drain: whatever is still in flight arrives before the bag closes
    t_end = time.perf_counter() + DRAIN_MAX_S
    while time.perf_counter() - node.last_rx < DRAIN_QUIET_S and time.perf_counter() < t_end:
        executor.spin_once(timeout_sec=0.05)
    executor.remove_node(node)
    return 0


def main() -> None:
    sys.exit(run(RecorderNode, loop))


if __name__ == "__main__":
    main()
