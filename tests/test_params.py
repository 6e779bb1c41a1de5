"""Parameter dataclasses: ranges, types, unknown names, cross-field rules; and a node
started with a wrong value stops with a message naming the parameter."""
import subprocess
import sys

import pytest

from lc_acc.core import AccParams
from lc_common.params import ParamError, build, load_yaml
from lc_common.road import RoadParams
from lc_common.vehicle import VehicleParams
from lc_common.rosnode import ros_environment

from conftest import REPO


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
    from lc_bringup import launch
    from lc_sim import scenario as scn
    sc = scn.load("thesis_event3")
    acc, shared = launch.acc_params(sc), launch.shared_params(sc)
    launch.check_envelope(acc, 0.05, shared["vehicle"])                 # the shipped files agree
    with pytest.raises(ParamError, match=r"jerk_max_mps3 = 5.0: outside lc_acc's acc.envelope_jerk_mps3 4"):
        launch.check_envelope(dataclasses.replace(acc, envelope_jerk_mps3=4.0), 0.05, shared["vehicle"])
    with pytest.raises(ParamError, match=r"a_max_mps2 = 2.94: outside"):
        launch.check_envelope(dataclasses.replace(acc, envelope_a_max_mps2=2.5), 0.05, shared["vehicle"])


@pytest.mark.graph
@pytest.mark.parametrize("override, words", [
    ("acc.time_gap_s:=0.5", "lc_acc.acc.time_gap_s = 0.5"),
    ("acc.no_such_gain:=1.0", "acc.no_such_gain"),
])
def test_node_stops_on_bad_parameter(override, words):
    proc = subprocess.run([sys.executable, "-m", "lc_acc.node", "--ros-args", "-p", override],
                          capture_output=True, text=True, timeout=60, env=ros_environment() | {"ROS_DOMAIN_ID": "101"})
    assert proc.returncode == 2
    assert words in proc.stderr


@pytest.mark.graph
def test_parameters_are_declared_to_ros_with_their_unit_range_and_read_only():
    """What ``ros2 param describe /lc_acc ...`` shows, through the node's own parameter services."""
    from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
    from rcl_interfaces.srv import DescribeParameters, SetParameters
    from rosharness import NodeUnderTest
    h = NodeUnderTest("lc_acc.node")
    try:
        def call(srv, name, req):
            cli = h.node.create_client(srv, f"/lc_acc/{name}")
            assert cli.wait_for_service(timeout_sec=30.0), f"/lc_acc/{name} never came up"
            fut = cli.call_async(req)
            while not fut.done():
                h.spin(0.05)
            return fut.result()
        names = ["acc.time_gap_s", "road.lanes", "vehicle.mass_kg", "input_sync"]
        d = call(DescribeParameters, "describe_parameters", DescribeParameters.Request(names=names)).descriptors
        gap, lanes, mass, sync = d
        assert (gap.floating_point_range[0].from_value, gap.floating_point_range[0].to_value) == (0.8, 2.2)
        assert "[s]" in gap.description and "eq. 2.2.4" in gap.description and gap.read_only
        assert (lanes.integer_range[0].from_value, lanes.integer_range[0].to_value) == (1, 6) and lanes.read_only
        assert "[kg]" in mass.description and "Table 2.1" in mass.description
        assert "exact" in sync.description and "latest" in sync.description
        value = ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=2.2)
        res = call(SetParameters, "set_parameters",
                   SetParameters.Request(parameters=[Parameter(name="acc.time_gap_s", value=value)]))
        assert not res.results[0].successful and "read-only" in res.results[0].reason
    finally:
        h.close()
