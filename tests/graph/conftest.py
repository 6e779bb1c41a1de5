"""The graph layer: tests that start processes (the nodes through bringup, a browser, Ray, SUMO, a command line).
Every test here is marked ``graph`` (``-m "not graph"`` leaves them out)."""
from __future__ import annotations

import pytest


def pytest_collection_modifyitems(config, items):
    for item in items:
        if "/tests/graph/" in str(item.path).replace("\\", "/"):
            item.add_marker(pytest.mark.graph)


@pytest.fixture(scope="session")
def follow_short_run(tmp_path_factory):
    """One follow_short through the real processes, read by test_graph and test_replay (issue 28: one run for
    the tests that only read it, not three).  Nobody may write into it."""
    from harness import run_highway
    out = tmp_path_factory.mktemp("follow_short") / "run"
    proc = run_highway("--scenario", "follow_short", "--out", str(out))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return out
