#!/usr/bin/env python3
"""Record the small bags in bags/ that the replay tests use: closed loops of the fake-LiDAR and
controller nodes over DDS (shared memory only), one per entry below. Each run replaces its bag.

    .venv/bin/python tools/record_bags.py            # all
    .venv/bin/python tools/record_bags.py mpc_4_uge  # one

Writes bags/README.md with what each bag holds. Takes about two minutes.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from uge_mpc_ros.ros.bag import bag_topics  # noqa: E402
from uge_mpc_ros.ros.closed_loop import ClosedLoopConfig, run_closed_loop  # noqa: E402

BAGS = {  # name: (world, storage, time limit s, controller overrides, fake LiDAR overrides, what)
    "mpc_4_uge": ("mpc_4", "mcap", 75.0, {}, {}, "UGE-MPC to the goal of mpc_4 (mcap)"),
    "mpc_3_uge_noisy_sqlite3": ("mpc_3", "sqlite3", 30.0, {},
                                {"lidar.noise_std": 0.02, "lidar.dropout_prob": 0.02, "seed": 3},
                                "the first 30 s of UGE-MPC in mpc_3 with 2 cm range noise and 2 % dropouts (sqlite3)"),
    # 15 s since issue 11 (the collision monitor's longer look-ahead: 0.26 m short of the goal at
    # 10 s, so the bag ended on a shutdown zero at 2 m/s); the name keeps the first limit.
    "mpc_1_mppi_10s": ("mpc_1", "mcap", 15.0, {"method": "mppi"}, {},
                       "MPPI in mpc_1, at most 15 s"),
}


def record(name: str) -> str:
    world, storage, limit, ctrl, lidar, what = BAGS[name]
    bag = ROOT / "bags" / name
    if bag.exists():
        shutil.rmtree(bag)
    cfg = ClosedLoopConfig(world=world, controller_params=ctrl, lidar_params=lidar, time_limit=limit, bag=bag,
                           storage=storage, log_dir=Path("/tmp/uge_mpc_record_bags") / name)
    result = run_closed_loop(cfg)
    size = sum(f.stat().st_size for f in bag.iterdir()) / 1e6
    arrival = result.status.get("time_since_motion_s")
    t = result.timing()
    line = (f"| `{name}` | {what} | {result.outcome}" + (f" in {arrival:.1f} s" if result.outcome == "arrived" else "")
            + f" | {t['cycles']} | {size:.2f} MB |")
    print(line, "exit codes", result.exit_codes, flush=True)
    if not result.clean_exit:
        raise SystemExit(f"{name}: a node did not exit cleanly: {result.exit_codes}")
    counts = bag_topics(bag)
    assert counts["/diagnostics"][1] > 0 and counts["/scan"][1] > 0, counts
    return line


def main(argv: list[str]) -> int:
    names = argv or list(BAGS)
    unknown = [n for n in names if n not in BAGS]
    if unknown:
        raise SystemExit(f"unknown bag(s) {unknown}; known: {list(BAGS)}")
    lines = [record(n) for n in names]
    if not argv:  # the full set: rewrite the index
        (ROOT / "bags" / "README.md").write_text(
            "# Recorded runs\n\nClosed loops of `fake_lidar_node` + `uge_mpc_node` over DDS, recorded with the "
            "rosbags library by `tools/record_bags.py` (which rewrites this file). Topics: /scan, /odom, "
            "/cmd_vel, /drive, /diagnostics, /goal_pose, /uge_mpc_node/config, /fake_lidar_node/status. "
            "Replay one with `uge-mpc replay bags/<name>`; `test/ros/test_replay.py` checks that the "
            "offline replay reproduces the recorded commands.\n\n"
            "| bag | run | outcome | controller cycles | size |\n|---|---|---|---|---|\n" + "\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
