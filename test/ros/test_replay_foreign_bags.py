"""Replay of 2D-LiDAR logs recorded by other people: ROS 1 .bag files, other topic names, no
odometry topic, the mount on /tf, odd scans, time jumps, no goal, damaged files. Every bag is
written here (foreign_bags.py: a truck driving past one post, exact ranges); each case gives a
correct replay (the post mapped where it stands in the odometry frame, finite commands within
the limits) or one error line and exit 2."""

from __future__ import annotations

import math

import numpy as np
import pytest
from foreign_bags import POST, Spec, bag_path, cell_occupied, pose_at, write_bag
from rosbags.rosbag1 import Writer as Writer1
from rosbags.typesys import Stores, get_typestore

from uge_mpc_ros.cli import main as cli_main
from uge_mpc_ros.ros import conversions as cv
from uge_mpc_ros.ros.bag import read_messages, typestore
from uge_mpc_ros.ros.params import default_values, settings_from_values
from uge_mpc_ros.ros.replay import Inputs, load_bag, replay_bag

VEHICLE = settings_from_values(default_values()).vehicle


def _bag(tmp_path, name="log", **kw) -> object:
    spec = Spec(**kw)
    return write_bag(bag_path(tmp_path, spec, name), spec)


def _sound(result) -> None:
    """A replay that drove, with finite commands within the vehicle's limits."""
    cmds = np.array([c.command for c in result.cycles])
    assert np.isfinite(cmds).all()
    assert (cmds[:, 0] >= VEHICLE.v_min - 1e-9).all() and (cmds[:, 0] <= VEHICLE.v_max + 1e-9).all()
    assert (np.abs(cmds[:, 1]) <= VEHICLE.max_steer + 1e-9).all()
    assert any(c.status == "driving" for c in result.cycles)


def _post_mapped(result) -> bool:
    return cell_occupied(result.costmap, POST[0] - POST[2], POST[1])  # the face the truck sees


def _cli(capsys, *argv) -> tuple[int, str, str]:
    code = cli_main(["replay", *map(str, argv)])
    out = capsys.readouterr()
    return code, out.out, out.err


def _one_error_line(code: int, err: str, *words: str) -> None:
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("uge-mpc replay: error:"), err
    for w in words:
        assert w in lines[0], (w, lines[0])


# -- ROS 1 ----------------------------------------------------------------------------------------
def test_a_ros1_bag_replays_exactly_as_the_same_log_in_rosbag2(tmp_path):
    ros1 = _bag(tmp_path, fmt="ros1")
    ros2 = _bag(tmp_path, fmt="mcap")
    a, b = load_bag(ros1), load_bag(ros2)
    assert [t for t, _ in a.scans] == [t for t, _ in b.scans] and len(a.scans) == 31
    assert np.array_equal(a.scans[3][1].ranges, b.scans[3][1].ranges)
    assert np.array_equal([p for _, p in a.odom], [p for _, p in b.odom])
    assert np.allclose(a.odom[20][1], pose_at(Spec(), 1.0))  # ROS 1 time: sec + nsec read right
    ra, rb = replay_bag(ros1), replay_bag(ros2)
    assert [c.status for c in ra.cycles] == [c.status for c in rb.cycles]
    assert np.array_equal([c.command for c in ra.cycles], [c.command for c in rb.cycles])
    _sound(ra)
    assert _post_mapped(ra)


def test_ros1_old_tf_message_type_gives_odometry_and_mount(tmp_path):
    bag = _bag(tmp_path, tf_type="tf/msg/tfMessage", odom_topic=None, odom_on_tf=True, mount_topic="/tf")
    data = load_bag(bag)
    assert data.odom_source == "/tf odom -> base_link"
    assert data.scans[0][1].mount.x == pytest.approx(0.3)
    result = replay_bag(bag)
    _sound(result)
    assert _post_mapped(result)


def test_ros1_messages_reach_the_dds_player_as_cdr(tmp_path):
    bag = _bag(tmp_path, fmt="ros1", duration=0.5)
    raw = next(m for m in read_messages(bag, ["/scan"], decode=False))
    assert raw.msgtype == "sensor_msgs/msg/LaserScan"
    msg = typestore().deserialize_cdr(raw.msg, raw.msgtype)
    assert msg.header.frame_id == "laser" and len(msg.ranges) == 360


