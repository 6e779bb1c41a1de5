"""run_stack: the controller nodes for a vehicle (or another simulator), in real time and ``latest`` mode.

Starts lc_perception, lc_maneuver, lc_planner, lc_mpc and lc_acc (no lc_sim) with the params files of
``--params-dir``, one road file and one vehicle file (the formats of bringup/params/road.yaml and
vehicle.yaml), says which topics it waits for and which it publishes, records a bag if asked, and stops
cleanly on Ctrl-C (or SIGTERM).  A controller that dies fails the run loudly (exit 1, its name).

Exit codes: 0 stopped by Ctrl-C / SIGTERM (or after --duration-s) with every node clean, 1 a node died, 2 bad
input (a file, a key, a value).
"""
from __future__ import annotations

import argparse
import datetime as _dt
import signal
import sys
import time
from pathlib import Path

from lc_acc.core import AccParams
from lc_common import contract as c
from lc_common.params import ParamError, build
from lc_common.road import RoadParams
from lc_common.rosnode import ros_environment
from lc_common.vehicle import VehicleParams
from lc_sim.scenario import ScenarioError, read_yaml

from . import topology
from .config import add_profile_arg, check_envelope, profile_overrides, write_launch, write_shared
from .process import Graph, claim_domain

#: what a vehicle publishes for the stack, and what the stack publishes for it
VEHICLE_INPUTS = (c.ODOM, c.DRIVER, c.SENSING)
STACK_OUTPUTS = (c.CONTROL_CMD, c.CONTROL_ACCEL, c.ACC_STATE, c.ACC_STATUS, c.MANEUVER_STATE, c.ADVICE, c.REQUEST,
                 c.TRAJECTORY, c.MPC_CMD, c.PERCEPTION, c.DIAGNOSTICS)


class StackError(ValueError):
    """A bad file, key or value (exit 2)."""


def _ros_parameters(path: Path) -> dict:
    """The ``ros__parameters`` of a ROS params file with one section (``/**`` or the node's name), read
    defensively (bounded size, UTF-8, no aliases, no duplicate keys)."""
    try:
        doc = read_yaml(path)
    except ScenarioError as exc:
        raise StackError(str(exc)) from None
    sections = list(doc.values()) if isinstance(doc, dict) else []
    if len(sections) != 1 or not isinstance(sections[0], dict) or \
            not isinstance(sections[0].get("ros__parameters"), dict):
        raise StackError(f"{path}: <file>: expected one section `<node or /**>: ros__parameters: {{...}}`")
    return sections[0]["ros__parameters"]


def _section(path: Path, name: str) -> dict:
    params = _ros_parameters(path)
    if not isinstance(params.get(name), dict):
        raise StackError(f"{path}: {name}: missing (the format of bringup/params/{name}.yaml: "
                         f"`/**: ros__parameters: {name}: {{...}}`)")
    return params[name]


def _refusal(exc: ParamError) -> StackError:
    return StackError(f"{exc.owner}: {exc.name}: {exc.value!r}: {exc.reason}")


def load_shared(road_file: Path, vehicle_file: Path) -> dict[str, dict]:
    shared = {"road": _section(road_file, "road"), "vehicle": _section(vehicle_file, "vehicle")}
    for (name, cls), f in zip((("road", RoadParams), ("vehicle", VehicleParams)), (road_file, vehicle_file)):
        try:
            build(cls, shared[name], owner=f"{f}: {name}")
        except ParamError as exc:
            raise _refusal(exc) from None
    return shared


def check_params_dir(params_dir: Path, vehicle: dict, tick_s: float) -> None:
    """Every controller's params file exists and is readable; lc_acc's values are valid and lc_mpc's bounds lie
    inside its envelope (each node checks the rest of its own at start: exit 2 and the reason)."""
    read = {}
    for spec in topology.CONTROLLERS:
        f = params_dir / spec.params_file.name
        if not f.is_file():
            raise StackError(f"{f}: <file>: missing (--params-dir must hold every controller's params file)")
        read[spec.name] = _ros_parameters(f)
    f = params_dir / topology.ACC.params_file.name
    try:
        acc = build(AccParams, read[topology.ACC.name].get("acc", {}), owner=f"{f}: lc_acc.acc")
        check_envelope(acc, tick_s, vehicle, params_dir / topology.MPC.params_file.name)
    except ParamError as exc:
        raise _refusal(exc) from None


def _stop(*_) -> None:
    raise KeyboardInterrupt  # SIGTERM stops the stack as Ctrl-C does


