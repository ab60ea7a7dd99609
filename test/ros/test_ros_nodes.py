"""The nodes as separate processes over real DDS: parameter services from another process,
live command messages, and clean shutdown on SIGINT / SIGTERM."""

import math
import os
import signal
import subprocess
import sys

import numpy as np
import pytest
from ackermann_msgs.msg import AckermannDriveStamped
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Twist
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType, ParameterValue
from rcl_interfaces.srv import DescribeParameters, GetParameters, ListParameters
from rclpy.parameter import parameter_value_to_python
from ros_helpers import PARAMS_FILE, assert_running, set_parameters

from uge_mpc_ros.ros import dds_env
from uge_mpc_ros.ros.conversions import command_of_drive, parse_diagnostics
from uge_mpc_ros.ros.params import SPECS

pytestmark = pytest.mark.dds
NODE = "/uge_mpc_node"


def start_pair(launch, lidar_params=None, **controller_params):
    lidar = launch("fake_lidar", world="mpc_4", **(lidar_params or {}))
    ctrl = launch("controller", params_file=PARAMS_FILE, goal_x=18.0, goal_y=18.0, goal_enabled=True,
                  **controller_params)
    return lidar, ctrl


class Listener:
    """Everything the controller publishes, as received."""

    def __init__(self, client):
        self.drives, self.twists, self.cycles = [], [], []
        # deep queues: a test process starved by the machine's load must not lose commands (the
        # k-th /drive and /cmd_vel are paired below)
        client.node.create_subscription(AckermannDriveStamped, "/drive", self.drives.append, 100)
        client.node.create_subscription(Twist, "/cmd_vel", self.twists.append, 100)
        client.node.create_subscription(DiagnosticArray, "/diagnostics", self._on_diag, 100)

    def _on_diag(self, msg) -> None:
        rec = parse_diagnostics(msg)  # None for the 1 Hz summary
        if rec is not None:
            self.cycles.append(rec)


def _value(v) -> ParameterValue:
    if isinstance(v, bool):
        return ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=v)
    if isinstance(v, int):
        return ParameterValue(type=ParameterType.PARAMETER_INTEGER, integer_value=v)
    if isinstance(v, float):
        return ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=v)
    return ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=v)


def set_param(client, name, value):
    return set_parameters(client, NODE, [ParameterMsg(name=name, value=_value(value))])[0]


def get_param(client, name):
    srv = client.node.create_client(GetParameters, f"{NODE}/get_parameters")
    return parameter_value_to_python(client.call(srv, GetParameters.Request(names=[name])).values[0])


