"""Scenario validation: every shipped file loads; malformed ones are refused with the
file, the key and the reason, and run_highway exits 2 before anything starts."""
import pytest

from lc_sim import scenario as scn

from harness import REPO
from scenario_cases import GOOD, _with


def test_shipped_scenarios_are_valid():
    files = sorted((REPO / "bringup" / "scenarios").glob("*.yaml"))
    assert files
    for f in files:
        sc = scn.load(str(f))
        assert sc.name == f.stem


def test_a_name_is_looked_up_in_the_catalogue_even_if_cwd_has_a_directory_of_that_name(tmp_path, monkeypatch):
    (tmp_path / "follow_short").mkdir()          # e.g. a run directory named after the scenario
    monkeypatch.chdir(tmp_path)
    assert scn.load("follow_short").path == str(scn.scenario_dir() / "follow_short.yaml")


def test_good_document_parses():
    sc = scn.parse(GOOD, "good.yaml")
    assert sc.vehicles[0].id == 1 and sc.lane_center_m(1) == pytest.approx(5.55)


@pytest.mark.parametrize("path, value, key, words", [
    ("ego.colour", "red", "ego.colour", "unknown key"),
    ("duration_s", "long", "duration_s", "must be a number"),
    ("vehicles.0.length_m", -4.0, "vehicles[0].length_m", "out of range"),
    ("vehicles.0.x_m", 2.0, "vehicles[0]", "overlaps ego"),
    ("vehicles.0.lane", 2, "vehicles[0].lane", "does not exist"),
    ("ego.lane", 3, "ego.lane", "does not exist"),
    ("road", KeyError, "road", "required key is missing"),
    ("driver.lane_change", "sometimes", "driver.lane_change", "must be one of"),
    ("vehicles.0.speed_profile", [[0, 18.0], [0, 10.0]], "vehicles[0].speed_profile[1]", "strictly increasing"),
    ("vehicles.0.speed_profile", [[0, 12.0]], "vehicles[0].speed_profile[0]", "must equal v_mps"),
    ("vehicles.0.lane_change_at_s", 3.0, "vehicles[0].to_lane", "needs the lane it goes to"),
    ("vehicles.0.to_lane", 0, "vehicles[0].to_lane", "lane next to"),
    ("vehicles.0.lane_change_s", 0.2, "vehicles[0].lane_change_s", "out of range"),
])
def test_malformed_documents_name_key_and_reason(path, value, key, words):
    with pytest.raises(scn.ScenarioError) as exc:
        scn.parse(_with(path, value), "bad.yaml")
    assert exc.value.key == key
    assert words in exc.value.reason
    assert str(exc.value).startswith("bad.yaml: ")


def test_at_time_needs_a_lane_to_change_into():
    doc = _with("driver", {"lane_change": "at_time", "at_s": 1.0, "direction": "right"})
    with pytest.raises(scn.ScenarioError, match="no lane to the right"):
        scn.parse(doc, "x.yaml")


def test_scenario_ranges_are_the_nodes_ranges():
    """The scenario schema takes its ranges from the dataclasses the nodes validate with (was 0.8-3.0 s for the
    ACC time gap against lc_acc's 0.8-2.2 s)."""
    for path, value, words in (("ego.time_gap_s", 2.5, "[0.8, 2.2]"), ("vehicles.0.length_m", 30.0, "[2.0, 25.0]"),
                               ("road.lanes", 7, "[1, 6]")):
        with pytest.raises(scn.ScenarioError) as exc:
            scn.parse(_with(path, value), "bad.yaml")
        assert words in exc.value.reason, path
