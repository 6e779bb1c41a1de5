"""run_highway: start the node graph for one scenario, run it, shut it down, summarise.

Every node is its own process (``python -m <module> --ros-args ...``) in its own
session, so a Ctrl-C reaches only this launcher, which then stops the graph in
order: the simulator first (it publishes its final state), the controllers, and
the recorder last (it drains what is in flight and closes the bag).  Children get
SIGTERM if the launcher dies (PR_SET_PDEATHSIG), so no orphan is left.

Exit codes: 0 run complete and expectations met, 1 collision or failed
expectation, 2 bad input (scenario or parameters), 3 the graph did not start.
"""
from __future__ import annotations

import argparse
import ctypes
import datetime as _dt
import fcntl
import json
import os
import random
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

from lc_acc.core import AccParams
from lc_common.params import ParamError, build, load_yaml
from lc_common.road import RoadParams
from lc_common.rosnode import ros_environment
from lc_common.vehicle import VehicleParams
from lc_sim import scenario as scn

from . import graph

DOMAIN_LOCK_DIR = Path(tempfile.gettempdir()) / "lc_highway_domains"
STOP_TIMEOUT_S = 15.0


def _pdeathsig() -> None:  # runs in the child between fork and exec
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except OSError:
        pass


def loopback_port_free(port: int, kind: int = socket.SOCK_DGRAM) -> bool:
    """``port`` (UDP, or TCP with ``kind`` SOCK_STREAM) can be bound on 127.0.0.1."""
    with socket.socket(socket.AF_INET, kind) as s:
        try:
            s.bind(("127.0.0.1", port))
        except OSError:
            return False
    return True


def _domain_port_free(domain: int) -> bool:
    """Fast DDS unicast metatraffic port of participant 0 in ``domain`` is free on loopback."""
    return loopback_port_free(7400 + 250 * domain + 10)


def claim_domain() -> tuple[int, object | None]:
    """ROS_DOMAIN_ID from the environment, or a free one held by a lock file for this run."""
    if os.environ.get("ROS_DOMAIN_ID"):
        raw = os.environ["ROS_DOMAIN_ID"]
        if not (raw.isdigit() and 0 <= int(raw) <= 232):
            raise ValueError(f"ROS_DOMAIN_ID={raw[:20]!r}: must be a whole number 0..232")
        return int(raw), None
    DOMAIN_LOCK_DIR.mkdir(exist_ok=True)
    start = random.SystemRandom().randrange(1, 101)
    for i in range(100):
        d = 1 + (start + i) % 100
        fh = open(DOMAIN_LOCK_DIR / f"{d}.lock", "w")
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            fh.close()
            continue
        if _domain_port_free(d):
            return d, fh
        fh.close()
    raise RuntimeError("no free ROS domain in 1..100")


def default_out(name: str) -> Path:
    stamp = _dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    base = Path.cwd() / "runs" / f"{name}-{stamp}"
    out, n = base, 1
    while out.exists():
        n += 1
        out = base.with_name(f"{base.name}-{n}")
    return out


class Graph:
    """The child processes of one run."""

    def __init__(self, out: Path, env: dict[str, str]):
        self.out, self.env = out, env
        self.procs: dict[str, subprocess.Popen] = {}
        (out / "logs").mkdir(parents=True, exist_ok=True)

    def start(self, spec: graph.NodeSpec, overrides: dict[str, object], shared: dict[str, Path] | None = None,
              params_dir: Path | None = None) -> None:
        """``shared``: the files of the shared descriptions (road, vehicle) this run uses; ``params_dir``: where
        the node's params file is (default bringup/params)."""
        cmd = [sys.executable, "-m", spec.module, "--ros-args"]
        params_file = spec.params_file if params_dir is None else params_dir / spec.params_file.name
        if params_file.exists():
            cmd += ["--params-file", str(params_file)]
        files = {"road": graph.ROAD_PARAMS, "vehicle": graph.VEHICLE_PARAMS} | (shared or {})
        for name in spec.shared:
            cmd += ["--params-file", str(files[name])]
        for k, v in overrides.items():
            cmd += ["-p", f"{k}:={_ros_value(v)}"]
        log = open(self.out / "logs" / f"{spec.name}.log", "w")
        self.procs[spec.name] = subprocess.Popen(cmd, env=self.env, stdout=log, stderr=subprocess.STDOUT,
                                                 stdin=subprocess.DEVNULL, start_new_session=True,
                                                 preexec_fn=_pdeathsig)

    def stop(self, *names: str, timeout: float = STOP_TIMEOUT_S) -> int | None:
        """SIGINT to all ``names`` at once, then wait for each (SIGKILL after ``timeout``)."""
        procs = [self.procs[n] for n in names if n in self.procs]
        for p in procs:
            if p.poll() is None:
                p.send_signal(signal.SIGINT)
        end = time.monotonic() + timeout
        for p in procs:
            try:
                p.wait(max(0.0, end - time.monotonic()))
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        return procs[-1].returncode if procs else None

    def shutdown(self, controllers) -> None:
        """The end of a run: the controllers (SIGINT, all at once), then the recorder (it drains what is in
        flight), then SIGKILL for anything left."""
        self.stop(*(c.name for c in controllers))
        self.stop(graph.RECORDER.name)
        self.kill_all()

    def exited(self) -> dict[str, int]:
        return {n: p.returncode for n, p in self.procs.items() if p.poll() is not None}

    def kill_all(self) -> None:
        for p in self.procs.values():
            if p.poll() is None:
                p.kill()
                p.wait()


