"""The process-starting tests of test_planner.py (tests/unit/lc_planner/test_planner.py has the rest)."""
import json
import subprocess
import sys

import pytest

from lc_planner import optimal as opt


def test_explain_cli_json_plot_and_exit_codes(tmp_path):
    png = tmp_path / "map.png"
    run = lambda *a: subprocess.run([sys.executable, "-m", "lc_planner.explain", *a], capture_output=True, text=True)
    p = run("--v0", "25", "--vf", "28", "--T", "3.576", "--d", "101", "--obstacle-x", "-17",
            "--obstacle-v", "28", "--no-dynamic-bounds", "--plot", str(png))
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout.strip().splitlines()[-1])
    for key in ("T", "d", "a6_admissible", "a6", "min_clearance_m", "peak_accel_mps2"):
        assert key in out
    assert out["a6"] is not None and any(lo <= out["a6"] <= hi for lo, hi in out["a6_admissible"])
    assert png.stat().st_size > 10_000
    p = run("--v0", "30", "--vf", "25", "--T", "3.585", "--d", "80", "--obstacle-x", "3", "--obstacle-v", "25")
    assert p.returncode == 0 and json.loads(p.stdout)["a6"] is None
    p = run("--v0", "25")                              # optimal T*, d*
    out = json.loads(p.stdout)
    assert (out["T"], out["d"]) == pytest.approx(opt.optimal(25.0, 3.7, 0.2 * 9.81))
    for bad in (["--v0", "25", "--T", "-1"], ["--v0", "nan"], ["--v0", "25", "--obstacle-x", "1", "--obstacle-v", "25",
                                                             "--obstacle-lane", "0"]):
        p = run(*bad)
        assert p.returncode == 2 and p.stderr.startswith("lc_planner.explain: ")
