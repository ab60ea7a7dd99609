"""Second bring-up review, topics: two publishers on the odometry topic (the wheel driver and
robot_localization's EKF both on odom), whose tracks drift apart while nothing said why; and
cmd_watchdog in a truck's namespace."""

from __future__ import annotations

import time

import numpy as np
import pytest
from nav_msgs.msg import Odometry

from uge_mpc_ros.ros import conversions as cv

pytestmark = pytest.mark.dds


def _wait(condition, timeout: float = 30.0) -> None:
    end = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < end, "timed out"
        time.sleep(0.01)


def test_a_second_publisher_on_the_odometry_topic_is_warned(in_process_controller, capfd):
    node = in_process_controller
    import rclpy

    helper = rclpy.create_node("odom_publishers")
    try:
        first = helper.create_publisher(Odometry, "/odom", 10)
        _wait(lambda: node._subs[1].get_publisher_count() == 1)
        capfd.readouterr()
        node._on_odom(cv.odom_msg(np.zeros(3), 0.0, 0.0, 10_000_000))
        assert "publishers" not in capfd.readouterr().err  # one publisher: nothing to say
        second = helper.create_publisher(Odometry, "/odom", 10)
        _wait(lambda: node._subs[1].get_publisher_count() == 2)
        node._odom_pubs_checked = -float("inf")  # counted at most once a second
        node._on_odom(cv.odom_msg(np.zeros(3), 0.0, 0.0, 20_000_000))
        err = capfd.readouterr().err
        assert "/odom has 2 publishers: their poses interleave" in err, err
        del first, second
    finally:
        helper.destroy_node()



def test_cmd_watchdog_follows_the_namespace_of_the_truck(domain_id):
    """One namespace per truck (uge_mpc.launch.xml namespace:=truck1): the controller's outputs
    move with it, the watchdog's absolute /drive_in -> /drive did not, so the namespaced drive got
    the controller's commands unwatched while the watchdog sent zeros to a global /drive."""
    import rclpy
    from ackermann_msgs.msg import AckermannDriveStamped
    from rclpy.executors import SingleThreadedExecutor

    from uge_mpc_ros.ros.cmd_watchdog import CmdWatchdog

    rclpy.init(args=["w", "--ros-args", "-r", "__ns:=/truck1"], domain_id=domain_id)
    watchdog = helper = executor = None
    try:
        watchdog = CmdWatchdog()
        assert watchdog.drive_pub.topic_name == "/truck1/drive" and watchdog.twist_pub.topic_name == "/truck1/cmd_vel"
        helper = rclpy.create_node("controller_side")
        got: list[float] = []
        helper.create_subscription(AckermannDriveStamped, "/truck1/drive", lambda m: got.append(m.drive.speed), 10)
        pub = helper.create_publisher(AckermannDriveStamped, "/truck1/drive_in", 10)
        executor = SingleThreadedExecutor()
        executor.add_node(watchdog)
        executor.add_node(helper)
        msg = AckermannDriveStamped()
        msg.drive.speed = 1.5
        end = time.monotonic() + 30.0
        while 1.5 not in got:  # relayed (zeros arrive meanwhile: nothing came in before)
            assert time.monotonic() < end, f"not relayed in the namespace: {got[-5:]}"
            pub.publish(msg)
            executor.spin_once(timeout_sec=0.05)
    finally:
        if executor is not None:
            executor.shutdown()
        for n in (watchdog, helper):
            if n is not None:
                n.destroy_node()
        rclpy.try_shutdown()