def _ros_value(v: object) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return v if v else "''"
    return repr(v)


def shared_params(sc) -> dict[str, dict]:
    """The road and the ego of this run, validated: the shipped road.yaml / vehicle.yaml with the scenario's
    road (lanes, lane width) and ego size.  Every node reads these (``road.*``, ``vehicle.*``)."""
    road = load_yaml(str(graph.ROAD_PARAMS), "").get("road", {}) | {"lanes": sc.lanes, "lane_width_m": sc.lane_width_m}
    vehicle = load_yaml(str(graph.VEHICLE_PARAMS), "").get("vehicle", {}) | {"length_m": sc.ego.length_m,
                                                                             "width_m": sc.ego.width_m}
    build(RoadParams, road, owner=f"{sc.path}: road")
    build(VehicleParams, vehicle, owner=f"{sc.path}: ego")
    return {"road": road, "vehicle": vehicle}


def write_shared(directory: Path, shared: dict[str, dict]) -> dict[str, Path]:
    """The shared descriptions as ROS params files (``/**: ros__parameters: {road: ...}``) in ``directory``."""
    directory.mkdir(parents=True, exist_ok=True)
    files = {}
    for name, values in shared.items():
        files[name] = directory / f"{name}.yaml"
        files[name].write_text(yaml.safe_dump({"/**": {"ros__parameters": {name: values}}}, sort_keys=False),
                               encoding="utf-8")
    return files


def acc_params(sc) -> AccParams:
    """lc_acc's ``acc.`` parameters of this run (its params file with the scenario's time gap), validated."""
    values = load_yaml(str(graph.ACC.params_file), graph.ACC.name).get("acc", {})
    if sc.time_gap_s:
        values = values | {"time_gap_s": sc.time_gap_s}
    return build(AccParams, values, owner=f"{sc.path}: ego.time_gap_s -> lc_acc.acc")


def check_envelope(acc: AccParams, tick_s: float, vehicle: dict, mpc_file: Path = graph.MPC.params_file) -> None:
    """lc_mpc's own bounds must lie inside lc_acc's safety envelope, or lc_acc would refuse its commands."""
    from lc_mpc.core import MpcParams
    mpc = build(MpcParams, load_yaml(str(mpc_file), graph.MPC.name).get("mpc", {}) | {"tick_s": tick_s},
                owner=f"{mpc_file}: lc_mpc.mpc")
    mass = build(VehicleParams, vehicle).mass_kg
    jerk = mpc.df_max_n / (mass * tick_s)
    jerk = min(jerk, mpc.jerk_max_mps3) if mpc.jerk_max_mps3 > 0 else jerk
    for name, value, ok, bound in (("a_max_mps2", mpc.a_max_mps2, mpc.a_max_mps2 <= acc.envelope_a_max_mps2,
                                    f"lc_acc's acc.envelope_a_max_mps2 {acc.envelope_a_max_mps2:g}"),
                                   ("a_min_mps2", mpc.a_min_mps2, mpc.a_min_mps2 >= acc.emergency_a_min_mps2,
                                    f"lc_acc's acc.emergency_a_min_mps2 {acc.emergency_a_min_mps2:g}"),
                                   ("jerk_max_mps3", jerk, jerk <= acc.envelope_jerk_mps3,
                                    f"lc_acc's acc.envelope_jerk_mps3 {acc.envelope_jerk_mps3:g} (with df_max_n)")):
        if not ok:
            raise ParamError(f"{mpc_file}: lc_mpc.mpc", name, value, f"outside {bound}: lc_acc would "
                                                                                   "refuse lc_mpc's commands")


