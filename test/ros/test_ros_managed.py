"""Issue 12 over DDS: names and namespaces, the lifecycle, the e-stop, time (sim time, the
steady-clock watchdog, backward jumps), QoS, diagnostics levels, the summary and the goal status.
The controller runs as its own process; this one is its sensors (``Rig``) and its operator."""

from __future__ import annotations

import json
import signal

import pytest
import yaml
from lifecycle_msgs.msg import Transition
from lifecycle_msgs.srv import GetState
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters
from rclpy.parameter import parameter_value_to_python
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from ros_helpers import PARAMS_FILE, Rig, assert_running, change_state, set_parameters, wait_for_log
from std_msgs.msg import Bool, String
from std_srvs.srv import SetBool

from uge_mpc_ros.ros.conversions import command_of_drive

pytestmark = pytest.mark.dds
GOAL = {"goal_x": 5.0, "goal_y": 0.0, "goal_enabled": True}
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)


def get_param(client, node: str, name: str):
    srv = client.node.create_client(GetParameters, f"{node}/get_parameters")
    return parameter_value_to_python(client.call(srv, GetParameters.Request(names=[name]), timeout=20.0).values[0])


def set_bool_param(client, node: str, name: str, value: bool):
    msg = ParameterMsg(name=name, value=ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=value))
    return set_parameters(client, node, [msg])[0]


def lifecycle(client, node: str, transition: int | None = None) -> str:
    """Trigger ``transition`` (if given) through ``~/change_state``; the state from ``~/get_state``."""
    if transition is not None:
        assert change_state(client, node, transition), f"transition {transition} refused"
    srv = client.node.create_client(GetState, f"{node}/get_state")
    return client.call(srv, GetState.Request(), timeout=20.0).current_state.label


def zero(msg) -> bool:
    return command_of_drive(msg)[0] == 0.0  # stopped (a stop holds the steering it had)


def with_params(tmp_path, **extra):
    """The vehicle params file plus ``extra`` under the same ``/**`` key."""
    tree = yaml.safe_load(PARAMS_FILE.read_text())
    tree["/**"]["ros__parameters"].update(extra)
    path = tmp_path / "params.yaml"
    path.write_text(yaml.safe_dump(tree))
    return path


# -- 12.1 names --------------------------------------------------------------------------------
@pytest.mark.parametrize("ros_args, fqn, ns", [(["-r", "__ns:=/truck"], "/truck/uge_mpc_node", "/truck"),
                                               (["-r", "__node:=other"], "/other", "")])
def test_the_params_file_applies_under_any_namespace_and_node_name(launch, client, ros_args, fqn, ns):
    ctrl = launch("controller", params_file=PARAMS_FILE, ros_args=ros_args, **GOAL)
    rig = Rig(client, ns=ns)
    assert get_param(client, fqn, "safety_time") == 0.3  # the file's value, not the default 0.0
    assert get_param(client, fqn, "vehicle.v_max") == 4.0
    rig.wait_connected()
    rig.wait_driving()  # the relative topics: scan/odom in, drive out, under the namespace
    config = []
    client.node.create_subscription(String, f"{fqn}/config", lambda m: config.append(json.loads(m.data)), LATCHED)
    client.spin_until(lambda: config, 20.0, "the latched ~/config")
    assert config[-1]["values"]["safety_time"] == 0.3
    log = wait_for_log(ctrl, "safety:")
    assert "safety_time 0.3 s" in log and "collision monitor is OFF" not in log
    assert f"{ns}/scan" in log and f"{ns}/drive" in log
    assert_running(ctrl)


def test_without_the_params_file_the_startup_log_warns_that_the_collision_monitor_is_off(launch):
    ctrl = launch("controller")
    log = wait_for_log(ctrl, "collision monitor is OFF")
    line = next(x for x in log.splitlines() if "collision monitor is OFF" in x)
    assert line.startswith("[WARN]"), line
    for words in ("v_max 4 m/s", "max_steer 30.0 deg", "stale_timeout 0.5 s", "safety_time 0 s", "watchdog_timeout"):
        assert words in log, (words, log)