def parse_args(argv):
    ap = argparse.ArgumentParser(prog="run_stack.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("--road", type=Path, default=topology.ROAD_PARAMS, help="road file (default bringup/params/road.yaml)")
    ap.add_argument("--vehicle", type=Path, default=topology.VEHICLE_PARAMS,
                    help="vehicle file (default bringup/params/vehicle.yaml)")
    ap.add_argument("--params-dir", type=Path, default=topology.PARAMS_DIR,
                    help="the controllers' params files (default bringup/params)")
    ap.add_argument("--record", type=Path, metavar="DIR", help="record a bag into DIR/bag (DIR new or empty)")
    ap.add_argument("--tick-s", type=float, default=0.05, help="the control period [s] (default 0.05)")
    ap.add_argument("--use-sim-time", action="store_true", help="the nodes follow /clock (a simulator's)")
    ap.add_argument("--no-mpc", action="store_true", help="without lc_mpc: lc_acc's fallback drives lane changes")
    ap.add_argument("--resistance-observer-s", type=float, default=0.3,
                    help="lc_acc's resistance observer time constant [s] (default 0.3; 0 = off: the vehicle is "
                         "exactly eq. 2.1.1 with the vehicle file)")
    ap.add_argument("--duration-s", type=float, default=0.0, help="stop after this long (default 0: until Ctrl-C)")
    add_profile_arg(ap, "regulation")
    return ap.parse_args(argv)


def main(argv=None) -> int:
    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGTERM, _stop)
    a = parse_args(argv)
    try:
        if not 0.005 <= a.tick_s <= 1.0:
            raise StackError(f"--tick-s: {a.tick_s}: outside [0.005, 1] s")
        if not 0 <= a.resistance_observer_s <= 10:
            raise StackError(f"--resistance-observer-s: {a.resistance_observer_s}: outside [0, 10] s")
        if not 0 <= a.duration_s <= 1e6:
            raise StackError(f"--duration-s: {a.duration_s}: outside [0, 1e6] s")
        shared = load_shared(a.road, a.vehicle)
        check_params_dir(a.params_dir, shared["vehicle"], a.tick_s)
        try:
            profile = profile_overrides(a.profile)
        except ScenarioError as exc:
            raise StackError(str(exc)) from None
        if a.record is not None and a.record.exists() and (not a.record.is_dir() or any(a.record.iterdir())):
            raise StackError(f"--record {a.record}: exists and is not an empty directory")
        domain, lock = claim_domain()
    except (StackError, ValueError, RuntimeError) as exc:
        print(f"run_stack: {exc}", file=sys.stderr)
        return 2
    stamp = _dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    out = a.record if a.record is not None else Path.cwd() / "runs" / f"stack-{stamp}"
    env = ros_environment() | {"ROS_DOMAIN_ID": str(domain)}
    controllers = [s for s in topology.CONTROLLERS if not (a.no_mpc and s is topology.MPC)]
    g = Graph(out, env)
    files = write_shared(out / "params", shared)
    overrides = {"input_sync": "latest", "use_sim_time": a.use_sim_time, "late_warn_s": a.tick_s / 2,
                 "stats_dir": str(out / "stats")}
    per_node = {topology.MPC.name: {"mpc.tick_s": a.tick_s, "mpc.time_limit_s": min(0.02, 0.4 * a.tick_s)},
                # a vehicle is not eq. 2.1.1 with vehicle.yaml: the resistance observer closes the loop on the
                # measured speed (bounds and time gap on the acceleration the ego shows)
                topology.ACC.name: {"tick_s": a.tick_s, "acc.resistance_observer_s": a.resistance_observer_s,
                                 **({"use_mpc": False} if a.no_mpc else {})}}
    for spec, values in profile.items():      # --profile (regulation: the files as shipped)
        per_node[spec.name] = values | per_node.get(spec.name, {})
    write_launch(out, {"stack": True}, {s.name: overrides | per_node.get(s.name, {}) for s in controllers}, files)
    code = 0
    try:
        if a.record is not None:
            g.start(topology.RECORDER, {"bag_dir": str(out / "bag"), "stats_dir": str(out / "stats"),
                                     "topics": ",".join(t.name for t in VEHICLE_INPUTS)})
        for spec in controllers:
            g.start(spec, overrides | per_node.get(spec.name, {}), files, a.params_dir)
        print(f"run_stack: {', '.join(s.name for s in controllers)} on ROS domain {domain} (latest mode, "
              f"{'sim' if a.use_sim_time else 'wall'} time, tick {a.tick_s:g} s); logs in {out / 'logs'}")
        print("run_stack: waiting for " + "; ".join(f"{t.name} ({t.type}, {t.frame})" for t in VEHICLE_INPUTS))
        print("run_stack: publishing " + ", ".join(f"{t.name} ({t.type})" for t in STACK_OUTPUTS
                                                   if not (a.no_mpc and t is c.MPC_CMD)))
        print("run_stack: Ctrl-C stops", flush=True)
        end = time.monotonic() + a.duration_s if a.duration_s > 0 else None
        while end is None or time.monotonic() < end:
            dead = g.exited()
            if dead:
                print(f"run_stack: node died: {', '.join(f'{n} (exit {c_})' for n, c_ in sorted(dead.items()))}; "
                      f"see {out / 'logs'}", file=sys.stderr)
                code = 1
                break
            time.sleep(0.1)
    except KeyboardInterrupt:
        print("run_stack: stopping", file=sys.stderr)
    finally:
        g.shutdown(controllers)
        if lock is not None:
            lock.close()
    bad = {n: c_ for n, c_ in g.exited().items() if c_ != 0}
    if bad and code == 0:
        print(f"run_stack: node died: {', '.join(f'{n} (exit {c_})' for n, c_ in sorted(bad.items()))}",
              file=sys.stderr)
        code = 1
    print(f"run_stack: {'stopped cleanly' if code == 0 else 'FAILED'} (exit {code}); {out}")
    return code


if __name__ == "__main__":
    sys.exit(main())
