"""Fault injection for lc_sim, ROS-free: dropped object messages and delayed odometry.

Drops are drawn from their own seeded stream, once per tick whatever the outcome, so
a scenario without faults keeps its random numbers and where the drops fall depends
on the seed only.  Delayed messages wait in a queue ordered by their wall-clock due
time (a constant delay keeps it in publish order).
"""
from __future__ import annotations

import math

import numpy as np

from .scenario import FaultSpec


class FaultInjector:
    def __init__(self, spec: FaultSpec, seed: int):
        self.spec = spec
        self.rng = np.random.default_rng([seed, 0xFA17])
        self.counts = {"objects_dropped": 0, "odom_delayed": 0}
        self.queue: list[tuple[float, object]] = []       # (wall due [s], what to publish)

    def drop_objects(self) -> bool:
        """Whether this tick's /sensing/objects message is dropped (one draw per tick)."""
        drop = bool(self.rng.random() < self.spec.drop_objects_p)
        self.counts["objects_dropped"] += drop
        return drop

    def delay_odom(self, item: object, now_s: float) -> bool:
        """Queue ``item`` if odometry is delayed; False: send it now."""
        if self.spec.odom_delay_s <= 0:
            return False
        self.queue.append((now_s + self.spec.odom_delay_s, item))
        self.counts["odom_delayed"] += 1
        return True

    def due(self, now_s: float, everything: bool = False) -> list:
        """The queued items due at ``now_s`` (all of them with ``everything``), oldest first."""
        n = len(self.queue) if everything else sum(1 for t, _ in self.queue if t <= now_s)
        out = [item for _, item in self.queue[:n]]
        del self.queue[:n]
        return out

    @property
    def next_due_s(self) -> float:
        return self.queue[0][0] if self.queue else math.inf


def latency_stats(samples_s: list[float]) -> dict:
    """p50 / p99 / max [ms] and the count of sensor-to-command latencies."""
    if not samples_s:
        return {"n": 0}
    ms = np.asarray(samples_s) * 1e3
    return {"n": int(ms.size), "p50": float(np.percentile(ms, 50)), "p99": float(np.percentile(ms, 99)),
            "max": float(ms.max())}