# -- 12.3 lifecycle ------------------------------------------------------------------------------
def test_lifecycle_transitions_over_the_services(launch, client):
    node = "/uge_mpc_node"
    ctrl = launch("controller", params_file=PARAMS_FILE, autostart=False, **GOAL)
    rig = Rig(client)
    assert lifecycle(client, node) == "unconfigured"
    rig.feed_until(lambda: len(rig.summaries) >= 2, 20.0, "two summaries")
    assert not rig.drives and not rig.cycles  # nothing drives before activation
    assert rig.summaries[-1]["lifecycle_state"] == "unconfigured"

    assert lifecycle(client, node, Transition.TRANSITION_CONFIGURE) == "inactive"
    assert lifecycle(client, node, Transition.TRANSITION_ACTIVATE) == "active"
    rig.wait_driving()

    assert lifecycle(client, node, Transition.TRANSITION_DEACTIVATE) == "inactive"
    rig.feed_until(lambda: rig.drives and zero(rig.drives[-1]), 30.0, "the zero command of deactivate")
    n_drives, n_cycles = len(rig.drives), len(rig.cycles)
    k = len(rig.summaries)
    rig.feed_until(lambda: len(rig.summaries) >= k + 2, 20.0, "two summaries while inactive")
    assert len(rig.drives) == n_drives and len(rig.cycles) == n_cycles  # the timer is stopped
    assert rig.summaries[-1]["lifecycle_state"] == "inactive" and rig.summaries[-1]["level"] == 1

    assert lifecycle(client, node, Transition.TRANSITION_ACTIVATE) == "active"
    rig.wait_driving()
    assert lifecycle(client, node, Transition.TRANSITION_DEACTIVATE) == "inactive"
    assert lifecycle(client, node, Transition.TRANSITION_CLEANUP) == "unconfigured"
    assert lifecycle(client, node, Transition.TRANSITION_CONFIGURE) == "inactive"
    assert change_state(client, node, Transition.TRANSITION_INACTIVE_SHUTDOWN)
    assert ctrl.wait(20.0) == 0, ctrl.log.read_text()[-3000:]
    assert zero(rig.drives[-1]) and "Traceback" not in ctrl.log.read_text()


def test_a_configure_with_invalid_parameters_fails_and_the_node_stays_unconfigured(launch, client):
    node = "/uge_mpc_node"
    ctrl = launch("controller", autostart=False, **{"uge.num_particles": 60})
    assert not change_state(client, node, Transition.TRANSITION_CONFIGURE)
    assert lifecycle(client, node) == "unconfigured"
    assert "exceeds sample_budget=512" in wait_for_log(ctrl, "configure refused")
    assert_running(ctrl)


# -- 12.4 e-stop -----------------------------------------------------------------------------------
def test_a_transition_the_state_does_not_offer_is_refused_and_the_node_keeps_running(launch, client):
    """rclpy's own ~/change_state raises out of the executor on such a request (rcl_lifecycle:
    "Transition is not registered"), which ended the process; rclcpp answers success=false. A
    repeated configure is what a lifecycle manager re-sends when an answer was lost."""
    node = "/uge_mpc_node"
    ctrl = launch("controller", autostart=False)
    assert lifecycle(client, node, Transition.TRANSITION_CONFIGURE) == "inactive"
    for transition in (Transition.TRANSITION_CONFIGURE, Transition.TRANSITION_DEACTIVATE, 200):
        assert not change_state(client, node, transition), transition
    assert not change_state(client, node, label="no_such_transition")
    assert lifecycle(client, node) == "inactive"
    assert "refused transition 200" in wait_for_log(ctrl, "not offered in state inactive")
    assert lifecycle(client, node, Transition.TRANSITION_ACTIVATE) == "active"  # still managed
    assert_running(ctrl)
    assert "Traceback" not in ctrl.log.read_text()


