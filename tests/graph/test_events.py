"""Scenario files event_01 ... event_13 (thesis section 3.3) through the real processes:
each asserts in its expect block the first state the maneuver module decides."""
import pytest

from lc_sim import scenario as scn

from harness import REPO, assert_headless_equals_graph, run_highway, summary_of

pytestmark = pytest.mark.graph

EVENT_FILES = sorted((REPO / "bringup" / "scenarios").glob("event_*.yaml"))


def test_there_is_one_file_per_event():
    assert [f.stem for f in EVENT_FILES] == [f"event_{k:02d}" for k in range(1, 14)]


@pytest.mark.parametrize("path", EVENT_FILES, ids=[f.stem for f in EVENT_FILES])
def test_event_scenario_passes(path, tmp_path):
    sc = scn.load(str(path))
    out = tmp_path / "run"
    proc = run_highway("--scenario", str(path), "--out", str(out))
    s = summary_of(out)
    assert proc.returncode == 0, (s["headline"], s["metrics"].get("maneuver_states"), s["expectations"])
    assert s["metrics"]["first_maneuver_state"] == sc.expect["first_maneuver_state"]
    assert s["lost_messages"] == {} and set(s["late_answers"].values()) == {0}
    # issue 16: the headless engine is the same system (forces and ground truth bit for bit)
    assert assert_headless_equals_graph(str(path), out) == int(round(sc.duration_s / 0.05)) + 1
