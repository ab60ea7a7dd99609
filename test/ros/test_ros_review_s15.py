"""Session 15 review over DDS (vehicle-team view): what the controller node's ROS surface took,
swallowed or sent that it should not have. Each test fails on the code before its fix."""

from __future__ import annotations

import pytest
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType, ParameterValue
from rcl_interfaces.srv import ListParameters, SetParametersAtomically
from ros_helpers import assert_running, set_parameters

pytestmark = pytest.mark.dds
NODE = "/uge_mpc_node"


def double(name: str, value: float) -> ParameterMsg:
    return ParameterMsg(name=name, value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=value))


# -- 2. an empty parameter name -----------------------------------------------------------------
def test_an_empty_parameter_name_is_refused_and_never_listed(launch, client):
    """rclpy's undeclared-name check is ``any(<undeclared names>)``, and "" is falsy: a parameter
    named "" was set (successful=true) and listed by ~/list_parameters from then on (rclcpp refuses
    an empty name)."""
    ctrl = launch("controller")
    result = set_parameters(client, NODE, [double("", 1.0)])[0]
    assert not result.successful and "must not be empty" in result.reason, result
    atomic = client.node.create_client(SetParametersAtomically, f"{NODE}/set_parameters_atomically")
    result = client.call(atomic, SetParametersAtomically.Request(parameters=[double("goal_x", 2.0), double("", 1.0)]),
                         timeout=20.0, probe=SetParametersAtomically.Request()).result
    assert not result.successful and "must not be empty" in result.reason, result
    lister = client.node.create_client(ListParameters, f"{NODE}/list_parameters")
    names = client.call(lister, ListParameters.Request(), timeout=20.0).result.names
    assert "" not in names and "safety_time" in names, names
    assert set_parameters(client, NODE, [double("goal_x", 1.0)])[0].successful  # the service still works
    assert_running(ctrl)
