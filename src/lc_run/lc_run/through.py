"""replay_bag --through: a regression test on a recorded bag.

Fresh instances of the named nodes are started (their own processes, the shipped
params, and the overrides the recording run used, from ``launch.json`` next to the
bag).  The bag's messages on their inputs are fed tick by tick in lock-step: all
inputs stamped t (``/clock`` first), then wait until every output the recording has up
to t has been answered.  So the comparison is exact and does not depend on the
machine's speed.  The new outputs are then compared with the recorded ones, message by
message (:mod:`lc_record.compare`): state sequences equal, numbers within tolerances.

Inputs the named nodes produce among themselves are not fed but regenerated: with
``--through lc_perception,lc_maneuver`` lc_maneuver runs on the new /perception/objects.
Exit codes: 0 equal, 1 a difference (or a node stopped answering), 2 bad arguments or
bag, 3 the nodes did not start.
"""
from __future__ import annotations

import os
import struct
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

from mcap.exceptions import McapError
from mcap.reader import make_reader

from lc_common import contract as c

from lc_record.bag import mcap_file, msg_class, stamped_first
from lc_record.compare import compare_stream, format_table

from . import topology
from .config import read_launch

PLUMBING = {c.DIAGNOSTICS.name, c.READY.name, c.ROSOUT, c.RECORDER_PROGRESS.name}
READY_TIMEOUT_S = 30.0


class ThroughError(ValueError):
    """Bad --through arguments or a bag that cannot serve them (exit 2)."""


def select(names: str) -> list[topology.NodeSpec]:
    specs = []
    for n in (s.strip() for s in names.split(",") if s.strip()):
        if n not in topology.BY_NAME:
            raise ThroughError(f"--through: unknown node '{n}' (choose from {', '.join(topology.BY_NAME)})")
        specs.append(topology.BY_NAME[n])
    if not specs:
        raise ThroughError("--through: no node named")
    return [s for s in topology.CONTROLLERS if s in specs]   # upstream first


def read_ticks(mcap: Path, inputs: set[str], outputs: set[str]):
    """(ticks: {t: [(topic, bytes)]} of inputs, recorded: {topic: [(t, bytes)]}, types: {topic: type})."""
    ticks: dict[int, list] = defaultdict(list)
    recorded: dict[str, list] = defaultdict(list)
    types: dict[str, str] = {}
    with open(mcap, "rb") as fh:
        reader = make_reader(fh)
        summary = reader.get_summary()
        if summary is not None:   # every recorded topic, also one without a message (an output to watch)
            types.update({ch.topic: summary.schemas[ch.schema_id].name for ch in summary.channels.values()
                          if ch.topic in inputs | outputs})
        for schema, channel, message in reader.iter_messages(log_time_order=True):
            topic = channel.topic
            if topic in inputs:
                ticks[message.log_time].append((topic, message.data))
                types[topic] = schema.name
            elif topic in outputs:
                recorded[topic].append((message.log_time, message.data))
                types[topic] = schema.name
    times = sorted(ticks)
    # An input without a stamp (DiagnosticStatus: the tick is in its values) was logged at the
    # recorder's newest /clock, which can be a tick late: feed it one tick early, so it is there
    # before its tick is waited for (the nodes' synchronisers hold it until then).
    early = {tp for tp in inputs if tp in types and not stamped_first(types[tp])}
    out = {t: [] for t in times}
    for j, t in enumerate(times):
        for topic, data in ticks[t]:
            out[times[max(j - 1, 0)] if topic in early else t].append((topic, data))
    for t in times:  # /clock first in each tick: the nodes' clocks are at t before its inputs arrive
        out[t].sort(key=lambda m: m[0] != c.CLOCK.name)
    return out, recorded, types


def check_inputs(specs, types: dict[str, str], fed: set[str]) -> str | None:
    """Why the bag cannot drive these nodes (None: it can): a topic they need is not in it (the list), or a
    topic of theirs has another type than the contract's."""
    produced = {t for s in specs for t in s.publishes}
    wrong = [f"{t} is {ty}, the contract's is {c.BY_NAME[t].type}" for t, ty in sorted(types.items())
             if t in fed and t in c.BY_NAME and ty != c.BY_NAME[t].type]
    if wrong:
        return "wrong message types: " + "; ".join(wrong)
    missing = sorted({" or ".join(group) for s in specs for group in s.needs
                      if not any(t in types or t in produced for t in group)})
    if missing:
        return f"the bag lacks topics the nodes need: {', '.join(missing)}"
    return None


