"""The suite's root conftest: its folder (tests/) on sys.path for the shared helpers (harness, rosharness,
stackharness, browser, mutants), and the fixtures every layer may use.  The layers: tests/unit/<package>/ (no
process, no DDS: tests/unit/conftest.py refuses to start one) and tests/graph/ (anything that starts a node, a
browser, Ray or SUMO), each marked by its folder's conftest (``unit`` / ``graph``)."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))


@pytest.fixture
def scenario_file(tmp_path):
    """Write a scenario dict to a YAML file and return its path."""
    import yaml

    def write(doc: dict, name: str = "sc.yaml") -> Path:
        p = tmp_path / name
        p.write_text(yaml.safe_dump(doc, sort_keys=False))
        return p
    return write
