"""Parameter dataclasses: ranges, types, unknown names, cross-field rules; and a node
started with a wrong value stops with a message naming the parameter."""

import pytest

from lc_acc.core import AccParams
from lc_common.params import ParamError, build, load_yaml
from lc_common.road import RoadParams
from lc_common.vehicle import VehicleParams

from harness import REPO


def test_defaults_are_valid():
    assert build(AccParams, {}).time_gap_s == 1.5
    assert build(VehicleParams, {}).mass_kg == 1569.0  # Table 2.1


@pytest.mark.parametrize("name, value, words", [
    ("time_gap_s", 0.5, "[0.8, 2.2]"),        # never below 0.8 s
    ("ctg_lambda", -1.0, "ctg_lambda"),
    ("a_max_mps2", "fast", "must be a number"),
    ("mpc_timeout_periods", 2.5, "whole number"),
    ("a_min_mps2", 1.0, "[-10.0, -0.1]"),     # a deceleration bound of the wrong sign
    ("time_gapp_s", 1.5, "unknown parameter"),
])
def test_bad_values_name_the_parameter(name, value, words):
    with pytest.raises(ParamError) as exc:
        build(AccParams, {name: value}, owner="lc_acc")
    assert f"lc_acc.{name}" in str(exc.value) and words in str(exc.value)


def test_cross_field_rule():
    with pytest.raises(ParamError, match=r"time_gap_s = 1.2: must be one of time_gap_options_s"):
        build(AccParams, {"time_gap_s": 1.2})
    with pytest.raises(ParamError, match="at least three"):
        build(AccParams, {"time_gap_options_s": [1.5, 2.0], "time_gap_s": 1.5})


def test_shipped_params_files_validate():
    acc = load_yaml(str(REPO / "bringup/params/lc_acc.yaml"), "lc_acc")
    build(AccParams, acc["acc"])
    veh = load_yaml(str(REPO / "bringup/params/vehicle.yaml"), "any_node")
    build(VehicleParams, veh["vehicle"])
    road = load_yaml(str(REPO / "bringup/params/road.yaml"), "any_node")
    assert build(RoadParams, road["road"]) == RoadParams()     # the shipped file holds the defaults


def test_lc_mpc_bounds_must_lie_inside_lc_accs_envelope():
    import dataclasses
    from lc_run import config as launch
    from lc_sim import scenario as scn
    sc = scn.load("thesis_event3")
    acc, shared = launch.acc_params(sc), launch.shared_params(sc)
    launch.check_envelope(acc, 0.05, shared["vehicle"])                 # the shipped files agree
    with pytest.raises(ParamError, match=r"jerk_max_mps3 = 5.0: outside lc_acc's acc.envelope_jerk_mps3 4"):
        launch.check_envelope(dataclasses.replace(acc, envelope_jerk_mps3=4.0), 0.05, shared["vehicle"])
    with pytest.raises(ParamError, match=r"a_max_mps2 = 2.94: outside"):
        launch.check_envelope(dataclasses.replace(acc, envelope_a_max_mps2=2.5), 0.05, shared["vehicle"])
