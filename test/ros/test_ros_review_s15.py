"""Session 15 review over DDS (vehicle-team view): what the controller node's ROS surface took,
swallowed or sent that it should not have. Each test fails on the code before its fix."""

from __future__ import annotations

import signal

import pytest
from lifecycle_msgs.msg import Transition
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType, ParameterValue
from rcl_interfaces.srv import ListParameters, SetParametersAtomically
from rclpy.lifecycle import TransitionCallbackReturn
from ros_helpers import PARAMS_FILE, Rig, assert_running, change_state, controller_in_process, set_parameters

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



def test_an_undeclared_parameter_is_refused_with_its_name(launch, client):
    """Found beside the empty name, the same rclpy line: its refusal of an undeclared name
    (``ros2 param set /uge_mpc_node safty_time 0.3``) read "Invalid access to undeclared
    parameter(s): []": the generator of names was used up by ``any()`` before the message was
    made, so the vehicle team was not told which name, nor the one meant."""
    ctrl = launch("controller")
    result = set_parameters(client, NODE, [double("safty_time", 0.3)])[0]
    assert not result.successful and "'safty_time'" in result.reason and "'safety_time'" in result.reason, result
    atomic = client.node.create_client(SetParametersAtomically, f"{NODE}/set_parameters_atomically")
    result = client.call(atomic, SetParametersAtomically.Request(parameters=[double("goal_x", 2.0), double("gaol_y", 1.0)]),
                         timeout=20.0, probe=SetParametersAtomically.Request()).result
    assert not result.successful and result.reason == "parameter(s) not declared: 'gaol_y' (did you mean 'goal_y'?)"
    assert_running(ctrl)

# -- 3. an exception in a lifecycle callback ---------------------------------------------------------
def _raise(*args, **kwargs):
    raise RuntimeError("numba compile failed")


@pytest.mark.parametrize("where", ["configure", "activate"])
def test_an_exception_in_a_lifecycle_callback_is_logged_and_the_node_ends_unconfigured(
        domain_id, monkeypatch, capfd, where):
    """rclpy turns an exception in a transition callback into ERROR without a log line: the
    transition failed, on_error ran (its own line names no reason) and the vehicle team saw no
    cause. Now one error line names the callback, the exception and where it was raised; the node
    ends unconfigured (on_error: zero command, navigator dropped), as rclpy's state machine goes."""
    from uge_mpc_ros.navigator import Navigator
    from uge_mpc_ros.ros.node_status import GoalTracker

    monkeypatch.setattr(Navigator if where == "configure" else GoalTracker,
                        "warm_up" if where == "configure" else "resume", _raise)
    with controller_in_process(domain_id, ["p", "--ros-args", "-p", "autostart:=false"]) as node:
        if where == "activate":
            assert node.trigger_configure() == TransitionCallbackReturn.SUCCESS
        trigger = node.trigger_configure if where == "configure" else node.trigger_activate
        assert trigger() == TransitionCallbackReturn.ERROR
        assert node._state_machine.current_state[1] == "unconfigured"  # rclpy has no public accessor
        assert node.navigator is None and not node.active and node.cycle_timer is None
        if where == "activate":  # unconfigured, it configures again
            assert node.trigger_configure() == TransitionCallbackReturn.SUCCESS
    err = capfd.readouterr().err
    lines = [line for line in err.splitlines() if "numba compile failed" in line]
    assert len(lines) == 1 and "[ERROR]" in lines[0] and f"on_{where} raised RuntimeError" in lines[0], err


def test_an_exception_in_on_error_too_ends_finalized_and_the_process_ends(domain_id, monkeypatch, capfd):
    """rcl_lifecycle's error processing that fails goes to finalized; the node says so and, as
    after the shutdown transition, run_node ends the process (``finished``)."""
    from uge_mpc_ros.navigator import Navigator
    from uge_mpc_ros.ros.controller_node import ControllerNode

    monkeypatch.setattr(Navigator, "warm_up", _raise)
    monkeypatch.setattr(ControllerNode, "_stop_cycling", _raise)
    with controller_in_process(domain_id, ["p", "--ros-args", "-p", "autostart:=false"]) as node:
        assert node.trigger_configure() == TransitionCallbackReturn.ERROR
        assert node._state_machine.current_state[1] == "finalized" and node.finished
    lines = [line for line in capfd.readouterr().err.splitlines() if "numba compile failed" in line]
    assert len(lines) == 2 and "on_configure raised" in lines[0] and "on_error raised" in lines[1], lines
    assert "finalized, exiting" in lines[1]


def test_an_exception_in_configure_at_startup_is_the_startup_error(domain_id, monkeypatch):
    """With autostart (the default) the process ended with ``cannot start: configure failed (see
    the log)``, and the log said nothing more."""
    from uge_mpc_ros.navigator import Navigator
    from uge_mpc_ros.ros.runtime import StartupError

    monkeypatch.setattr(Navigator, "warm_up", _raise)
    with pytest.raises(StartupError, match=r"on_configure raised RuntimeError\('numba compile failed'\)"):
        with controller_in_process(domain_id, ["p"]):
            pass


