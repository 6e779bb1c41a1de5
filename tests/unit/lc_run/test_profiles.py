"""Decision profiles (issue 29): the scenario's ``profile:``, --profile, bringup/params/profiles.yaml, and the
three changes UN R79 refuses (thesis_event3, event_03, b_accelerates) run headless under each profile."""
import json

import pytest
import yaml

from lc_common.params import build, load_yaml
from lc_acc.core import AccParams
from lc_maneuver.fsm import ManeuverParams
from lc_mpc.core import MpcParams
from lc_run import topology
from lc_run.config import BadInput, node_overrides, prepare, profile_overrides
from lc_run.headless import Engine
from lc_sim import scenario as scn


def _maneuver_under(profile: str) -> ManeuverParams:
    values = load_yaml(str(topology.MANEUVER.params_file), topology.MANEUVER.name)["maneuver"]
    for k, v in profile_overrides(profile).get(topology.MANEUVER, {}).items():
        values[k.split(".", 1)[1]] = v
    return build(ManeuverParams, values)


def test_the_shipped_files_are_the_regulation_profile_and_the_thesis_profile_restores_the_thesis():
    reg, th = _maneuver_under("regulation"), _maneuver_under("thesis")
    assert (reg.profile, reg.a_lat_max_mps2, reg.a_dec_mps2) == ("regulation", 1.5, -2.0)     # R171 6.2.3, 6.2.4.3
    assert (th.profile, th.a_lat_max_mps2, th.a_dec_mps2) == ("thesis", 1.962, -2.94)        # 0.2 g, 0.3 g
    # the thesis's numbers are ManeuverParams' own defaults (the thesis as a library)
    d = ManeuverParams()
    assert (d.profile, d.a_lat_max_mps2, d.a_dec_mps2) == (th.profile, th.a_lat_max_mps2, th.a_dec_mps2)
    mpc = load_yaml(str(topology.MPC.params_file), topology.MPC.name)["mpc"]
    assert (mpc["a_min_mps2"], mpc["h_min_s"], mpc["brake_margin_mps2"]) == (-2.0, 0.6, 2.0)    # R171, D50
    assert profile_overrides("thesis")[topology.MPC] == {"mpc.a_min_mps2": -2.94, "mpc.brake_margin_mps2": 0.0,
                                                         "mpc.h_min_s": 0.5}
    d = MpcParams()
    assert (d.a_min_mps2, d.h_min_s, d.brake_margin_mps2) == (-2.94, 0.5, 0.0)
    # D51: lc_acc bounds its approach braking while a change is advised, except in the thesis profile
    assert load_yaml(str(topology.ACC.params_file), topology.ACC.name)["acc"]["advised_brake_bound"] is True
    assert profile_overrides("thesis")[topology.ACC] == {"acc.advised_brake_bound": False}
    assert AccParams().advised_brake_bound is False


def test_the_profile_comes_from_the_file_then_the_command_line_with_its_expectations(scenario_file):
    sc = scn.load("thesis_event3")
    assert sc.profile == "thesis" and sc.expect["first_maneuver_state"] == "S3_ACCEL_LEAD_B"
    reg = scn.under(sc, "regulation")
    assert reg.profile == "regulation" and reg.expect["first_maneuver_state"] == "S2_WAIT"
    assert reg.expect_under["thesis"] == sc.expect and scn.under(reg, "thesis").expect == sc.expect
    ov = node_overrides(reg, 0.05)
    assert topology.MANEUVER not in ov and ov[topology.MPC] == {"mpc.tick_s": 0.05}
    ov = node_overrides(sc, 0.05)
    assert ov[topology.MANEUVER]["maneuver.profile"] == "thesis"
    # a scenario without profile: runs regulation
    doc = yaml.safe_load(scn.resolve("follow_short").read_text())
    doc.pop("profile")
    assert prepare(str(scenario_file(doc)))[0].profile == "regulation"
    for bad, key in ((dict(doc, profile="strict"), "profile"),
                     (dict(doc, profile="thesis", expect_under={"thesis": {"lane_changes": 0}}), "expect_under.thesis"),
                     (dict(doc, expect_under={"regulation": {"final_lane": 4}}), "expect_under.regulation")):
        with pytest.raises(BadInput, match=key.replace(".", r"\.")):
            prepare(str(scenario_file(bad)))


def test_a_malformed_profiles_file_is_refused_with_its_key(tmp_path):
    f = tmp_path / "profiles.yaml"
    for text, key in (("regulation: {}\n", "<root>"), ("regulation: {}\nthesis: {lc_nav: {}}\n", "thesis.lc_nav"),
                      ("regulation: {}\nthesis: {lc_mpc: [1]}\n", "thesis.lc_mpc")):
        f.write_text(text)
        with pytest.raises(scn.ScenarioError, match=key):
            profile_overrides("thesis", f)


@pytest.mark.parametrize("name", ["thesis_event3", "event_03", "b_accelerates"])
def test_the_changes_r79_refuses_wait_under_regulation_and_run_as_before_under_the_thesis(name, tmp_path):
    for profile, r79 in (("regulation", 0), ("thesis", 1)):
        eng = Engine(name, profile=profile)
        eng.run()
        s = eng.summary(tmp_path / profile, 0.0)
        failed = {k: e for k, e in s["expectations"].items() if not e["ok"]}
        assert s["profile"] == profile and s["exit_code"] == 0 and not failed, json.dumps(failed)
        judged = s["metrics"]["judges"]
        assert judged["r79_violations"] == r79       # the thesis's E3 change breaks R79 (issue 29's figures)
        if profile == "thesis":
            assert judged["r79_min_margin_m"] < -10.0
