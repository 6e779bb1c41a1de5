"""The headless engine: one scenario in one process, without DDS, the same system as the node graph.

lc_sim's world and every controller's wiring (``<package>.wiring.wire``: the session, the synchroniser, the
contract's decoders and encoders, the parameters read from the same params files) are stepped in the
lock-step order of docs/interfaces.md: each tick's messages go to their subscribers in publish order (lc_sim ->
lc_perception -> lc_maneuver -> lc_planner -> lc_mpc -> lc_acc), each node steps when its synchroniser has the
tick complete, and the plant is integrated with /control/cmd's force held, as lc_sim's lock-step does.  Every
message crosses the contract's encode and decode as it does between processes, so the numbers are the graph's
bit for bit (tests/graph/test_catalogue.py compares the two on the catalogue).  It writes the same summary.json and,
with ``record``, the same kind of bag (MCAP, CDR) and report as run_highway, so ``replay_bag --through`` and the
report work on it.

What it does not have is what only processes have: a node that dies, a late answer, a wall-clock pace
(``--realtime``), a delayed odometry fault (which needs the wall clock; refused as run_highway refuses it
without --realtime).
"""
from __future__ import annotations

import functools
import importlib
import json
import time
from dataclasses import dataclass, field, fields
from pathlib import Path

import numpy as np

from lc_common import contract as c
from lc_common.params import build
from lc_common.vehicle import VehicleParams
from lc_common.wiring import EVERY, Counted, DiagBook, InputFeed, Outputs, ParamFiles
from lc_sim.faults import FaultInjector
from lc_sim.lockstep import AnswerBook
from lc_sim.models import X
from lc_sim.tick import advise_driver, run_stats, tick_messages, viz_due
from lc_sim.world import World

from lc_record.summary import SERIES_TOPICS, build_summary, series_of

from . import topology
from .config import BadInput, node_overrides, prepare, write_launch, write_shared


def _decoded(decode, msg):
    """The contract's sample of ``msg`` (or its Refused), its arrays read-only: every subscriber gets the same
    one, so a session that wrote into its input would fail here instead of changing another's."""
    if isinstance(msg, c.Passed):
        sample = msg.value
    else:
        try:
            sample = decode(msg)
        except c.Refused as exc:
            return exc
    if isinstance(sample, c.Refused):
        return sample
    for name in _array_fields(type(sample)):
        v = getattr(sample, name)
        if isinstance(v, np.ndarray):
            v.flags.writeable = False
    return sample


@functools.cache
def _array_fields(cls: type) -> tuple[str, ...]:
    """The fields of a sample class that may hold an array (annotated ``np.ndarray``: the object rows, a plan's
    columns, a prediction's positions)."""
    return tuple(f.name for f in fields(cls) if "ndarray" in str(f.type))


def entry_time_gap(s: dict) -> float | None:
    """The time gap to the lead of the run's least time gap at the tick it became the lead (a cut-in's, or the
    first lead's at t = 0): what the ego was handed, before anything it did."""
    v, gap, lead = s["ego"]["vx"], s["gap"], s["lead_id"]
    with np.errstate(divide="ignore", invalid="ignore"):
        tg = np.where((v > 0.5) & np.isfinite(gap), gap / v, np.inf)
    if not np.isfinite(tg).any():
        return None
    k = int(np.argmin(tg))
    k0 = k
    while k0 > 0 and lead[k0 - 1] == lead[k]:
        k0 -= 1
    return float(tg[k0])


@dataclass
class _Node:
    """One controller in the engine: its wiring, input path, diagnostics and published counts."""
    name: str
    wiring: object
    feed: InputFeed = None
    diags: DiagBook = field(default_factory=DiagBook)
    published: Counted = field(default_factory=Counted)
    now_ns: int = 0
    cpu_s: float = 0.0


def controller_params(spec: topology.NodeSpec, shared: dict[str, dict], overrides: dict,
                      params_dir: Path | None = None) -> ParamFiles:
    """A controller's parameters as run_highway starts it: its params file, the run's road and vehicle, the
    launcher's overrides."""
    f = spec.params_file if params_dir is None else Path(params_dir) / spec.params_file.name
    return ParamFiles(spec.name, [f] if f.exists() else [], overrides,
                      sections={k: shared[k] for k in spec.shared})