def node_overrides(sc, tick_s: float) -> dict:
    """Per controller node, the parameters bringup derives from the scenario beyond the shared road and vehicle
    files: the control period (lc_sim's tick_s) and the driver's time gap."""
    return {
        graph.MPC: {"mpc.tick_s": tick_s},
        graph.ACC: {"tick_s": tick_s, **({"acc.time_gap_s": sc.time_gap_s} if sc.time_gap_s else {})},
    }


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text[:20]!r} is not a whole number") from None
    if not -1 <= value <= 2 ** 31 - 1:
        raise argparse.ArgumentTypeError(f"{value} is outside -1..2^31-1")
    return value


class BadInput(Exception):
    """A scenario, parameter or argument refused before anything starts (exit 2)."""


def prepare(scenario, realtime: bool = False, person: bool = False):
    """The scenario (a NAME, a PATH or a parsed Scenario) and the parameters of a run, validated before anything
    starts: (scenario, SimParams, AccParams, shared road and vehicle); BadInput with the file, the key and the
    reason.  ``person``: bringup/drive.py's run, where a person at the page drives (any other run refuses a
    scenario whose driver is ``person``: nobody would steer)."""
    from lc_sim.params import SimParams
    try:
        sc = scenario if isinstance(scenario, scn.Scenario) else scn.load(scenario)
        sim = build(SimParams, load_yaml(str(graph.SIM.params_file), graph.SIM.name), owner=str(graph.SIM.params_file))
        acc = acc_params(sc)
        shared = shared_params(sc)
        check_envelope(acc, sim.tick_s, shared["vehicle"])
        ratio = sim.tick_s / sc.dt_s
        if abs(ratio - round(ratio)) > 1e-6:
            raise scn.ScenarioError(sc.path, "dt_s", f"{sc.dt_s} s does not divide lc_sim's tick_s {sim.tick_s} s")
    except scn.ScenarioError as exc:
        raise BadInput(f"bad scenario: {exc}") from None
    except ParamError as exc:
        raise BadInput(f"bad parameter: {exc}") from None
    if sc.traffic.engine == "sumo":
        from lc_sim.sumo import SumoError, sumo_home
        try:
            sumo_home()
        except SumoError as exc:       # the optional extra is not installed: refused before anything starts
            raise BadInput(f"bad scenario: {sc.path}: traffic.engine: {exc}") from None
    if sc.faults.odom_delay_s > 0 and not realtime:
        # in lock-step the simulator waits for every answer: a wall-clock delay would only slow the run
        raise BadInput(f"bad scenario: {sc.path}: faults.odom_delay_s: a delay needs --realtime")
    if sc.driver.person and not person:
        raise BadInput(f"bad scenario: {sc.path}: driver.lane_change: person: a person drives it with "
                       "bringup/drive.py (here nobody would steer)")
    return sc, sim, acc, shared


def check_out(out: Path) -> str | None:
    """Why ``out`` cannot be a run directory, or None."""
    if out.exists() and not out.is_dir():
        return f"--out {out}: exists and is not a directory"
    if out.exists() and any(out.iterdir()):
        return f"--out {out}: directory exists and is not empty"
    return None


