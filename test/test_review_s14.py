"""Session 14 review, ROS-free: a LiDAR mount from TF that no lidar_* parameter could give.

A URDF written in millimetres (``<origin xyz="250 0 300"/>`` for a LiDAR 0.25 m ahead of the rear
axle) gives TF ``base_link -> laser`` 250 m ahead. The node took that mount: every return was
fused 250 m ahead, outside the 20 m local map, so a wall 3 m in front of the truck was never
mapped and the truck drove through it at 4 m/s (status ``driving``, no fault; the mount's
INFO line at startup the only trace). The same offset as ``lidar_offset`` is refused (range
[-10, 10] m). Now such a mount is refused as a tilted one is: its scans are refused with the
reason, the truck stops through staleness. Node (``tf_listener``) and replay share ``lidar_mount``.
"""

from __future__ import annotations

import numpy as np
import pytest

from navigator_fixtures import MS, SMALL, scan
from uge_mpc_ros.frames import MAX_MOUNT_OFFSET, TransformTree, lidar_mount, quaternion_of
from uge_mpc_ros.input_gate import STALE_SCAN, WAITING
from uge_mpc_ros.navigator import Navigator, NavigatorConfig
from uge_mpc_ros.param_meta import meta_of


@pytest.mark.parametrize("translation", [(250.0, 0.0, 300.0), (0.0, -10.5, 0.3), (-120.0, 40.0, 0.0)])
def test_a_tf_mount_farther_than_the_lidar_parameters_allow_is_refused(translation):
    tree = TransformTree()
    tree.set("base_link", "laser", translation, quaternion_of(), static=True)
    mount, why, refused = lidar_mount(tree, "base_link", "laser")
    assert mount is None and refused, (mount, why)
    assert f"more than {MAX_MOUNT_OFFSET:g} m" in why and "millimetres" in why


def test_a_mount_within_reach_is_used_as_before():
    tree = TransformTree()
    tree.set("base_link", "laser", (0.25, 0.0, 0.3), quaternion_of(), static=True)
    tree.set("base_link", "mast", (-MAX_MOUNT_OFFSET, MAX_MOUNT_OFFSET, 2.0), quaternion_of(), static=True)
    assert lidar_mount(tree, "base_link", "laser")[0].x == 0.25
    mount, why, refused = lidar_mount(tree, "base_link", "mast")
    assert (mount.x, mount.y, why, refused) == (-MAX_MOUNT_OFFSET, MAX_MOUNT_OFFSET, "", False)


def test_the_bound_is_the_range_of_the_lidar_parameters():
    for name in ("lidar_offset", "lidar_y"):
        assert meta_of(NavigatorConfig, name).range == (-MAX_MOUNT_OFFSET, MAX_MOUNT_OFFSET)


def test_the_scans_of_a_mount_250_m_away_are_refused_and_the_wall_ahead_is_not_driven_through():
    """Through the navigator as the node feeds it (the node passes lidar_mount's reason as the
    scan's mount_problem): nothing is fused and the command is zero."""
    tree = TransformTree()
    tree.set("base_link", "laser", (250.0, 0.0, 300.0), quaternion_of(), static=True)
    mount, why, refused = lidar_mount(tree, "base_link", "laser")
    assert refused
    nav = Navigator(SMALL)
    nav.set_goal(np.array([6.0, 0.0]))
    wall = np.full(360, np.inf)
    wall[170:191] = 3.0
    for k in range(10):
        t = k * 100 * MS
        nav.on_odom(t, np.zeros(3), "odom")
        nav.on_scan(t, scan(wall, frame="laser", mount_problem=f"LiDAR mount from TF refused ({why})"))
        out = nav.cycle(t + 10 * MS)
        assert out.status in (WAITING, STALE_SCAN) and out.command[0] == 0.0, out.status
    assert nav.dropped_scans == 10


# -- the same bound for the odometry of another vehicle frame ----------------------------------------
def test_odometry_of_a_vehicle_frame_farther_than_the_bound_is_not_moved_to_the_base_but_refused():
    """An odometry whose child_frame_id is the IMU, with TF base_link -> imu_link from a URDF in
    millimetres (100 for 0.1 m): the base pose was put 100 m behind the truck, so a goal 5 m
    ahead lay 105 m ahead; in-process the truck drove past it at 4 m/s and turned about chasing
    it (6 s, never reached). Now base_pose_through refuses it with the reason (the node counts it in
    odom_refused and stops on stale odometry, replay notes it)."""
    from uge_mpc_ros.frames import base_pose_through

    tree = TransformTree()
    tree.set("base_link", "imu_link", (100.0, 0.0, 100.0), quaternion_of(), static=True)
    pose, why = base_pose_through(tree, "imu_link", "base_link", np.array([0.1, 0.0, 0.0]))
    assert pose is None and f"more than {MAX_MOUNT_OFFSET:g} m" in why and "millimetres" in why
    tree.set("base_link", "imu", (0.1, 0.0, 0.1), quaternion_of(), static=True)
    pose, why = base_pose_through(tree, "imu", "base_link", np.array([0.1, 0.0, 0.0]))
    assert why == "" and pose.tolist() == pytest.approx([0.0, 0.0, 0.0], abs=1e-12)