def test_a_truncated_or_garbage_ros1_bag_is_refused_in_one_line(tmp_path, capsys):
    good = _bag(tmp_path, fmt="ros1")
    data = good.read_bytes()
    for name, content in (("half.bag", data[: len(data) // 2]), ("head.bag", data[:100]),
                          ("garbage.bag", bytes(np.random.default_rng(3).integers(0, 256, 5000, dtype=np.uint8))),
                          ("empty.bag", b"")):
        path = tmp_path / name
        path.write_bytes(content)
        code, _, err = _cli(capsys, path, "--out", tmp_path / "out")
        _one_error_line(code, err, name)
        assert not (tmp_path / "out" / "summary.json").exists()


def test_a_ros1_type_with_another_definition_is_refused(tmp_path, capsys):
    store = get_typestore(Stores.ROS1_NOETIC)
    path = tmp_path / "custom.bag"
    writer = Writer1(path)
    writer.open()
    conn = writer.add_connection("/scan", "sensor_msgs/msg/LaserScan", msgdef="float32[] ranges\n",
                                 md5sum="0" * 32)
    writer.write(conn, 1, b"\x00\x00\x00\x00")
    writer.add_connection("/odom", "nav_msgs/msg/Odometry", typestore=store)
    writer.close()
    code, _, err = _cli(capsys, path)
    _one_error_line(code, err, "/scan", "other than ROS 1 Noetic's")


# -- topics ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("topic", ["/base_scan", "/laser/scan"])
def test_the_only_laserscan_topic_is_used_and_named(tmp_path, topic):
    result = replay_bag(_bag(tmp_path, fmt="mcap", scan_topic=topic, duration=2.0))
    assert any(n.startswith(f"scan topic {topic}") for n in result.notes)
    _sound(result)
    assert _post_mapped(result)


def test_two_scan_topics_need_a_choice(tmp_path, capsys):
    bag = _bag(tmp_path, fmt="mcap", scan_topic="/front/scan", extra_scan_topics=("/rear/scan",), duration=2.0)
    code, _, err = _cli(capsys, bag)
    _one_error_line(code, err, "/front/scan", "/rear/scan", "--scan-topic")
    code, out, _ = _cli(capsys, bag, "--scan-topic", "/rear/scan", "--out", tmp_path / "out")
    assert code == 0 and "scans fused" in out
    code, _, err = _cli(capsys, bag, "--scan-topic", "/nope")
    _one_error_line(code, err, "--scan-topic /nope", "/front/scan")
    code, _, err = _cli(capsys, bag, "--scan-topic", "/rear/scan", "--odom-topic", "/front/scan")
    _one_error_line(code, err, "not nav_msgs/msg/Odometry")


def test_another_odometry_topic_name_is_used(tmp_path):
    result = replay_bag(_bag(tmp_path, fmt="ros1", odom_topic="/wheel/odometry", duration=2.0))
    assert any("/wheel/odometry" in n for n in result.notes)
    _sound(result)


def test_odometry_from_tf_is_the_odometry_topics_pose(tmp_path):
    tf = load_bag(_bag(tmp_path, "tf", fmt="mcap", odom_topic=None, odom_on_tf=True))
    topic = load_bag(_bag(tmp_path, "topic", fmt="mcap"))
    assert tf.odom_source == "/tf odom -> base_link" and len(tf.odom) == len(topic.odom) == 61
    assert [t for t, _ in tf.odom] == [t for t, _ in topic.odom]
    assert np.allclose([p for _, p in tf.odom], [p for _, p in topic.odom], atol=1e-9)
    result = replay_bag(tmp_path / "tf")
    _sound(result)
    assert _post_mapped(result)


def test_odometry_from_tf_of_a_base_footprint_robot(tmp_path):
    """odom -> base_footprint on /tf and the LiDAR on base_footprint: no base_link at all."""
    bag = _bag(tmp_path, fmt="mcap", odom_topic=None, odom_on_tf=True, base_frame="base_footprint")
    data = load_bag(bag)
    assert data.base_frame == "base_footprint"
    result = replay_bag(bag)
    assert _post_mapped(result)


CENTRE = ("centre", 0.4, 0.05, -0.1)  # a made-up odometry point: ahead of base_link, left, turned


def test_odometry_of_another_vehicle_frame_is_moved_to_the_base_frame_as_on_the_node(tmp_path):
    """The odometry reports the pose of 'centre' (child_frame_id), which TF puts 0.4 m ahead of
    base_link, 0.05 m left, turned by -0.1 rad: replay uses base_link's pose, as the node does
    (controller_node._on_odom), not the centre's; the post is mapped where it stands."""
    bag = _bag(tmp_path, fmt="mcap", odom_child=CENTRE)
    data = load_bag(bag, Inputs(base_frame="base_link"))
    assert data.base_frame == "base_link" and len(data.odom) == 61
    for t, (ns, pose) in ((0.0, data.odom[0]), (1.5, data.odom[30]), (3.0, data.odom[60])):
        assert np.allclose(pose, pose_at(Spec(), t), atol=1e-9), (t, pose)
    assert any("moved to 'base_link' through TF" in n for n in data.notes), data.notes
    result = replay_bag(bag, inputs=Inputs(base_frame="base_link"))
    _sound(result)
    assert _post_mapped(result)


def test_odometry_of_another_frame_without_its_transform_is_refused_with_the_reason(tmp_path, capsys):
    bag = _bag(tmp_path, fmt="mcap", odom_child=CENTRE, odom_child_tf=False, duration=1.0)
    data = load_bag(bag, Inputs(base_frame="base_link"))
    assert data.odom == []
    assert any(n.startswith("21 odometry message(s) refused") and "'centre' is not base frame 'base_link'" in n
               for n in data.notes), data.notes
    code, _, err = _cli(capsys, bag, "--base-frame", "base_link")
    _one_error_line(code, err, "replay needs odometry")


def test_no_odometry_at_all_is_one_error(tmp_path, capsys):
    bag = _bag(tmp_path, fmt="mcap", odom_topic=None, duration=1.0)
    code, _, err = _cli(capsys, bag)
    _one_error_line(code, err, "no odometry", "'odom' -> 'base_link'", "--odom-topic")
    bag = _bag(tmp_path, "tf", fmt="mcap", odom_topic=None, odom_on_tf=True, duration=1.0)
    code, _, err = _cli(capsys, bag, "--odom-frame", "map")
    _one_error_line(code, err, "'map' -> 'base_link'", "frames: base_link, laser, odom")


# -- the LiDAR mount ------------------------------------------------------------------------------
def test_a_mount_on_dynamic_tf_is_used_and_mapped_in_the_right_place(tmp_path):
    """A ROS 1 static_transform_publisher repeats base_link -> laser on /tf: turned round here."""
    turned = (0.3, 0.1, math.pi, False)
    ok = replay_bag(_bag(tmp_path, "tf", mount=turned, mount_topic="/tf"))
    assert abs(abs(load_bag(tmp_path / "tf.bag").scans[0][1].mount.yaw) - math.pi) < 1e-9
    _sound(ok)
    assert _post_mapped(ok)
    assert not any("changes" in n for n in ok.notes)
    # without any TF the lidar_* parameters (facing forward) put the post behind the truck
    blind = replay_bag(_bag(tmp_path, "none", mount=turned, mount_topic=None))
    assert any("lidar_* parameters" in n for n in blind.notes)
    assert not _post_mapped(blind)


def test_an_upside_down_mount_from_tf_maps_the_post(tmp_path):
    result = replay_bag(_bag(tmp_path, fmt="mcap", mount=(0.3, -0.1, 0.4, True)))
    assert load_bag(tmp_path / "log").scans[0][1].mount.mirrored
    assert _post_mapped(result)


# -- the scans ------------------------------------------------------------------------------------
def test_negative_angle_increment_maps_like_the_same_beams_listed_forward(tmp_path):
    fwd = replay_bag(_bag(tmp_path, "fwd", fmt="mcap"))
    rev = replay_bag(_bag(tmp_path, "rev", fmt="mcap", reverse=True))
    assert np.array_equal(fwd.costmap.occupied, rev.costmap.occupied) and _post_mapped(rev)
    assert np.array_equal([c.command for c in fwd.cycles], [c.command for c in rev.cycles])


def test_the_node_fuses_a_scan_with_negative_angle_increment(in_process_controller):
    """The node's own path (LaserScan message -> _on_scan -> the navigator's map)."""
    from uge_mpc_ros.lidar import LidarConfig

    node = in_process_controller
    nav = node.navigator
    config = LidarConfig(num_beams=360, mount_x=0.0)
    beams = 2 * math.pi / 360
    ranges = np.full(360, np.inf)
    ranges[60:121] = 2.0  # listed clockwise from +pi: beams 60..120 are an arc round +pi/2 (left)
    msg = cv.scan_msg(ranges, config, 10_000_000, frame="")
    msg.angle_min, msg.angle_increment = math.pi - beams, -beams
    msg.angle_max = msg.angle_min + 359 * msg.angle_increment
    for k in range(3):
        node._on_odom(cv.odom_msg(np.zeros(3), 0.0, 0.0, k * 10_000_000))
    node._on_scan(msg)
    nav.cycle(30_000_000)
    assert nav.fusion.refused == 0 and nav.last_scan_ns == 10_000_000
    cm = nav.map.costmap()
    offset = nav.settings.navigator.lidar_mount
    assert cell_occupied(cm, offset.x, 2.0 + offset.y, radius=0.05)  # left of the truck
    assert not cell_occupied(cm, offset.x, -2.0 + offset.y, radius=0.3)  # not mirrored to the right


@pytest.mark.parametrize("kw", [dict(nan_fraction=0.3), dict(intensities=True, beams=1440), dict(scan_hz=5.0),
                                dict(scan_hz=40.0)], ids=["nan", "1440_intensities", "5hz", "40hz"])
def test_odd_but_valid_scans_replay(tmp_path, kw):
    result = replay_bag(_bag(tmp_path, fmt="ros1", **kw))
    _sound(result)
    assert _post_mapped(result)
    assert result.summary()["scans_fused"] >= 0.9 * 3 * kw.get("scan_hz", 10.0)


def test_scans_that_teach_nothing_are_one_error(tmp_path, capsys):
    code, _, err = _cli(capsys, _bag(tmp_path, "nan", fmt="mcap", nan_fraction=1.0, duration=1.0))
    _one_error_line(code, err, "no scan on /scan could be used", "without a valid beam")
    code, _, err = _cli(capsys, _bag(tmp_path, "lim", fmt="mcap", range_min=5.0, range_max=5.0, duration=1.0))
    _one_error_line(code, err, "no scan on /scan could be used", "range limits")


def test_limits_that_clip_every_range_are_reported(tmp_path, capsys):
    bag = _bag(tmp_path, fmt="mcap", range_max=0.5, inf_beyond_max=False, duration=2.0)
    code, out, _ = _cli(capsys, bag, "--out", tmp_path / "out")
    assert code == 0 and "100% of the finite ranges on /scan lie outside [range_min, range_max] = [0.1, 0.5]" in out


# -- time -----------------------------------------------------------------------------------------
def test_a_forward_time_jump_is_skipped_not_cycled_through(tmp_path):
    result = replay_bag(_bag(tmp_path, fmt="mcap", stamp_jump=(1.5, 600.0)))
    stamps = np.array([c.stamp_ns for c in result.cycles])
    assert len(stamps) <= 33  # 31 ticks of data and one in the silence, not 6000
    assert np.diff(stamps).max() > 590e9
    _sound(result)


def test_a_backward_time_jump_is_one_error(tmp_path, capsys):
    code, _, err = _cli(capsys, _bag(tmp_path, fmt="ros1", stamp_jump=(1.5, -30.0)))
    _one_error_line(code, err, "jump back by 29.9", "1.5")


# -- the goal -------------------------------------------------------------------------------------
def test_no_goal_is_one_error_and_goal_replaces_it(tmp_path, capsys):
    bag = _bag(tmp_path, fmt="ros1", goal=None, duration=2.0)
    code, _, err = _cli(capsys, bag)
    _one_error_line(code, err, "no goal", "--goal X Y", "(1.00, 2.00)")
    code, out, _ = _cli(capsys, bag, "--goal", 8, 4.5, "--out", tmp_path / "out")
    assert code == 0 and "driving" in out


def test_a_goal_in_another_frame_is_transformed_or_refused(tmp_path, capsys):
    from foreign_bags import _Out

    bag = _bag(tmp_path, "refused", fmt="mcap", goal_frame="map", goal_topic="/move_base_simple/goal", duration=1.0)
    code, _, err = _cli(capsys, bag)
    _one_error_line(code, err, "no goal", "in frame 'map' refused")
    # map -> odom: odom's origin is 2 m east of map's; the goal (8, 4.5) in map is (6, 4.5) in odom
    out = _Out(tmp_path / "unused", "mcap")
    tf = out.tf("tf2_msgs/msg/TFMessage", [out.transform(0, "map", "odom", (2.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))])
    out.close()
    spec = Spec(fmt="mcap", goal_frame="map", duration=1.0, extra=[("/tf_static", "tf2_msgs/msg/TFMessage", 1, tf)])
    data = load_bag(write_bag(tmp_path / "moved", spec))
    assert np.allclose(data.goals[0][1], [6.0, 4.5])
    assert any("is (6.00, 4.50) in 'odom'" in n for n in data.notes)


def test_inputs_select_frames_explicitly(tmp_path):
    bag = _bag(tmp_path, fmt="mcap", odom_topic=None, odom_on_tf=True, odom_frame="world", base_frame="chassis",
               goal_frame="world", duration=2.0)
    with pytest.raises(ValueError, match="no odometry"):
        load_bag(bag)
    data = load_bag(bag, Inputs(odom_frame="world", base_frame="chassis"))
    assert data.odom_source == "/tf world -> chassis" and data.scans[0][1].mount is not None
    _sound(replay_bag(bag, inputs=Inputs(odom_frame="world", base_frame="chassis")))


# -- habits of older or other logs ----------------------------------------------------------------
@pytest.mark.parametrize("compression", ["bz2", "lz4"])
def test_a_compressed_ros1_bag_replays(tmp_path, compression):
    result = replay_bag(_bag(tmp_path, compression=compression, duration=2.0))
    _sound(result)
    assert _post_mapped(result)


def test_frame_names_with_a_leading_slash_as_in_ros1_logs(tmp_path):
    bag = _bag(tmp_path, odom_topic=None, odom_on_tf=True, odom_frame="/odom", base_frame="/base_link",
               laser_frame="/laser", goal_frame="/odom", mount=(0.3, 0.1, math.pi, False), duration=2.0)
    data = load_bag(bag)
    assert data.odom_source == "/tf odom -> base_link" and abs(abs(data.scans[0][1].mount.yaw) - math.pi) < 1e-9
    assert _post_mapped(replay_bag(bag))


def test_a_log_on_sim_time_takes_its_goal_and_drives(tmp_path):
    """Stamps from a simulator's clock (near 0), log times from the wall clock."""
    bag = _bag(tmp_path, fmt="mcap", stamp_origin_ns=12_000_000_000, duration=2.0)
    data = load_bag(bag)
    assert data.scans[0][0] == 12_000_000_000
    assert abs(data.goals[0][0] - 12_000_000_000) < 10_000_000  # timed on the stamps' clock
    result = replay_bag(bag)
    assert result.cycles[0].status == "driving"
    _sound(result)


def test_an_own_topic_name_of_another_type_is_ignored_with_a_note(tmp_path):
    """A foreign /drive (here a Float64) must not stop the replay of its scans."""
    from foreign_bags import _Out

    out = _Out(tmp_path / "unused", "ros1")
    f = out.t("std_msgs/msg/Float64")(data=1.0)
    out.close()
    spec = Spec(duration=2.0, extra=[("/drive", "std_msgs/msg/Float64", 1_700_000_000_000_000_000 + k, f)
                                     for k in range(3)])
    result = replay_bag(write_bag(tmp_path / "drive.bag", spec))
    assert any(n.startswith("/drive ignored: type std_msgs/msg/Float64") for n in result.notes)
    _sound(result)


def test_an_unfinished_ros1_recording_is_refused_in_one_line(tmp_path, capsys):
    data = _bag(tmp_path, duration=1.0).read_bytes()
    path = tmp_path / "log_2024.bag.active"
    path.write_bytes(data[: len(data) - 600])  # the recorder died before it wrote the index
    code, _, err = _cli(capsys, path)
    _one_error_line(code, err, "log_2024.bag.active", "cannot be read")


def test_bit_flips_in_a_ros1_bag_give_a_replay_or_one_error_line(tmp_path, capsys):
    """ROS 1 bags carry no checksum: a flipped byte may decode to other values (then the replay
    must stay sound) or break a record (then one error line, exit 2), never a traceback."""
    data = _bag(tmp_path, duration=1.0).read_bytes()
    rng = np.random.default_rng(11)
    outcomes = set()
    for trial in range(10):
        broken = bytearray(data)
        for i in rng.integers(len(data) // 10, len(data) - len(data) // 10, 20):
            broken[i] ^= 0xFF
        path = tmp_path / f"flipped_{trial}.bag"
        path.write_bytes(bytes(broken))
        code, out, err = _cli(capsys, path, "--goal", 8, 4.5, "--out", tmp_path / f"out_{trial}")
        if code == 0:
            summary = (tmp_path / f"out_{trial}" / "cycles.csv").read_text().splitlines()[1:]
            assert all(np.isfinite(float(row.split(",")[2])) for row in summary)  # v
        else:
            _one_error_line(code, err, f"flipped_{trial}.bag")
        outcomes.add(code)
    assert outcomes == {0, 2}  # both kinds happened: the test exercised both paths


def test_a_message_record_disagreeing_with_the_index_is_one_error_line(tmp_path, capsys):
    """The time of a message record no longer matches the bag's index (rosbags asserts it)."""
    data = bytearray(_bag(tmp_path, duration=1.0).read_bytes())
    record = data.index(b"op=\x02", data.index(b"op=\x05"))  # the first message after the first chunk header
    at = data.index(b"time=", record - 40) + len(b"time=")  # its header's time field, next to op
    data[at] ^= 0x01  # one nanosecond... of the seconds field's lowest byte
    path = tmp_path / "retimed.bag"
    path.write_bytes(bytes(data))
    code, _, err = _cli(capsys, path)
    _one_error_line(code, err, "retimed.bag", "cannot be read")


def test_a_backward_jump_of_tf_odometry_is_one_error(tmp_path, capsys):
    bag = _bag(tmp_path, fmt="mcap", odom_topic=None, odom_on_tf=True, stamp_jump=(1.5, -30.0), jump_only_odom_tf=True)
    code, _, err = _cli(capsys, bag)
    _one_error_line(code, err, "stamps on /tf jump back by 29.9")


def test_a_default_name_of_another_type_gives_way_to_the_only_right_one(tmp_path):
    """A /scan that is not a LaserScan, and one LaserScan under another name: that one is used."""
    from foreign_bags import _Out

    out = _Out(tmp_path / "unused", "ros1")
    f = out.t("std_msgs/msg/Float64")(data=1.0)
    out.close()
    spec = Spec(scan_topic="/laser/scan", duration=2.0,
                extra=[("/scan", "std_msgs/msg/Float64", 1_700_000_000_000_000_000 + k, f) for k in range(3)])
    result = replay_bag(write_bag(tmp_path / "scan.bag", spec))
    assert any(n.startswith("scan topic /laser/scan") for n in result.notes)
    _sound(result)


def test_a_reversed_scan_keeps_its_beam_count_check():
    """Reversing a clockwise scan keeps the header's own angle span: a span that disagrees with
    the number of ranges is still refused by the input gate, as a forward one is."""
    from types import SimpleNamespace

    from uge_mpc_ros.input_gate import GateConfig, InputGate
    from uge_mpc_ros.odometry import TrackConfig

    gate = InputGate(GateConfig(TrackConfig(), 0.5, 0.1), [], lambda: None)
    inc = -2 * math.pi / 360
    ok = SimpleNamespace(ranges=np.arange(360.0), angle_min=math.pi, angle_increment=inc,
                         angle_max=math.pi + 359 * inc, range_min=0.1, range_max=12.0)
    scan = cv.scan_of_msg(ok)
    assert scan.angle_increment == pytest.approx(-inc) and scan.angle_min == pytest.approx(math.pi + 359 * inc)
    assert scan.ranges[0] == 359.0 and scan.ranges[-1] == 0.0  # the most clockwise beam first now
    assert gate.scan_problem(0, scan, 0) is None
    bad = SimpleNamespace(**{**vars(ok), "angle_max": math.pi + 179 * inc})  # a span of 180 beams
    assert "ranges but the angles give 180 beams" in gate.scan_problem(0, cv.scan_of_msg(bad), 0)


# -- a sweep at speed ------------------------------------------------------------------------------
def _worst_post_error(costmap) -> float:
    """Largest distance (m) from an occupied cell to the post's surface (the post is all there is)."""
    rows, cols = np.nonzero(costmap.occupied)
    res = costmap.resolution
    x, y = costmap.origin[0] + (cols + 0.5) * res, costmap.origin[1] + (rows + 0.5) * res
    assert x.size > 0
    return float(np.abs(np.hypot(x - POST[0], y - POST[1]) - POST[2]).max())


def test_a_log_at_speed_maps_the_post_where_it_stands_only_deskewed(tmp_path):
    """A real LiDAR's beams are time_increment apart: at 4 m/s the post was mapped up to 0.4 m
    behind where it stands (every cell from the pose of the first beam); each part of the sweep
    from the pose of its own time, within the map's cells."""
    bag = _bag(tmp_path, fmt="mcap", speed=4.0, duration=1.0, goal=(12.0, 6.0))
    fixed = replay_bag(bag)
    skewed = replay_bag(bag, overrides={"scan_deskew": False})
    assert _worst_post_error(fixed.costmap) <= 0.08, _worst_post_error(fixed.costmap)
    assert _worst_post_error(skewed.costmap) >= 0.15, _worst_post_error(skewed.costmap)
    _sound(fixed)