def test_e_stop_service_and_topic_latch_and_both_must_release(launch, client):
    ctrl = launch("controller", params_file=PARAMS_FILE, **GOAL)
    rig = Rig(client)
    estop_pub = client.node.create_publisher(Bool, "/e_stop", QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
    enable = client.node.create_client(SetBool, "/uge_mpc_node/enable")
    rig.wait_connected()
    rig.wait_driving()

    def held(n: int = 5) -> None:
        """The next n cycles are all e_stop, ERROR, with zero commands on both topics."""
        k, j = len(rig.cycles), len(rig.drives)
        rig.feed_until(lambda: len(rig.cycles) >= k + n and len(rig.drives) >= j + n, 20.0, f"{n} held cycles")
        assert all(c["status"] == "e_stop" and c["level"] == 2 for c in rig.cycles[k:]), rig.cycles[k:]
        assert all(zero(m) for m in rig.drives[j:]) and all(t.linear.x == 0.0 for t in rig.twists[-n:])

    answer = client.call(enable, SetBool.Request(data=False))
    assert answer.success and "~/enable" in answer.message
    rig.feed_until(lambda: rig.status() == "e_stop", 30.0, "the e-stop")
    held()
    rig.feed_until(lambda: rig.summaries and rig.summaries[-1]["level"] == 2, 20.0, "an ERROR summary")
    assert "~/enable" in rig.summaries[-1]["e_stop"]

    rig.feed_until(lambda: estop_pub.get_subscription_count() > 0, 30.0, "e_stop matched")
    estop_pub.publish(Bool(data=True))  # now both hold
    # a matched subscription is not a delivered message: wait until the node reports the topic's
    # stop too, or the service call below may overtake it (seen once in a fresh-clone CI run)
    rig.feed_until(lambda: rig.summaries and rig.summaries[-1]["e_stop"] == "stopped by ~/enable and e_stop", 30.0,
                   "the topic's e-stop reported")
    answer = client.call(enable, SetBool.Request(data=True))
    assert answer.success and "e_stop" in answer.message and "stopped" in answer.message
    held()  # the topic still holds the truck
    estop_pub.publish(Bool(data=False))
    rig.wait_driving()  # both released
    estop_pub.publish(Bool(data=True))  # the topic alone stops it too
    rig.feed_until(lambda: rig.status() == "e_stop", 30.0, "the e-stop by topic")
    held()
    log = ctrl.log.read_text()
    assert log.count("E-STOP") >= 2 and "e-stop released" in log
    assert_running(ctrl)


def test_e_stop_requests_while_deactivated_are_latched_and_answered(launch, client):
    node = "/uge_mpc_node"
    ctrl = launch("controller", params_file=PARAMS_FILE, **GOAL)
    rig = Rig(client)
    enable = client.node.create_client(SetBool, f"{node}/enable")
    rig.wait_connected()
    rig.wait_driving()
    assert lifecycle(client, node, Transition.TRANSITION_DEACTIVATE) == "inactive"
    assert client.call(enable, SetBool.Request(data=False)).success
    assert client.call(enable, SetBool.Request(data=False)).success  # again: no crash
    assert lifecycle(client, node, Transition.TRANSITION_CLEANUP) == "unconfigured"
    assert client.call(enable, SetBool.Request(data=False)).success
    assert lifecycle(client, node, Transition.TRANSITION_CONFIGURE) == "inactive"
    assert lifecycle(client, node, Transition.TRANSITION_ACTIVATE) == "active"
    cycles = rig.feed_cycles(5)
    assert {c["status"] for c in cycles} == {"e_stop"}  # the stop survived deactivate and cleanup
    assert client.call(enable, SetBool.Request(data=True)).success
    rig.wait_driving()
    assert_running(ctrl)


# -- 14.4 QoS ---------------------------------------------------------------------------------------
def test_best_effort_odometry_drives_and_an_incompatible_publisher_is_named(launch, client):
    ctrl = launch("controller", params_file=PARAMS_FILE, **GOAL)
    rig = Rig(client, odom_qos=QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT))
    rig.wait_connected()
    rig.wait_driving()
    # A best-effort e_stop publisher cannot reach a reliable subscription: the log says so.
    client.node.create_publisher(Bool, "/e_stop", QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT))
    line = next(x for x in wait_for_log(ctrl, "incompatible QoS").splitlines() if "incompatible QoS" in x)
    assert "/e_stop" in line and "RELIABILITY" in line and "reliability reliable" in line, line
    assert_running(ctrl)


