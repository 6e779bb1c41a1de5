"""The process-starting tests of test_scenario_mutants.py (tests/unit/lc_sim/test_scenario_mutants.py has the rest)."""
from __future__ import annotations

import os
import subprocess
import sys

import pytest

from harness import RUN_HIGHWAY
from mutants import MUTANTS













@pytest.mark.graph
@pytest.mark.parametrize("label", ["billion laughs", "deep nesting", "5000-digit integer", "thesis_ch2:latin-1",
                                   "thesis_ch2:traversal", "thesis_ch2:dt does not divide the tick"])
def test_the_command_line_refuses_them_too(label, tmp_path):
    data = dict(MUTANTS)[label]
    f = tmp_path / "bad.yaml"
    f.write_bytes(data)
    out = tmp_path / "run"
    p = subprocess.run([sys.executable, str(RUN_HIGHWAY), "--scenario", str(f), "--out", str(out)],
                       capture_output=True, text=True, timeout=60, cwd=tmp_path)
    assert p.returncode == 2 and str(f) in p.stderr and "Traceback" not in p.stderr, p.stderr
    assert not out.exists() and not (tmp_path / "runs").exists()


@pytest.mark.graph
@pytest.mark.parametrize("args, env, words", [
    (["--seed", "-5"], {}, "outside -1..2^31-1"),
    (["--seed", "x"], {}, "not a whole number"),
    (["--out", "FILE"], {}, "exists and is not a directory"),
    ([], {"ROS_DOMAIN_ID": "abc"}, "ROS_DOMAIN_ID='abc'"),
])
def test_bad_arguments_and_environment_are_refused(args, env, words, tmp_path):
    (tmp_path / "FILE").write_text("not a directory")
    args = [str(tmp_path / "FILE") if a == "FILE" else a for a in args]
    if "--out" not in args:
        args += ["--out", str(tmp_path / "run")]
    e = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"} | env
    p = subprocess.run([sys.executable, str(RUN_HIGHWAY), "--scenario", "follow_short", *args],
                       capture_output=True, text=True, timeout=60, cwd=tmp_path, env=e)
    assert p.returncode == 2 and words in p.stderr and "Traceback" not in p.stderr, p.stderr
    assert not (tmp_path / "run").exists() and (tmp_path / "FILE").read_text() == "not a directory"
