"""Scenario families: a base scenario and distributions for its parameters (bringup/families/*.yaml,
docs/scenarios.md "Scenario families").  ROS-free and Ray-free: ``Family.sample(n, seed)`` draws ``n``
scenario documents, deterministically (the same family, n and seed give the same documents, in the same
order, wherever and however they are then run).

A family file::

    family: random_2lane
    description: ...
    base: {duration_s: 12, road: {...}, ego: {...}, vehicles: [...], driver: {...}}   # or a catalogue NAME
    params:                      # a path into the scenario document -> its distribution
      ego.v_mps: {uniform: [18, 30]}
      vehicles.1.x_m: {uniform: [-60, 60]}
      vehicles.1.acc.set_speed_mps: {ref: vehicles.1.v_mps}            # the same value as another parameter
      vehicles.1.speed_profile.1.0: {ref: vehicles.1.speed_profile.0.0, plus: {uniform: [1, 4]}}
      vehicles.2: {present_p: 0.5}                                      # the element is there with this probability
      seed: {int: [0, 1000000]}

Distributions: ``uniform: [lo, hi]``, ``normal: [mean, sd, lo, hi]`` (clipped), ``int: [lo, hi]`` (inclusive),
``choice: [v1, v2, ...]`` (any YAML values), ``present_p: p``, ``ref: path`` (``plus``: a number or a
distribution added).  Paths use dots, list elements by index.  A draw that breaks the scenario schema (two
vehicles overlapping at t = 0) is drawn again from the same stream, at most ``MAX_REDRAWS`` times.
"""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from lc_sim import scenario as scn

KINDS = ("uniform", "normal", "int", "choice", "present_p", "ref")
MAX_REDRAWS = 100


class FamilyError(ValueError):
    """A family file that cannot be used: the file, the key and the reason."""

    def __init__(self, path: str, key: str, reason: str):
        self.path, self.key, self.reason = path, key, reason
        super().__init__(f"{path}: {key}: {reason}")


def family_dir() -> Path:
    return Path(__file__).resolve().parents[3] / "bringup" / "families"


def resolve(name_or_path: str) -> Path:
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml") or p.is_file():
        return p
    return family_dir() / f"{name_or_path}.yaml"


def _split(path: str) -> list:
    return [int(k) if k.isdigit() else k for k in path.split(".")]


def get_path(doc: Any, path: str) -> Any:
    for k in _split(path):
        doc = doc[k]
    return doc


def set_path(doc: Any, path: str, value: Any) -> None:
    keys = _split(path)
    for k in keys[:-1]:
        doc = doc[k]
    doc[keys[-1]] = value