# -- 12.5 time ----------------------------------------------------------------------------------------
def test_sim_time_from_the_params_file_drives_the_cycle_and_the_watchdog_covers_a_stopped_clock(
        launch, client, tmp_path):
    node = "/uge_mpc_node"
    ctrl = launch("controller", params_file=with_params(tmp_path, use_sim_time=True), **GOAL)
    rig = Rig(client, sim_clock=True)
    assert get_param(client, node, "use_sim_time") is True
    rig.wait_connected()
    rig.wait_driving()
    # The cycles are stamped with /clock time (from 1000 s), not the system's (~1.8e9 s).
    assert 1000e9 < rig.cycles[-1]["stamp_ns"] <= rig.sim_ns + 1e9
    # /clock stops: no cycle runs, but zero commands keep coming from the steady-clock watchdog.
    rig.clock_running = False
    k = len(rig.drives)
    rig.feed_until(lambda: sum(zero(m) for m in rig.drives[k:]) >= 10, 20.0, "10 zero commands")
    n_cycles = len(rig.cycles)
    rig.feed_until(lambda: rig.summaries and rig.summaries[-1]["level"] == 2
                   and "stalled" in rig.summaries[-1]["message"], 20.0, "an ERROR summary: stalled")
    assert len(rig.cycles) == n_cycles  # no cycle ran: these were the watchdog's
    assert all(zero(m) for m in rig.drives[k + 1:])  # (the first may be the last cycle's)
    assert int(rig.summaries[-1]["watchdog_stops"]) > 0
    rig.clock_running = True
    rig.wait_driving()
    log = wait_for_log(ctrl, "control cycles resumed")  # polled: the line may still be in flight
    assert "no control cycle for" in log and "/clock stopped?" in log
    # after the watchdog's zeros the cycle starts again from zero, within the rate limits
    # (the node's own cycle records, reliable with depth 10: a loaded test process can miss a
    # /drive message, depth 1, and then sees 0.6 after 0.0)
    rig.feed_until(lambda: any(c["v"] > 0.0 for c in rig.cycles[n_cycles:]), 20.0, "a moving cycle after the stop")
    resumed = [c["v"] for c in rig.cycles[n_cycles:] if c["v"] > 0.0]
    assert resumed[0] <= 0.3 + 1e-6, resumed[:3]
    # use_sim_time changes at runtime are accepted (it is rclpy's parameter, not refused as unknown)
    result = set_bool_param(client, node, "use_sim_time", False)
    assert result.successful, result.reason
    assert "odometry, scans and local map cleared" in wait_for_log(ctrl, "ROS time jumped")
    assert_running(ctrl)


def test_a_backward_clock_jump_clears_the_inputs(launch, client, tmp_path):
    """A bag played with --loop: /clock jumps back and odometry carries on from there, but no
    scan arrives. The pre-jump scans must not count as fresh: zero commands, ``waiting``."""
    ctrl = launch("controller", params_file=with_params(tmp_path, use_sim_time=True), **GOAL)
    rig = Rig(client, sim_clock=True)
    rig.wait_connected()
    rig.wait_driving()
    before = rig.cycles[-1]["stamp_ns"]
    rig.sim_ns -= 60_000_000_000  # back by a minute
    rig.scans = False
    cycles = rig.feed_cycles(15)
    jumped = [c for c in cycles if c["stamp_ns"] < before - 30e9]  # cycles run after the jump
    assert len(jumped) >= 10, cycles
    assert all(c["status"] in ("waiting", "stale_scan") for c in jumped), [c["status"] for c in jumped]
    # an ordinary stop: braked at max_decel (4 m/s^2 x 0.1 s) from the speed it had when the
    # clock jumped (which depends on how long this loaded process took to see it driving) to zero
    trace = " ".join(f"{c['status']}:{c['v']:.2f}<-{c.get('prev_v', 0):.2f}" for c in jumped)
    assert all(c["v"] <= max(c.get("prev_v", 0.0) - 0.4, 0.0) + 1e-6 for c in jumped) and jumped[-1]["v"] == 0.0, trace
    assert "ROS time jumped by -" in ctrl.log.read_text()
    rig.scans = True
    rig.wait_driving()  # fresh data after the jump: it drives again
    assert_running(ctrl)


