"""The last cycles of a demo bag before its first recovery: where the plan thought it would pass the goal.

    PYTHONPATH=. .venv/bin/python tools/goal_approach_trace.py docs/results/demo_runs/s16_loop_seed42_bag \
        [--cycles 30] [--set NAME=VALUE ...]

Replays the bag as `uge-mpc replay` does (the recorded inputs and parameters; with no --set the
commands are the recorded ones, bit for bit) and prints per cycle: status, distance to the goal,
the published command, the goal in the truck's frame (ahead, left), and the plan's closest
approach to the goal (distance and step) with its reached flag. A plan that reached the disk one
cycle and cannot the next shows how far execution left the plan (docs/algorithms-notes.md, "The
goal disk in the plan"). Without a recovery, the last cycles.
"""

from __future__ import annotations

import argparse

import numpy as np
import yaml

from uge_mpc_ros.navigator import RECOVERING, Navigator
from uge_mpc_ros.ros import replay


def trace(bag: str, overrides: dict | None, count: int) -> list[str]:
    captured: list[tuple[object, np.ndarray | None]] = []
    original = Navigator.cycle

    def recording(self: Navigator, now_ns: int):
        cycle = original(self, now_ns)
        captured.append((cycle, None if self.goal is None else self.goal.copy()))
        return cycle

    Navigator.cycle = recording
    try:
        result = replay.replay_bag(bag, overrides=overrides)
    finally:
        Navigator.cycle = original
    same = sum(1 for c in result.cycles if c.recorded is not None and np.allclose(c.command, c.recorded))
    first = next((i for i, (c, _) in enumerate(captured) if c.status == RECOVERING), len(captured))
    lines = [f"{len(result.cycles)} cycles, {same} with the recorded command; first recovery at cycle "
             f"{first if first < len(captured) else 'none'}"]
    for i in range(max(0, first - count), min(len(captured), first + 2)):
        cycle, goal = captured[i]
        line = (f"{i:4d} {cycle.status:11s} d={cycle.goal_distance:.3f} "
                f"cmd=({cycle.command[0]:.2f}, {cycle.command[1]:+.2f})")
        if cycle.pose is not None and goal is not None:
            ahead = goal - cycle.pose[:2]
            c, s = np.cos(cycle.pose[2]), np.sin(cycle.pose[2])
            line += f" goal ahead {c * ahead[0] + s * ahead[1]:+.2f} left {-s * ahead[0] + c * ahead[1]:+.2f}"
        if cycle.plan is not None and goal is not None:
            d = np.hypot(cycle.plan.states[:, 0] - goal[0], cycle.plan.states[:, 1] - goal[1])
            line += (f" plan closest {d.min():.3f} at step {int(d.argmin())}, reached {bool(cycle.plan.reached)},"
                     f" planned v0 {cycle.plan.controls[0, 0]:.2f}")
        lines.append(line)
    return lines


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("bag")
    ap.add_argument("--cycles", type=int, default=30, help="cycles shown before the first recovery")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help="a parameter changed in replay")
    args = ap.parse_args(argv)
    overrides = {}
    for item in args.set:
        name, _, text = item.partition("=")
        overrides[name] = yaml.safe_load(text)
    for line in trace(args.bag, overrides or None, args.cycles):
        print(line)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
