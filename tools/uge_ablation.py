#!/usr/bin/env python3
"""UGE-TO ablation: process noise Q and the separation stage itself, on the goals behind the robot.

Trajectory optimisation from the straight warm start (10 seeds per goal, 100 iterations,
lambda_obs = 50), goals (-6, 0), (-6, 4), (-6, -4). Prints success counts and mean iterations.
Usage: .venv/bin/python tools/uge_ablation.py [--budget 512] [--worlds to_open,to_cluttered]
       [--seeds 10] [--goals '-6,0;-6,4;-6,-4']
"""

from __future__ import annotations

import argparse

import numpy as np

from uge_mpc_ros.controllers import make_controller
from uge_mpc_ros.cost import CostConfig
from uge_mpc_ros.costmap import Costmap
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.trajopt import optimise_to_goal
from uge_mpc_ros.world import World, resolve_world_path

VARIANTS = {
    "Q = (0.01, 0.01, 0.0005)": {"process_noise": (0.01, 0.01, 0.0005)},
    "Q = (0.05, 0.05, 0.002)": {"process_noise": (0.05, 0.05, 0.002)},
    "Q = (0.2, 0.2, 0.01) (default)": {},
    "Q = (0.5, 0.5, 0.02)": {"process_noise": (0.5, 0.5, 0.02)},
    "no separation": {"separation": False},
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--budget", type=int, default=512)
    parser.add_argument("--worlds", default="to_open,to_cluttered")
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--goals", default="-6,0;-6,4;-6,-4", help="x,y pairs separated by ';'")
    args = parser.parse_args()
    goals = [tuple(float(v) for v in pair.split(",")) for pair in args.goals.split(";")]
    vehicle = VehicleConfig()
    print(f"| world | variant | success | mean iterations (successes) |\n|---|---|---|---|")
    for world_name in args.worlds.split(","):
        world = World.load(resolve_world_path(world_name))
        costmap = Costmap.from_world(world, vehicle)
        for label, settings in VARIANTS.items():
            its = []
            for goal in goals:
                for seed in range(args.seeds):
                    controller = make_controller("uge", vehicle, CostConfig(lambda_obs=50.0),
                                                 sample_budget=args.budget, seed=seed, **settings)
                    result = optimise_to_goal(controller, costmap, world.start, np.array(goal), 100)
                    its.append(result.iterations if result.success else None)
            done = [i for i in its if i is not None]
            mean = f"{np.mean(done):.1f}" if done else "-"
            print(f"| {world_name} | {label} | {len(done)}/{len(its)} | {mean} |", flush=True)


if __name__ == "__main__":
    main()
