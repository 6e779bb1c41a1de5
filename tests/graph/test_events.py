"""Scenario files event_NN (thesis section 3.3) through the real processes: two events whose decisions
differ (E3 -> S3 leading b, E11 -> S6 following b; a waiting S2 runs through the graph in test_catalogue's
thesis_event3 under the regulation profile), each meeting its expect block and the
headless engine the same system bit for bit (issue 16).  Every event file runs headless in
tests/unit/lc_run/test_events.py (issue 28)."""
import pytest

from lc_sim import scenario as scn

from harness import REPO, assert_headless_equals_graph, run_highway, summary_of

pytestmark = pytest.mark.graph

THROUGH_THE_GRAPH = [REPO / "bringup" / "scenarios" / f"event_{k:02d}.yaml" for k in (3, 11)]


@pytest.mark.parametrize("path", THROUGH_THE_GRAPH, ids=[f.stem for f in THROUGH_THE_GRAPH])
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