def run(bag: str, names: str, atol: float, rtol: float, timeout_s: float, out: str | None) -> int:
    try:
        specs = select(names)
        bag_dir = Path(bag)
        mcap = mcap_file(bag_dir)
    except (ThroughError, OSError) as exc:
        print(f"replay_bag: {exc}", file=sys.stderr)
        return 2
    outputs = {t for s in specs for t in s.publishes} - PLUMBING
    inputs = {t for s in specs for t in s.subscribes} - outputs
    try:
        ticks, recorded, types = read_ticks(mcap, inputs, outputs)
    except (OSError, ValueError, McapError) as exc:
        print(f"replay_bag: cannot read {bag}: {exc}", file=sys.stderr)
        return 2
    problem = check_inputs(specs, types, inputs | outputs)
    if problem:
        print(f"replay_bag: {bag}: {problem}", file=sys.stderr)
        return 2
    if not ticks:
        print(f"replay_bag: {bag}: no message on the inputs of {names} ({', '.join(sorted(inputs))})",
              file=sys.stderr)
        return 2
    overrides, shared, source = read_launch(bag_dir if bag_dir.is_dir() else bag_dir.parent)
    work = Path(out) if out else Path(tempfile.mkdtemp(prefix="lc_through_"))
    print(f"replay_bag: --through {','.join(s.name for s in specs)}: {len(ticks)} ticks; parameters: {source}; "
          f"logs in {work / 'logs'}", file=sys.stderr)
    from .process import Graph, claim_domain
    from lc_common.rosnode import ros_environment
    domain, lock = claim_domain()
    env = ros_environment() | {"ROS_DOMAIN_ID": str(domain)}
    saved = dict(os.environ)
    os.environ.update(env)
    g = Graph(work, env)
    try:
        new, stalled = _feed(g, specs, overrides, shared, ticks, recorded, types, work, timeout_s)
    finally:
        g.stop(*(s.name for s in specs))
        g.kill_all()
        os.environ.clear()
        os.environ.update(saved)
        if lock is not None:
            lock.close()
    if new is None:
        print(f"replay_bag: the nodes did not report ready within {READY_TIMEOUT_S:g} s; see {work / 'logs'}",
              file=sys.stderr)
        return 3
    from rclpy.serialization import deserialize_message
    diffs = []
    for topic in sorted(outputs & (set(recorded) | set(new))):
        cls = msg_class(types[topic])
        diffs.append(compare_stream(topic, recorded.get(topic, []), new.get(topic, []), atol, rtol,
                                    decode=lambda data, cls=cls: deserialize_message(data, cls)))
    print(format_table(diffs))
    ok = all(d.equal and d.changes_recorded == d.changes_new for d in diffs) and stalled is None
    if stalled is not None:
        print(f"replay_bag: no complete answer to the tick at t = {stalled * 1e-9:.3f} s within {timeout_s:g} s",
              file=sys.stderr)
    print(f"replay_bag: {'outputs equal' if ok else 'DIFFERENT outputs'} "
          f"(atol {atol:g}, rtol {rtol:g}) over {len(ticks)} ticks")
    return 0 if ok else 1


def _feed(g, specs, overrides, shared, ticks, recorded, types, work, timeout_s):
    """Start the nodes, feed every tick, collect their outputs: ({topic: [(t, msg)]}, stalled t or None)."""
    import rclpy
    from lc_common.contract import QOS_PUB, QOS_SUB
    rclpy.init()
    node = rclpy.create_node("lc_replay_through")
    try:
        pubs = {t: node.create_publisher(msg_class(types[t]), t, QOS_PUB) for t in {m[0] for v in ticks.values()
                                                                                  for m in v}}
        new: dict[str, list] = defaultdict(list)
        now = {"t": 0}

        def collector(topic, stamped):
            def cb(data: bytes) -> None:      # kept raw: decoded once, after the run
                t = struct.unpack_from("<iI", data, 4) if stamped else None
                new[topic].append((t[0] * 1_000_000_000 + t[1] if t else now["t"], data))
            return cb
        produced = {o for s in specs for o in s.publishes}
        for t, ty in types.items():           # the node keeps the subscriptions
            if t in produced:
                node.create_subscription(msg_class(ty), t, collector(t, stamped_first(ty)), QOS_SUB, raw=True)
        ready: set[str] = set()
        def on_ready(m) -> None:
            try:
                ready.add(c.decode_ready(m).node)
            except c.Refused:       # not one of the nodes started here
                pass
        node.create_subscription(c.READY.msg, c.READY.name, on_ready, c.READY.sub_qos)
        for s in specs:
            g.start(s, {**overrides.get(s.name, {}), "use_sim_time": True, "stats_dir": str(work / "stats")}, shared)
        deadline = time.monotonic() + READY_TIMEOUT_S
        while not {s.name for s in specs} <= ready:
            if time.monotonic() > deadline or g.exited():
                return None, None
            rclpy.spin_once(node, timeout_sec=0.02)
        # the answer to wait for after tick t: what the recording has on each output up to t.
        # An output without a stamp was logged at the recorder's newest /clock, which can be a
        # tick early or late (callbacks of different writers run in any order): wait for those
        # one tick behind, and for all of them at the end.
        due = {topic: [t for t, _ in recorded.get(topic, [])] for topic in types if topic in produced - PLUMBING}
        lagged = {topic for topic in due if not stamped_first(types[topic])}
        idx = {topic: 0 for topic in due}
        times = list(ticks)

        def wait(limit: dict) -> bool:
            end = time.monotonic() + timeout_s
            while any(len(new[tp]) < limit[tp] for tp in limit):
                if time.monotonic() > end or g.exited():
                    behind = {tp: f"{len(new[tp])}/{limit[tp]}" for tp in limit if len(new[tp]) < limit[tp]}
                    print(f"replay_bag: waiting for {behind}; exited: {g.exited() or 'none'}", file=sys.stderr)
                    return False
                rclpy.spin_once(node, timeout_sec=0.01)
            return True
        for j, t in enumerate(times):
            now["t"] = t
            for topic, data in ticks[t]:
                pubs[topic].publish(data)
            for topic, ts in due.items():
                if topic in lagged and j == 0:
                    continue
                upto = times[j - 1] if topic in lagged else t
                while idx[topic] < len(ts) and ts[idx[topic]] <= upto:
                    idx[topic] += 1
            if not wait(idx):
                return new, t
        if not wait({topic: len(ts) for topic, ts in due.items()}):
            return new, times[-1]
        quiet = time.monotonic() + 0.5        # anything the nodes send after the last tick
        while time.monotonic() < quiet:
            rclpy.spin_once(node, timeout_sec=0.02)
        return new, None
    finally:
        node.destroy_node()
        rclpy.shutdown()
