"""run_highway: start the node graph for one scenario, run it, shut it down, summarise.

The processes are started and stopped by :mod:`lc_run.process` (see there for the order and the signals); the
scenario's parameters come from :mod:`lc_run.config`; the summary and report from :mod:`lc_record`.

Exit codes: 0 run complete and expectations met, 1 collision or failed
expectation, 2 bad input (scenario or parameters), 3 the graph did not start.
"""
from __future__ import annotations

import argparse
import importlib
import os
import signal
import sys
import threading
import time
from pathlib import Path

from lc_common.rosnode import ros_environment
from lc_record.results import write_results

from . import topology
from .config import BadInput, add_profile_arg, check_out, default_out, node_overrides, prepare, seed_arg, write_launch, write_shared
from .process import Graph, claim_domain


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(prog="run_highway.py", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", default="thesis_ch2", help="scenario NAME (bringup/scenarios) or PATH")
    ap.add_argument("--out", help="run directory (default runs/<scenario>-<timestamp>/)")
    ap.add_argument("--realtime", action="store_true", help="pace the simulation to the wall clock")
    ap.add_argument("--no-record", action="store_true", help="do not record a bag (no report either)")
    ap.add_argument("--seed", type=seed_arg, default=-1, help="random seed 0..2^31-1 (default -1: the scenario's)")
    ap.add_argument("--quiet", action="store_true", help="print only the summary line")
    ap.add_argument("--executor", choices=("single", "events"), default="events",
                    help="rclpy executor of every node: the EventsExecutor (default: thesis_ch2 1.3-1.7x faster, "
                         "half the CPU, same results) or the SingleThreadedExecutor (see bench/bench_topology.py)")
    ap.add_argument("--sumo-gui", action="store_true",
                    help="a SUMO scenario's traffic in sumo-gui (needs a display; not needed for tests)")
    ap.add_argument("--no-mpc", action="store_true",
                    help="without lc_mpc: lc_acc's fallback law drives the lane changes (for comparison)")
    add_profile_arg(ap)
    return ap.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    # Ctrl-C / SIGINT stops the run however it was started: a shell starts background jobs
    # with SIGINT ignored, and Python then leaves it ignored (seen: a test suite run with `&`)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    args = parse_args(argv)
    try:
        sc, sim, acc, shared = prepare(args.scenario, args.realtime, profile=args.profile)
    except BadInput as exc:
        print(f"run_highway: {exc}", file=sys.stderr)
        return 2
    out = Path(args.out) if args.out else default_out(sc.name)
    bad = check_out(out)
    if bad:
        print(f"run_highway: {bad}", file=sys.stderr)
        return 2
    return run_graph(sc, sim, acc, shared, out, args)


#: what the end of a run imports (the summary, the judges' filter, the report): 1.4 s of CPU here
END_OF_RUN_MODULES = ("lc_record.summary", "scipy.signal", "matplotlib", "lc_record.report")


def warm_up(modules=END_OF_RUN_MODULES) -> threading.Thread:
    """Import ``modules`` in a thread at the lowest CPU priority while the graph runs, so the run's end does not
    wait for them: the nodes run first (the thread's nice is 19 on Linux; elsewhere it just runs), and a
    module the main thread needs before the thread got to it is imported there as usual (Python's import
    lock).  Lock-step runs do not depend on the machine's load, so the bag is the same."""
    def body():
        try:
            os.setpriority(os.PRIO_PROCESS, threading.get_native_id(), 19)
        except (AttributeError, OSError):
            pass
        for m in modules:
            try:
                if m == "matplotlib":
                    importlib.import_module(m).use("Agg")
                    m = "matplotlib.pyplot"
                importlib.import_module(m)
            except Exception:  # noqa: BLE001 - the run's end imports it again and says what is wrong
                return
    t = threading.Thread(target=body, name="warm_up", daemon=True)
    t.start()
    return t


def run_graph(sc, sim, acc, shared, out: Path, args, prog: str = "run_highway", extra=(),
              sim_overrides: dict | None = None, ctrl_c_ends: bool = False) -> int:
    """Run the graph for a prepared scenario into ``out``; the exit code.  ``args``: run_highway's options
    (realtime, no_record, seed, quiet, executor, sumo_gui, no_mpc).  ``extra``: (NodeSpec, overrides) of nodes
    beyond the controllers (bringup/drive.py's lc_web): lc_sim waits for them to be ready, the recorder records
    what they publish, and when one ends (the person quit) the run ends, cleanly if it exited 0.  With
    ``ctrl_c_ends`` a Ctrl-C is the end of the run as the person chose it (drive.py), not an interruption."""
    try:
        domain, lock = claim_domain()
    except (ValueError, RuntimeError) as exc:
        print(f"{prog}: {exc}", file=sys.stderr)
        return 2
    env = ros_environment()
    env["ROS_DOMAIN_ID"] = str(domain)
    env.setdefault("RCUTILS_LOGGING_BUFFERED_STREAM", "1")
    stats = out / "stats"
    tick = sim.tick_s
    controllers = [c for c in topology.CONTROLLERS if not (args.no_mpc and c is topology.MPC)]
    extras = [spec for spec, _ in extra]
    expected = [c.name for c in controllers + extras] + ([] if args.no_record else [topology.RECORDER.name])
    g = Graph(out, env)
    t_wall = time.perf_counter()
    interrupted = False
    sim_code = None
    failures: dict[str, dict] = {}      # optional nodes that died during the run
    died: dict[str, dict] = {}          # required nodes that died before the run was over
    try:
        ex = {"executor": args.executor}
        if not args.no_record:
            g.start(topology.RECORDER, {**ex, "bag_dir": str(out / "bag"), "stats_dir": str(stats),
                                     "topics": ",".join(topology.all_topics([topology.SIM, topology.RECORDER] + controllers + extras))})
        shared_files = write_shared(out / "params", shared)
        overrides = node_overrides(sc, tick)
        # paced to the wall clock an input can be late: every controller says so (late_warn_s)
        common = {**ex, **({"late_warn_s": 0.025} if args.realtime else {})}
        for spec in controllers:
            overrides.setdefault(spec, {}).update(common)
        if args.no_mpc:
            overrides[topology.ACC]["use_mpc"] = False
        if args.realtime:
            # paced to the wall clock a late solve is a late command: bound it (lc_mpc then falls
            # back); in lock-step a wall-clock limit would make the result depend on the machine's load
            overrides[topology.MPC]["mpc.time_limit_s"] = 0.02
        # what each node was started with beyond its params file: replay_bag --through repeats it
        write_launch(out, {"scenario": sc.name}, {c.name: overrides.get(c, {}) for c in controllers}, shared_files)
        for spec in controllers:
            g.start(spec, {"stats_dir": str(stats), "use_sim_time": True, **overrides.get(spec, {})}, shared_files)
        for spec, over in extra:
            g.start(spec, {**ex, "stats_dir": str(stats), **over}, shared_files)
        sumo = {"work_dir": str(out / "sumo"), "sumo_gui": args.sumo_gui} if sc.traffic.engine == "sumo" else {}
        g.start(topology.SIM, {**ex, "scenario": str(Path(sc.path).resolve()), "stats_dir": str(stats),
                            "seed": args.seed, "realtime": args.realtime, "expected_nodes": ",".join(expected),
                            **sumo, **(sim_overrides or {})}, shared_files)
        if not args.quiet:
            print(f"{prog}: {sc.name} ({sc.duration_s:g} s) on ROS domain {domain} -> {out}")
        warm_up(END_OF_RUN_MODULES if not args.no_record else END_OF_RUN_MODULES[:1])
        optional = {c.name for c in controllers if c.optional}
        while True:
            codes = g.exited()
            if "lc_sim" in codes:
                sim_code = codes["lc_sim"]
                break
            ended = {n: codes[n] for n in codes if n in {e.name for e in extras}}
            if ended:
                for n, code in ended.items():
                    if code != 0:
                        died[n] = {"exit_code": code, "wall_s": time.perf_counter() - t_wall}
                        print(f"{prog}: {n} exited ({code}); see {out / 'logs'}", file=sys.stderr)
                print(f"{prog}: {', '.join(ended)} ended the run", file=sys.stderr)
                sim_code = g.stop("lc_sim")
                break
            for n in sorted(set(codes) & optional - set(failures)):
                failures[n] = {"exit_code": codes[n], "wall_s": time.perf_counter() - t_wall}
                print(f"{prog}: {n} exited ({codes[n]}); going on without it (see {out / 'logs'})",
                      file=sys.stderr)
            dead = {n: c for n, c in codes.items() if n != "lc_sim" and n not in optional and n not in died}
            if dead:
                died.update({n: {"exit_code": c, "wall_s": time.perf_counter() - t_wall} for n, c in dead.items()})
                print(f"{prog}: node(s) exited early: {dead}; see {out / 'logs'}", file=sys.stderr)
                sim_code = g.stop("lc_sim")
                break
            time.sleep(0.05)
    except KeyboardInterrupt:
        interrupted = not ctrl_c_ends
        print(f"{prog}: {'interrupted' if interrupted else 'Ctrl-C: the end of the run'}, stopping the graph",
              file=sys.stderr)
        sim_code = g.stop("lc_sim")
    finally:
        g.shutdown(controllers + extras)
        if lock is not None:
            lock.close()
    wall = time.perf_counter() - t_wall

    from lc_record.summary import build_summary, load_series  # only after the run: keeps start-up light
    # a required node that did not end cleanly (killed, crashed, or had to be killed at the stop) fails the run
    codes = g.exited()
    for n, c in codes.items():
        if n != topology.SIM.name and n not in failures and c not in (0, 2) and n not in died:
            died[n] = {"exit_code": c, "wall_s": None}
    salvaged = None
    bag = out / "bag"
    if not args.no_record and topology.RECORDER.name in died and bag.is_dir() and any(bag.glob("*.mcap")):
        from lc_record.bag import salvage
        try:
            salvaged = salvage(bag)
            print(f"{prog}: the recorder died; its bag was salvaged: {salvaged['messages']} messages up to "
                  f"{salvaged['last_log_time_s']} s (the rest is lost)", file=sys.stderr)
        except Exception as exc:  # noqa: BLE001 - the run says the bag is lost instead
            salvaged = {"lost": f"{type(exc).__name__}: {exc}"}
            print(f"{prog}: the recorder died and its bag is lost: {salvaged['lost']}", file=sys.stderr)
    series, bag_error = None, None
    if not args.no_record:
        try:
            series = load_series(out / "bag")
        except Exception as exc:  # noqa: BLE001 - a damaged bag still gets a summary
            bag_error = f"could not read the bag: {exc}"
    summary = build_summary(sc, series, stats, wall_s=wall, sim_code=sim_code, interrupted=interrupted,
                            recorded=not args.no_record, domain=domain, proc_codes=codes,
                            bag_error=bag_error, node_failures=failures, died=died, bag_salvaged=salvaged)
    return write_results(out, sc, acc, series, summary, prog)


if __name__ == "__main__":
    sys.exit(main())
