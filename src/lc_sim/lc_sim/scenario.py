"""Scenario files: validation and loading (docs/scenarios.md); the reading and the schema are in
:mod:`lc_sim.scenario_yaml`.

A scenario is refused before anything starts when it is malformed: unknown
key, wrong type, value out of range, vehicles overlapping at t = 0, lane out
of range.  The error names the file, the key (as a dotted path) and the reason.

The file itself is read defensively (a scenario may come from anyone): at most
``MAX_FILE_BYTES``, UTF-8 only, YAML without anchors or aliases (no "billion
laughs"), no duplicate keys, nested at most ``MAX_DEPTH`` deep, no number a
float cannot hold; the name is a plain file name (it names the run directory).
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from lc_common.road import lane_centre
from lc_common.vehicle import VehicleParams

from .scenario_yaml import MAX_DEPTH, MAX_FILE_BYTES, SCHEMA, ScenarioError, _check_map, read_yaml

PROFILES = ("thesis", "regulation")   # lc_maneuver's decision profiles (maneuver.profile)

__all__ = ["MAX_DEPTH", "MAX_FILE_BYTES", "SCHEMA", "DriverSpec", "FaultSpec", "Scenario", "ScenarioError",
           "SensorSpec", "TrafficSpec", "VehicleSpec", "load", "parse", "read_yaml", "resolve", "scenario_dir"]




















@dataclass(frozen=True)
class VehicleSpec:
    id: int
    lane: int
    x_m: float
    v_mps: float
    length_m: float = 4.8
    width_m: float = 1.8
    accel_mps2: float | None = None
    speed_profile: tuple = ()
    to_lane: int | None = None          # one lane change (a cut-in) to this lane ...
    lane_change_at_s: float = 0.0       # ... starting at this time ...
    lane_change_s: float = 4.0          # ... over this duration (minimum-jerk lateral profile)
    acc_time_gap_s: float | None = None  # driven by its own ACC (lc_acc's core) with this time gap ...
    acc_set_speed_mps: float = 0.0       # ... and set speed (with a speed_profile: the set speed over time) ...
    acc_following: bool = False          # ... starting in FOLLOW (a formed platoon), not CRUISE
    sumo: bool = False                   # driven by SUMO from where it starts (traffic.engine sumo)
    lateral_vy_mps: float | None = None  # the lane change at this constant lateral speed (R157's cut-ins)
    gap_rule: tuple[float, float] | None = None   # (time gap s, decel m/s^2): the change starts at lane_change_at_s
    #   or later, once the vehicle behind in the target lane is that time gap behind and would not have to brake
    #   harder than that to keep it (issue 30: a cutter a real driver would recognise); None: at lane_change_at_s


@dataclass(frozen=True)
class DriverSpec:
    lane_change: str = "never"
    at_s: float = 0.0
    direction: str = "left"
    reaction_s: float = 1.0
    steer_gain: float = 1.0
    duration_s: float = 5.0
    signal_s: float = 1.0
    duration_from_advice: bool = False   # steer the advised T (the HMI shows it) instead of duration_s
    abort_at_progress: float | None = None   # give up at this share of the lateral distance, steer back
    abort_on_advice: bool = True   # steer back when the system says abort (/maneuver/advice), after reaction_s
    signal: str = "always"         # the indicator: always (signal_s before steering) | never | late (issue 31)
    signal_late_s: float = 1.0     # late: the indicator comes this long after the steering starts
    wander_m: float = 0.0          # lane keeping drifts slowly by up to this off the lane centre (0: none)

    @property
    def person(self) -> bool:
        """A person drives (bringup/drive.py, lc_sim.person), not the model."""
        return self.lane_change == "person"


@dataclass(frozen=True)
class SensorSpec:
    noise_pos_m: float = 0.0
    noise_vel_mps: float = 0.0
    dropout_p: float = 0.0
    nan_p: float = 0.0          # fault injection: probability that a detection's x is NaN
    range_m: float = 200.0


@dataclass(frozen=True)
class TrafficSpec:
    """Who drives the traffic: the scripts of ``vehicles`` alone (``scripted``), or SUMO (``sumo``: lc_sim.sumo;
    the scripted vehicles are then pushed into SUMO, its own vehicles react to everyone)."""
    engine: str = "scripted"
    density_veh_per_km_lane: float = 15.0   # SUMO vehicles placed at t = 0, per lane
    ahead_m: float = 800.0                  # ... from behind_m behind the ego's start to ahead_m ahead of it
    behind_m: float = 300.0
    car_following: str = "IDM"              # SUMO carFollowModel
    lane_change_model: str = "SL2015"       # SL2015: sublane, lateral motion continuous (a cut-in looks like one)
    lc_assertive: float = 1.0               # SUMO lcAssertive: > 1 accepts smaller gaps
    lc_speed_gain: float = 1.0              # SUMO lcSpeedGain: eagerness to change for speed
    lc_cooperative: float = 1.0             # SUMO lcCooperative: 0 never makes room
    desired_speed_mps: float = 25.0         # the types' desired speed (desiredMaxSpeed) ...
    speed_dev: float = 0.1                  # ... times a speed factor ~ N(1, speed_dev), clipped to [0.5, 1.5]
    length_m: float = 4.8
    width_m: float = 1.8
    accel_mps2: float = 2.6
    decel_mps2: float = 4.5
    tau_s: float = 1.0
    min_gap_m: float = 2.5
    onramp: dict | None = None              # {x_m, accel_lane_m, vehicles, gap_m, speed_mps}: lc_sim.sumo


@dataclass(frozen=True)
class FaultSpec:
    """Fault injection by lc_sim (reported on /diagnostics and in summary.json)."""
    drop_objects_p: float = 0.0   # a /sensing/objects message is not sent (the whole tick's frame)
    odom_delay_s: float = 0.0     # /vehicle/odom is sent this long after its tick (--realtime only)


@dataclass(frozen=True)
class Scenario:
    name: str
    path: str
    duration_s: float
    dt_s: float
    lanes: int
    lane_width_m: float
    ego: VehicleSpec
    set_speed_mps: float
    vehicles: tuple
    driver: DriverSpec
    sensor: SensorSpec
    description: str = ""
    seed: int = 0
    lateral_model: str | None = None
    controller: str = "stack"          # the ego's longitudinal control: the system, R157's careful driver, or the
    #                                    system until the careful driver perceives a risk (cc_takeover)
    time_gap_s: float | None = None
    expect: dict = field(default_factory=dict)
    profile: str = "regulation"      # lc_maneuver's decision profile (issue 29): the file's, else regulation
    expect_under: dict = field(default_factory=dict)   # expectations under the other profile
    faults: FaultSpec = field(default_factory=FaultSpec)
    traffic: TrafficSpec = field(default_factory=TrafficSpec)

    def lane_center_m(self, lane: int) -> float:
        """Lane k (0 = rightmost) is centred at y = (k + 0.5) * lane_width."""
        return lane_centre(lane, self.lane_width_m)


def parse(doc: Any, path: str) -> Scenario:
    """Validate a loaded YAML document; ScenarioError on the first problem."""
    if not isinstance(doc, dict):
        raise ScenarioError(path, "<root>", "must be a mapping of scenario keys")
    d = _check_map(path, "", doc, SCHEMA)
    lanes = d["road"]["lanes"]
    e = d["ego"]
    veh = VehicleParams()    # the ego's size defaults to the vehicle description's (vehicle.yaml)
    ego = VehicleSpec(0, e["lane"], e.get("x_m", 0.0), e["v_mps"], e.get("length_m", veh.length_m),
                      e.get("width_m", veh.width_m))
    vehicles = []
    for i, v in enumerate(d.get("vehicles", [])):
        key = f"vehicles[{i}]"
        if "accel_mps2" in v and "speed_profile" in v:
            raise ScenarioError(path, key, "give accel_mps2 or speed_profile, not both")
        prof = tuple(v.get("speed_profile", ()))
        if prof and prof[0][0] == 0.0 and abs(prof[0][1] - v["v_mps"]) > 1e-9:
            raise ScenarioError(path, f"{key}.speed_profile[0]", "speed at t = 0 must equal v_mps")
        if "acc" in v and "accel_mps2" in v:
            raise ScenarioError(path, f"{key}.acc", "an ACC-driven vehicle has no accel_mps2 (a speed_profile is "
                                "its set speed over time)")
        if ("lane_change_at_s" in v or "lane_change_s" in v) and "to_lane" not in v:
            raise ScenarioError(path, f"{key}.to_lane", "a lane change needs the lane it goes to")
        if "gap_rule" in v and "to_lane" not in v:
            raise ScenarioError(path, f"{key}.gap_rule", "a gap rule needs a lane change (to_lane)")
        if "lateral" in v and "to_lane" not in v:
            raise ScenarioError(path, f"{key}.lateral", "a lateral speed needs a lane change (to_lane)")
        if "lateral" in v and "lane_change_s" in v:
            raise ScenarioError(path, f"{key}.lateral", "give lateral.vy_mps or lane_change_s, not both")
        if "to_lane" in v and abs(v["to_lane"] - v["lane"]) != 1:
            raise ScenarioError(path, f"{key}.to_lane", "must be a lane next to vehicles[].lane")
        vehicles.append(VehicleSpec(i + 1, v["lane"], v["x_m"], v["v_mps"], v.get("length_m", 4.8),
                                    v.get("width_m", 1.8), v.get("accel_mps2"), prof, v.get("to_lane"),
                                    v.get("lane_change_at_s", 0.0), v.get("lane_change_s", 4.0),
                                    v["acc"]["time_gap_s"] if "acc" in v else None,
                                    v["acc"]["set_speed_mps"] if "acc" in v else 0.0,
                                    v.get("acc", {}).get("following", False), v.get("driven_by") == "sumo",
                                    v.get("lateral", {}).get("vy_mps"),
                                    (v["gap_rule"]["time_gap_s"], v["gap_rule"]["decel_mps2"]) if "gap_rule" in v
                                    else None))
    targets = [(f"vehicles[{i}].to_lane", v.to_lane) for i, v in enumerate(vehicles) if v.to_lane is not None]
    for key, lane in targets:
        if lane >= lanes:
            raise ScenarioError(path, key, f"lane {lane} does not exist on a {lanes}-lane road (0..{lanes - 1})")
    for key, veh in [("ego.lane", ego)] + [(f"vehicles[{i}].lane", v) for i, v in enumerate(vehicles)]:
        if veh.lane >= lanes:
            raise ScenarioError(path, key, f"lane {veh.lane} does not exist on a {lanes}-lane road (0..{lanes - 1})")
    width = d["road"]["lane_width_m"]
    for key, veh in [("ego.width_m", ego)] + [(f"vehicles[{i}].width_m", v) for i, v in enumerate(vehicles)]:
        if veh.width_m >= width:
            raise ScenarioError(path, key, f"{veh.width_m} m does not fit a {width} m lane")
    everyone = [("ego", ego)] + [(f"vehicles[{i}]", v) for i, v in enumerate(vehicles)]
    for i, (ka, a) in enumerate(everyone):
        for kb, b in everyone[i + 1:]:
            if a.lane == b.lane and abs(a.x_m - b.x_m) < 0.5 * (a.length_m + b.length_m):
                raise ScenarioError(path, kb, f"overlaps {ka} at t = 0 (lane {a.lane}, x {a.x_m} vs {b.x_m})")
    drv = DriverSpec(**d.get("driver", {}))
    if drv.lane_change == "at_time" and "at_s" not in d.get("driver", {}):
        raise ScenarioError(path, "driver.at_s", "required when lane_change is at_time")
    target = ego.lane + (1 if drv.direction == "left" else -1)
    if drv.lane_change == "at_time" and not 0 <= target < lanes:
        raise ScenarioError(path, "driver.direction", f"no lane to the {drv.direction} of lane {ego.lane}")
    traffic = TrafficSpec(**d.get("traffic", {}))
    for i, v in enumerate(d.get("vehicles", [])):
        if v.get("driven_by") == "sumo":
            if traffic.engine != "sumo":
                raise ScenarioError(path, f"vehicles[{i}].driven_by", "sumo needs traffic.engine sumo")
            if {"accel_mps2", "speed_profile", "to_lane", "acc"} & set(v):
                raise ScenarioError(path, f"vehicles[{i}].driven_by", "a SUMO-driven vehicle has no accel_mps2, "
                                                                      "speed_profile, to_lane or acc: SUMO drives it")
    if traffic.onramp is not None:
        if traffic.engine != "sumo":
            raise ScenarioError(path, "traffic.onramp", "an on-ramp needs traffic.engine sumo")
        if traffic.onramp["x_m"] < ego.x_m - traffic.behind_m:
            raise ScenarioError(path, "traffic.onramp.x_m", "the merge must lie on the road (ahead of behind_m)")
    if traffic.engine == "sumo":
        if any(v.acc_time_gap_s is not None for v in vehicles):
            raise ScenarioError(path, "traffic.engine", "ACC-driven vehicles (vehicles[].acc) need engine scripted")
        if any(v.to_lane is not None for v in vehicles):
            raise ScenarioError(path, "traffic.engine", "with SUMO, cut-ins come from SUMO's drivers, not to_lane")
    profile = d.get("profile", "regulation")
    for key, exp in [("expect", d.get("expect", {}))] + [(f"expect_under.{k}", v)
                                                         for k, v in d.get("expect_under", {}).items()]:
        if exp.get("final_lane", 0) >= lanes:
            raise ScenarioError(path, f"{key}.final_lane", f"{exp['final_lane']}: the road has {lanes} lanes "
                                                           f"(0..{lanes - 1}), so the expectation cannot hold")
    if profile in d.get("expect_under", {}):
        raise ScenarioError(path, f"expect_under.{profile}", f"the file's own profile is {profile}: its "
                                                             "expectations are `expect`")
    dt = d.get("dt_s", 0.01)
    if d["duration_s"] < dt:
        raise ScenarioError(path, "duration_s", "shorter than one step dt_s")
    return Scenario(name=d["name"], path=path, duration_s=d["duration_s"], dt_s=dt, lanes=lanes,
                    lane_width_m=width, ego=ego, set_speed_mps=e["set_speed_mps"], vehicles=tuple(vehicles),
                    driver=drv, sensor=SensorSpec(**d.get("sensor", {})), description=d.get("description", ""),
                    seed=d.get("seed", 0), lateral_model=e.get("lateral_model"),
                    controller=e.get("controller", "stack"), time_gap_s=e.get("time_gap_s"),
                    expect=d.get("expect", {}), profile=profile, expect_under=d.get("expect_under", {}), faults=FaultSpec(**d.get("faults", {})), traffic=traffic)


def under(sc: Scenario, profile: str | None) -> Scenario:
    """``sc`` run under ``profile`` (None: its own): the profile set and the expectations written for it
    (``expect_under``; none if the file has none for it)."""
    if profile is None or profile == sc.profile:
        return sc
    if profile not in PROFILES:
        raise ScenarioError(sc.path, "profile", f"must be one of {list(PROFILES)}, got {profile!r}")
    exp = dict(sc.expect_under)
    exp[sc.profile] = sc.expect
    return replace(sc, profile=profile, expect=exp.pop(profile, {}), expect_under=exp)


def scenario_dir() -> Path:
    """bringup/scenarios of this repository (the shipped catalogue)."""
    return Path(__file__).resolve().parents[3] / "bringup" / "scenarios"


def resolve(name_or_path: str) -> Path:
    """A scenario NAME from the catalogue, or a PATH to a YAML file."""
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml") or p.is_file():   # a directory named like a scenario is not one
        return p
    return scenario_dir() / f"{name_or_path}.yaml"


def load(name_or_path: str) -> Scenario:
    path = resolve(name_or_path)
    if not path.is_file():
        raise ScenarioError(str(path), "<file>", "no such scenario file")
    return parse(read_yaml(path), str(path))