def test_parameters_list_describe_set_and_refuse_over_services(launch, client, domain_id):
    lidar, ctrl = start_pair(launch)
    seen = Listener(client)
    srv = client.node.create_client(ListParameters, f"{NODE}/list_parameters")
    names = set(client.call(srv, ListParameters.Request(), timeout=20.0).result.names)
    assert {s.name for s in SPECS} <= names
    srv = client.node.create_client(DescribeParameters, f"{NODE}/describe_parameters")
    (d,) = client.call(srv, DescribeParameters.Request(names=["vehicle.v_max"])).descriptors
    assert "speed" in d.description and d.floating_point_range[0].to_value == 20.0

    # Driving at the file's limit (4 m/s) first ...
    client.spin_until(lambda: any(m.drive.speed > 1.5 for m in seen.drives), 90.0, "a command above 1.5 m/s",
                      lambda: f"last speeds {[round(m.drive.speed, 2) for m in seen.drives[-20:]]}, "
                              f"statuses {[c['status'] for c in seen.cycles[-20:]]}")
    assert_running(lidar, ctrl)
    # ... then a lower limit: accepted; the command in force ramps down to it at max_decel (a
    # lowered limit is a ramp, not a 30 m/s^2 step: docs/reliability.md) and then obeys it.
    result = set_param(client, "vehicle.v_max", 1.0)
    assert result.successful, result.reason
    k = len(seen.cycles)  # the cycle in progress may still use the old limit: skip two
    client.spin_until(lambda: len(seen.cycles) >= k + 2, 20.0, "two more cycles")
    del seen.drives[:]
    k = len(seen.cycles)
    # it drives on under the new limit (in one CI run the truck crawled for 1.5 s after the
    # change, near an obstacle of mpc_4: wait for motion, not for a count of commands)
    client.spin_until(lambda: len(seen.drives) >= 15 and sum(m.drive.speed > 0.2 for m in seen.drives) >= 3,
                      60.0, "15 commands, three of them above 0.2 m/s")
    speeds = [m.drive.speed for m in seen.drives]
    over = next((i for i, v in enumerate(speeds) if v <= 1.0 + 1e-6), len(speeds))
    why = (speeds, [c["status"] for c in seen.cycles[k:]])
    assert over < len(speeds) and max(speeds[over:]) <= 1.0 + 1e-6, why  # under it for good
    # above it only on the way down, by at least max_decel * 0.1 s (4 m/s^2) a command, so from
    # 4 m/s at most 8 commands
    assert over <= 8 and all(b <= max(a - 0.35, 1.0 + 1e-6) for a, b in zip(speeds[:over], speeds[1:over + 1])), why

    refused = {
        "uge.num_particles": (60, "exceeds sample_budget=512"),
        "method": ("dwa", "choose one of"),
        "vehicle.v_max": (50.0, "out of range"),
        "horizon": (2.5, "type"),
        "vehicle.v_min": (-1.0, "allow_reverse"),
    }
    for name, (value, words) in refused.items():
        result = set_param(client, name, value)
        assert not result.successful and words in result.reason, (name, result.reason)
    assert get_param(client, "vehicle.v_max") == 1.0 and get_param(client, "method") == "uge"
    # The same through the command line that stands in for `ros2 param set` here.
    cli = subprocess.run([sys.executable, "-m", "uge_mpc_ros.cli", "param", "set", NODE, "uge.mppi_samples", "600",
                          "--domain-id", str(domain_id)], env=dds_env.child_env(domain_id), capture_output=True,
                         text=True, timeout=60)
    assert cli.returncode == 1 and "exceeds sample_budget=512" in cli.stdout, cli.stdout + cli.stderr

    assert set_param(client, "method", "mppi").successful
    client.spin_until(lambda: any(c and c["method"] == "mppi" and c["status"] == "driving" for c in seen.cycles),
                      10.0, "an MPPI cycle")
    mppi = [c for c in seen.cycles if c and c["method"] == "mppi" and c["status"] == "driving"]
    assert mppi[-1]["rollouts"] == 512  # MPPI fills the budget; UGE's count differs
    assert all(c["rollouts"] != 512 for c in seen.cycles if c and c["method"] == "uge" and c["status"] == "driving")
    assert_running(lidar, ctrl)


def test_live_commands_agree_and_visualisation_is_published(launch, client):
    """The plant follows /cmd_vel here (the closed-loop test uses /drive), so the Twist alone
    must carry the command; with visualisation on, plan, candidates and costmap appear."""
    from nav_msgs.msg import OccupancyGrid, Odometry, Path
    from visualization_msgs.msg import MarkerArray

    start_pair(launch, {"command_source": "cmd_vel"}, visualize=True, publish_costmap=True, costmap_every=2)
    seen = Listener(client)
    got: dict[str, list] = {"plan": [], "markers": [], "costmap": [], "odom": []}
    client.node.create_subscription(Path, f"{NODE}/plan", got["plan"].append, 1)
    client.node.create_subscription(MarkerArray, f"{NODE}/candidates", got["markers"].append, 1)
    client.node.create_subscription(OccupancyGrid, f"{NODE}/costmap", got["costmap"].append, 1)
    client.node.create_subscription(Odometry, "/odom", got["odom"].append, 10)
    # Every stream asserted on below is waited for: subscriptions made after the nodes started
    # match at their own pace (discovery), so none may be assumed to have data yet.
    client.spin_until(lambda: sum(m.drive.speed > 0.1 for m in seen.drives) >= 20 and len(seen.twists) >= 20
                      and all(got[k] for k in ("costmap", "plan", "markers", "odom")), 90.0,
                      "20 moving commands, as many twists, a plan, markers, a costmap and odometry")
    # Same QoS, same publisher order per cycle: the k-th of each belong together, except that one
    # stream may have started a message earlier; align on the best offset.
    best = min((0, 1, -1), key=lambda off: _mismatch(seen.drives, seen.twists, off))
    assert _mismatch(seen.drives, seen.twists, best) == 0
    for drive in seen.drives:
        v, delta = command_of_drive(drive)
        assert 0.0 <= v <= 4.0 + 1e-6 and abs(delta) <= math.radians(30) + 1e-6
    last = got["odom"][-1].pose.pose.position
    assert math.hypot(last.x - 2.0, last.y - 2.0) > 1.0  # moved from mpc_4's start, on /cmd_vel alone
    assert len(got["plan"][-1].poses) == 81  # horizon 80 + the start
    namespaces = {m.ns for m in got["markers"][-1].markers}
    assert {"candidates", "plan", "uncertainty"} <= namespaces
    grid = got["costmap"][-1]
    assert grid.info.width * grid.info.height == len(grid.data) and 100 in grid.data


