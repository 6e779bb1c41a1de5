"""Exact-stamp input synchronisation, ROS-free.

In lock-step every input of a tick carries the same stamp, but DDS gives no order
across topics: the objects of tick k may arrive before the odometry of tick k.
``StampSync`` collects the inputs per stamp and hands out a tick only when all of
them are there, so a node computes on a consistent set and a run is reproducible.
Incomplete older ticks are dropped (counted) once a newer tick completes; a
message older than the last completed tick is refused as out of order.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .params import param


class StampSync:
    """``optional`` keys may be given up on: ``expire`` completes a tick without them once
    it has waited ``grace_s`` (wall clock) for them, and from then on ticks complete without
    a lost key until it sends again.  A healthy source answers within milliseconds, so
    lock-step runs stay exact; a dead one (lc_mpc killed) costs one grace period, once."""

    def __init__(self, keys: tuple[str, ...], max_pending: int = 20, optional: tuple[str, ...] = (),
                 grace_s: float = 0.3):
        self.keys = keys
        self.pending: dict[int, dict[str, Any]] = {}
        self.last_done = -1
        self.dropped = 0
        self.max_pending = max_pending
        self.optional, self.grace_s = set(optional), grace_s
        self.lost: set[str] = set()
        self._first_seen: dict[int, float] = {}

    def add(self, key: str, stamp_ns: int, msg: Any) -> tuple[int, dict[str, Any]] | None:
        """Store one input; returns (stamp, {key: msg}) when that tick is complete.

        Raises ValueError for a message at or before the last completed tick.
        """
        if stamp_ns <= self.last_done:
            raise ValueError(f"{key} stamped {stamp_ns} ns is not newer than the last tick {self.last_done} ns")
        self.lost.discard(key)                       # it sends again: wait for it again
        slot = self.pending.setdefault(stamp_ns, {})
        slot[key] = msg
        if not self._complete(slot):
            if len(self.pending) > self.max_pending:
                self.pending.pop(min(self.pending))
                self.dropped += 1
            return None
        return self._done(stamp_ns)

    def _complete(self, slot: dict) -> bool:
        return all(k in slot or k in self.lost for k in self.keys)

    def _done(self, stamp_ns: int) -> tuple[int, dict[str, Any]]:
        for old in [s for s in self.pending if s < stamp_ns]:
            del self.pending[old]
            self._first_seen.pop(old, None)
            self.dropped += 1
        slot = self.pending.pop(stamp_ns)
        self._first_seen.pop(stamp_ns, None)
        self.last_done = stamp_ns
        return stamp_ns, {k: slot.get(k) for k in self.keys}

    def expire(self, now_s: float) -> list[tuple[int, dict[str, Any]]]:
        """Ticks that now complete without their optional keys (oldest first); the keys that
        were missing are marked lost.  ``now_s``: a monotonic wall clock."""
        out = []
        for stamp in sorted(self.pending):
            slot = self.pending[stamp]
            missing = [k for k in self.keys if k not in slot and k not in self.lost]
            if not missing:
                out.append(self._done(stamp))
                continue
            if any(k not in self.optional for k in missing):
                continue
            first = self._first_seen.setdefault(stamp, now_s)
            if now_s - first >= self.grace_s:
                self.lost.update(missing)
                out.append(self._done(stamp))
        return out


class InputSync:
    """The two ways a node gathers one step's inputs.

    * ``exact`` (lock-step): a step runs when every key has arrived with the same stamp
      (``StampSync``).
    * ``latest`` (a real vehicle stack): every ``trigger`` message runs a step with the
      newest message of every other key; one older than ``stale_s`` is passed as None.

    A message older than its predecessor is refused in both modes; in ``latest`` mode
    also one older than ``stale_s`` against ``now_ns`` (the node clock, 0 = unknown).
    In ``exact`` mode staleness is not checked: lock-step stamps say which tick a message
    belongs to, and a node the simulator does not wait for (lc_planner) may legitimately
    run behind the /clock.

    Time you can trust, in both modes, against the node clock (when it is known):
    * a message stamped more than ``future_s`` ahead of it is refused (``future:<key>``):
      one forged or mis-stamped message must not make every real one after it "out of order";
    * what the synchroniser holds from more than ``future_s`` ahead of the clock means the
      clock jumped back (a restarted vehicle computer, a replayed bag): it starts afresh
      (``resets`` counts it) instead of refusing every new message for good.

    ``add`` returns a (key, reason) pair for the node to report instead of raising.
    """

    def __init__(self, keys: tuple[str, ...], trigger: str, mode: str, stale_s: float,
                 optional: tuple[str, ...] = (), grace_s: float = 0.3, future_s: float = 0.5,
                 wait_for: tuple[str, ...] = (), wait_s: float = 0.0):
        if mode not in ("exact", "latest"):
            raise ValueError(f"input sync mode must be exact or latest, not {mode!r}")
        self.keys, self.trigger, self.mode, self.stale_ns = keys, trigger, mode, int(stale_s * 1e9)
        self.future_ns = int(future_s * 1e9)
        self.optional, self.grace_s = optional, grace_s
        self.exact = StampSync(keys, optional=optional, grace_s=grace_s)
        self.latest: dict[str, tuple[int, Any]] = {}
        self.resets = 0
        # latest mode: keys computed on the trigger itself (lc_mpc's answer to the same object list): a step
        # waits up to wait_s (node clock) for their message of the trigger's stamp; then it goes without them
        self.wait_for, self.wait_ns = tuple(wait_for), int(wait_s * 1e9)
        self.pending: tuple[int, int, Any] | None = None  # (the trigger's stamp, node clock then, its value)
        self.missed = {k: 0 for k in wait_for}           # consecutive waits given up, per key (3: not awaited)
        self.gave_up = 0

    @property
    def dropped(self) -> int:
        return self.exact.dropped

    def expire(self, now_s: float) -> list[tuple[int, dict[str, Any]]]:
        """exact mode: ticks completed without optional inputs that stopped arriving
        (StampSync.expire); latest mode needs none (a stale input is passed as None)."""
        return self.exact.expire(now_s) if self.mode == "exact" and self.optional else []

    def _newest_held(self) -> int:
        held = [t for t, _ in self.latest.values()] + list(self.exact.pending) + [self.exact.last_done]
        return max(held)

    def add(self, key: str, t_ns: int, value: Any, now_ns: int = 0):
        """Returns ("step", stamp, inputs), ("refused", key, reason) or None (wait for more)."""
        if now_ns > 0:
            if t_ns - now_ns > self.future_ns:
                return ("refused", f"future:{key}", f"{key} stamped {(t_ns - now_ns) * 1e-9:.3f} s ahead of the "
                                                    f"node clock (limit {self.future_ns * 1e-9:g} s)")
            if self._newest_held() - now_ns > self.future_ns:     # the clock jumped back: start afresh
                dropped = self.exact.dropped
                self.exact = StampSync(self.keys, optional=self.optional, grace_s=self.grace_s)
                self.exact.dropped = dropped
                self.latest.clear()
                self.resets += 1
        if self.mode == "latest" and now_ns > 0 and now_ns - t_ns > self.stale_ns:
            return ("refused", f"stale:{key}", f"{key} is {(now_ns - t_ns) * 1e-9:.3f} s old "
                                               f"(limit {self.stale_ns * 1e-9:g} s)")
        if self.mode == "exact":
            try:
                tick = self.exact.add(key, t_ns, value)
            except ValueError as exc:
                return ("refused", f"out_of_order:{key}", str(exc))
            return None if tick is None else ("step", tick[0], tick[1])
        last = self.latest.get(key)
        if last is not None and t_ns < last[0]:
            return ("refused", f"out_of_order:{key}", f"{key} stamped {t_ns} ns is older than the previous one")
        self.latest[key] = (t_ns, value)
        if key in self.missed:
            self.missed[key] = 0
        if key != self.trigger:
            if self.pending is not None and not self._awaited(self.pending[0]):
                (t_p, _, trig), self.pending = self.pending, None
                return ("step", t_p, self._inputs(t_p, trig))
            return None
        out = self._give_up() if self.pending is not None else None   # a new trigger: the old one goes on
        if out is not None or (self.wait_ns > 0 and self._awaited(t_ns)):
            self.pending = (t_ns, now_ns, value)
            return out
        return ("step", t_ns, self._inputs(t_ns, value))

    def _inputs(self, t_ns: int, trigger_value: Any, without: tuple[str, ...] = ()) -> dict[str, Any]:
        """The step of the trigger of stamp t_ns: its value, the newest of the others (None when stale)."""
        inputs = {}
        for k in self.keys:
            got = self.latest.get(k)
            inputs[k] = None if got is None or t_ns - got[0] > self.stale_ns or k in without else got[1]
        inputs[self.trigger] = trigger_value
        return inputs

    def _awaited(self, t_ns: int) -> list[str]:
        """The wait_for keys without a message of stamp t_ns yet (a key given up 3 times running is not
        awaited until it comes again: a dead lc_mpc does not delay every step)."""
        return [k for k in self.wait_for if self.missed[k] < 3 and (k not in self.latest or self.latest[k][0] < t_ns)]

    def _give_up(self):
        (t_p, _, trig), self.pending = self.pending, None
        late = tuple(self._awaited(t_p))
        for k in late:
            self.missed[k] += 1
        self.gave_up += bool(late)
        return ("step", t_p, self._inputs(t_p, trig, without=late))

    def expire_waits(self, now_ns: int):
        """latest mode: the pending step, once what it waits for came or ``wait_s`` is over (node clock)."""
        if self.pending is None:
            return None
        t_p, since, trig = self.pending
        if not self._awaited(t_p):
            self.pending = None
            return ("step", t_p, self._inputs(t_p, trig))
        return self._give_up() if now_ns - since >= self.wait_ns else None


@dataclass(frozen=True)
class SyncParams:
    """How a node gathers its inputs: the two parameters every lc_* node shares (its own
    parameter dataclass derives from this one)."""

    input_sync: str = param("exact", choices=("exact", "latest"),
                            doc="exact: step when every input of one stamp is in (lock-step); latest: step on "
                                "each trigger message with the newest of the other inputs (a real vehicle stack)")
    stale_s: float = param(0.2, "s", 0.01, 5.0, "in latest mode, inputs older than this (against the node clock) "
                                                "are refused")
    late_warn_s: float = param(0.0, "s", 0.0, 10.0, "report an input on /diagnostics (late:<key>) when it arrives "
                                                   "this much after its stamp (node clock); 0 = off, as in lock-step "
                                                   "(run_highway --realtime sets 0.025)")
    future_s: float = param(0.5, "s", 0.05, 60.0, "an input stamped further than this ahead of the node clock is "
                                                 "refused (future:<key>); held inputs that far ahead mean the clock "
                                                 "jumped back: the synchroniser starts afresh")

    def input_sync_for(self, keys: tuple[str, ...], trigger: str, optional: tuple[str, ...] = (),
                       wait_for: tuple[str, ...] = (), wait_s: float = 0.0) -> InputSync:
        """``wait_for``/``wait_s``: in latest mode, keys computed on the trigger itself (InputSync)."""
        latest = self.input_sync == "latest"
        return InputSync(keys, trigger, self.input_sync, self.stale_s, optional, future_s=self.future_s,
                         wait_for=wait_for if latest else (), wait_s=wait_s if latest else 0.0)