def write_results(out: Path, sc, acc: AccParams, series: dict | None, summary: dict, prog: str,
                  report: bool = True) -> int:
    """summary.json and, with a series and ``report``, report.png; prints the headline; the exit code."""
    (out / "summary.json").write_text(json.dumps(summary, indent=1))
    if report and summary["series_ok"]:
        from .report import write_report
        write_report(series, out / "report.png", sc, summary, time_gap_s=acc.time_gap_s,
                     accel_bounds_mps2=(acc.a_max_mps2, acc.a_min_mps2))
    code = summary["exit_code"]
    print(f"{prog}: {summary['headline']} (exit {code}); {out}")
    return code


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(prog="run_highway.py", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", default="thesis_ch2", help="scenario NAME (bringup/scenarios) or PATH")
    ap.add_argument("--out", help="run directory (default runs/<scenario>-<timestamp>/)")
    ap.add_argument("--realtime", action="store_true", help="pace the simulation to the wall clock")
    ap.add_argument("--no-record", action="store_true", help="do not record a bag (no report either)")
    ap.add_argument("--seed", type=_seed, default=-1, help="random seed 0..2^31-1 (default -1: the scenario's)")
    ap.add_argument("--quiet", action="store_true", help="print only the summary line")
    ap.add_argument("--executor", choices=("single", "events"), default="events",
                    help="rclpy executor of every node: the EventsExecutor (default: thesis_ch2 1.3-1.7x faster, "
                         "half the CPU, same results) or the SingleThreadedExecutor (see bench/bench_graph.py)")
    ap.add_argument("--sumo-gui", action="store_true",
                    help="a SUMO scenario's traffic in sumo-gui (needs a display; not needed for tests)")
    ap.add_argument("--no-mpc", action="store_true",
                    help="without lc_mpc: lc_acc's fallback law drives the lane changes (for comparison)")
    return ap.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    # Ctrl-C / SIGINT stops the run however it was started: a shell starts background jobs
    # with SIGINT ignored, and Python then leaves it ignored (seen: a test suite run with `&`)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    args = parse_args(argv)
    try:
        sc, sim, acc, shared = prepare(args.scenario, args.realtime)
    except BadInput as exc:
        print(f"run_highway: {exc}", file=sys.stderr)
        return 2
    out = Path(args.out) if args.out else default_out(sc.name)
    bad = check_out(out)
    if bad:
        print(f"run_highway: {bad}", file=sys.stderr)
        return 2
    return run_graph(sc, sim, acc, shared, out, args)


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
    controllers = [c for c in graph.CONTROLLERS if not (args.no_mpc and c is graph.MPC)]
    extras = [spec for spec, _ in extra]
    expected = [c.name for c in controllers + extras] + ([] if args.no_record else [graph.RECORDER.name])
    g = Graph(out, env)
    t_wall = time.perf_counter()
    interrupted = False
    sim_code = None
    failures: dict[str, dict] = {}      # optional nodes that died during the run
    died: dict[str, dict] = {}          # required nodes that died before the run was over
    try:
        ex = {"executor": args.executor}
        if not args.no_record:
            g.start(graph.RECORDER, {**ex, "bag_dir": str(out / "bag"), "stats_dir": str(stats),
                                     "topics": ",".join(graph.all_topics([graph.SIM, graph.RECORDER] + controllers + extras))})
        shared_files = write_shared(out / "params", shared)
        overrides = node_overrides(sc, tick)
        # paced to the wall clock an input can be late: every controller says so (late_warn_s)
        common = {**ex, **({"late_warn_s": 0.025} if args.realtime else {})}
        for spec in controllers:
            overrides.setdefault(spec, {}).update(common)
        if args.no_mpc:
            overrides[graph.ACC]["use_mpc"] = False
        if args.realtime:
            # paced to the wall clock a late solve is a late command: bound it (lc_mpc then falls
            # back); in lock-step a wall-clock limit would make the result depend on the machine's load
            overrides[graph.MPC]["mpc.time_limit_s"] = 0.02
        # what each node was started with beyond its params file: replay_bag --through repeats it
        (out / "launch.json").write_text(json.dumps(
            {"scenario": sc.name, "nodes": {c.name: overrides.get(c, {}) for c in controllers},
             "shared": {k: str(v.relative_to(out)) for k, v in shared_files.items()}}, indent=1))
        for spec in controllers:
            g.start(spec, {"stats_dir": str(stats), "use_sim_time": True, **overrides.get(spec, {})}, shared_files)
        for spec, over in extra:
            g.start(spec, {**ex, "stats_dir": str(stats), **over}, shared_files)
        sumo = {"work_dir": str(out / "sumo"), "sumo_gui": args.sumo_gui} if sc.traffic.engine == "sumo" else {}
        g.start(graph.SIM, {**ex, "scenario": str(Path(sc.path).resolve()), "stats_dir": str(stats),
                            "seed": args.seed, "realtime": args.realtime, "expected_nodes": ",".join(expected),
                            **sumo, **(sim_overrides or {})}, shared_files)
        if not args.quiet:
            print(f"{prog}: {sc.name} ({sc.duration_s:g} s) on ROS domain {domain} -> {out}")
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

    from .summary import build_summary, load_series  # only after the run: keeps start-up light
    # a required node that did not end cleanly (killed, crashed, or had to be killed at the stop) fails the run
    codes = g.exited()
    for n, c in codes.items():
        if n != graph.SIM.name and n not in failures and c not in (0, 2) and n not in died:
            died[n] = {"exit_code": c, "wall_s": None}
    salvaged = None
    bag = out / "bag"
    if not args.no_record and graph.RECORDER.name in died and bag.is_dir() and any(bag.glob("*.mcap")):
        from .bag import salvage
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