def _mismatch(drives, twists, offset):
    bad = 0
    for k in range(max(0, -offset), min(len(drives), len(twists) - offset)):
        v, delta = command_of_drive(drives[k])
        tw = twists[k + offset]
        ok = (np.isfinite([tw.linear.x, tw.angular.z]).all() and abs(tw.linear.x - v) < 1e-6
              and abs(tw.angular.z - v * math.tan(delta) / 0.5) < 1e-5)
        bad += not ok
    return bad


@pytest.mark.parametrize("controller_signal, lidar_signal", [(signal.SIGINT, signal.SIGTERM),
                                                             (signal.SIGTERM, signal.SIGINT)])
def test_clean_shutdown(launch, client, controller_signal, lidar_signal):
    lidar, ctrl = start_pair(launch)
    seen = Listener(client)
    client.spin_until(lambda: any(m.drive.speed > 0.1 for m in seen.drives), 40.0, "the vehicle to move")
    ctrl.send_signal(controller_signal)
    client.spin_until(lambda: ctrl.poll() is not None, 20.0, "the controller to exit")
    # its last words (acknowledged by this reader before it exited): zero speed, the steering held,
    # and the braking the drive may use
    client.spin_until(lambda: seen.drives[-1].drive.speed == 0.0 and seen.drives[-1].drive.acceleration == 4.0,
                      10.0, "the last zero")
    lidar.send_signal(lidar_signal)
    try:
        lidar.wait(10.0)
    except subprocess.TimeoutExpired:
        pytest.fail("the fake LiDAR did not exit within 10 s")
    if (ctrl.returncode, lidar.returncode) != (0, 0):
        pytest.fail(f"exit codes {ctrl.returncode}, {lidar.returncode}\n--- controller\n{ctrl.log.read_text()}"
                    f"\n--- fake LiDAR\n{lidar.log.read_text()}")
    assert seen.drives[-1].drive.speed == 0.0 and seen.drives[-2].drive.steering_angle == pytest.approx(
        seen.drives[-1].drive.steering_angle)  # its last words: a stop on the arc it was on
    for proc in (ctrl, lidar):  # nothing left of either process group
        with pytest.raises(ProcessLookupError):
            os.killpg(proc.pid, 0)
    assert "Traceback" not in ctrl.log.read_text() + lidar.log.read_text()


@pytest.mark.parametrize("which, params, words", [
    ("controller", {"vehicle.v_min": -1.0}, "allow_reverse"),
    ("controller", {"uge.num_particles": 60}, "exceeds sample_budget=512"),
    ("fake_lidar", {"world": "no_such_world"}, "no_such_world"),
])
def test_invalid_startup_parameters_exit_2_with_the_reason(launch, which, params, words):
    proc = launch(which, **params)
    assert proc.wait(30.0) == 2
    log = proc.log.read_text()
    assert "cannot start" in log and words in log and "Traceback" not in log, log


def test_lost_sensors_stop_the_vehicle(launch, client):
    """The fake LiDAR dies mid-run: within stale_timeout the controller commands standstill."""
    lidar, ctrl = start_pair(launch)
    seen = Listener(client)
    client.spin_until(lambda: any(m.drive.speed > 0.1 for m in seen.drives), 40.0, "the vehicle to move")
    lidar.send_signal(signal.SIGTERM)
    assert lidar.wait(20.0) == 0, lidar.log.read_text()
    # messages already in flight may still arrive after the simulator exited: wait for a
    # sustained stale_odom (five cycles in a row), then check what follows
    client.spin_until(lambda: len(seen.cycles) >= 5 and all(c and c["status"] == "stale_odom" for c in seen.cycles[-5:]),
                      20.0, "five stale_odom cycles in a row (stale_timeout 0.5 s)")
    del seen.drives[:], seen.cycles[:]
    # standstill, and it stays: five zero commands in a row from stale cycles (an ordinary stop
    # brakes at max_decel on the way; one full-suite run under load saw the speed rise for a few
    # cycles before the stop, unexplained: see the session note)
    client.spin_until(lambda: len(seen.drives) >= 5 and all(m.drive.speed == 0.0 for m in seen.drives[-5:]),
                      20.0, "five zero commands in a row")
    speeds = [m.drive.speed for m in seen.drives]
    assert all(0.0 <= a - b <= 0.4 + 1e-6 for a, b in zip(speeds[-6:], speeds[-5:])), speeds
    assert {c["status"] for c in seen.cycles} == {"stale_odom"}, seen.cycles
    assert_running(ctrl)