def _is_num(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _check_dist(path: str, key: str, d: Any, params: dict) -> None:
    if not isinstance(d, dict) or not d:
        raise FamilyError(path, key, f"must be a distribution, one of {', '.join(KINDS)}")
    kinds = [k for k in d if k in KINDS]
    extra = sorted(set(d) - set(KINDS) - {"plus"})
    if len(kinds) != 1 or extra:
        raise FamilyError(path, key, f"give exactly one of {', '.join(KINDS)} (got {', '.join(map(str, d))})")
    kind, arg = kinds[0], d[kinds[0]]
    if "plus" in d and kind != "ref":
        raise FamilyError(path, key, "plus goes with ref")
    if kind in ("uniform", "int"):
        if not (isinstance(arg, list) and len(arg) == 2 and all(_is_num(v) for v in arg) and arg[0] <= arg[1]):
            raise FamilyError(path, f"{key}.{kind}", "must be [lo, hi] with lo <= hi")
        if kind == "int" and not all(float(v).is_integer() for v in arg):
            raise FamilyError(path, f"{key}.int", "bounds must be whole numbers")
    elif kind == "normal":
        if not (isinstance(arg, list) and len(arg) == 4 and all(_is_num(v) for v in arg) and arg[1] >= 0
                and arg[2] <= arg[3]):
            raise FamilyError(path, f"{key}.normal", "must be [mean, sd >= 0, lo, hi] with lo <= hi")
    elif kind == "choice":
        if not (isinstance(arg, list) and arg):
            raise FamilyError(path, f"{key}.choice", "must be a non-empty list of values")
    elif kind == "present_p":
        if not (_is_num(arg) and 0.0 <= arg <= 1.0):
            raise FamilyError(path, f"{key}.present_p", "must be a probability in [0, 1]")
    elif kind == "ref":
        if arg not in params or "ref" in params[arg]:
            raise FamilyError(path, f"{key}.ref", f"'{arg}' must be another parameter of this family (not a ref)")
        if "plus" in d and not _is_num(d["plus"]):
            _check_dist(path, f"{key}.plus", d["plus"], params)


@dataclass
class Family:
    name: str
    path: str
    description: str
    base: dict
    params: dict[str, dict]
    failure: dict = field(default_factory=dict)

    # -- sampling ------------------------------------------------------------------------------
    @staticmethod
    def _draw(rng: np.random.Generator, d: dict, drawn: dict) -> Any:
        if "uniform" in d:
            lo, hi = d["uniform"]
            return float(rng.uniform(lo, hi))
        if "normal" in d:
            mean, sd, lo, hi = d["normal"]
            return float(np.clip(rng.normal(mean, sd), lo, hi))
        if "int" in d:
            lo, hi = d["int"]
            return int(rng.integers(int(lo), int(hi) + 1))
        if "choice" in d:
            return copy.deepcopy(d["choice"][int(rng.integers(len(d["choice"])))])
        if "present_p" in d:
            return bool(rng.random() < d["present_p"])
        plus = d.get("plus", 0.0)
        return drawn[d["ref"]] + (plus if _is_num(plus) else Family._draw(rng, plus, drawn))

    def draw(self, rng: np.random.Generator, fixed: dict | None = None) -> tuple[dict, dict]:
        """One document and the values drawn for it (by parameter path; present_p as true/false); ``fixed``
        values replace the draws of their parameters (the failure search's)."""
        doc = copy.deepcopy(self.base)
        drawn: dict[str, Any] = {}
        order = [k for k, d in self.params.items() if "ref" not in d] + \
                [k for k, d in self.params.items() if "ref" in d]
        for key in order:
            drawn[key] = self._draw(rng, self.params[key], drawn)     # drawn anyway: the stream stays the same
            if fixed and key in fixed:
                drawn[key] = fixed[key]
        absent = []
        for key in self.params:                 # in file order, so a path can go into an element set above
            if "present_p" in self.params[key]:
                if not drawn[key]:
                    absent.append(key)
            else:
                set_path(doc, key, drawn[key])
        for key in sorted(absent, key=lambda k: [str(p).zfill(6) for p in _split(k)], reverse=True):
            keys = _split(key)
            parent = get_path(doc, ".".join(map(str, keys[:-1]))) if len(keys) > 1 else doc
            del parent[keys[-1]]                # list elements from the highest index down
        return doc, drawn

    def sample(self, n: int, seed: int, start: int = 0, fixed: list[dict] | None = None) -> list[tuple[dict, dict]]:
        """``n`` valid scenario documents ``(doc, drawn)``; run ``i`` is named ``<family>_<i>`` (from ``start``);
        ``fixed[i]``: values the i-th draw takes instead of drawing them."""
        rng = np.random.default_rng([seed, 0x5EE9, start])
        out = []
        for i in range(n):
            for _ in range(MAX_REDRAWS):
                doc, drawn = self.draw(rng, fixed[i] if fixed else None)
                doc["name"] = f"{self.name}_{start + i:05d}"
                try:
                    scn.parse(doc, doc["name"])
                except scn.ScenarioError:
                    continue
                break
            else:
                raise FamilyError(self.path, "params", f"{MAX_REDRAWS} draws in a row broke the scenario schema")
            out.append((doc, drawn))
        return out

    def runs(self, first: int, n: int, seed: int) -> list[tuple[int, dict, dict]]:
        """Runs ``first`` .. ``first + n - 1`` of the sweep of this family and seed, as ``(index, doc, drawn)``:
        the same documents as in a sweep of ``first + n`` runs, so sweeps of consecutive ranges add up to one
        (drawing is cheap; running is what is split)."""
        return [(first + k, d, dr) for k, (d, dr) in enumerate(self.sample(first + n, seed)[first:])]

    def continuous(self) -> dict[str, tuple[float, float]]:
        """The parameters drawn from a uniform or normal distribution, with their ranges (the search's space)."""
        return {k: self.support(k) for k, d in self.params.items() if "uniform" in d or "normal" in d}

    def support(self, key: str) -> tuple[float, float] | list | None:
        """The range a parameter's draws lie in: (lo, hi) for numbers, the values for a choice, None otherwise."""
        d = self.params[key]
        for kind in ("uniform", "int"):
            if kind in d:
                return tuple(d[kind])
        if "normal" in d:
            return tuple(d["normal"][2:])
        if "choice" in d:
            return list(d["choice"])
        return None


def parse(doc: Any, path: str) -> Family:
    if not isinstance(doc, dict):
        raise FamilyError(path, "<root>", "must be a mapping with family, base and params")
    unknown = sorted(set(doc) - {"family", "description", "base", "params", "failure"})
    if unknown:
        raise FamilyError(path, unknown[0], "unknown key (known: family, description, base, params, failure)")
    name = doc.get("family")
    if not (isinstance(name, str) and name.isidentifier()):
        raise FamilyError(path, "family", "must be a name (letters, digits, _)")
    base = doc.get("base")
    if isinstance(base, str):
        try:
            base = scn.read_yaml(scn.resolve(base))
        except scn.ScenarioError as exc:
            raise FamilyError(path, "base", str(exc)) from None
    if not isinstance(base, dict):
        raise FamilyError(path, "base", "must be a scenario document or a catalogue scenario's name")
    base = dict(base, name=name)
    try:
        scn.parse(copy.deepcopy(base), f"{path}: base")
    except scn.ScenarioError as exc:
        raise FamilyError(path, "base", str(exc)) from None
    params = doc.get("params")
    if not isinstance(params, dict) or not params:
        raise FamilyError(path, "params", "must map scenario paths to distributions")
    for key, d in params.items():
        if not isinstance(key, str) or not key:
            raise FamilyError(path, f"params.{key}", "must be a path such as vehicles.1.v_mps")
        _check_dist(path, f"params.{key}", d, params)
        keys = _split(key)
        try:
            parent = get_path(base, ".".join(map(str, keys[:-1]))) if len(keys) > 1 else base
        except (KeyError, IndexError, TypeError):
            raise FamilyError(path, f"params.{key}", "the path does not lead into the base scenario") from None
        if isinstance(parent, list) and not (isinstance(keys[-1], int) and keys[-1] < len(parent)):
            raise FamilyError(path, f"params.{key}", "no such list element in the base scenario")
        if not isinstance(parent, (list, dict)):
            raise FamilyError(path, f"params.{key}", "the path does not lead into the base scenario")
        if "present_p" in d and keys[-1] not in (parent if isinstance(parent, dict) else range(len(parent))):
            raise FamilyError(path, f"params.{key}", "present_p needs the element in the base scenario")
    failure = doc.get("failure", {})
    known = {"min_ttc_s", "min_time_gap_s", "max_accel_mps2", "min_accel_mps2"}
    if not isinstance(failure, dict) or set(failure) - known or not all(_is_num(v) for v in failure.values()):
        raise FamilyError(path, "failure", f"must map some of {sorted(known)} to numbers")
    fam = Family(name, path, doc.get("description", ""), base, params, failure)
    try:
        fam.sample(1, 0)        # a family whose draws never make a valid scenario is refused here
    except FamilyError:
        raise
    return fam


def load(name_or_path: str) -> Family:
    path = resolve(name_or_path)
    if not path.is_file():
        raise FamilyError(str(path), "<file>", "no such family file")
    try:
        doc = scn.read_yaml(path)
    except scn.ScenarioError as exc:
        raise FamilyError(str(path), "<file>", exc.args[0] if exc.args else str(exc)) from None
    return parse(doc, str(path))
