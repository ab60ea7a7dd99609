"""Session 14 review over DDS: inputs on the controller node's ROS surface that ended its process,
hung it or let a wrong command out. Each test fails on the code before its fix."""

from __future__ import annotations

import json
import signal

import pytest
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, SetParametersAtomically
from rclpy.parameter import parameter_value_to_python
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from lifecycle_msgs.msg import Transition
from ros_helpers import PARAMS_FILE, Rig, assert_running, change_state, set_parameters, wait_for_log
from rosgraph_msgs.msg import Clock
from std_msgs.msg import String
from std_srvs.srv import SetBool

from uge_mpc_ros.ros import dds_env
from uge_mpc_ros.ros.closed_loop import node_command, start_process, stop_process

pytestmark = pytest.mark.dds
NODE = "/uge_mpc_node"


def get_param(client, name: str):
    srv = client.node.create_client(GetParameters, f"{NODE}/get_parameters")
    return parameter_value_to_python(client.call(srv, GetParameters.Request(names=[name]), timeout=20.0).values[0])


def set_atomically(client, params: list):
    """``~/set_parameters_atomically`` (the empty request, which sets nothing, probes the response path)."""
    srv = client.node.create_client(SetParametersAtomically, f"{NODE}/set_parameters_atomically")
    return client.call(srv, SetParametersAtomically.Request(parameters=params), timeout=20.0,
                       probe=SetParametersAtomically.Request()).result


def double(name: str, value: float) -> ParameterMsg:
    return ParameterMsg(name=name, value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=value))


def test_a_parameter_of_an_unknown_type_is_refused_and_the_node_keeps_running(launch, client):
    """ParameterValue.type is a uint8 of which 0-9 are defined; rclpy's parameter service turns
    any other into ``Parameter.Type(99)`` unguarded, and its ValueError left the executor: the
    controller process ended (a client built against a newer rcl_interfaces, a corrupt bridge)."""
    ctrl = launch("controller", safety_time=0.3)
    bogus = ParameterMsg(name="safety_time", value=ParameterValue(type=99, double_value=0.0))
    result = set_parameters(client, NODE, [bogus])[0]
    assert not result.successful and "type 99" in result.reason, result
    result = set_atomically(client, [double("goal_x", 2.0), bogus])
    assert not result.successful and "type 99" in result.reason, result
    assert get_param(client, "safety_time") == 0.3 and get_param(client, "goal_x") == 0.0  # nothing applied
    assert set_parameters(client, NODE, [double("safety_time", 0.25)])[0].successful  # the service still works
    assert get_param(client, "safety_time") == 0.25
    assert "unknown type 99" in wait_for_log(ctrl, "parameter refused")
    assert_running(ctrl)
    assert "Traceback" not in ctrl.log.read_text()


def test_cmd_watchdog_survives_a_parameter_of_an_unknown_type(domain_id, client, tmp_path):
    """The same request to the stall watchdog between controller and drive: it ended too (a zero
    on its way out), and the controller's commands then reached no drive."""
    log = tmp_path / "cmd_watchdog.log"
    proc = start_process(node_command("uge_mpc_ros.ros.cmd_watchdog", None, {}), dds_env.child_env(domain_id), log)
    proc.log = log
    try:
        bogus = ParameterMsg(name="timeout", value=ParameterValue(type=200))
        result = set_parameters(client, "/cmd_watchdog", [bogus], timeout=20.0)[0]
        assert not result.successful and "type 200" in result.reason, result
        assert "unknown type 200" in wait_for_log(proc, "parameter refused")
        assert_running(proc)
    finally:
        stop_process(proc, signal.SIGINT, timeout=5.0)


def test_a_negative_clock_is_dropped_and_the_node_keeps_cycling_on_the_last_time(launch, client):
    """builtin_interfaces/Time.sec is an int32: a /clock at sec -1 (a simulator or bag tool that
    subtracts an offset) went to rclpy's ``Time.from_msg`` in its TimeSource, whose ValueError
    ("Seconds value must not be negative") left the executor: with use_sim_time the controller
    process ended (run_node's clean-up sent a zero on the way out)."""
    ctrl = launch("controller", params_file=PARAMS_FILE, use_sim_time=True, goal_x=5.0, goal_y=0.0, goal_enabled=True)
    rig = Rig(client, sim_clock=True)
    rig.wait_connected()
    rig.wait_driving()
    bad = Clock()
    bad.clock.sec, bad.clock.nanosec = -1, 0
    # best effort, depth 1: sent with every tick until the node says it dropped one
    rig.feed_until(lambda: "/clock refused" in ctrl.log.read_text() or ctrl.poll() is not None, 30.0,
                   "the refusal of the negative /clock", extra=lambda: rig.clock_pub.publish(bad))
    assert_running(ctrl)
    assert "Seconds value must not be negative" not in ctrl.log.read_text()
    k = len(rig.cycles)
    rig.feed_until(lambda: len(rig.cycles) >= k + 5, 30.0, "cycles on the good /clock after the bad one")
    assert rig.cycles[-1]["status"] == "driving", rig.evidence()
    assert_running(ctrl)


