"""The graph layer: tests that start processes (the nodes through bringup, a browser, Ray, SUMO, a command line).
Every test here is marked ``graph`` (``-m "not graph"`` leaves them out)."""
from __future__ import annotations

import pytest


def pytest_collection_modifyitems(config, items):
    for item in items:
        if "/tests/graph/" in str(item.path).replace("\\", "/"):
            item.add_marker(pytest.mark.graph)
