"""A vehicle team's own logs (sllidar_ros2 scans, micro-ROS odometry, robot_state_publisher TF)
through ``uge-mpc replay``: the cases the other foreign-log tests do not write. Each bag is
written here in tmp_path (foreign_bags.py), small and deterministic; each case gives a correct
replay (the map in the odometry frame, REP 105) or one error line and exit 2."""

from __future__ import annotations

import math
import shutil

import numpy as np
from foreign_bags import POST, Spec, bag_path, cell_occupied, write_bag

from uge_mpc_ros.cli import main as cli_main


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
