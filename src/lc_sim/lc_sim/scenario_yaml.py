"""Scenario files, the reading and the schema: the file read defensively (a scenario may come from anyone: at most
``MAX_FILE_BYTES``, UTF-8 only, YAML without anchors or aliases (no "billion laughs"), no duplicate keys, scalar
keys only, nested at most ``MAX_DEPTH`` deep, no number a float cannot hold) and every key checked against
``SCHEMA`` (type, range, required).  The error names the file, the key (as a dotted path) and the reason.
:mod:`lc_sim.scenario` builds the Scenario from the checked document."""
from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Hashable
from pathlib import Path
from typing import Any

import yaml

from lc_acc.core import AccParams   # the ACC-driven traffic runs lc_acc's core: the time gaps it accepts
from lc_common.contract import AccState, ManeuverState
from lc_common.road import RoadParams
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
            if not isinstance(key, Hashable):
                # a complex key (``? [a, b]``): no scenario key is one, and a list cannot even be looked up
                raise yaml.constructor.ConstructorError(None, None, f"a mapping key must be a plain scalar, got "
                                                                    f"a {type(key).__name__}", key_node.start_mark)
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
        "time_gap_s": _TIME_GAP, "controller": ("choice:stack|cc_driver|cc_takeover", False),
    }, True),
    "vehicles": ([{
        "lane": (int, True, 0, 5), "x_m": (float, True, -1e4, 1e4), "v_mps": (float, True, 0.0, 60.0),
        "accel_mps2": (float, False, -10.0, 5.0), "speed_profile": ("profile", False),
        "length_m": (float, False, 2.0, 25.0), "width_m": (float, False, 1.0, 3.5),
        "to_lane": (int, False, 0, 5), "lane_change_at_s": (float, False, 0.0, 3600.0),
        "lane_change_s": (float, False, 1.0, 12.0), "driven_by": ("choice:script|sumo", False),
        "lateral": ({"vy_mps": (float, True, 0.1, 5.0)}, False),
        "gap_rule": ({"time_gap_s": (float, True, 0.0, 5.0), "decel_mps2": (float, True, 0.5, 10.0)}, False),
        "acc": ({"time_gap_s": _TIME_GAP[:1] + (True,) + _TIME_GAP[2:], "set_speed_mps": (float, True, 0.0, 60.0),
                 "following": (bool, False)}, False),
    }], False),
    "driver": ({
        "lane_change": ("choice:on_advice|at_time|never|person", True), "at_s": (float, False, 0.0, 3600.0),
        "direction": ("choice:left|right", False), "reaction_s": (float, False, 0.0, 5.0),
        "steer_gain": (float, False, 0.3, 2.0), "duration_s": (float, False, 2.0, 12.0),
        "signal_s": (float, False, 0.0, 5.0), "duration_from_advice": (bool, False),
        "abort_at_progress": (float, False, 0.05, 0.95),
        "abort_on_advice": (bool, False), "signal": ("choice:always|never|late", False),
        "signal_late_s": (float, False, 0.0, 10.0), "wander_m": (float, False, 0.0, 1.0),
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
    "profile": ("choice:thesis|regulation", False),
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
        "r79_violations": (int, False, 0, 100), "r171_violations": (int, False, 0, 100),
        "no_unthreatened_braking": (bool, False),
    }, False),
}
# expectations of a run under the other profile (run_highway --profile): the same keys as expect
SCHEMA["expect_under"] = ({name: SCHEMA["expect"] for name in ("thesis", "regulation")}, False)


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
