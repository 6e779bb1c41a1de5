"""The process-starting tests of test_scenario.py (tests/unit/lc_sim/test_scenario.py has the rest)."""
import copy

import pytest


from harness import run_highway

GOOD = {
    "name": "t", "duration_s": 10.0,
    "road": {"lanes": 2, "lane_width_m": 3.7},
    "ego": {"lane": 0, "x_m": 0.0, "v_mps": 20.0, "set_speed_mps": 25.0},
    "vehicles": [{"lane": 0, "x_m": 50.0, "v_mps": 18.0}],
    "driver": {"lane_change": "never"},
}


def _with(path, value):
    doc = copy.deepcopy(GOOD)
    node = doc
    keys = path.split(".")
    for k in keys[:-1]:
        node = node[int(k)] if k.isdigit() else node[k]
    last = keys[-1]
    if value is KeyError:
        del node[last]
    else:
        node[last] = value
    return doc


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
