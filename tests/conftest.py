"""Shared test helpers.  Graph tests start the real processes through bringup, which
claims a free ROS domain per run and uses the shipped loopback-only DDS profile."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
RUN_HIGHWAY = REPO / "bringup" / "run_highway.py"


def run_highway(*args: str, timeout: float = 300.0, env: dict | None = None) -> subprocess.CompletedProcess:
    """Run bringup/run_highway.py as a user would; returns the completed process."""
    e = dict(os.environ)
    e.pop("ROS_DOMAIN_ID", None)  # let every run claim its own domain
    e.update(env or {})
    return subprocess.run([sys.executable, str(RUN_HIGHWAY), *args], capture_output=True, text=True,
                          timeout=timeout, env=e, cwd=REPO)


def pids_with(*parts: str, exclude: str | None = None) -> list[int]:
    """Processes whose command line contains every one of ``parts`` (and not ``exclude``), from /proc."""
    pids = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                cmd = (d / "cmdline").read_bytes().decode(errors="replace")
            except OSError:
                continue
            if all(p in cmd for p in parts) and not (exclude and exclude in cmd):
                pids.append(int(d.name))
    return pids


def summary_of(out: Path) -> dict:
    return json.loads((out / "summary.json").read_text())


@pytest.fixture
def scenario_file(tmp_path):
    """Write a scenario dict to a YAML file and return its path."""
    import yaml

    def write(doc: dict, name: str = "sc.yaml") -> Path:
        p = tmp_path / name
        p.write_text(yaml.safe_dump(doc, sort_keys=False))
        return p
    return write
