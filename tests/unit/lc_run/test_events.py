"""Scenario files event_01 ... event_13 (thesis section 3.3) through the headless engine: each asserts in its
expect block the first state the maneuver module decides (issue 28: the graph runs three of them and compares
the two engines bit for bit, tests/graph/test_events.py)."""
import pytest

from lc_run.headless import Engine
from lc_sim import scenario as scn

from harness import REPO

EVENT_FILES = sorted((REPO / "bringup" / "scenarios").glob("event_*.yaml"))


def test_there_is_one_file_per_event():
    assert [f.stem for f in EVENT_FILES] == [f"event_{k:02d}" for k in range(1, 14)]


@pytest.mark.parametrize("path", EVENT_FILES, ids=[f.stem for f in EVENT_FILES])
def test_event_scenario_passes(path, tmp_path):
    sc = scn.load(str(path))
    eng = Engine(str(path))
    eng.run()
    s = eng.summary(tmp_path / "stats", 0.0)
    assert s["exit_code"] == 0, (s["headline"], s["metrics"].get("maneuver_states"), s["expectations"])
    assert s["metrics"]["first_maneuver_state"] == sc.expect["first_maneuver_state"]
    assert all(e["ok"] for e in s["expectations"].values()) and len(s["expectations"]) == len(sc.expect)
