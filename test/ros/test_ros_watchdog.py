"""Issue 14, stall protection: ``cmd_watchdog`` between the controller and a drive that holds its
last command. Stopping the controller process (SIGSTOP) must end with the truck stopped."""

import math
import os
import signal

import pytest
from ackermann_msgs.msg import AckermannDriveStamped
from nav_msgs.msg import Odometry
from ros_helpers import PARAMS_FILE, assert_running

from uge_mpc_ros.ros import dds_env
from uge_mpc_ros.ros.closed_loop import CONTROLLER_MODULE, FAKE_LIDAR_MODULE, node_command, start_process, stop_process
from uge_mpc_ros.ros.cmd_watchdog import Gate

WATCHDOG_MODULE = "uge_mpc_ros.ros.cmd_watchdog"
MS = 1_000_000


def test_the_gate_is_silent_before_the_first_command_and_after_the_timeout():
    gate = Gate(0.25)
    assert gate.expired(0)  # nothing yet: zero
    assert gate.arrived(10 * MS)  # the first command ends the (initial) stall
    assert not gate.expired(200 * MS) and not gate.expired(260 * MS)
    assert gate.expired(261 * MS) and gate.stalled
    assert gate.arrived(300 * MS) and not gate.expired(300 * MS)
    assert not gate.arrived(310 * MS)  # no stall to end


@pytest.fixture
def procs(domain_id, tmp_path):
    started = []

    def start(module, params_file=None, remaps=(), **params):
        cmd = node_command(module, params_file, params)
        for remap in remaps:
            cmd += ["-r", remap]
        log = tmp_path / f"{module.rsplit('.', 1)[-1]}_{len(started)}.log"
        proc = start_process(cmd, dds_env.child_env(domain_id), log)
        proc.log = log
        started.append(proc)
        return proc

    yield start
    for proc in started:
        try:
            os.kill(proc.pid, signal.SIGCONT)  # a stopped process cannot handle SIGINT
        except ProcessLookupError:
            pass
        stop_process(proc, signal.SIGINT, timeout=5.0)


@pytest.mark.dds
def test_a_stopped_controller_ends_with_the_truck_stopped(procs, client):
    # The plant holds its last command for good (an ESC without a timeout).
    plant = procs(FAKE_LIDAR_MODULE, world="mpc_1", command_source="drive", command_timeout=1000.0)
    ctrl = procs(CONTROLLER_MODULE, PARAMS_FILE, remaps=("/cmd_vel:=/cmd_vel_in", "/drive:=/drive_in"),
                 goal_x=18.0, goal_y=18.0, goal_enabled=True)
    dog = procs(WATCHDOG_MODULE, timeout=0.25)
    drives, speeds = [], []
    client.node.create_subscription(AckermannDriveStamped, "/drive", lambda m: drives.append(m.drive.speed), 50)
    client.node.create_subscription(Odometry, "/odom", lambda m: speeds.append(m.twist.twist.linear.x), 50)

    client.spin_until(lambda: len(speeds) > 3 and speeds[-1] > 0.5 and drives and drives[-1] > 0.5, 90.0,
                      "the truck driving through the watchdog")
    assert_running(plant, ctrl, dog)
    os.kill(ctrl.pid, signal.SIGSTOP)  # the controller stalls: its last command was to drive
    try:
        n_drives, n_speeds = len(drives), len(speeds)
        client.spin_until(lambda: len(drives) > n_drives and drives[-1] == 0.0, 20.0, "a zero command")
        client.spin_until(lambda: len(speeds) > n_speeds + 2 and speeds[-1] == 0.0 and speeds[-2] == 0.0, 20.0,
                          "the truck stopped")
        stopped_at, n_speeds = len(drives), len(speeds)
        # the stall goes on: zero keeps coming, nothing else (counted messages, not wall time)
        client.spin_until(lambda: len(drives) > stopped_at + 5 and len(speeds) > n_speeds + 5, 20.0,
                          "five more zero commands and odometry", lambda: f"drives {drives[-10:]}, speeds {speeds[-10:]}")
        assert all(v == 0.0 for v in drives[stopped_at:]), drives[stopped_at:]
        assert all(v == 0.0 for v in speeds[n_speeds:]), speeds[n_speeds:]
    finally:
        os.kill(ctrl.pid, signal.SIGCONT)
    # the controller is back: commands are relayed again and the truck drives on
    n_speeds = len(speeds)
    client.spin_until(lambda: len(speeds) > n_speeds and speeds[-1] > 0.5, 30.0, "driving again")
    assert_running(plant, ctrl, dog)
    assert all(math.isfinite(v) for v in drives)
    dog.send_signal(signal.SIGINT)
    assert dog.wait(10.0) == 0
    assert "publishing zero (1 stalls)" in dog.log.read_text()


