"""The one place a scenario becomes node parameters, validated before anything starts.

``prepare`` turns a scenario (NAME, PATH or parsed) into the run's SimParams, AccParams and shared road and
vehicle descriptions, or refuses it (:class:`BadInput`: the file, the key, the reason; exit 2).
``node_overrides`` gives each controller what the scenario sets beyond its params file, and
``write_launch`` / ``read_launch`` are the one writer and reader of a run's ``launch.json`` (what each node was
started with: ``replay_bag --through`` starts its nodes with it).
"""
from __future__ import annotations

import argparse
import functools
import datetime as _dt
import json
from pathlib import Path

import yaml

from lc_acc.core import AccParams
from lc_common.params import ParamError, build, load_yaml
from lc_common.road import RoadParams
from lc_common.vehicle import VehicleParams
from lc_sim import scenario as scn

from . import topology


def default_out(name: str) -> Path:
    stamp = _dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    base = Path.cwd() / "runs" / f"{name}-{stamp}"
    out, n = base, 1
    while out.exists():
        n += 1
        out = base.with_name(f"{base.name}-{n}")
    return out


def ros_value(v: object) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return v if v else "''"
    return repr(v)


def shared_params(sc) -> dict[str, dict]:
    """The road and the ego of this run, validated: the shipped road.yaml / vehicle.yaml with the scenario's
    road (lanes, lane width) and ego size.  Every node reads these (``road.*``, ``vehicle.*``)."""
    road = load_yaml(str(topology.ROAD_PARAMS), "").get("road", {}) | {"lanes": sc.lanes, "lane_width_m": sc.lane_width_m}
    vehicle = load_yaml(str(topology.VEHICLE_PARAMS), "").get("vehicle", {}) | {"length_m": sc.ego.length_m,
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


def scenario_acc(sc) -> dict:
    """lc_acc's ``acc.`` values the scenario sets (its driver's time gap): the one source of both the validated
    AccParams of the run and lc_acc's overrides."""
    return {"time_gap_s": sc.time_gap_s} if sc.time_gap_s else {}


def acc_params(sc) -> AccParams:
    """lc_acc's ``acc.`` parameters of this run (its params file with the scenario's time gap), validated."""
    values = load_yaml(str(topology.ACC.params_file), topology.ACC.name).get("acc", {}) | scenario_acc(sc)
    return build(AccParams, values, owner=f"{sc.path}: ego.time_gap_s -> lc_acc.acc")


def check_envelope(acc: AccParams, tick_s: float, vehicle: dict, mpc_file: Path = topology.MPC.params_file) -> None:
    """lc_mpc's own bounds must lie inside lc_acc's safety envelope, or lc_acc would refuse its commands."""
    from lc_mpc.core import MpcParams
    mpc = build(MpcParams, load_yaml(str(mpc_file), topology.MPC.name).get("mpc", {}) | {"tick_s": tick_s},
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


PROFILES_FILE = topology.ROAD_PARAMS.parent / "profiles.yaml"


@functools.cache
def _profiles_doc(path: Path, stamp: tuple):
    return scn.read_yaml(path)      # read once per version of the file (a sweep prepares thousands of runs)


def profile_overrides(profile: str, path: Path = PROFILES_FILE) -> dict:
    """What decision profile ``profile`` changes in the shipped params files, per controller
    (bringup/params/profiles.yaml; issue 29).  A malformed file is a scn.ScenarioError on its key."""
    try:
        st = Path(path).stat()
    except OSError as exc:
        raise scn.ScenarioError(str(path), "<root>", f"cannot read the profiles: {exc.strerror}") from None
    doc = _profiles_doc(Path(path), (st.st_mtime_ns, st.st_size))
    if not isinstance(doc, dict) or set(doc) != set(scn.PROFILES):
        raise scn.ScenarioError(str(path), "<root>", f"must map exactly the profiles {list(scn.PROFILES)}")
    by_name = {s.name: s for s in topology.CONTROLLERS}
    out = {}
    for node, values in (doc[profile] or {}).items():
        if node not in by_name:
            raise scn.ScenarioError(str(path), f"{profile}.{node}", f"not a controller ({', '.join(by_name)})")
        if not isinstance(values, dict) or not all(isinstance(k, str) for k in values):
            raise scn.ScenarioError(str(path), f"{profile}.{node}", "must map parameter names to values")
        out[by_name[node]] = dict(values)
    return out


def node_overrides(sc, tick_s: float) -> dict:
    """Per controller node, the parameters bringup derives from the scenario beyond the shared road and vehicle
    files: its decision profile's (profiles.yaml), the control period (lc_sim's tick_s) and the driver's time
    gap."""
    out = profile_overrides(sc.profile)
    out[topology.MPC] = out.get(topology.MPC, {}) | {"mpc.tick_s": tick_s}
    out[topology.ACC] = out.get(topology.ACC, {}) | {"tick_s": tick_s,
                                                     **{f"acc.{k}": v for k, v in scenario_acc(sc).items()}}
    return out


def add_profile_arg(ap: argparse.ArgumentParser, default: str | None = None) -> None:
    """``--profile thesis|regulation``: the decision profile (bringup/params/profiles.yaml, issue 29)."""
    ap.add_argument("--profile", choices=scn.PROFILES, default=default,
                    help="decision profile: regulation (UN R79 / R171) or thesis (section 3.2); default: "
                         + (default or "the scenario's (profile:, else regulation)"))


def seed_arg(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text[:20]!r} is not a whole number") from None
    if not -1 <= value <= 2 ** 31 - 1:
        raise argparse.ArgumentTypeError(f"{value} is outside -1..2^31-1")
    return value


class BadInput(Exception):
    """A scenario, parameter or argument refused before anything starts (exit 2)."""


def prepare(scenario, realtime: bool = False, person: bool = False, profile: str | None = None):
    """The scenario (a NAME, a PATH or a parsed Scenario) and the parameters of a run, validated before anything
    starts: (scenario, SimParams, AccParams, shared road and vehicle); BadInput with the file, the key and the
    reason.  ``person``: bringup/drive.py's run, where a person at the page drives (any other run refuses a
    scenario whose driver is ``person``: nobody would steer).  ``profile``: run under this decision profile instead of
    the scenario's own (``--profile``; the expectations written for it, scn.under)."""
    from lc_sim.params import SimParams
    try:
        sc = scn.under(scenario if isinstance(scenario, scn.Scenario) else scn.load(scenario), profile)
        profile_overrides(sc.profile)
        sim = build(SimParams, load_yaml(str(topology.SIM.params_file), topology.SIM.name), owner=str(topology.SIM.params_file))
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


def write_launch(out: Path, head: dict, nodes: dict, shared_files: dict[str, Path], tail: dict | None = None) -> None:
    """``launch.json``: ``head`` (the scenario, or ``stack``), the per-node overrides, ``tail`` (the engine) and the
    run's shared description files relative to ``out``."""
    doc = {**head, "nodes": nodes, **(tail or {}), "shared": {k: str(v.relative_to(out)) for k, v in shared_files.items()}}
    (out / "launch.json").write_text(json.dumps(doc, indent=1))


def read_launch(bag_dir: Path) -> tuple[dict, dict[str, Path], str]:
    """The per-node parameter overrides of the recording run and its road and vehicle files (launch.json next to
    the bag or in its run directory), and where from."""
    for f in (bag_dir / "launch.json", bag_dir.parent / "launch.json"):
        if f.is_file():
            info = json.loads(f.read_text())
            shared = {k: f.parent / v for k, v in info.get("shared", {}).items()}
            return info.get("nodes", {}), shared, str(f)
    return {}, {}, "none found: the shipped params only"
