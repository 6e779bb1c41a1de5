"""The topic contract of the lc_* graph, in one place.

Everything two nodes must agree on lives here and nowhere else, in five modules:

* :mod:`.samples` (no ROS import): the frames, the enums carried on the wire (:class:`Role`,
  :class:`AccState`, :class:`ManeuverState`, :class:`AdviceLevel`, :class:`Phase`), the PointCloud2 layouts
  of ``/sensing/objects``, ``/perception/objects`` and ``/sim/ground_truth``, the physical ranges and the
  typed frozen samples (:class:`Odom`, :class:`DriverInput`, :class:`ObjectList`, :class:`Advice`,
  :class:`Request`, :class:`Trajectory`, :class:`Command`, ...);
* :mod:`.topics`: every topic, its name, message type, QoS, frame, publisher, content and rate
  (:data:`TOPICS`; docs/interfaces.md is generated from it: ``python -m lc_common.contract``);
* :mod:`.codecs`: **one encode / decode pair per message**.  Decoders validate: a message that breaks the
  contract raises :class:`Refused` with the reason (and the tick's stamp when it is known, so a node can still
  answer that tick).  Floats travel losslessly;
* :mod:`.transport`: the headless engine's in-process hand-over (``pass_sample``);
* :mod:`.doc`: the generated tables of docs/interfaces.md.

Every name stays importable from here (``from lc_common.contract import Odom, encode_odom``).  The samples
are imported at once; the ROS halves only when one of their names is first asked for, so a session that
imports only samples never imports rclpy or a message package (tests/unit/test_structure.py).

Nodes never read a message field by hand; sessions (the per-tick logic) see samples only.
"""
from __future__ import annotations

import importlib

from .samples import *  # noqa: F401,F403  (the ROS-free names: every one is public API)
from .samples import __all__ as _SAMPLES

#: the modules that import rclpy or a message package, loaded on first use of one of their names
_ROS_MODULES = ("topics", "codecs", "transport", "doc")


def __getattr__(name: str):
    if name.startswith("__"):
        raise AttributeError(name)
    for mod in _ROS_MODULES:
        m = importlib.import_module(f"{__name__}.{mod}")
        if name in vars(m) and not name.startswith("_"):
            value = globals()[name] = vars(m)[name]
            return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    names = set(_SAMPLES) | set(_ROS_MODULES)
    for mod in _ROS_MODULES:
        names |= {n for n in vars(importlib.import_module(f"{__name__}.{mod}")) if not n.startswith("_")}
    return sorted(names)
