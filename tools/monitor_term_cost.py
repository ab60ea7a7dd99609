"""What the collision monitor's term (``cost.lambda_monitor``) costs a control step.

One UGE-MPC (or any method's) controller built from the vehicle file as the navigator builds it
(its stopping rule included), timed on `uge-mpc latency`'s four LiDAR scenes of mpc_1 with the
term on and with the rule removed (the term then adds nothing); prints the medians.

    .venv/bin/python tools/monitor_term_cost.py [--params config/uge_mpc.yaml] [--steps 30]
"""

from __future__ import annotations

import argparse
import gc
import time

import numpy as np

from uge_mpc_ros.bench.latency import scene
from uge_mpc_ros.navigator import Navigator
from uge_mpc_ros.params_file import load_node_params
from uge_mpc_ros.ros.params import settings_from_values


def step_times(navigator: Navigator, scenes, goal, steps: int, with_rule: bool) -> np.ndarray:
    controller = navigator.controller
    rule = controller.stopping_rule
    controller.stopping_rule = rule if with_rule else None
    samples = []
    for pose, costmap in scenes:
        controller.reset()
        for _ in range(5):  # warm start and compile
            controller.step(pose, costmap, goal)
        gc.collect()
        for _ in range(steps):
            start = time.perf_counter()
            controller.step(pose, costmap, goal)
            samples.append(time.perf_counter() - start)
    controller.stopping_rule = rule
    return np.asarray(samples) * 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--params", default="config/uge_mpc.yaml")
    parser.add_argument("--steps", type=int, default=30, help="timed steps per scene and setting")
    args = parser.parse_args()
    settings = settings_from_values(load_node_params(args.params))
    world, scenes = scene("mpc_1")
    navigator = Navigator(settings)
    if navigator.controller.stopping_rule is None:
        raise SystemExit(f"{args.params}: the collision monitor is off (safety_time 0): no term to time")
    on = step_times(navigator, scenes, world.goals[0], args.steps, True)
    off = step_times(navigator, scenes, world.goals[0], args.steps, False)
    print(f"{settings.method} (lambda_monitor {settings.cost.lambda_monitor:g}, margin "
          f"{settings.cost.monitor_margin:g} m): term on {np.median(on):.2f} ms, off {np.median(off):.2f} ms "
          f"median of {on.size} steps each; the term costs {np.median(on) - np.median(off):+.2f} ms")


if __name__ == "__main__":
    main()
