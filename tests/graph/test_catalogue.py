"""Issue 8's scenario catalogue through the real processes: every expectation of each file (exit 0), nothing
lost or late, and the headless engine the same system, bit for bit (issue 16).  What each scenario is about is
asserted on its headless run (tests/unit/lc_run/test_catalogue.py, issue 28): here the graph runs three files
whose paths through the nodes differ from the others' (a cut-in taken as the lead before its centre crosses,
an abort for a car entering the target lane, lc_acc's fallback braking with no plan; the platoon's ACC traffic
is the plant's, the same World in both engines: bench/bag_hashes.py compares it), and test_events, test_sumo, test_graph,
test_replay, test_faults and test_mpc_e2e run more; bench/bag_hashes.py --scenarios compares any file."""
import json

import pytest

from harness import assert_headless_equals_graph, run_highway, summary_of

pytestmark = pytest.mark.graph

THROUGH_THE_GRAPH = ["cut_in_close", "target_lane_intrusion", "unsafe_signal"]


@pytest.mark.parametrize("name", THROUGH_THE_GRAPH)
def test_the_graph_meets_the_files_expectations_and_equals_the_headless_engine(tmp_path, name):
    out = tmp_path / "run"
    proc = run_highway("--scenario", name, "--out", str(out))
    s = summary_of(out)
    assert proc.returncode == 0, (s["headline"], s["expectations"])
    assert s["expectations"] and all(e["ok"] for e in s["expectations"].values())
    assert set(s["late_answers"].values()) == {0} and s["lost_messages"] == {}
    assert assert_headless_equals_graph(name, out) > 20


def test_under_the_regulation_profile_thesis_event3_waits_through_the_graph_as_headless(tmp_path):
    """issue 29: --profile regulation through the real processes: no change (R79's S_rear), the expectations
    written for that profile met, and the headless engine the same system under it too."""
    out = tmp_path / "run"
    proc = run_highway("--scenario", "thesis_event3", "--profile", "regulation", "--out", str(out))
    s = summary_of(out)
    assert proc.returncode == 0, (s["headline"], s["expectations"])
    assert s["profile"] == "regulation" and s["expectations"]["r79_violations"]["ok"]
    assert s["expectations"]["first_maneuver_state"]["actual"] == "S2_WAIT"
    launch = json.loads((out / "launch.json").read_text())
    assert "maneuver.profile" not in json.dumps(launch)          # regulation: the params files as shipped
    assert assert_headless_equals_graph("thesis_event3", out, profile="regulation") == 201