# -- 4. the last zero after cleanup ------------------------------------------------------------------
@pytest.mark.parametrize("end", ["shutdown", "sigint"])
def test_the_zero_sent_after_cleanup_carries_the_configured_limits(launch, client, end):
    """After cleanup there is no navigator, and the zero the shutdown transition or SIGINT sends
    took max_decel and max_steer_rate from the default vehicle (4 m/s^2, 3 rad/s), not the ones
    configured: a drive that brakes at what it is sent braked harder than the truck was set to."""
    ctrl = launch("controller", params_file=PARAMS_FILE,
                  **{"vehicle.max_decel": 2.0, "vehicle.max_steer_rate": 1.5, "vehicle.emergency_decel": 6.0})
    rig = Rig(client)
    rig.wait_connected()
    assert change_state(client, NODE, Transition.TRANSITION_DEACTIVATE)
    client.spin_until(lambda: rig.drives and rig.drives[-1].drive.acceleration == 2.0, 20.0, "the deactivate zero")
    assert change_state(client, NODE, Transition.TRANSITION_CLEANUP)
    n = len(rig.drives)
    if end == "shutdown":
        assert change_state(client, NODE, Transition.TRANSITION_UNCONFIGURED_SHUTDOWN)
    else:
        ctrl.send_signal(signal.SIGINT)
    assert ctrl.wait(20.0) == 0
    client.spin_until(lambda: len(rig.drives) > n, 20.0, "the zero after cleanup")
    for msg in rig.drives[n:]:
        assert msg.drive.speed == 0.0, msg.drive
        assert (msg.drive.acceleration, msg.drive.steering_angle_velocity) == (2.0, 1.5), msg.drive


# -- 5. wildcards in a params file's node keys ------------------------------------------------------
KEYS = ["/**", "**", "/*", "*", "/*/uge_mpc_node", "/**/uge_mpc_node", "/truck/*", "/*/*", "/**/*", "/truck/**",
        "/a/**/uge_mpc_node", "uge_mpc_node", "/uge_*", "/uge_mpc_nod*", "/t*/uge_mpc_node", "/truck-1/*"]
FQNS = ["/uge_mpc_node", "/truck/uge_mpc_node", "/a/b/uge_mpc_node"]


def _rcl_applies(domain_id: int, path, fqn: str) -> bool | None:
    """Whether rclpy gives the node ``fqn`` the file's ``probe`` (None: rcl refuses the file)."""
    import rclpy
    from rclpy.context import Context
    from rclpy.node import Node

    context = Context()
    try:
        rclpy.init(args=["p", "--ros-args", "--params-file", str(path)], context=context, domain_id=domain_id)
    except RuntimeError:  # RCLError: "Couldn't parse params file"
        return None
    try:
        ns, name = fqn.rsplit("/", 1)
        node = Node(name, namespace=ns or "/", context=context, automatically_declare_parameters_from_overrides=True)
        applied = node.has_parameter("probe")
        node.destroy_node()
        return applied
    finally:
        rclpy.shutdown(context=context)


def test_node_keys_match_as_rcl_applies_them(domain_id, tmp_path):
    """``params_file`` (the node's "a section applies" check, the benchmarks' reading of a file)
    against rclpy itself. The reported defect, a '*' matched across '/', is not there: on every
    key rcl takes, ``matches`` agrees with it. A '*' inside a name (``/uge_*``) is no wildcard:
    rcl refuses the whole file (the node cannot start), which ``load_node_params`` took as a
    wildcard (``bench mpc --params`` ran a file the node refuses); now it refuses it too."""
    from uge_mpc_ros.params_file import key_problem, load_node_params, matches

    rcl, ours = {}, {}
    for i, key in enumerate(KEYS):
        path = tmp_path / f"keys{i}.yaml"
        path.write_text(f'"{key}":\n  ros__parameters:\n    probe: 1\n')
        for fqn in FQNS:
            rcl[key, fqn] = _rcl_applies(domain_id, path, fqn)
            ours[key, fqn] = None if key_problem(key) is not None else matches(key, fqn)
            if rcl[key, fqn] is None:
                with pytest.raises(ValueError, match="no wildcard"):
                    load_node_params(path, fqn)
    assert ours == rcl
    assert rcl["/*", "/truck/uge_mpc_node"] is False and rcl["/uge_*", "/uge_mpc_node"] is None
    both = tmp_path / "both.yaml"  # one bad key refuses the file, even when another applies
    both.write_text('"/**":\n  ros__parameters:\n    probe: 1\n"/other_*":\n  ros__parameters:\n    x: 1\n')
    assert _rcl_applies(domain_id, both, "/uge_mpc_node") is None
    with pytest.raises(ValueError, match="'/other_\\*'"):
        load_node_params(both)
