"""How a controller node is put together, ROS-free, so that the ROS node (lc_common.rosnode.LcNode) and the
headless engine (lc_run.headless) run the very same thing.

A package's ``wire(load)`` returns a :class:`Wiring`: its parameters read through ``load(cls, prefix)`` (ROS
parameters in the node, the same params files read here in the headless engine), the session, the input
synchroniser, the inputs (key, contract topic, decoder) and ``encode(t_ns, out)``: the messages of one step, in
publish order.  :class:`InputFeed` is the path of one input message: contract decode, refusal on /diagnostics,
synchroniser, the complete tick to step.  :class:`DiagBook` counts /diagnostics events and rate-limits them to
one per key per simulated second.  :class:`ParamFiles` reads a node's parameters from its ROS params files the
way ``--params-file`` and ``-p`` give them to the node.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any, Callable

from .contract import Refused, Topic, decoder, pass_sample
from .params import ParamError, build, load_yaml
from .sync import InputSync

DIAG_PERIOD_S = 1.0  # one diagnostic per key per simulated second at most
#: parameters every node takes beyond its dataclasses (ROS's own and the launcher's)
COMMON_PARAMETERS = ("use_sim_time", "stats_dir", "executor")


@dataclass(frozen=True)
class Input:
    key: str                           # the session's argument
    topic: Topic

    @property
    def decode(self) -> Callable[[Any], Any]:
        """message -> the contract's sample (raises Refused): the contract's one decoder of the topic."""
        return decoder(self.topic)


@dataclass(frozen=True)
class Outputs:
    """Which outputs a step produces, and how: the ROS node publishes every output as its message (``EVERY``); the
    headless engine skips what nobody reads, records or summarises (``topics``) and hands the samples of the
    ``passed`` topics on in-process (contract.pass_sample: what the decode of the message would give)."""
    topics: frozenset[str] | None = None      # None: every output
    passed: frozenset[str] = frozenset()

    def wanted(self, topic: Topic) -> bool:
        return self.topics is None or topic.name in self.topics

    def emit(self, topic: Topic, sample: Any, encode: Callable[[Any], Any]) -> Any:
        """``encode(sample)``, the message; or for a passed topic the contract's Passed sample."""
        return pass_sample(topic, sample) if topic.name in self.passed else encode(sample)


EVERY = Outputs()


@dataclass
class Wiring:
    """One controller: what it reads, what it runs each tick, what it publishes."""
    name: str
    params: Any                        # the node's own parameters (a SyncParams): input_sync, late_warn_s, ...
    session: Any                       # .step(t_ns, **inputs) -> an output with ``diags``
    sync: InputSync
    inputs: tuple[Input, ...]
    outputs: tuple[Topic, ...]
    encode: Callable[..., list]        # (t_ns, out, how=EVERY) -> [(Topic, message)] in publish order
    stats: Callable[[], dict] = dict                   # node-specific figures for summary.json
    describe: Callable[[Any], str | None] = lambda out: None     # a log line for the step (a transition)
    optional: tuple[str, ...] = ()     # inputs the node goes on without if their source dies
    awaited: bool = False              # latest mode: waits for an input computed on the trigger (lc_acc)


class DiagBook:
    """/diagnostics events of one node: ``add`` counts every event and says whether to publish it (at most once
    per key per simulated second; a clock that went back publishes at once)."""

    def __init__(self) -> None:
        self.counts: dict[str, int] = {}
        self._last: dict[str, int] = {}

    def add(self, key: str, now_ns: int) -> bool:
        self.counts[key] = self.counts.get(key, 0) + 1
        last = self._last.get(key)
        if last is not None and now_ns - last < DIAG_PERIOD_S * 1e9 and now_ns >= last:
            return False
        self._last[key] = now_ns
        return True


