#!/usr/bin/env python3
"""Where one control step spends its time: cProfile over `uge-mpc latency`'s scenes, the
functions' own time grouped into kernels (parallel over samples), serial numpy and the rest.

    .venv/bin/python tools/profile_step.py --method uge --budgets 512,2048 --threads 1,2

Prints a markdown table: per budget and thread count the median step (ms of CPU time by default,
or of the wall clock with --timer wall; with the profiler's overhead) and each group's share of
the profiled time. Run it on another checkout with
PYTHONPATH=that/checkout to profile that code with the same groups.
"""

from __future__ import annotations

import argparse
import cProfile
import os
import pstats
import re
import time

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):  # as `uge-mpc latency`
    os.environ[_var] = "1"

import numpy as np  # noqa: E402

# (group, regex on "file:function"), first match wins; what matches none is "Python and numpy glue".
GROUPS = (
    ("pairwise Bhattacharyya kernel", r"kernels\.py:_pairs_(serial|parallel)"),
    ("projection+rollout+covariance kernels", r"kernels\.py:_(pipeline|rollout|covariance|project)_(serial|parallel)"),
    ("footprint kernel", r"kernels\.py:_footprint_(serial|parallel)"),
    ("noise draw (numpy ziggurat)", r"base\.py:(noise|white_noise)$|noise_ahead\.py:take"),
    ("waiting for the noise helper thread",
     r"threading\.py:wait$|_base\.py:result$|:<method 'acquire' of '_thread\.lock"),
    ("cost terms and rules (numpy)", r"cost\.py:|costmap\.py:footprint_cost$"),
    ("log det, selection, softmax (numpy)", r"gaussian\.py:|uge\.py:(overlap_score|select|euclidean_score)$|"
                                            r"base\.py:(softmax_weights|mppi_update)$|numeric\.py:tensordot"),
)
PARALLEL = {"pairwise Bhattacharyya kernel", "projection+rollout+covariance kernels", "footprint kernel"}


def group_of(filename: str, function: str) -> str:
    key = f"{os.path.basename(filename)}:{function}"
    for name, pattern in GROUPS:
        if re.search(pattern, key):
            return name
    return "Python and numpy glue"


def profile(method: str, budget: int, threads: int, steps: int, timer: str = "cpu",
            profiled: bool = True) -> tuple[float, dict[str, float]]:
    from uge_mpc_ros import kernels
    from uge_mpc_ros.bench.latency import scene
    from uge_mpc_ros.bench.settings import method_settings
    from uge_mpc_ros.controllers import make_controller
    from uge_mpc_ros.cost import CostConfig
    from uge_mpc_ros.dynamics import VehicleConfig

    kernels.set_threads(threads)
    world, scenes = scene("mpc_1")
    goal = world.goals[0]
    controller = make_controller(method, VehicleConfig(), CostConfig(),
                                 **{**method_settings(method, budget, 0), "horizon": 80})
    # "cpu": the process's CPU time (all its threads), robust to other load on the machine but
    # with 2 threads a share of the work, not of the latency; "wall": the clock.
    clock = time.process_time if timer == "cpu" else time.perf_counter
    profiler = cProfile.Profile(clock)
    times = []
    for pose, costmap in scenes:
        controller.reset()
        for _ in range(5):  # warm start (and compile) outside the profile
            controller.step(pose, costmap, goal)
        for _ in range(steps):
            start = clock()
            if profiled:
                profiler.enable()
            controller.step(pose, costmap, goal)
            if profiled:
                profiler.disable()
            times.append(clock() - start)
    if not profiled:
        return float(np.median(times)) * 1e3, {}
    shares: dict[str, float] = {}
    for (filename, _, function), (_, _, own, _, _) in pstats.Stats(profiler).stats.items():
        shares[group_of(filename, function)] = shares.get(group_of(filename, function), 0.0) + own
    total = sum(shares.values())
    return float(np.median(times)) * 1e3, {k: v / total for k, v in shares.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--method", default="uge")
    parser.add_argument("--budgets", default="512,2048")
    parser.add_argument("--threads", default="1,2")
    parser.add_argument("--steps", type=int, default=10, help="profiled steps per scene (4 scenes)")
    parser.add_argument("--timer", choices=("cpu", "wall"), default="cpu",
                        help="cpu: the process's CPU time (robust to load; default), wall: the clock")
    parser.add_argument("--plain", action="store_true",
                        help="no profiler: print the median step time per budget and thread count only")
    args = parser.parse_args()
    columns = [(int(b), int(t)) for b in args.budgets.split(",") for t in args.threads.split(",")]
    if args.plain:
        for col in columns:
            print(f"{args.method} budget {col[0]} threads {col[1]}: median step "
                  f"{profile(args.method, *col, args.steps, args.timer, profiled=False)[0]:.2f} ms ({args.timer})")
        print(f"load average at the end: {os.getloadavg()[0]:.1f} (1 min)")
        return
    results = {col: profile(args.method, *col, args.steps, args.timer) for col in columns}
    names = [name for name, _ in GROUPS] + ["Python and numpy glue"]
    print("| share of the step | " + " | ".join(f"{b}, {t} thr" for b, t in columns) + " |")
    print("|---|" + "---|" * len(columns))
    print(f"| median step (ms {args.timer}, profiled) | " + " | ".join(f"{results[c][0]:.2f}" for c in columns) + " |")
    for name in names:
        mark = " (prange)" if name in PARALLEL else ""
        print(f"| {name}{mark} | " + " | ".join(f"{100 * results[c][1].get(name, 0.0):.1f} %" for c in columns) + " |")
    parallel = {c: sum(v for k, v in results[c][1].items() if k in PARALLEL) for c in columns}
    print("| **parallel kernels together** | " + " | ".join(f"**{100 * parallel[c]:.1f} %**" for c in columns) + " |")
    print("| Amdahl bound on 2 threads (1 / (s + p/2)) | " + " | ".join(
        f"x{1 / ((1 - parallel[c]) + parallel[c] / 2):.2f}" if c[1] == 1 else "" for c in columns) + " |")
    print(f"\nload average at the end: {os.getloadavg()[0]:.1f} (1 min)")


if __name__ == "__main__":
    main()
