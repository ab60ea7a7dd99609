#!/usr/bin/env python3
"""Median time of one scan's update of the local map on mpc_1: the compiled ray clearing
(kernels.mark_rays) against the numpy reference (RollingCostmap._cleared_numpy), alternating in
one process, and whether both give the same map.

    .venv/bin/python tools/bench_map_clearing.py [--repeats 60]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from uge_mpc_ros.lidar import LidarConfig, simulate_scan
from uge_mpc_ros.local_map import RollingCostmap
from uge_mpc_ros.world import World, resolve_world_path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=60)
    repeats = parser.parse_args().repeats
    world, lidar = World.load(resolve_world_path("mpc_1")), LidarConfig()
    poses = [np.array(p) for p in ((2.0, 2.0, 1.5), (5.0, 6.0, 0.7), (9.0, 9.5, 0.8))]
    scans = [simulate_scan(world, pose, lidar, None) for pose in poses]
    grids = {"compiled": RollingCostmap(), "numpy": RollingCostmap()}
    grids["numpy"]._cleared = grids["numpy"]._cleared_numpy  # the reference path on this instance
    times: dict[str, list[float]] = {name: [] for name in grids}
    for i in range(repeats):
        for name, grid in grids.items():
            pose, scan = poses[i % len(poses)], scans[i % len(poses)]
            start = time.perf_counter()
            grid.update(pose, scan, lidar.angle_min, lidar.angle_increment, lidar.range_min, lidar.range_max,
                        lidar.mount)
            times[name].append(time.perf_counter() - start)
    same = np.array_equal(grids["compiled"].log_odds, grids["numpy"].log_odds)
    print(", ".join(f"{name} {1e3 * float(np.median(t)):.2f} ms" for name, t in times.items())
          + f" per scan update ({lidar.num_beams} beams, {repeats} scans each); same map: {same}")


if __name__ == "__main__":
    main()
