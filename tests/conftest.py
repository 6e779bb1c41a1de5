"""The suite's root conftest: its folder (tests/) on sys.path for the shared helpers (harness, rosharness,
stackharness, browser, mutants), and the fixtures every layer may use.  The layers: tests/unit/<package>/ (no
process, no DDS: tests/unit/conftest.py refuses to start one) and tests/graph/ (anything that starts a node, a
browser, Ray or SUMO), each marked by its folder's conftest (``unit`` / ``graph``)."""
from __future__ import annotations

import os
import sys
import warnings
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))


@pytest.fixture(autouse=True)
def _environment_as_found():
    """Every test leaves os.environ as it found it.  The ROS harnesses point os.environ at the domain they claim
    (rclpy in the test process reads it at init) and put it back when they close; a test whose harness did not
    get that far would leave ROS_DOMAIN_ID behind, and the next claim_domain() in that process would take the
    stale domain as the user's choice (seen once with two xdist workers: a lock of None)."""
    saved = dict(os.environ)
    if "ROS_DOMAIN_ID" in saved:
        warnings.warn(f"ROS_DOMAIN_ID={saved['ROS_DOMAIN_ID']} is set in the test process before this test "
                      "(a fixture's or the shell's): harnesses claim their own domain regardless")
    yield
    if dict(os.environ) != saved:
        os.environ.clear()
        os.environ.update(saved)


@pytest.fixture
def scenario_file(tmp_path):
    """Write a scenario dict to a YAML file and return its path."""
    import yaml

    def write(doc: dict, name: str = "sc.yaml") -> Path:
        p = tmp_path / name
        p.write_text(yaml.safe_dump(doc, sort_keys=False))
        return p
    return write
