"""Where each recovery of a ROS-free demo-timing run begins: the distance to the goal then.

    PYTHONPATH=. .venv/bin/python tools/first_recovery_distance.py gen_mpc_2000/9 gen_mpc_2002/3 \
        [--worlds config/worlds/generated/mpc_train] [--set NAME=VALUE ...]

Each argument is WORLD/SEED (the controller seed, as `tools/demo_runs.py --ros-free` runs it:
the vehicle params file, the demo's 50 ms / 30 ms delays, LiDAR seed 0). Tells a truck that
stops beside the goal (a recovery begun within a metre of it) from one stuck at a gap on the way.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import yaml

from uge_mpc_ros.navigator import RECOVERING, Navigator
from uge_mpc_ros.params_file import load_node_params
from uge_mpc_ros.ros.params import settings_from_values
from uge_mpc_ros.sim.closed_loop import SimConfig, simulate
from uge_mpc_ros.world import World

ROOT = Path(__file__).resolve().parents[1]


def recovery_distances(world: World, values: dict, seed: int) -> tuple[str, float, list[float]]:
    settings = settings_from_values({**values, "seed": seed})
    result = simulate(world, Navigator(settings), seed=0,
                      config=SimConfig(time_limit=60.0, safety_time=settings.navigator.safety_time,
                                       cycle_delay=0.05, command_delay=0.03))
    goal = np.asarray(world.goals[0], float)
    steps_per_cycle = len(result.states) / max(1, len(result.statuses))
    starts = [i for i, s in enumerate(result.statuses)
              if s == RECOVERING and (i == 0 or result.statuses[i - 1] != RECOVERING)]
    where = [result.states[min(len(result.states) - 1, int(i * steps_per_cycle))][:2] for i in starts]
    return result.reason, result.sim_time_s, [round(float(np.hypot(*(p - goal))), 2) for p in where]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", metavar="WORLD/SEED")
    ap.add_argument("--worlds", type=Path, default=ROOT / "config/worlds/generated/mpc_train")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    args = ap.parse_args(argv)
    values = load_node_params(ROOT / "config/uge_mpc.yaml")
    for item in args.set:
        name, _, text = item.partition("=")
        values[name] = yaml.safe_load(text)
    for run in args.runs:
        name, _, seed = run.partition("/")
        world = World.load(args.worlds / f"{name}.yaml")
        reason, sim_s, distances = recovery_distances(world, values, int(seed))
        print(f"{run}: {reason} at {sim_s:.2f} s; recoveries begin at goal distance (m) {distances}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
