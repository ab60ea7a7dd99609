"""The watchdog's zero and a stalled cycle, in the node (in this process, no DDS peers): a zero
sent while a cycle computes must be the start of that cycle's rate limits, and of the next's.

Found by the 20-runs check (issue 15, item 7) on a loaded machine: the watchdog sent zero during
a 275 ms cycle, then the cycle published the command it had shaped from the speed before the
zero. With a faster truck that is a jump from 0 to well beyond max_accel x period."""

import numpy as np
import pytest

from uge_mpc_ros.lidar import LidarConfig
from uge_mpc_ros.ros import conversions as cv


@pytest.fixture
def node(in_process_controller):
    in_process_controller.safety.stop()  # the test calls the watchdog's tick itself, at the moment it needs
    return in_process_controller


def test_a_watchdog_zero_during_a_cycle_limits_that_cycle_and_the_next(node, monkeypatch):
    sent = []
    real_publish = node.drive_pub.publish
    monkeypatch.setattr(node.drive_pub, "publish", lambda m: (sent.append(cv.command_of_drive(m)), real_publish(m)))
    node._on_goal(cv.goal_pose_msg(np.array([15.0, 0.0]), 0))
    lidar, pose = LidarConfig(), np.zeros(3)

    def cycle() -> np.ndarray:
        now = node.get_clock().now().nanoseconds
        node._on_odom(cv.odom_msg(pose, 0.0, 0.0, now))
        node._on_scan(cv.scan_msg(np.full(lidar.num_beams, np.inf), lidar, now))
        node._on_timer()
        return sent[-1]

    for _ in range(8):  # accelerating on an open field (3 m/s^2 x 0.1 s a cycle)
        before = cycle()
    assert before[0] > 1.0, sent  # driving: the cycle would go on from here

    vehicle, period = node.navigator.settings.vehicle, 0.1
    real_cycle = node.navigator.cycle

    def stalled(now_ns):  # the cycle takes longer than watchdog_timeout: the watchdog's tick meanwhile
        node._last_cycle_steady -= int(1e9)
        node._on_watchdog()
        return real_cycle(now_ns)

    monkeypatch.setattr(node.navigator, "cycle", stalled)
    after = cycle()
    monkeypatch.setattr(node.navigator, "cycle", real_cycle)
    zero = sent[-2]
    assert zero[0] == 0.0 and zero[1] == before[1], sent[-3:]  # the watchdog's stop, steering held
    tol = 1e-6  # /drive is float32
    assert after[0] <= vehicle.max_accel * period + tol, sent[-3:]
    assert abs(after[1] - zero[1]) <= vehicle.max_steer_rate * period + tol, sent[-3:]
    nxt = cycle()  # the next cycle goes on from what was published, not from its own plan
    assert nxt[0] - after[0] <= vehicle.max_accel * period + tol, sent[-4:]
    assert nxt[0] > after[0]  # and it does go on


def test_limited_from_speeds_up_within_max_accel_and_never_rises_while_braking():
    from uge_mpc_ros.dynamics import VehicleConfig
    from uge_mpc_ros.ros.controller_node import limited_from

    vehicle, period = VehicleConfig(), 0.1  # 3 m/s^2, 3 rad/s: 0.3 m/s and 0.3 rad a period
    zero = np.array([0.0, 0.1])
    got = limited_from(zero, np.array([1.9, 0.5]), vehicle, period, in_effect=np.array([1.6, 0.4]))
    assert got == pytest.approx([0.3, 0.4])  # speeding up: 0.3 from the zero; steering 0.3 from 0.1
    # braking from 0.8 to 0.4 after the watchdog's zero: stays at zero, not 0 -> 0.3
    got = limited_from(zero, np.array([0.4, 0.1]), vehicle, period, in_effect=np.array([0.8, 0.1]))
    assert got == pytest.approx([0.0, 0.1])
    # braking towards a speed below the one sent is never held back
    got = limited_from(np.array([1.0, 0.0]), np.array([0.6, 0.0]), vehicle, period, in_effect=np.array([1.0, 0.0]))
    assert got == pytest.approx([0.6, 0.0])
