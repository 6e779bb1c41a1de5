"""Exact-stamp input synchronisation, ROS-free.

In lock-step every input of a tick carries the same stamp, but DDS gives no order
across topics: the objects of tick k may arrive before the odometry of tick k.
``StampSync`` collects the inputs per stamp and hands out a tick only when all of
them are there, so a node computes on a consistent set and a run is reproducible.
Incomplete older ticks are dropped (counted) once a newer tick completes; a
message older than the last completed tick is refused as out of order.
"""
from __future__ import annotations

from typing import Any


class StampSync:
    def __init__(self, keys: tuple[str, ...], max_pending: int = 20):
        self.keys = keys
        self.pending: dict[int, dict[str, Any]] = {}
        self.last_done = -1
        self.dropped = 0
        self.max_pending = max_pending

    def add(self, key: str, stamp_ns: int, msg: Any) -> tuple[int, dict[str, Any]] | None:
        """Store one input; returns (stamp, {key: msg}) when that tick is complete.

        Raises ValueError for a message at or before the last completed tick.
        """
        if stamp_ns <= self.last_done:
            raise ValueError(f"{key} stamped {stamp_ns} ns is not newer than the last tick {self.last_done} ns")
        slot = self.pending.setdefault(stamp_ns, {})
        slot[key] = msg
        if len(slot) < len(self.keys):
            if len(self.pending) > self.max_pending:
                self.pending.pop(min(self.pending))
                self.dropped += 1
            return None
        for old in [s for s in self.pending if s < stamp_ns]:
            del self.pending[old]
            self.dropped += 1
        del self.pending[stamp_ns]
        self.last_done = stamp_ns
        return stamp_ns, slot