class Engine:
    """One run of ``scenario`` (a NAME, a PATH or a parsed Scenario).  ``record``: a bag directory to write;
    ``no_mpc``: without lc_mpc (run_highway --no-mpc).  ``run()`` returns lc_sim's figures of the run and writes
    nothing but the bag; the series (``series()``), the figures of a sweep row (``outcome()``) and the stats and
    summary.json (``summary()``) come from the engine afterwards."""

    def __init__(self, scenario, seed: int = -1, record: Path | None = None, no_mpc: bool = False,
                 work_dir: Path | None = None, params_dir: Path | None = None, profile: str | None = None):
        self.sc, self.sim, self.acc, self.shared = prepare(scenario, profile=profile)
        sc, sim = self.sc, self.sim
        self.seed = sc.seed if seed < 0 else seed
        self.tick_s = sim.tick_s
        self.steps_per_tick = int(round(sim.tick_s / sc.dt_s))
        vehicle = build(VehicleParams, self.shared["vehicle"])
        self.controllers = [s for s in topology.CONTROLLERS if not (no_mpc and s is topology.MPC)]
        overrides = node_overrides(sc, sim.tick_s)
        if no_mpc:
            overrides[topology.ACC]["use_mpc"] = False
        self.overrides = {s.name: overrides.get(s, {}) for s in self.controllers}
        self.nodes: list[_Node] = []
        for spec in self.controllers:
            pf = controller_params(spec, self.shared, self.overrides[spec.name], params_dir)
            w = importlib.import_module(spec.wiring).wire(pf.load)
            pf.check_unknown()
            node = _Node(spec.name, w)
            node.feed = InputFeed(w.sync, self._warner(node))
            self.nodes.append(node)
        self.subscribers: dict[str, list] = {}
        for node in self.nodes:
            for inp in node.wiring.inputs:
                self.subscribers.setdefault(inp.topic.name, []).append((node, inp))
        if sc.traffic.engine == "sumo" and work_dir is None and record is not None:
            work_dir = Path(record).parent / "sumo"
        self.world = World(sc, vehicle, sim.lateral_model, self.seed, sim.tick_s, str(work_dir or ""), False)
        self.faults = FaultInjector(sc.faults, self.seed)
        self.answers = AnswerBook([t for t in (s.strip() for s in sim.answer_topics.split(",")) if t], c.ADVICE.name)
        self.sim_node = _Node(topology.SIM.name, None)
        self.bag = None
        if record is not None:
            from lc_record.bag import BagWriter
            from rclpy.serialization import serialize_message
            self.bag, self._serialize = BagWriter(str(record)), serialize_message
        self.kept: list = []        # (topic, log time, message) of the series topics
        # outputs encoded: all of them for the bag, else what a node reads, the summary needs or lc_sim awaits
        # and the object lists and plans handed on as samples (contract.pass_sample), unless they are recorded
        self.how = EVERY if self.bag is not None else Outputs(
            frozenset(set(self.subscribers) | SERIES_TOPICS | set(self.answers.stamp)), frozenset(c.PASSABLE))
        self.t_ns = 0
        self.wall_s = 0.0

    # -- diagnostics ----------------------------------------------------------------------
    def _warner(self, node: _Node):
        def warn(key: str, message: str, level: int = 1) -> None:
            if not node.diags.add(key, node.now_ns):
                return
            if self.bag is None:
                node.published.add(c.DIAGNOSTICS.name)      # counted as published, built only for the bag
            else:
                self._publish(node, c.DIAGNOSTICS, c.encode_diagnostic(node.name, key, message, level, node.now_ns,
                                                                       node.diags.counts[key]), deliver=False)
        return warn

    # -- messages -------------------------------------------------------------------------
    def _publish(self, node: _Node, topic: c.Topic, msg, deliver: bool = True) -> None:
        node.published.add(topic.name)
        if self.bag is not None:
            if topic.name not in self.bag.topics:
                self.bag.add_topic(topic.name, topic.type, True)
            stamp = msg.header.stamp if hasattr(msg, "header") else getattr(msg, "clock", None)
            self.bag.write(topic.name, self.t_ns if stamp is None else c.stamp_ns(stamp), self._serialize(msg))
        if topic.name in SERIES_TOPICS:
            self.kept.append((topic.name, self.t_ns, msg))
        if deliver:
            self.queue.append((topic, msg))

    def _deliver(self, messages: list) -> None:
        """Hand messages to their subscribers, and what they publish in turn, until nothing is left."""
        self.queue = list(messages)
        i = 0
        while i < len(self.queue):
            topic, msg = self.queue[i]
            i += 1
            subs = self.subscribers.get(topic.name, ())
            sim_reads = topic.name == c.ADVICE.name or topic.name in self.answers.force
            if not (subs or sim_reads):
                continue
            sample = _decoded(c.decoder(topic), msg)    # decoded once, read-only, for every reader
            for node, inp in subs:
                try:
                    tick = node.feed.sample(inp, sample, self.t_ns)
                    if tick is not None:
                        self._step(node, *tick)
                except Exception as exc:  # noqa: BLE001 - as LcNode's guard: reported, the node goes on
                    node.feed.warn(f"callback:{topic.name}", f"{type(exc).__name__}: {exc}", 2)
            if isinstance(sample, c.Refused) or not sim_reads:
                continue
            if topic.name == c.ADVICE.name:           # lc_sim's driver reads the advice; it answers the tick
                advise_driver(self.world, sample)
                if c.ADVICE.name in self.answers.stamp:
                    self.answers.on_advice(str(sample.t_ns))
            else:
                self.answers.on_force(topic.name, sample.t_ns, 0.0 if sample.force_n is None else sample.force_n, 0.0)

    def _step(self, node: _Node, t_ns: int, inputs: dict) -> None:
        t0 = time.process_time()
        node.now_ns = t_ns
        w = node.wiring
        out = w.session.step(t_ns, **inputs)
        for d in out.diags:
            node.feed.warn(d.key, d.message, d.level)
        msgs = w.encode(t_ns, out, self.how)
        node.cpu_s += time.process_time() - t0
        for topic, msg in msgs:
            self._publish(node, topic, msg)

    def _tick(self) -> bool:
        """Send the world's tick through the controllers; False when nobody answers it (a dropped frame)."""
        w, sim = self.world, self.sim_node
        tick = tick_messages(w, self.sc, self.faults, 0.0,
                             self.bag is not None and viz_due(w, self.steps_per_tick, self.tick_s,
                                                              self.sim.viz_period_s), self.how)
        self.t_ns = sim.now_ns = tick.t_ns
        warn = self._warner(sim)
        for d in tick.diags:
            warn(d.key, d.message, d.level)
        for topic, msg in tick.messages:
            self._publish(sim, topic, msg, deliver=False)
        self._deliver(tick.messages)
        return not tick.skip_answers

    # -- the run --------------------------------------------------------------------------
    def run(self) -> dict:
        w = self.world
        force = 0.0
        t0 = time.perf_counter()
        while not w.done:
            if self._tick():
                force = self.answers.close(self.answers.pending(self.t_ns))
            for _ in range(self.steps_per_tick):
                w.step(force)
                if w.done:
                    break
        self.wall_s = time.perf_counter() - t0
        self._tick()                    # the final state, as lc_sim publishes it
        w.close()
        result = run_stats(w, self.sc, self.tick_s, self.wall_s, self.answers.late, 0, self.faults, {"n": 0})
        self._publish(self.sim_node, c.SIM_RESULT, c.SIM_RESULT.msg(data=json.dumps(result)), deliver=False)
        self.result = result
        if self.bag is not None:
            self.bag.close()
        return result

    @property
    def code(self) -> int:
        """lc_sim's exit code: 1 on a collision or a failed integration, else 0."""
        w = self.world
        return 1 if (w.collision is not None or w.failure is not None) else 0

    def stats(self) -> dict[str, dict]:
        """Every node's stats file (what LcNode.finish writes), by node name."""
        out = {}
        for node in self.nodes:
            out[node.name] = {"node": node.name, "published": dict(node.published.counts),
                              "diagnostics": dict(node.diags.counts), "cpu_s": node.cpu_s, **node.wiring.stats()}
        sim = self.sim_node
        out[sim.name] = {"node": sim.name, "published": dict(sim.published.counts),
                         "diagnostics": dict(sim.diags.counts), "cpu_s": None, **self.result}
        if self.bag is not None:
            out[topology.RECORDER.name] = {"node": topology.RECORDER.name, "published": {}, "diagnostics": {},
                                        "recorded": self.bag.counts(), "bag_dir": str(self.bag.dir)}
        return out

    def series(self) -> dict:
        return series_of(self.kept)

    def node_stats(self) -> dict[str, dict]:
        """Each controller's stats (its wiring's: transitions, lane changes, dropped inputs ...) by node name."""
        return {n.name: n.wiring.stats() for n in self.nodes}

    def collision_figures(self) -> dict:
        """The ego's collision, if any (two traffic vehicles that ran into each other are ``traffic_collision``,
        not the ego's): when, with whom, and from where (behind, ahead or the side, by the other's position)."""
        w = self.world
        col = w.collision
        traffic_col = col is not None and col.a != 0      # two traffic vehicles (scripted) ran into each other
        if traffic_col:
            col = None
        where = None
        if col is not None:
            other = int(col.b if col.a == 0 else col.a)
            tr, k = w.traffic, w.k
            j = int(np.flatnonzero(tr.ids == other)[0])
            dx = tr.x[k][j] - w.s[X]
            where = "behind" if dx < -0.5 * self.sc.ego.length_m else "ahead" if dx > 0.5 * self.sc.ego.length_m \
                else "side"
        return {"collision": col is not None, "traffic_collision": bool(traffic_col),
                "collision_t_s": None if col is None else col.t_s,
                "collision_with": None if col is None else int(col.b), "collision_from": where}

    def summary(self, stats_dir: Path, wall_s: float) -> dict:
        """summary.json of the run, from the stats written into ``stats_dir``."""
        stats_dir.mkdir(parents=True, exist_ok=True)
        for name, st in self.stats().items():
            (stats_dir / f"{name}.json").write_text(json.dumps(st, indent=1))
        s = build_summary(self.sc, self.series(), stats_dir, wall_s=wall_s, sim_code=self.code, interrupted=False,
                          recorded=self.bag is not None, domain=None,
                          proc_codes={n.name: 0 for n in self.nodes}, checked=True)
        s["engine"] = "headless"
        return s