@pytest.mark.dds
def test_the_watchdog_relays_replaces_non_finite_commands_and_zeroes_silence(procs, client):
    from geometry_msgs.msg import Twist
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    dog = procs(WATCHDOG_MODULE, timeout=0.25)
    qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE)
    pub = client.node.create_publisher(Twist, "/cmd_vel_in", qos)
    out = []
    client.node.create_subscription(Twist, "/cmd_vel", lambda m: out.append((m.linear.x, m.angular.z)), 50)
    client.spin_until(lambda: out and pub.get_subscription_count() > 0, 30.0, "the watchdog")
    assert all(v == (0.0, 0.0) for v in out)  # before any command: zero

    def send(v, w):
        msg = Twist()
        msg.linear.x, msg.angular.z = v, w
        pub.publish(msg)

    def relayed(v, w):
        return lambda: out and out[-1] == (v, w)

    # re-sent (as a controller would) until relayed: the first message after matching can be lost
    client.spin_until(lambda: (send(1.5, 0.2), relayed(1.5, 0.2)())[1], 20.0, "a relayed command", lambda: f"{out[-10:]}")
    send(math.nan, 0.2)
    client.spin_until(relayed(0.0, 0.0), 20.0, "zero for a NaN command")
    send(2.0, -0.1)
    client.spin_until(relayed(2.0, -0.1), 20.0, "relaying again")
    n = len(out)
    client.spin_until(lambda: len(out) > n + 5 and out[-1] == (0.0, 0.0), 20.0, "zeros after the silence")
    assert all(math.isfinite(v) and math.isfinite(w) for v, w in out)  # the NaN never went out
    assert_running(dog)


@pytest.mark.dds
def test_the_watchdogs_zero_drive_keeps_the_steering_last_relayed(domain_id):
    """A zero that snapped the wheels straight at speed changed the path of the stop."""
    import rclpy
    from ackermann_msgs.msg import AckermannDriveStamped

    from uge_mpc_ros.ros.cmd_watchdog import CmdWatchdog

    rclpy.init(domain_id=domain_id)
    dog = None
    try:
        dog = CmdWatchdog()
        sent = []
        dog.drive_pub.publish = sent.append  # what goes out, in this process
        msg = AckermannDriveStamped()
        msg.drive.speed, msg.drive.steering_angle = 3.0, 0.3
        dog._on_drive(msg)
        dog.publish_zero("drive")
        assert sent[-1].drive.speed == 0.0 and sent[-1].drive.steering_angle == pytest.approx(0.3)
        msg.drive.speed, msg.drive.steering_angle = math.nan, -0.2  # refused: zero, the last good steering
        dog._on_drive(msg)
        assert sent[-1].drive.speed == 0.0 and sent[-1].drive.steering_angle == pytest.approx(0.3)
    finally:
        if dog is not None:
            dog.destroy_node()
        rclpy.try_shutdown()


@pytest.mark.dds
def test_the_watchdogs_zero_drive_brakes_at_stop_decel_not_as_fast_as_possible(domain_id):
    """AckermannDrive's acceleration 0 means "as fast as possible": the zero says stop_decel
    (default 8 m/s^2, the vehicle file's emergency_decel), or the value set; a relayed command
    keeps its own."""
    import rclpy
    from ackermann_msgs.msg import AckermannDriveStamped
    from rclpy.parameter import Parameter

    from uge_mpc_ros.ros.cmd_watchdog import CmdWatchdog

    rclpy.init(domain_id=domain_id)
    dogs = []
    try:
        for overrides, expected in (([], 8.0), ([Parameter("stop_decel", value=5.5)], 5.5)):
            dog = CmdWatchdog(parameter_overrides=overrides)
            dogs.append(dog)
            sent = []
            dog.drive_pub.publish = sent.append
            msg = AckermannDriveStamped()
            msg.drive.speed, msg.drive.acceleration = 2.0, 3.0
            dog._on_drive(msg)
            assert sent[-1].drive.acceleration == pytest.approx(3.0)  # relayed as it came
            dog.publish_zero("drive")
            assert sent[-1].drive.speed == 0.0 and sent[-1].drive.acceleration == pytest.approx(expected)
    finally:
        for dog in dogs:
            dog.destroy_node()
        rclpy.try_shutdown()
