"""The house rules of issue 27, checked on the source: files a newcomer can read, lc_acc's arbiter a short
pipeline, sessions and cores that import without ROS, and the node topology the same as each package's wiring."""
from __future__ import annotations

import ast
import contextlib
import importlib
import importlib.abc
import sys

import pytest

from harness import REPO

SRC = REPO / "src"
MAX_LINES = 450


def test_no_source_file_is_over_450_lines():
    long = {str(f.relative_to(REPO)): n for f in sorted(SRC.glob("lc_*/lc_*/**/*.py"))
            if (n := len(f.read_text(encoding="utf-8").splitlines())) > MAX_LINES}
    assert not long, long


def test_acc_core_update_is_a_short_pipeline():
    tree = ast.parse((SRC / "lc_acc" / "lc_acc" / "core.py").read_text(encoding="utf-8"))
    cls = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "AccCore")
    update = next(n for n in cls.body if isinstance(n, ast.FunctionDef) and n.name == "update")
    length = update.end_lineno - update.lineno + 1
    assert length <= 60, f"AccCore.update is {length} lines"


ROS = ("rclpy", "rosidl_runtime_py", "builtin_interfaces", "std_msgs", "geometry_msgs", "nav_msgs", "sensor_msgs",
       "diagnostic_msgs", "trajectory_msgs", "visualization_msgs", "rosgraph_msgs")
ROS_FREE = [f"{pkg}.{mod}" for pkg in ("lc_acc", "lc_perception", "lc_maneuver", "lc_planner", "lc_mpc")
            for mod in ("session", "core", "tracker", "fsm") if (SRC / pkg / pkg / f"{mod}.py").is_file()]


class _NoRos(importlib.abc.MetaPathFinder):
    """Refuses every ROS module: importing one is the failure under test."""
    seen: list

    def __init__(self):
        self.seen = []

    def find_spec(self, fullname, path=None, target=None):
        if fullname.split(".")[0] in ROS:
            self.seen.append(fullname)
            raise ImportError(f"{fullname} imported by a module that must not need ROS")
        return None


@contextlib.contextmanager
def without_ros():
    """lc_* and every ROS module unloaded and ROS refused, for the block; then both put back as they were (other
    modules, numpy's C extension among them, cannot be loaded twice and stay)."""
    def ours(name):
        return name.split(".")[0] in ROS or name.startswith("lc_")
    saved = {n: m for n, m in sys.modules.items() if ours(n)}
    blocker = _NoRos()
    for name in saved:
        del sys.modules[name]
    sys.meta_path.insert(0, blocker)
    try:
        yield blocker
    finally:
        sys.meta_path.remove(blocker)
        for name in [n for n in sys.modules if ours(n)]:
            del sys.modules[name]
        sys.modules.update(saved)


def test_sessions_and_cores_import_without_rclpy():
    """Imported in this process with every ROS module unloaded and refused."""
    assert ROS_FREE and "lc_acc.session" in ROS_FREE and "lc_mpc.core" in ROS_FREE
    with without_ros() as blocker:
        for mod in ROS_FREE:
            importlib.import_module(mod)
        loaded = sorted(n for n in sys.modules if n.split(".")[0] in ROS)
    assert not blocker.seen and not loaded, (blocker.seen, loaded)


def test_the_blocker_does_catch_a_ros_import():
    """The check above can fail: the contract's codecs do need ROS."""
    with without_ros(), pytest.raises(ImportError):
        importlib.import_module("lc_common.contract.codecs")


def test_the_topology_is_what_each_package_wires():
    """lc_run.topology's NodeSpec of each controller publishes exactly what its ``wire()`` publishes, and
    subscribes to everything it reads (with the shipped parameters and with the graph's lc_acc)."""
    from lc_run import topology
    from lc_run.config import node_overrides, shared_params
    from lc_run.headless import controller_params
    from lc_sim import scenario as scn
    sc = scn.load("thesis_event3")
    shared, overrides = shared_params(sc), node_overrides(sc, 0.05)
    for spec in topology.CONTROLLERS:
        wiring = importlib.import_module(spec.wiring).wire(controller_params(spec, shared, overrides.get(spec, {})).load)
        assert wiring.name == spec.name
        assert {t.name for t in wiring.outputs} == set(spec.publishes), spec.name
        assert {i.topic.name for i in wiring.inputs} <= set(spec.subscribes), spec.name
