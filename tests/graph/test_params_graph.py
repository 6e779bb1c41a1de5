"""The process-starting tests of test_params.py (tests/unit/lc_common/test_params.py has the rest)."""
import subprocess
import sys

import pytest

from lc_common.rosnode import ros_environment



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