def test_an_array_parameter_set_live_is_published_in_the_config_and_the_node_keeps_driving(launch, client):
    """rclpy hands a DOUBLE_ARRAY set over the parameter service (``ros2 param set ... uge.process_noise
    "[0.3, 0.3, 0.02]"``) to the node as an array.array, which ``~/config``'s JSON could not
    encode: the next cycle raised TypeError out of the executor before publishing its command,
    and the controller process ended (from a params file or ``-p`` the value is a list, so
    startup was fine)."""
    ctrl = launch("controller", params_file=PARAMS_FILE, goal_x=5.0, goal_y=0.0, goal_enabled=True)
    rig = Rig(client)
    configs = []
    latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    client.node.create_subscription(String, f"{NODE}/config", lambda m: configs.append(json.loads(m.data)), latched)
    rig.wait_connected()
    rig.wait_driving()
    noise = ParameterMsg(name="uge.process_noise", value=ParameterValue(
        type=ParameterType.PARAMETER_DOUBLE_ARRAY, double_array_value=[0.3, 0.3, 0.02]))
    assert set_parameters(client, NODE, [noise])[0].successful
    rig.feed_until(lambda: (configs and configs[-1]["values"]["uge.process_noise"] == [0.3, 0.3, 0.02])
                   or ctrl.poll() is not None, 30.0, "the new value in ~/config")
    assert_running(ctrl)
    k = len(rig.cycles)
    rig.feed_until(lambda: len(rig.cycles) >= k + 5, 30.0, "cycles after the change")
    assert rig.status() == "driving", rig.evidence()
    assert_running(ctrl)
    assert "Traceback" not in ctrl.log.read_text()


@pytest.mark.parametrize("end", ["deactivate", "sigint"])
def test_the_last_command_is_zero_when_the_node_stops_during_an_e_stop_ramp(launch, client, end):
    """The e-stop brakes at emergency_decel through the command stage: non-zero commands for a
    few cycles. Deactivate and SIGINT each send one last command and no more, but that command
    was the e-stop's next ramp step: at 4 m/s with emergency_decel 8 the
    last /drive said 2.4 m/s (in-process), and a drive that holds its setpoint kept going. (Here
    emergency_decel 0.5 m/s^2, so the ramp lasts seconds and the stop surely lands inside it.)"""
    ctrl = launch("controller", params_file=PARAMS_FILE, goal_x=60.0, goal_y=0.0, goal_enabled=True,
                  **{"vehicle.max_decel": 0.5, "vehicle.emergency_decel": 0.5})
    rig = Rig(client)
    rig.good_scan = lambda: rig.cv.scan_msg(rig.np.full(rig.lidar.num_beams, rig.np.inf), rig.lidar, rig.now())
    rig.wait_connected()
    rig.feed_until(lambda: rig.drives and rig.drives[-1].drive.speed > 2.0, 40.0, "a command above 2 m/s")
    enable = client.node.create_client(SetBool, f"{NODE}/enable")
    assert client.call(enable, SetBool.Request(data=False)).success
    rig.feed_until(lambda: rig.status() == "e_stop", 20.0, "the e-stop cycles")
    assert rig.drives[-1].drive.speed > 1.0  # still braking down the ramp
    if end == "deactivate":
        assert change_state(client, NODE, Transition.TRANSITION_DEACTIVATE)
        wait_for_log(ctrl, "inactive: zero command sent")
    else:
        ctrl.send_signal(signal.SIGINT)
        assert ctrl.wait(20.0) == 0
    n = len(rig.summaries)
    rig.feed_until(lambda: len(rig.summaries) >= n + 2 or (ctrl.poll() is not None and len(rig.summaries) >= n),
                   20.0, "time for the last commands to arrive")
    client.spin_for(0.5)  # reliable depth-1 commands already sent: let the last one be taken
    last = rig.drives[-1]
    assert last.drive.speed == 0.0 and rig.twists[-1].linear.x == 0.0, (end, last.drive)
    assert last.drive.acceleration == 0.5  # still braking at the e-stop's emergency_decel


@pytest.mark.parametrize("node_class, bad", [("fake_lidar", "plant.limit_scale:='x'"), ("cmd_watchdog", "timeout:='x'")])
def test_a_node_whose_constructor_fails_is_freed_at_once(domain_id, node_class, bad):
    """The guards' wrappers hold the logger, not the node: holding the node put it in a cycle
    with its own services, so a node whose constructor raised stayed alive, and a process that
    had built such nodes did not end (tools/fake_lidar_param_snapshot.py, which builds one per
    refused probe, ran at 100 % CPU after its last probe: the snapshot test timed out in CI)."""
    import gc
    import weakref

    import rclpy

    # (not the controller: rclpy's LifecycleNode binds its own services to itself, a cycle of rclpy's)
    if node_class == "fake_lidar":
        from uge_mpc_ros.ros.fake_lidar_node import FakeLidarNode as Base
    else:
        from uge_mpc_ros.ros.cmd_watchdog import CmdWatchdog as Base
    refs: list = []

    class Probe(Base):
        def __init__(self) -> None:
            refs.append(weakref.ref(self))
            super().__init__()

    gc.disable()  # only reference counting may free it
    rclpy.init(args=["probe", "--ros-args", "-p", bad], domain_id=domain_id)
    try:
        with pytest.raises(Exception, match="(?i)type"):
            Probe()
        assert refs and refs[0]() is None, "the node outlived its failed constructor"
    finally:
        gc.enable()
        rclpy.shutdown()
