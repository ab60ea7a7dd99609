"""``uge-mpc trajopt``: optimise one goal of a world from the straight warm start."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from ..controllers import METHODS, make_controller
from . import _threads
from ..cost import CostConfig
from ..costmap import Costmap
from ..trajopt import TO_SETTINGS, TO_VEHICLE, optimise_to_goal
from ..world import World, resolve_world_path


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--world", default="to_open", help="world file or shipped world name (default to_open)")
    p.add_argument("--goal", type=float, nargs=2, default=(-6.0, 0.0), metavar=("X", "Y"),
                   help="goal position (default -6 0: behind the robot)")
    p.add_argument("--method", choices=METHODS, default="uge")
    p.add_argument("--budget", type=int, default=512, help="rollouts per iteration (default 512)")
    p.add_argument("--max-iters", type=int, default=100)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", type=Path, default=Path("out/trajopt.png"), help="PNG to draw")
    _threads.add_argument(p)


def run(args: argparse.Namespace) -> int:
    _threads.apply(args)
    world = World.load(resolve_world_path(args.world))
    vehicle = TO_VEHICLE
    goal = np.asarray(args.goal, float)
    problem = world.goal_problem(goal) or world.start_problem(vehicle)
    if problem:  # before: optimised anyway, "did not reach" after every iteration
        goals = ", ".join(f"({g[0]:g}, {g[1]:g})" for g in world.goals)
        raise ValueError(f"{problem} (the world's goals: {goals}; --goal X Y)")
    costmap = Costmap.from_world(world, vehicle)
    controller = make_controller(args.method, vehicle, CostConfig(lambda_obs=50.0),
                                 sample_budget=args.budget, seed=args.seed, **TO_SETTINGS)
    result = optimise_to_goal(controller, costmap, world.start, goal, args.max_iters, keep_history=True)
    verdict = "reached" if result.success else "did not reach"
    print(f"{args.method} {verdict} goal ({goal[0]:g}, {goal[1]:g}) in {world.name}: "
          f"{result.iterations} iterations, {result.wall_s:.2f} s, "
          f"at most {result.rollouts_max} of {args.budget} rollouts per iteration, final cost {result.plan.cost:.1f}")
    draw(world, goal, result, args.method, args.out)
    print(f"figure: {args.out}")
    return 0 if result.success else 1


def draw(world: World, goal: np.ndarray, result, method: str, out: Path) -> None:
    import matplotlib.pyplot as plt

    from ..bench.plots import METHOD_COLOURS, draw_trajectories, draw_world, save

    fig, ax = plt.subplots(figsize=(8, 6))
    draw_world(ax, world, goals=False)
    ax.add_patch(plt.Circle(goal, 0.25, color="tab:red", alpha=0.6))
    draw_trajectories(ax, result.history, "0.6", alpha=0.25)
    if result.plan.candidates is not None:
        draw_trajectories(ax, result.plan.candidates, "tab:cyan", alpha=0.5)
    states = result.plan.states
    ax.plot(states[:, 0], states[:, 1], color=METHOD_COLOURS.get(method, "k"), linewidth=2.5,
            label=f"{method}: {'success' if result.success else 'failure'} after {result.iterations} it.")
    ax.legend(loc="upper right")
    ax.set_title(f"Trajectory optimisation in {world.name} (grey: nominal per iteration)")
    save(fig, out)
