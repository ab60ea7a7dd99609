"""Third review, another truck: a LiDAR whose TF mount is tilted (mounted high, pitched down
3 deg). TF's mount was refused and the scans were fused with the lidar_* parameters instead
(forward, 0.25 m ahead by default), wherever TF put the LiDAR: a rear LiDAR facing backwards
mapped the wall behind the truck ahead of it. Now such scans are refused, on the node (its TF
listener, stub node, no DDS) and in replay alike."""

from __future__ import annotations

import math

import numpy as np
import pytest
from foreign_bags import Spec, bag_path, write_bag
from tf2_msgs.msg import TFMessage

from navigator_fixtures import MS, SMALL, scan
from stub_node import StubNode
from uge_mpc_ros.frames import TransformTree, lidar_mount, quaternion_of
from uge_mpc_ros.input_gate import STALE_SCAN, WAITING
from uge_mpc_ros.navigator import Navigator
from uge_mpc_ros.ros.replay import replay_bag
from uge_mpc_ros.ros.tf_listener import TfListener, transform_msg

REAR_PITCHED = dict(translation=(-0.3, 0.0, 0.4), quaternion=quaternion_of(pitch=math.radians(3.0), yaw=math.pi))


def test_lidar_mount_tells_a_missing_transform_from_an_unusable_one():
    tree = TransformTree()
    mount, why, refused = lidar_mount(tree, "base_link", "laser")
    assert mount is None and not refused and "no transform" in why  # no TF: the parameters stand in
    tree.set("base_link", "laser", REAR_PITCHED["translation"], REAR_PITCHED["quaternion"], static=True)
    mount, why, refused = lidar_mount(tree, "base_link", "laser")
    assert mount is None and refused and "tilted by 3.0 deg" in why
    tree.set("base_link", "level", (-0.3, 0.0, 0.4), quaternion_of(yaw=math.pi), static=True)
    mount, why, refused = lidar_mount(tree, "base_link", "level")
    assert (mount.x, round(abs(mount.yaw), 9), why, refused) == (-0.3, round(math.pi, 9), "", False)
    assert lidar_mount(tree, "base_link", "")[2] is False


def test_the_tf_listener_refuses_the_scans_of_a_tilted_mount_and_says_why():
    node = StubNode()
    tf = TfListener(node, "base_link")
    tf._on_tf(TFMessage(transforms=[transform_msg("base_link", "laser", REAR_PITCHED["translation"],
                                                  REAR_PITCHED["quaternion"], 0)]), True)
    assert tf.scan_mount("laser") == (None, False)
    problem = tf.mount_problem("laser")
    assert "from TF refused (scan plane tilted by 3.0 deg" in problem and "lidar_* parameters" in problem
    assert node.log.lines[-1][0] == "warning" and "its scans are refused" in node.log.lines[-1][1]
    tf.scan_mount("other")  # no transform at all: the parameters, no refusal
    assert tf.mount_problem("other") == ""


def test_a_scan_with_a_refused_mount_is_refused_not_fused_with_the_parameters():
    """The wall 1.7 m ahead of the rear LiDAR is 2 m behind the truck; with the parameters'
    forward mount it was mapped 1.95 m ahead. Now nothing is mapped and the truck stops."""
    nav = Navigator(SMALL)
    nav.set_goal(np.array([6.0, 0.0]))
    wall = np.full(360, np.inf)
    wall[170:191] = 1.7
    problem = "LiDAR mount 'base_link' -> 'laser' from TF refused (scan plane tilted by 3.0 deg ...)"
    statuses = []
    for k in range(10):
        t = k * 100 * MS
        nav.on_odom(t, np.zeros(3), "odom")
        nav.on_scan(t, scan(wall, frame="laser", mount_problem=problem))
        out = nav.cycle(t + 10 * MS)
        statuses.append(out.status)
        assert f"scan refused: {problem}" in out.faults
    assert set(statuses) <= {WAITING, STALE_SCAN} and not nav.map.occupied.any()
    assert nav.dropped_scans == 10
    # the same scan without the problem (a level mount from the parameters) is fused
    nav.on_scan(10 * 100 * MS, scan(wall, frame="laser"))
    nav.on_odom(10 * 100 * MS, np.zeros(3), "odom")
    nav.cycle(10 * 100 * MS + 10 * MS)
    assert nav.map.occupied.any()


def test_replay_refuses_the_scans_of_a_tilted_mount_as_the_node_does(tmp_path):
    spec = Spec(fmt="mcap", duration=1.0)
    assert replay_bag(write_bag(bag_path(tmp_path, spec, "level"), spec)).summary()["scans_fused"] > 0
    tilted = Spec(fmt="mcap", duration=1.0, mount_pitch=math.radians(3.0))
    with pytest.raises(ValueError, match=r"no scan on /scan could be used .*'laser' from TF refused "
                                         r"\(scan plane tilted by 3.0 deg"):
        replay_bag(write_bag(bag_path(tmp_path, tilted, "tilted"), tilted))
