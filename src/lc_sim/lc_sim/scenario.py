"""Scenario files: schema, validation and loading (docs/scenarios.md).

A scenario is refused before anything starts when it is malformed: unknown
key, wrong type, value out of range, vehicles overlapping at t = 0, lane out
of range.  The error names the file, the key (as a dotted path) and the reason.

The file itself is read defensively (a scenario may come from anyone): at most
``MAX_FILE_BYTES``, UTF-8 only, YAML without anchors or aliases (no "billion
laughs"), no duplicate keys, nested at most ``MAX_DEPTH`` deep, no number a
float cannot hold; the name is a plain file name (it names the run directory).
"""
from __future__ import annotations

import dataclasses
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from lc_acc.core import AccParams   # the ACC-driven traffic runs lc_acc's core: the time gaps it accepts
from lc_common.contract import AccState, ManeuverState
from lc_common.road import RoadParams, lane_centre
from lc_common.vehicle import VehicleParams


class ScenarioError(ValueError):
    def __init__(self, path: str, key: str, reason: str):
        self.path, self.key, self.reason = path, key, reason
        super().__init__(f"{path}: {key}: {reason}")


MAX_FILE_BYTES = 256 * 1024
MAX_DEPTH = 12
NAME_RE = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]{0,99}")


class _Loader(yaml.SafeLoader):
    """yaml.SafeLoader that refuses anchors and aliases, duplicate keys and deep nesting."""

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            raise yaml.constructor.ConstructorError(None, None, "anchors and aliases are not allowed",
                                                    self.peek_event().start_mark)
        if self.check_event(yaml.ScalarEvent, yaml.SequenceStartEvent, yaml.MappingStartEvent):
            if self.peek_event().anchor is not None:
                raise yaml.constructor.ConstructorError(None, None, "anchors and aliases are not allowed",
                                                        self.peek_event().start_mark)
        self._depth = getattr(self, "_depth", 0) + 1
        try:
            if self._depth > MAX_DEPTH:
                raise yaml.constructor.ConstructorError(None, None, f"nested deeper than {MAX_DEPTH} levels",
                                                        self.peek_event().start_mark)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                raise yaml.constructor.ConstructorError(None, None, f"duplicate key {key!r}", key_node.start_mark)
            seen.add(key)
        return super().construct_mapping(node, deep)


