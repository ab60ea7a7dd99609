"""The TF listener's decisions without DDS: messages handed in directly, a stub node's log."""

import math

import numpy as np
from stub_node import StubNode
from tf2_msgs.msg import TFMessage

from uge_mpc_ros.frames import PlanarMount, quaternion_of
from uge_mpc_ros.ros.tf_listener import TfListener, transform_msg


def _static(listener, *transforms):
    listener._on_tf(TFMessage(transforms=list(transforms)), True)


def test_the_mount_is_logged_once_and_again_when_it_changes():
    node = StubNode()
    tf = TfListener(node, "base_link")
    assert node.topics == ["/tf", "/tf_static"]
    assert tf.scan_mount("laser") == (None, False)  # nothing published: the parameters
    assert tf.scan_mount("laser") == (None, False)
    assert [lvl for lvl, _ in node.log.lines] == ["warning"] and "lidar_* parameters" in node.log.lines[0][1]
    _static(tf, transform_msg("base_link", "laser", (0.1, 0.0, 0.3), quaternion_of(roll=math.pi, yaw=math.pi), 0))
    mount, changed = tf.scan_mount("laser")
    assert changed and mount.mirrored and abs(abs(mount.yaw) - math.pi) < 1e-9 and mount.x == 0.1
    assert tf.scan_mount("laser") == (mount, False)
    assert len(node.log.lines) == 2 and "upside down" in node.log.lines[1][1]


def test_a_tilted_or_invalid_mount_is_not_used_with_the_reason():
    node = StubNode()
    tf = TfListener(node, "base_link")
    _static(tf, transform_msg("base_link", "laser", (0.1, 0.0, 0.3), quaternion_of(pitch=0.3), 0))
    assert tf.scan_mount("laser") == (None, False)
    assert "tilted by 17.2 deg" in node.log.lines[-1][1]
    assert "tilted by 17.2 deg" in tf.mount_problem("laser")  # its scans are refused (test_review3_mount.py)
    _static(tf, transform_msg("base_link", "cam", (0, 0, 0), (0.0, 0.0, 0.0, 3.0), 0))
    assert tf.refused == 1 and "norm 3.0000" in node.log.lines[-1][1]
    assert tf.scan_mount("") == (None, False)  # no frame in the scans: the same parameters, said once
    assert "no header.frame_id" in node.log.lines[-1][1]


def test_goals_are_converted_or_refused_with_a_throttled_reason():
    node = StubNode()
    tf = TfListener(node, "base_link")
    assert tf.goal_in("odom", "", 1.0, 2.0) == (1.0, 2.0)
    assert tf.goal_in("odom", "odom", 1.0, 2.0) == (1.0, 2.0)
    tf._on_tf(TFMessage(transforms=[transform_msg("map", "odom", (10.0, 0.0, 0.0), quaternion_of(yaw=math.pi / 2), 5)]),
              False)
    np.testing.assert_allclose(tf.goal_in("odom", "map", 10.0, 3.0), (3.0, 0.0), atol=1e-12)
    before = len(node.log.lines)
    for _ in range(3):
        assert tf.goal_in("odom", "camera", 1.0, 1.0) is None
    refusals = [t for lvl, t in node.log.lines[before:] if lvl == "warning"]
    assert len(refusals) == 1 and "'camera'" in refusals[0]  # throttled


def test_a_dynamic_transform_cannot_replace_the_static_mount():
    node = StubNode()
    tf = TfListener(node, "base_link")
    _static(tf, transform_msg("base_link", "laser", (0.25, 0.0, 0.2), quaternion_of(), 0))
    tf._on_tf(TFMessage(transforms=[transform_msg("base_link", "laser", (5.0, 0.0, 0.0), quaternion_of(), 9)]), False)
    assert tf.scan_mount("laser")[0] == PlanarMount(0.25, 0.0, 0.0, False)
    assert tf.refused == 1


def test_the_built_tf2_msgs_is_wire_compatible_with_jazzy():
    """interfaces/tf2_msgs stands in for the real package here: same type hash as upstream Jazzy."""
    import json
    from pathlib import Path

    import tf2_msgs
    from rosbags.typesys import Stores, get_typestore

    share = Path(tf2_msgs.__file__).resolve().parents[4] / "share" / "tf2_msgs" / "msg" / "TFMessage.json"
    hashes = {h["type_name"]: h["hash_string"] for h in json.loads(share.read_text())["type_hashes"]}
    assert hashes["tf2_msgs/msg/TFMessage"] == get_typestore(Stores.ROS2_JAZZY).hash_rihs01("tf2_msgs/msg/TFMessage")


def test_the_map_is_void_only_when_the_mount_in_effect_changes():
    """TF arriving after the first scans with the same mount as the parameters: nothing to clear;
    with another mount: clear."""
    node = StubNode()
    tf = TfListener(node, "base_link")
    params = PlanarMount(0.25)
    assert tf.scan_mount("laser", params) == (None, False)
    _static(tf, transform_msg("base_link", "laser", (0.25, 0.0, 0.2), quaternion_of(), 0))
    assert tf.scan_mount("laser", params) == (PlanarMount(0.25), False)
    _static(tf, transform_msg("base_link", "laser", (0.25, 0.0, 0.2), quaternion_of(yaw=math.pi), 0))
    mount, changed = tf.scan_mount("laser", params)
    assert changed and mount != params


def test_two_lidars_on_one_topic_keep_their_mounts_and_the_map():
    """Front and rear LiDAR publishing on one scan topic: the frames alternate. The mount in
    effect changed at every scan, so the node cleared its map at every scan (and logged it)."""
    node = StubNode()
    tf = TfListener(node, "base_link")
    _static(tf, transform_msg("base_link", "front", (0.6, 0.0, 0.2), quaternion_of(), 0),
            transform_msg("base_link", "rear", (-0.1, 0.0, 0.2), quaternion_of(yaw=math.pi), 0))
    seen = [tf.scan_mount(frame) for frame in ("front", "rear") * 5]
    assert not any(changed for _, changed in seen)
    assert {m.x for m, _ in seen} == {0.6, -0.1}
    assert len(node.log.lines) == 2  # each mount logged once
    _static(tf, transform_msg("base_link", "rear", (-0.2, 0.0, 0.2), quaternion_of(yaw=math.pi), 0))
    assert tf.scan_mount("front")[1] is False and tf.scan_mount("rear")[1] is True  # the rear one moved
