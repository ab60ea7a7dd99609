"""A vehicle team's own logs (sllidar_ros2 scans, micro-ROS odometry, robot_state_publisher TF)
through ``uge-mpc replay``: the cases the other foreign-log tests do not write. Each bag is
written here in tmp_path (foreign_bags.py), small and deterministic; each case gives a correct
replay (the map in the odometry frame, REP 105) or one error line and exit 2."""

from __future__ import annotations

import math
import shutil

import numpy as np
from foreign_bags import POST, Spec, bag_path, cell_occupied, pose_at, write_bag

from uge_mpc_ros.cli import main as cli_main
from uge_mpc_ros.ros.replay import load_bag, replay_bag


def _bag(tmp_path, name="log", **kw):
    spec = Spec(**kw)
    return write_bag(bag_path(tmp_path, spec, name), spec)


def _cli(capsys, *argv) -> tuple[int, str, str]:
    code = cli_main(["replay", *map(str, argv)])
    out = capsys.readouterr()
    return code, out.out, out.err


def _one_error_line(code: int, err: str, *words: str) -> None:
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("uge-mpc replay: error:"), err
    for w in words:
        assert w in lines[0], (w, lines[0])


# -- damaged files --------------------------------------------------------------------------------
def test_a_sqlite3_bag_cut_short_anywhere_near_its_end_is_one_error_line_or_a_replay(tmp_path, capsys):
    """A .db3 whose last pages are missing (recorder killed, copy cut short): the corruption is
    found while the messages are read (apsw.CorruptError from rosbags' sqlite3 storage), which
    must end as one error line like any other unreadable bag, not a traceback."""
    good = _bag(tmp_path, "good", fmt="sqlite3", duration=1.0)
    data = next(good.glob("*.db3")).read_bytes()
    for kib in (1, 2, 3, 4, 6):
        bag = tmp_path / f"cut{kib}"
        shutil.copytree(good, bag)
        db = next(bag.glob("*.db3"))
        db.write_bytes(data[: len(data) - kib * 1024])
        code, out, err = _cli(capsys, bag, "--out", tmp_path / f"out{kib}")
        if code == 0:  # the cut removed only unused pages
            assert "driving" in out, out
        else:
            _one_error_line(code, err, str(bag), "cannot be read")


# -- TF -------------------------------------------------------------------------------------------
def test_a_namespaced_robots_tf_gives_the_mount_of_a_backwards_lidar(tmp_path):
    """A namespaced robot records /robot1/scan, /robot1/odom, /robot1/tf and /robot1/tf_static.
    The LiDAR faces backwards (yaw pi in TF): the post ahead-left of the truck must be mapped
    where it stands in the odometry frame, not mirrored behind the truck by the forward-facing
    lidar_* parameters (as when the bag's TF was ignored)."""
    bag = _bag(tmp_path, fmt="mcap", scan_topic="/robot1/scan", odom_topic="/robot1/odom", tf_prefix="/robot1",
               mount=(0.3, 0.1, math.pi, False))
    data = load_bag(bag)
    assert abs(abs(data.scans[0][1].mount.yaw) - math.pi) < 1e-9
    assert any("/robot1/tf_static" in n for n in data.notes), data.notes
    result = replay_bag(bag)
    assert cell_occupied(result.costmap, POST[0] - POST[2], POST[1])  # the face the truck sees
    x, y, th = result.poses[-1]
    behind = (x - (POST[0] - x) , y - (POST[1] - y))  # the post mirrored through the truck
    assert not cell_occupied(result.costmap, *behind, radius=0.3)


def test_the_namespaced_tf_is_the_odometry_without_an_odometry_topic(tmp_path):
    bag = _bag(tmp_path, fmt="sqlite3", scan_topic="/robot1/scan", odom_topic=None, odom_on_tf=True,
               tf_prefix="/robot1", duration=1.5)
    data = load_bag(bag)
    assert data.odom_source == "/tf odom -> base_link" and len(data.odom) == 31
    assert np.allclose(data.odom[-1][1], pose_at(Spec(duration=1.5), 1.5))


# -- stamps ---------------------------------------------------------------------------------------
def test_messages_with_an_unset_stamp_are_skipped_not_a_restarted_log(tmp_path):
    """A driver publishes a few messages with header stamp 0 (its clock not yet set: a micro-ROS
    board before its time sync). The node cannot use them (odometry older than the previous one
    is refused as out of order, a scan stamped 0 is stale); replay skips them with a note instead
    of refusing the whole log as "restarted or looped", and replays the rest as the clean log."""
    clean = load_bag(_bag(tmp_path, "clean", fmt="mcap", duration=2.0))
    bag = _bag(tmp_path, "unset", fmt="mcap", duration=2.0, unset_odom_stamps=(0, 17, 18), unset_scan_stamps=(9,))
    data = load_bag(bag)
    keep = [o for k, o in enumerate(clean.odom) if k not in (0, 17, 18)]
    assert [t for t, _ in data.odom] == [t for t, _ in keep]
    assert np.array_equal([p for _, p in data.odom], [p for _, p in keep])
    assert [t for t, _ in data.scans] == [t for k, (t, _) in enumerate(clean.scans) if k != 9]
    assert any("3 message(s) on /odom" in n and "stamp 0" in n for n in data.notes), data.notes
    assert any("1 message(s) on /scan" in n and "stamp 0" in n for n in data.notes), data.notes
    result = replay_bag(bag)
    assert np.isfinite([c.command for c in result.cycles]).all()
    assert result.cycles[0].stamp_ns == keep[0][0]  # the grid starts at the first real stamp, not at 0
    assert any(c.status == "driving" for c in result.cycles)
    assert cell_occupied(result.costmap, POST[0] - POST[2], POST[1])