def read_yaml(path: Path) -> Any:
    """The YAML document of a scenario file, read defensively; ScenarioError with the reason."""
    try:
        size = path.stat().st_size
        if size > MAX_FILE_BYTES:
            raise ScenarioError(str(path), "<file>", f"{size} bytes: larger than {MAX_FILE_BYTES} bytes")
        raw = path.read_bytes()
    except OSError as exc:
        raise ScenarioError(str(path), "<file>", f"cannot read: {exc.strerror or exc}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ScenarioError(str(path), "<file>", f"not UTF-8 text (byte {exc.start})") from None
    try:
        return yaml.load(text, Loader=_Loader)   # noqa: S506 - _Loader is a SafeLoader
    except yaml.YAMLError as exc:
        raise ScenarioError(str(path), "<yaml>", f"not valid YAML: {exc}".replace("\n", " ")[:400]) from None
    except (ValueError, RecursionError, OverflowError) as exc:    # e.g. an integer of 5000 digits
        raise ScenarioError(str(path), "<yaml>", f"not a scenario document: {type(exc).__name__}: "
                                                 f"{str(exc)[:200]}") from None


# Schema: key -> (type, required, lo, hi).  Types: float, int, str, bool, "choice:a|b", dict, list.
_NUM = (int, float)


def _of(cls: type, name: str, required: bool) -> tuple:
    """The schema entry of a value that ends up as parameter ``name`` of ``cls``: its type and range from the
    dataclass, so the scenario refuses what the node would refuse (one source for both)."""
    f = next(f for f in dataclasses.fields(cls) if f.name == name)
    default = f.default if f.default is not dataclasses.MISSING else f.default_factory()
    kind = type(default[0]) if isinstance(default, list) else type(default)
    return (kind, required, f.metadata["lo"], f.metadata["hi"])


_TIME_GAP = _of(AccParams, "time_gap_s", False)
SCHEMA: dict[str, Any] = {
    "name": ("name", True),
    "description": (str, False),
    "duration_s": (float, True, 0.1, 3600.0),
    "dt_s": (float, False, 0.001, 0.1),
    "seed": (int, False, 0, 2**31 - 1),
    "road": ({"lanes": _of(RoadParams, "lanes", True), "lane_width_m": _of(RoadParams, "lane_width_m", True)}, True),
    "ego": ({
        "lane": (int, True, 0, 5), "x_m": (float, False, -1e4, 1e4), "v_mps": (float, True, 0.0, 60.0),
        "set_speed_mps": (float, True, 0.0, 60.0), "length_m": _of(VehicleParams, "length_m", False),
        "width_m": _of(VehicleParams, "width_m", False), "lateral_model": ("choice:point_mass|bicycle", False),
        "time_gap_s": _TIME_GAP,
    }, True),
    "vehicles": ([{
        "lane": (int, True, 0, 5), "x_m": (float, True, -1e4, 1e4), "v_mps": (float, True, 0.0, 60.0),
        "accel_mps2": (float, False, -10.0, 5.0), "speed_profile": ("profile", False),
        "length_m": (float, False, 2.0, 25.0), "width_m": (float, False, 1.0, 3.5),
        "to_lane": (int, False, 0, 5), "lane_change_at_s": (float, False, 0.0, 3600.0),
        "lane_change_s": (float, False, 1.0, 12.0), "driven_by": ("choice:script|sumo", False),
        "acc": ({"time_gap_s": _TIME_GAP[:1] + (True,) + _TIME_GAP[2:], "set_speed_mps": (float, True, 0.0, 60.0),
                 "following": (bool, False)}, False),
    }], False),
    "driver": ({
        "lane_change": ("choice:on_advice|at_time|never|person", True), "at_s": (float, False, 0.0, 3600.0),
        "direction": ("choice:left|right", False), "reaction_s": (float, False, 0.0, 5.0),
        "steer_gain": (float, False, 0.3, 2.0), "duration_s": (float, False, 2.0, 12.0),
        "signal_s": (float, False, 0.0, 5.0), "duration_from_advice": (bool, False),
        "abort_at_progress": (float, False, 0.05, 0.95),
        "abort_on_advice": (bool, False),
    }, False),
    "traffic": ({
        "engine": ("choice:scripted|sumo", True),
        "density_veh_per_km_lane": (float, False, 0.5, 120.0), "ahead_m": (float, False, 0.0, 5000.0),
        "behind_m": (float, False, 0.0, 5000.0), "car_following": ("choice:IDM|Krauss", False),
        "lane_change_model": ("choice:LC2013|SL2015", False), "lc_assertive": (float, False, 0.1, 10.0),
        "lc_speed_gain": (float, False, 0.0, 100.0), "lc_cooperative": (float, False, 0.0, 1.0),
        "desired_speed_mps": (float, False, 1.0, 60.0), "speed_dev": (float, False, 0.0, 0.3),
        "length_m": (float, False, 2.0, 25.0), "width_m": (float, False, 1.0, 3.5),
        "accel_mps2": (float, False, 0.1, 10.0), "decel_mps2": (float, False, 0.1, 10.0),
        "tau_s": (float, False, 0.1, 5.0), "min_gap_m": (float, False, 0.0, 20.0),
        "onramp": ({
            "x_m": (float, True, -1e4, 1e5), "accel_lane_m": (float, False, 50.0, 1000.0),
            "vehicles": (int, False, 1, 50), "gap_m": (float, False, 10.0, 500.0),
            "speed_mps": (float, False, 1.0, 40.0),
        }, False),
    }, False),
    "sensor": ({
        "noise_pos_m": (float, False, 0.0, 5.0), "noise_vel_mps": (float, False, 0.0, 5.0),
        "dropout_p": (float, False, 0.0, 1.0), "range_m": (float, False, 1.0, 1000.0),
        "nan_p": (float, False, 0.0, 1.0),
    }, False),
    "faults": ({
        "drop_objects_p": (float, False, 0.0, 1.0), "odom_delay_s": (float, False, 0.0, 1.0),
    }, False),
    "expect": ({
        "no_collision": (bool, False), "acc_states": ("strlist:" + "|".join(st.value for st in AccState), False),
        "max_speed_mps": (float, False, 0.0, 100.0), "max_accel_mps2": (float, False, 0.0, 20.0),
        "min_accel_mps2": (float, False, -20.0, 0.0), "max_jerk_mps3": (float, False, 0.0, 100.0),
        "final_lane": (int, False, 0, 5), "min_gap_m": (float, False, 0.0, 1000.0),
        "first_maneuver_state": ("choice:S1_NORMAL_LC|S2_WAIT|S3_ACCEL_LEAD_B|S4_ACCEL_FOLLOW_B|"
                                 "S5_ACCEL_LEAD_B_VDES|S6_DECEL_FOLLOW_B|S7_ACCEL_LEAD_B_DSTAR|S8_CRUISE", False),
        "maneuver_states_include": ("strlist:" + "|".join(st.value for st in ManeuverState), False),
        "min_ttc_s": (float, False, 0.0, 100.0), "min_time_gap_s": (float, False, 0.0, 10.0),
        "lane_changes": (int, False, 0, 100), "lane_change_min_time_gap_s": (float, False, 0.0, 10.0),
    }, False),
}


def _check(path: str, key: str, value: Any, spec: tuple) -> Any:
    kind = spec[0]
    if isinstance(kind, dict):
        if not isinstance(value, dict):
            raise ScenarioError(path, key, f"must be a mapping, got {type(value).__name__}")
        return _check_map(path, key, value, kind)
    if isinstance(kind, list):
        if not isinstance(value, list):
            raise ScenarioError(path, key, f"must be a list, got {type(value).__name__}")
        return [_check(path, f"{key}[{i}]", v, (kind[0], True)) for i, v in enumerate(value)]
    if kind is bool:
        if not isinstance(value, bool):
            raise ScenarioError(path, key, "must be true or false")
        return value
    if kind in (float, int):
        if isinstance(value, bool) or not isinstance(value, _NUM):
            raise ScenarioError(path, key, f"must be a number, got {value!r}")
        if isinstance(value, int) and abs(value) > 2 ** 53:
            raise ScenarioError(path, key, f"{str(value)[:20]}... is out of range")
        if kind is int and not float(value).is_integer():
            raise ScenarioError(path, key, f"must be a whole number, got {value!r}")
        value = kind(value)
        if not math.isfinite(value):
            raise ScenarioError(path, key, "must be finite")
        lo, hi = spec[2], spec[3]
        if value < lo or value > hi:
            raise ScenarioError(path, key, f"{value} is out of range [{lo}, {hi}]")
        return value
    if kind is str:
        if not isinstance(value, str) or not value:
            raise ScenarioError(path, key, "must be a non-empty string")
        return value
    if kind == "name":
        if not isinstance(value, str) or not NAME_RE.fullmatch(value):
            raise ScenarioError(path, key, f"{str(value)[:40]!r} must be a plain name: letters, digits, _ . - "
                                           "(it names the run directory)")
        return value
    if kind.startswith("strlist"):
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise ScenarioError(path, key, "must be a list of strings")
        allowed = kind[8:].split("|") if kind.startswith("strlist:") else None
        bad = [v for v in value if allowed and v not in allowed]
        if bad:
            raise ScenarioError(path, key, f"{bad[0]!r} is not one of {allowed}")
        return value
    if kind.startswith("choice:"):
        choices = kind[7:].split("|")
        if value not in choices:
            raise ScenarioError(path, key, f"must be one of {choices}, got {value!r}")
        return value
    if kind == "profile":
        if not isinstance(value, list) or not value:
            raise ScenarioError(path, key, "must be a non-empty list of [t_s, v_mps] pairs")
        out = []
        for i, pt in enumerate(value):
            if (not isinstance(pt, list) or len(pt) != 2
                    or not all(isinstance(c, _NUM) and not isinstance(c, bool) and abs(c) <= 1e9 and math.isfinite(c)
                               for c in pt)):
                raise ScenarioError(path, f"{key}[{i}]", "must be a pair [t_s, v_mps] of numbers")
            if pt[1] < 0 or pt[1] > 60:
                raise ScenarioError(path, f"{key}[{i}]", f"speed {pt[1]} is out of range [0, 60]")
            if out and pt[0] <= out[-1][0]:
                raise ScenarioError(path, f"{key}[{i}]", "times must be strictly increasing")
            if pt[0] < 0:
                raise ScenarioError(path, f"{key}[{i}]", "time must be >= 0")
            out.append((float(pt[0]), float(pt[1])))
        return out
    raise AssertionError(kind)


def _check_map(path: str, prefix: str, doc: dict, schema: dict) -> dict:
    for k in doc:
        if k not in schema:
            where = f"{prefix}.{k}" if prefix else str(k)
            raise ScenarioError(path, where, f"unknown key (allowed: {', '.join(schema)})")
    out = {}
    for k, spec in schema.items():
        where = f"{prefix}.{k}" if prefix else k
        if k not in doc:
            if spec[1]:
                raise ScenarioError(path, where, "required key is missing")
            continue
        out[k] = _check(path, where, doc[k], spec)
    return out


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
    acc_set_speed_mps: float = 0.0       # ... and set speed, instead of a profile ...
    acc_following: bool = False          # ... starting in FOLLOW (a formed platoon), not CRUISE
    sumo: bool = False                   # driven by SUMO from where it starts (traffic.engine sumo)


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
    time_gap_s: float | None = None
    expect: dict = field(default_factory=dict)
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
        if "acc" in v and ({"accel_mps2", "speed_profile", "to_lane"} & set(v)):
            raise ScenarioError(path, f"{key}.acc", "an ACC-driven vehicle has no accel_mps2, speed_profile or to_lane")
        if ("lane_change_at_s" in v or "lane_change_s" in v) and "to_lane" not in v:
            raise ScenarioError(path, f"{key}.to_lane", "a lane change needs the lane it goes to")
        if "to_lane" in v and abs(v["to_lane"] - v["lane"]) != 1:
            raise ScenarioError(path, f"{key}.to_lane", "must be a lane next to vehicles[].lane")
        vehicles.append(VehicleSpec(i + 1, v["lane"], v["x_m"], v["v_mps"], v.get("length_m", 4.8),
                                    v.get("width_m", 1.8), v.get("accel_mps2"), prof, v.get("to_lane"),
                                    v.get("lane_change_at_s", 0.0), v.get("lane_change_s", 4.0),
                                    v["acc"]["time_gap_s"] if "acc" in v else None,
                                    v["acc"]["set_speed_mps"] if "acc" in v else 0.0,
                                    v.get("acc", {}).get("following", False), v.get("driven_by") == "sumo"))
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
    dt = d.get("dt_s", 0.01)
    if d["duration_s"] < dt:
        raise ScenarioError(path, "duration_s", "shorter than one step dt_s")
    return Scenario(name=d["name"], path=path, duration_s=d["duration_s"], dt_s=dt, lanes=lanes,
                    lane_width_m=width, ego=ego, set_speed_mps=e["set_speed_mps"], vehicles=tuple(vehicles),
                    driver=drv, sensor=SensorSpec(**d.get("sensor", {})), description=d.get("description", ""),
                    seed=d.get("seed", 0), lateral_model=e.get("lateral_model"), time_gap_s=e.get("time_gap_s"),
                    expect=d.get("expect", {}), faults=FaultSpec(**d.get("faults", {})), traffic=traffic)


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
