"""Odometry whose child_frame_id is not base_frame: the pose of another point of the vehicle.
It was used as the base's pose (footprint and LiDAR placed from the wrong point, silently);
now it is moved to base_frame through TF, or refused with the reason."""

from __future__ import annotations

import math

import numpy as np
import pytest

from uge_mpc_ros.frames import quaternion_of
from uge_mpc_ros.ros import conversions as cv

pytestmark = pytest.mark.dds


def _newest(node) -> np.ndarray | None:
    newest = node.navigator.odom.newest
    return None if newest is None else newest[1]


def test_odometry_of_an_unknown_child_frame_is_refused_with_the_reason(in_process_controller, capfd):
    node = in_process_controller
    capfd.readouterr()
    node._on_odom(cv.odom_msg(np.array([1.0, 2.0, 0.5]), 0.0, 0.0, 10_000_000, child="imu_link"))
    assert _newest(node) is None and node.navigator.odom_refused == 1
    err = capfd.readouterr().err
    assert "child_frame_id 'imu_link' is not base_frame 'base_link'" in err and "set base_frame" in err, err
    node._on_odom(cv.odom_msg(np.array([1.0, 2.0, 0.5]), 0.0, 0.0, 20_000_000, child="/base_link"))  # tf2: no slash
    assert np.allclose(_newest(node), [1.0, 2.0, 0.5])


def test_odometry_of_another_vehicle_frame_is_moved_to_base_frame_through_tf(in_process_controller):
    """A centre-of-axle odometry: base_link (the rear axle) is 0.4 m behind 'centre' and turned
    by 0.1 rad (a made-up mount, so both the offset and the rotation are exercised)."""
    node = in_process_controller
    node.tf.tree.set("base_link", "centre", (0.4, 0.0, 0.1), tuple(quaternion_of(yaw=-0.1)), static=True)
    centre = np.array([3.0, 1.0, math.pi / 2])
    node._on_odom(cv.odom_msg(centre, 0.0, 0.0, 10_000_000, child="centre"))
    got = _newest(node)
    assert got is not None and abs(got[2] - (centre[2] + 0.1)) < 1e-9, got  # the centre is turned by -0.1
    # and lies 0.4 m ahead of the base along the base's heading
    ahead = got[:2] + 0.4 * np.array([math.cos(got[2]), math.sin(got[2])])
    assert np.allclose(ahead, centre[:2], atol=1e-9), got