def test_the_watchdog_runs_beside_a_stalled_cycle(launch, client):
    """Cycles far longer than watchdog_timeout: zero commands go out while a cycle computes
    (the watchdog has its own callback group and executor thread), so the slow cycles'
    records count watchdog stops."""
    from test_ros_nodes import set_param

    ctrl = launch("controller", params_file=PARAMS_FILE, watchdog_timeout=0.15, **GOAL)  # >= 1.5 periods
    rig = Rig(client)
    rig.wait_connected()
    rig.wait_driving()
    assert set_param(client, "sample_budget", 40000).successful  # UGE fits its candidates to it: slow
    rig.feed_until(lambda: sum(c["compute_ms"] > 250.0 for c in rig.cycles) >= 2, 90.0, "two cycles over 250 ms")
    assert rig.cycles[-1]["watchdog_stops"] > 0
    assert "cycle stalled?" in ctrl.log.read_text()
    assert_running(ctrl)


# -- 12.7 diagnostics and goal status --------------------------------------------------------------
def test_goal_status_is_latched_and_follows_the_goal(launch, client):
    from test_ros_nodes import set_param

    node = "/uge_mpc_node"
    launch("controller", params_file=PARAMS_FILE, **GOAL)
    rig = Rig(client)
    rig.wait_connected()
    rig.wait_driving()

    def latest_status() -> dict:
        """A new, late subscriber: transient local delivers the last status."""
        got = []
        sub = client.node.create_subscription(String, f"{node}/goal_status", lambda m: got.append(json.loads(m.data)),
                                              LATCHED)
        client.spin_until(lambda: got, 20.0, "the latched goal status")
        client.node.destroy_subscription(sub)
        return got[-1]

    assert latest_status()["state"] == "active" and latest_status()["goal"] == [5.0, 0.0]
    rig.pose = rig.np.array([5.0, 0.0, 0.0])  # the truck is at the goal
    rig.feed_until(lambda: rig.status() == "reached", 20.0, "reached")
    assert latest_status()["state"] == "reached"
    assert set_param(client, "goal_x", 9.0).successful
    rig.feed_until(lambda: rig.status() == "driving", 20.0, "driving to the new goal")
    assert latest_status() == {**latest_status(), "state": "active", "goal": [9.0, 0.0]}
    assert set_param(client, "goal_enabled", False).successful
    status = latest_status()
    assert status["state"] == "aborted" and "canceled" in status["reason"], status
    assert set_param(client, "goal_enabled", True).successful
    assert latest_status()["state"] == "active"
    assert lifecycle(client, node, Transition.TRANSITION_DEACTIVATE) == "inactive"
    status = latest_status()
    assert status["state"] == "aborted" and status["reason"] == "node deactivated", status
    assert lifecycle(client, node, Transition.TRANSITION_ACTIVATE) == "active"
    assert latest_status()["state"] == "active"


def test_diagnostics_levels_and_the_one_hertz_summary(launch, client):
    # a small budget (UGE needs 173): an OK summary needs a second without a deadline miss, rare on a loaded machine
    ctrl = launch("controller", params_file=PARAMS_FILE, ros_args=["-r", "__node:=truck_ctrl"], sample_budget=256,
                  **GOAL)
    rig = Rig(client)
    rig.wait_connected()
    rig.wait_driving()
    rig.feed_until(lambda: rig.summaries and rig.summaries[-1]["message"].startswith("OK"), 90.0, "an OK summary")
    s = rig.summaries[-1]
    assert s["name"] == "truck_ctrl: summary" and s["hardware_id"] == "/truck_ctrl"  # diagnostic_updater's naming
    assert int(s["cycles_last_period"]) >= 1 and s["lifecycle_state"] == "active" and s["goal_state"] == "active"
    assert rig.cycles[-1]["level"] == 0
    rig.scans = False  # stale input: WARN, not ERROR
    rig.feed_until(lambda: rig.status() == "stale_scan", 20.0, "stale_scan")
    assert rig.cycles[-1]["level"] == 1
    rig.feed_until(lambda: rig.summaries[-1]["level"] == 1 and "stale_scan" in rig.summaries[-1]["message"], 20.0,
                   "a WARN summary")
    assert_running(ctrl)
    ctrl.send_signal(signal.SIGINT)
    assert ctrl.wait(20.0) == 0
