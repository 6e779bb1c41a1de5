"""The graph layer: tests that start processes (the nodes through bringup, a browser, Ray, SUMO, a command line).
Every test here is marked ``graph`` (``-m "not graph"`` leaves them out) and is in xdist group ``graph``: with
the suite's two workers (addopts ``-n 2 --dist loadgroup``) one worker runs the whole graph layer, one test at a
time as without xdist, while the other runs the unit layer (issue 28: the graph layer keeps about one core
busy; the unit layer is the other core's).  Within the layer the tests paced to the wall clock run last
(``WALL_CLOCK_LAST``): by then the unit layer is done, and they run on an otherwise idle machine as before."""
from __future__ import annotations

import pytest


#: files with tests paced to the wall clock (20 Hz publishers in the test process, --realtime runs, a browser, a
#: person's page): a load on the other core could make them miss a deadline, so they run after the rest
WALL_CLOCK_LAST = ("test_acc_node.py", "test_mpc_node.py", "test_planner_node.py", "test_perception_graph.py",
                   "test_hostile_graph.py", "test_faults.py", "test_graph.py", "test_web_graph.py", "test_drive.py",
                   "test_run_stack.py")


def pytest_collection_modifyitems(config, items):
    """Mark the graph layer (``graph``, xdist group ``graph``) and move its wall-clock files to its end, in the
    order of WALL_CLOCK_LAST (each file keeps its own order: Python's sort is stable)."""
    last = {name: i for i, name in enumerate(WALL_CLOCK_LAST)}
    graph = [it for it in items if "/tests/graph/" in str(it.path).replace("\\", "/")]
    for item in graph:
        item.add_marker(pytest.mark.graph)
        item.add_marker(pytest.mark.xdist_group("graph"))
    order = {id(it): (1, last[it.path.name]) if it.path.name in last else (0, 0) for it in graph}
    items.sort(key=lambda it: order.get(id(it), (-1, 0)))


@pytest.fixture(scope="session")
def follow_short_run(tmp_path_factory):
    """One follow_short through the real processes, read by test_graph and test_replay (issue 28: one run for
    the tests that only read it, not three).  Nobody may write into it."""
    from harness import run_highway
    out = tmp_path_factory.mktemp("follow_short") / "run"
    proc = run_highway("--scenario", "follow_short", "--out", str(out))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return out