def test_odometry_from_tf_with_an_unset_stamp_is_skipped(tmp_path):
    bag = _bag(tmp_path, fmt="mcap", odom_topic=None, odom_on_tf=True, duration=1.5, unset_odom_stamps=(10,))
    data = load_bag(bag)
    assert len(data.odom) == 30 and all(t > 0 for t, _ in data.odom)
    assert any("/tf" in n and "stamp 0" in n for n in data.notes), data.notes


def test_odometry_from_tf_refused_by_tf_adds_no_sample(tmp_path):
    """Transform 10 of odom -> base_link on /tf has a zero quaternion: TF refuses it (a note says
    so), and it is no odometry sample either. Before the fix the tree's previous transform was
    added again with the refused one's stamp: a stale pose stamped as new."""
    good = load_bag(_bag(tmp_path, "good", fmt="mcap", odom_topic=None, odom_on_tf=True, duration=1.5))
    data = load_bag(_bag(tmp_path, "bad", fmt="mcap", odom_topic=None, odom_on_tf=True, duration=1.5,
                         invalid_odom_tf=(10,)))
    assert len(good.odom) == 31 and len(data.odom) == 30
    refused_stamp = good.odom[10][0]
    assert refused_stamp not in {t for t, _ in data.odom}
    kept = dict(data.odom)
    for t, pose in good.odom:
        if t != refused_stamp:
            np.testing.assert_allclose(kept[t], pose, atol=1e-9)  # every other sample as without the fault
    assert any("TF odom -> base_link refused" in n for n in data.notes), data.notes


def test_scans_on_a_clock_behind_the_odometry_are_named_stale_in_the_error(tmp_path, capsys):
    """The LiDAR's computer stamps 5 s behind the odometry's (clocks not synchronised): every
    scan is stale when its cycle comes. The one error line names that (the refusal of nearly
    every scan, whatever its age), not the flood cap that dropped the scans queued before the
    first odometry once."""
    bag = _bag(tmp_path, fmt="mcap", scan_clock_offset=-5.0)
    code, _, err = _cli(capsys, bag, "--out", tmp_path / "out")
    _one_error_line(code, err, "no scan on /scan could be used", "s old (stale_timeout 0.5 s)")
    assert "skipped: more than" not in err


def test_a_folder_without_metadata_yaml_names_it_and_its_data_file_replays(tmp_path, capsys):
    """Only the .mcap was copied off the vehicle (into a folder of its own): the error names the
    missing metadata.yaml and the data file, which replays as it is."""
    good = _bag(tmp_path, "good", fmt="mcap", duration=1.0)
    folder = tmp_path / "copied"
    folder.mkdir()
    data = next(good.glob("*.mcap"))
    shutil.copy(data, folder / data.name)
    code, _, err = _cli(capsys, folder, "--out", tmp_path / "out")
    _one_error_line(code, err, str(folder), "metadata.yaml", str(folder / data.name))
    code, out, _ = _cli(capsys, folder / data.name, "--out", tmp_path / "out")
    assert code == 0 and "driving" in out


# -- parameters -----------------------------------------------------------------------------------
def test_a_foreign_log_replayed_with_the_collision_monitor_off_says_so(tmp_path, capsys):
    """A log without the node's ~/config is replayed with the parameter defaults, where
    safety_time is 0: the collision monitor is off. The node warns of that at startup
    (params.safety_notes); replay must not leave it unsaid, and --set turns it on."""
    bag = _bag(tmp_path, fmt="mcap", duration=1.0)
    code, out, _ = _cli(capsys, bag, "--out", tmp_path / "out")
    assert code == 0 and "note: parameters: collision monitor is OFF (safety_time 0)" in out, out
    code, out, _ = _cli(capsys, bag, "--out", tmp_path / "out", "--set", "safety_time:=0.3")
    assert code == 0 and "collision monitor is OFF" not in out, out


def test_a_foreign_log_replays_with_the_vehicles_params_file(tmp_path, capsys):
    """``--params FILE``: the log replays with what the node takes from the vehicle's params file
    (its collision monitor on: no monitor-off note), --set on top; a file that is not a params
    file, or --params with --dds, is one error line and exit 2."""
    from pathlib import Path

    vehicle_file = Path(__file__).resolve().parents[2] / "config/uge_mpc.yaml"
    bag = _bag(tmp_path, fmt="mcap", duration=1.0)
    code, out, _ = _cli(capsys, bag, "--out", tmp_path / "out", "--params", vehicle_file)
    assert code == 0 and "collision monitor is OFF" not in out, out
    code, out, _ = _cli(capsys, bag, "--out", tmp_path / "out", "--params", vehicle_file, "--set", "safety_time:=0.0")
    assert code == 0 and "note: parameters: collision monitor is OFF (safety_time 0)" in out, out
    not_params = tmp_path / "not_params.yaml"
    not_params.write_text("safety_time: 0.3\n")
    code, _, err = _cli(capsys, bag, "--out", tmp_path / "out", "--params", not_params)
    _one_error_line(code, err, "not_params.yaml", "ros__parameters")
    code, _, err = _cli(capsys, bag, "--dds", "--params", vehicle_file)
    _one_error_line(code, err, "--params", "--dds")