def run_headless(scenario: str, out: Path, seed: int = -1, record: bool = False, no_mpc: bool = False,
                 prog: str = "run_headless", profile: str | None = None, report: bool = True) -> int:
    """One scenario headless into run directory ``out`` (summary.json; with ``record`` the bag, launch.json,
    the run's params and report.png, as run_highway writes them).  Raises BadInput before anything starts."""
    from lc_record.results import write_results
    t0 = time.perf_counter()
    out.mkdir(parents=True, exist_ok=True)
    eng = Engine(scenario, seed, record=out / "bag" if record else None, no_mpc=no_mpc,
                 work_dir=out / "sumo" if record else None, profile=profile)
    if record:
        files = write_shared(out / "params", eng.shared)
        write_launch(out, {"scenario": eng.sc.name}, eng.overrides, files, {"engine": "headless"})
    eng.run()
    summary = eng.summary(out / "stats", time.perf_counter() - t0)
    return write_results(out, eng.sc, eng.acc, eng.series(), summary, prog, report=record and report)


def main(argv: list[str] | None = None) -> int:
    import argparse
    import sys
    from .config import add_profile_arg, check_out, default_out, seed_arg
    ap = argparse.ArgumentParser(prog="run_headless.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenario", default="thesis_ch2", help="scenario NAME (bringup/scenarios) or PATH")
    ap.add_argument("--out", help="run directory (default runs/<scenario>-<timestamp>-headless/)")
    ap.add_argument("--seed", type=seed_arg, default=-1, help="random seed 0..2^31-1 (default -1: the scenario's)")
    ap.add_argument("--record", action="store_true", help="write the bag and the report, as run_highway does")
    ap.add_argument("--no-mpc", action="store_true", help="without lc_mpc (as run_highway --no-mpc)")
    add_profile_arg(ap)
    args = ap.parse_args(argv)
    try:
        name = prepare(args.scenario, profile=args.profile)[0].name
    except BadInput as exc:
        print(f"run_headless: {exc}", file=sys.stderr)
        return 2
    out = Path(args.out) if args.out else default_out(name + "-headless")
    bad = check_out(out)
    if bad:
        print(f"run_headless: {bad}", file=sys.stderr)
        return 2
    return run_headless(args.scenario, out, args.seed, args.record, args.no_mpc, profile=args.profile)