class InputFeed:
    """The path of one input message into a node: ``message(inp, msg, now_ns)`` decodes it with the contract
    (a refused one is reported ``bad_<key>`` and, when its tick is known, that tick goes on without it), hands it
    to the synchroniser and returns the complete tick to step, (t_ns, inputs), or None.  ``warn(key, message,
    level)`` reports on /diagnostics."""

    def __init__(self, sync: InputSync, warn: Callable[..., None], late_warn_s: float = 0.0):
        self.sync, self.warn, self.late_warn_s = sync, warn, late_warn_s
        self._dropped = self._resets = 0

    def message(self, inp: Input, msg: Any, now_ns: int):
        try:
            sample = inp.decode(msg)
        except Refused as exc:
            return self.sample(inp, exc, now_ns)
        return self.sample(inp, sample, now_ns)

    def sample(self, inp: Input, sample: Any, now_ns: int):
        """An input already decoded (the sample, or the contract's Refused)."""
        if isinstance(sample, Refused):
            self.warn(f"bad_{inp.key}", f"{inp.topic.name} refused: {sample.reason}")
            return None if sample.t_ns is None else self.add(inp.key, sample.t_ns, None, now_ns)
        return self.add(inp.key, sample.t_ns, sample, now_ns)

    def add(self, key: str, t_ns: int, value: Any, now_ns: int):
        sync = self.sync
        gave_up = sync.gave_up
        res = sync.add(key, t_ns, value, now_ns)
        self.report_gave_up(gave_up)
        if self.late_warn_s > 0 and now_ns > 0 and now_ns - t_ns > self.late_warn_s * 1e9:
            self.warn(f"late:{key}", f"{key} arrived {(now_ns - t_ns) * 1e-6:.0f} ms after its stamp")
        if self._resets < sync.resets:
            self._resets = sync.resets
            self.warn("clock_jump", f"inputs held from {sync.future_ns * 1e-9:g} s or more ahead of the node "
                                    "clock (it jumped back): the input synchroniser starts afresh", 2)
        while self._dropped < sync.dropped:     # a tick that never completed (a lost input): count each
            self._dropped += 1
            self.warn("skipped_tick", f"an incomplete tick given up ({sync.dropped} in all): an input of "
                                      "that tick never came")
        if res is None:
            return None
        if res[0] == "refused":
            self.warn(res[1], res[2])
            return None
        return res[1], res[2]

    def report_gave_up(self, before: int) -> None:
        if self.sync.gave_up > before:
            self.warn(f"late:{','.join(self.sync.wait_for)}", f"no {', '.join(self.sync.wait_for)} of the step's "
                      f"stamp within {self.sync.wait_ns * 1e-9:g} s: the step goes without it")


def _flatten(values: dict, prefix: str = "") -> dict[str, Any]:
    out = {}
    for k, v in values.items():
        if isinstance(v, dict):
            out.update(_flatten(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


class ParamFiles:
    """A node's parameters as ROS gives them from ``--params-file`` (each file's section of the node or ``/**``,
    nested keys joined with dots) and ``-p name:=value`` (``overrides``, later wins), without ROS.
    ``load(cls, prefix)`` builds and validates ``cls`` from the ``prefix``-ed names; ``check_unknown()`` refuses a
    name no dataclass took, as the node does."""

    def __init__(self, node: str, files: list[str], overrides: dict[str, Any] | None = None,
                 sections: dict[str, dict] | None = None):
        """``sections``: parameters given as mappings instead of files (``{"road": {...}}``)."""
        self.node = node
        self.values: dict[str, Any] = {}
        for f in files:
            self.values.update(_flatten(load_yaml(str(f), node)))
        self.values.update(_flatten(sections or {}))
        self.values.update(overrides or {})
        self.used: set[str] = set()

    def load(self, cls: type, prefix: str = "") -> Any:
        values = {}
        for f in dataclasses.fields(cls):
            name = prefix + f.name
            if name in self.values:
                values[f.name] = self.values[name]
                self.used.add(name)
        return build(cls, values, owner=f"{self.node}.{prefix}".rstrip("."))

    def check_unknown(self) -> None:
        for name in sorted(set(self.values) - self.used - set(COMMON_PARAMETERS)):
            raise ParamError(self.node, name, self.values[name], "unknown parameter (misspelt key?)")


@dataclass
class Counted:
    """Messages a node published, per topic (summary.json's ``published``)."""
    counts: dict[str, int] = field(default_factory=dict)

    def add(self, topic: str) -> None:
        self.counts[topic] = self.counts.get(topic, 0) + 1
