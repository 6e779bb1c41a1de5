"""The process-starting tests of test_scenario.py (tests/unit/lc_sim/test_scenario.py has the rest)."""
import pytest

from harness import run_highway
from scenario_cases import _with


@pytest.mark.graph
def test_run_highway_refuses_a_bad_file_before_anything_starts(scenario_file, tmp_path):
    bad = scenario_file(_with("vehicles.0.width_m", 9.0))
    out = tmp_path / "run"
    proc = run_highway("--scenario", str(bad), "--out", str(out), timeout=60)
    assert proc.returncode == 2
    assert str(bad) in proc.stderr and "vehicles[0].width_m" in proc.stderr
    assert not out.exists()  # nothing written
    proc = run_highway("--scenario", "no_such_scenario", "--out", str(out), timeout=60)
    assert proc.returncode == 2 and "no such scenario file" in proc.stderr
    # what a node would refuse is refused before anything starts: lc_acc's time gaps are its options only
    bad = scenario_file(_with("ego.time_gap_s", 0.9))
    proc = run_highway("--scenario", str(bad), "--out", str(out), timeout=60)
    assert proc.returncode == 2 and not out.exists()
    assert str(bad) in proc.stderr and "time_gap_s = 0.9: must be one of time_gap_options_s" in proc.stderr
