"""Validated parameter dataclasses, ROS-free.

Every node keeps its parameters in one frozen dataclass whose fields carry a
unit, a closed range and a one-line meaning (``param(...)``).  The node reads
the values from ROS parameters (so ``--params-file bringup/params/<node>.yaml``
works as everywhere in ROS 2), builds the dataclass with :func:`build`, and a
wrong value stops the node with a :class:`ParamError` naming the parameter,
the value and the allowed range.  Cross-field rules live in a ``check()``
method on the dataclass and raise the same error.
"""
from __future__ import annotations

import copy
import dataclasses
import functools
import math
import os
from typing import Any, Mapping

import yaml


class ParamError(ValueError):
    """A parameter value is out of range or of the wrong type."""

    def __init__(self, owner: str, name: str, value: Any, reason: str):
        self.owner, self.name, self.value, self.reason = owner, name, value, reason
        super().__init__(f"parameter {owner}.{name} = {value!r}: {reason}")


def param(default: Any, unit: str = "", lo: float | None = None, hi: float | None = None,
          doc: str = "", choices: tuple | None = None) -> Any:
    """Declare a dataclass field with a unit, a closed range [lo, hi] and a meaning."""
    meta = {"unit": unit, "lo": lo, "hi": hi, "doc": doc, "choices": choices}
    if isinstance(default, (list, dict)):
        return dataclasses.field(default_factory=lambda: type(default)(default), metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def _check_scalar(owner: str, name: str, value: Any, kind: type, meta: Mapping) -> Any:
    if kind is bool:
        if not isinstance(value, bool):
            raise ParamError(owner, name, value, "must be true or false")
        return value
    if kind in (int, float):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ParamError(owner, name, value, f"must be a number ({meta.get('unit') or 'no unit'})")
        if kind is int and (not float(value).is_integer()):
            raise ParamError(owner, name, value, "must be a whole number")
        value = kind(value)
        if not math.isfinite(value):
            raise ParamError(owner, name, value, "must be finite")
        lo, hi, unit = meta.get("lo"), meta.get("hi"), meta.get("unit", "")
        if (lo is not None and value < lo) or (hi is not None and value > hi):
            rng = f"[{'-inf' if lo is None else lo}, {'inf' if hi is None else hi}]"
            raise ParamError(owner, name, value, f"must be in {rng} {unit}".rstrip())
        return value
    if kind is str:
        if not isinstance(value, str):
            raise ParamError(owner, name, value, "must be a string")
        choices = meta.get("choices")
        if choices and value not in choices:
            raise ParamError(owner, name, value, f"must be one of {list(choices)}")
        return value
    raise ParamError(owner, name, value, f"unsupported parameter type {kind}")


def _field_kind(f: dataclasses.Field) -> tuple[type, type | None]:
    """(outer type, element type for lists) from the field's default."""
    default = f.default if f.default is not dataclasses.MISSING else f.default_factory()
    if isinstance(default, list):
        elem = type(default[0]) if default else float
        return list, elem
    return type(default), None


def build(cls: type, values: Mapping[str, Any], owner: str | None = None) -> Any:
    """Build and validate ``cls`` from ``values``; unknown names are refused."""
    owner = owner or cls.__name__
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(values) - set(fields))
    if unknown:
        raise ParamError(owner, unknown[0], values[unknown[0]],
                         f"unknown parameter (known: {', '.join(sorted(fields))})")
    kwargs = {}
    for name, f in fields.items():
        if name not in values:
            continue
        kind, elem = _field_kind(f)
        value = values[name]
        if kind is list:
            if not isinstance(value, (list, tuple)):
                raise ParamError(owner, name, value, "must be a list")
            value = [_check_scalar(owner, f"{name}[{i}]", v, elem, f.metadata) for i, v in enumerate(value)]
        else:
            value = _check_scalar(owner, name, value, kind, f.metadata)
        kwargs[name] = value
    obj = cls(**kwargs)
    # Defaults are validated too: a default outside its own range is a bug worth stopping on.
    for name, f in fields.items():
        if name not in kwargs:
            kind, elem = _field_kind(f)
            if kind is not list:
                _check_scalar(owner, name, getattr(obj, name), kind, f.metadata)
    check = getattr(obj, "check", None)
    if check is not None:
        try:
            check()
        except ParamError:
            raise
        except ValueError as exc:  # cross-field rules raise ValueError("name: reason")
            name, _, reason = str(exc).partition(": ")
            raise ParamError(owner, name, getattr(obj, name, None), reason) from None
    return obj


@functools.lru_cache(maxsize=64)
def _parsed(path: str, mtime_ns: int, size: int) -> Any:
    """A params file parsed once per version of it (a sweep's runs read the same ten files: PyYAML took
    about 20 ms of each run)."""
    with open(path, encoding="utf-8") as fh:
        return yaml.safe_load(fh) or {}


def load_yaml(path: str, node_name: str) -> dict[str, Any]:
    """The ``ros__parameters`` mapping of ``node_name`` in a ROS 2 params file (a copy: callers may change it)."""
    st = os.stat(path)
    doc = _parsed(os.path.abspath(path), st.st_mtime_ns, st.st_size)
    section = doc.get(node_name) or doc.get("/**") or {}
    return copy.deepcopy(dict(section.get("ros__parameters") or {}))


def describe(cls: type) -> list[dict[str, Any]]:
    """Name, default, unit, range and meaning of every field (for docs and --help)."""
    rows = []
    for f in dataclasses.fields(cls):
        default = f.default if f.default is not dataclasses.MISSING else f.default_factory()
        rows.append({"name": f.name, "default": default, **f.metadata})
    return rows
