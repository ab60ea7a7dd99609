"""Second bring-up review: two publishers on the odometry topic (the wheel driver and
robot_localization's EKF both on odom). Their tracks drift apart; the node saw one track
jumping back and forth (jumps refused, confirmed, the map cleared) and nothing said why."""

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

