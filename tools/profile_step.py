#!/usr/bin/env python3
"""Where one control step spends its time: cProfile over `uge-mpc latency`'s scenes, the
functions' own time grouped into kernels (parallel over samples), serial numpy and the rest.

    .venv/bin/python tools/profile_step.py --method uge --budgets 512,2048 --threads 1,2

Prints a markdown table: per budget and thread count the median step (ms of CPU time by default,
or of the wall clock with --timer wall; with the profiler's overhead) and each group's share of
the profiled time. Run it on another checkout with
PYTHONPATH=that/checkout to profile that code with the same groups.

    .venv/bin/python tools/profile_step.py --launches --budgets 512,2048 --threads 2
    .venv/bin/python tools/profile_step.py --fork-join
    .venv/bin/python tools/profile_step.py --alternate 3 --steps 4 --budgets 512,2048
    .venv/bin/python tools/profile_step.py --kernels --budgets 512,2048
    .venv/bin/python tools/profile_step.py --scaling 5 --budgets 512,2048

--kernels times the pairwise Bhattacharyya and the sample pipeline kernels alone (one thread,
process CPU time, median over repeats) on the very inputs a step hands them (captured from steps
on the latency scenes): per call and per pair-step / sample-step.

--scaling ROUNDS asks what a second thread can give at all: wall time of the same captured kernel
calls on 1 thread and on 2 (every call above the work threshold parallel, no adaptive choice),
alternating for ROUNDS rounds, beside a compute-bound reference kernel (no memory traffic, no
imbalance, one launch of ~0.1 s) that measures the machine's own 2-thread ceiling.

--launches counts, per step, the kernel calls above the work threshold and the parallel regions
actually launched (per kernel and estimated work); --fork-join times one launch of a trivial
prange kernel on 1 and 2 threads under this process's threading layer and OpenMP wait policy
(NUMBA_THREADING_LAYER, OMP_WAIT_POLICY, GOMP_SPINCOUNT), back to back and with Python work
between launches (as in a step).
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


def launches(method: str, budget: int, threads: int, steps: int) -> list[str]:
    """Kernel calls and parallel launches of one step (median over ``steps`` steps per scene)."""
    from collections import Counter

    from uge_mpc_ros import kernels
    from uge_mpc_ros.bench.latency import scene
    from uge_mpc_ros.bench.settings import method_settings
    from uge_mpc_ros.controllers import make_controller
    from uge_mpc_ros.cost import CostConfig
    from uge_mpc_ros.dynamics import VehicleConfig

    kernels.set_threads(threads)
    world, scenes = scene("mpc_1")
    controller = make_controller(method, VehicleConfig(), CostConfig(),
                                 **{**method_settings(method, budget, 0), "horizon": 80})
    seen: Counter = Counter()
    real = kernels._dispatch
    timing = False

    def counting(name, work, serial, parallel, *args):
        nonlocal timing
        ran = []
        wrap = lambda kernel, tag: (lambda *a: ran.append(tag) or kernel(*a))  # noqa: E731
        out = real(name, work, wrap(serial, "plain"), wrap(parallel, "parallel"), *args)
        if timing:
            seen[(name, round(work), ran[0])] += 1
        return out

    kernels._dispatch = counting
    try:
        timing = False
        for pose, costmap in scenes:
            controller.reset()
            timing = False
            for _ in range(5):
                controller.step(pose, costmap, world.goals[0])
            timing = True
            for _ in range(steps):
                controller.step(pose, costmap, world.goals[0])
    finally:
        kernels._dispatch = real
    steps *= len(scenes)
    lines = [f"{method} budget {budget} threads {threads} (adaptive {kernels.adaptive}), per step:"]
    total = sum(v for k, v in seen.items() if k[2] == "parallel") / steps
    calls = sum(seen.values()) / steps
    for (name, work, variant), n in sorted(seen.items()):
        lines.append(f"  {name:16s} ~{work:6d} us of work (1 thread)  {variant:8s} x{n / steps:.2f}")
    lines.append(f"  {calls:.1f} kernel calls, {total:.1f} parallel launches per step")
    return lines


def kernel_times(method: str, budget: int, steps: int, repeat: int = 15) -> list[str]:
    """CPU time of the pairwise and pipeline kernels alone, 1 thread, on a step's own inputs."""
    from uge_mpc_ros import kernels

    kernels.set_threads(1)
    captured, real, calls_per_step = _captured_calls(method, budget, steps)
    lines = [f"{method} budget {budget}, 1 thread, CPU time per call (median of {repeat}), summed over a step:"]
    for name, calls in captured.items():
        per_call, units = [], 0
        for args, kwargs in calls:
            real[name](*args, **kwargs)  # compiled and warm
            times = []
            for _ in range(repeat):
                start = time.process_time()
                real[name](*args, **kwargs)
                times.append(time.process_time() - start)
            per_call.append(float(np.median(times)))
            units += (args[0].shape[0] * args[0].shape[1] * args[3].shape[0] * args[0].shape[2] if name == "pairwise"
                      else args[12].shape[0] * args[12].shape[1])
        total = sum(per_call)
        unit = "pair-step" if name == "pairwise" else "sample-step"
        lines.append(f"  {name:9s} {calls_per_step[name]:.0f} calls/step, {1e3 * total / len(calls) * calls_per_step[name]:.3f} "
                     f"ms/step, {1e9 * total / units:.2f} ns per {unit}")
    return lines


def _captured_calls(method: str, budget: int, steps: int) -> tuple[dict, dict, dict]:
    """The pairwise and pipeline kernel calls of ``steps`` steps per latency scene (after three
    warm-up steps each), their real functions and the calls per step."""
    from uge_mpc_ros import kernels
    from uge_mpc_ros.bench.latency import scene
    from uge_mpc_ros.bench.settings import method_settings
    from uge_mpc_ros.controllers import make_controller
    from uge_mpc_ros.cost import CostConfig
    from uge_mpc_ros.dynamics import VehicleConfig

    world, scenes = scene("mpc_1")
    controller = make_controller(method, VehicleConfig(), CostConfig(),
                                 **{**method_settings(method, budget, 0), "horizon": 80})
    captured: dict[str, list[tuple]] = {"pairwise": [], "pipeline": []}
    real = {"pairwise": kernels.pairwise_log_bc, "pipeline": kernels.sample_pipeline}

    def capture(name):
        def wrapper(*args, **kwargs):
            captured[name].append((args, kwargs))
            return real[name](*args, **kwargs)
        return wrapper

    for pose, costmap in scenes:
        controller.reset()
        for _ in range(3):
            controller.step(pose, costmap, world.goals[0])
        kernels.pairwise_log_bc, kernels.sample_pipeline = capture("pairwise"), capture("pipeline")
        try:
            for _ in range(steps):
                controller.step(pose, costmap, world.goals[0])
        finally:
            kernels.pairwise_log_bc, kernels.sample_pipeline = real["pairwise"], real["pipeline"]
    per_step = {name: len(calls) / (steps * len(scenes)) for name, calls in captured.items()}
    return captured, real, per_step


def _reference_kernel():
    from numba import njit, prange

    @njit(parallel=True, nogil=True)
    def compute(x, reps):  # sin/exp per item, nothing shared: the best case for two threads
        out = np.empty(x.shape[0])
        for i in prange(x.shape[0]):
            total, v = 0.0, x[i]
            for r in range(reps):
                total += np.sin(v + r) * np.exp(-v * 1e-3)
            out[i] = total
        return out
    return compute


def scaling(method: str, budgets: list[int], rounds: int) -> list[str]:
    """Median wall time, 1 thread against 2, of the captured kernel calls and of a compute-bound
    reference kernel, alternating thread counts round by round in one process."""
    import numba

    from uge_mpc_ros import kernels

    kernels.set_adaptive(False)
    kernels.set_threads(1)
    compute, x = _reference_kernel(), np.random.default_rng(0).random(1024)
    compute(x, 10)
    cases = {}
    for budget in budgets:
        captured, real, per_step = _captured_calls(method, budget, 1)
        for name, calls in captured.items():
            cases[f"{name} kernel at {budget}"] = (real[name], calls, per_step[name])
    times: dict[tuple[str, int], list[float]] = {}
    for _ in range(rounds):
        for threads in (1, 2):
            kernels.set_threads(threads)
            numba.set_num_threads(threads)
            for label, (function, calls, per_step) in cases.items():
                for args, kwargs in calls[:2]:  # compiled and warm on this thread count
                    function(*args, **kwargs)
                start = time.perf_counter()
                for args, kwargs in calls:
                    function(*args, **kwargs)
                times.setdefault((label, threads), []).append(
                    (time.perf_counter() - start) / len(calls) * per_step)
            start = time.perf_counter()
            compute(x, 20000)
            times.setdefault(("reference (compute-bound)", threads), []).append(time.perf_counter() - start)
    kernels.set_threads(1)
    lines = [f"{method}, wall time, median of {rounds} alternating rounds (ms per step for the kernels; "
             "ms per call for the reference)",
             "| kernel | 1 thread | 2 threads | 1 / 2 threads |", "|---|---|---|---|"]
    for label in list(cases) + ["reference (compute-bound)"]:
        one, two = (1e3 * float(np.median(times[(label, t)])) for t in (1, 2))
        lines.append(f"| {label} | {one:.3f} | {two:.3f} | x{one / two:.2f} |")
    return lines


def alternate(method: str, budget: int, rounds: int, steps: int) -> list[str]:
    """Wall time of a step, in one process alternating round by round: 1 thread, 2 threads with
    every call above the work threshold in parallel ("fixed"), 2 threads adaptive, and 2 threads
    adaptive without the noise read-ahead: medians over rounds of the per-round medians, ms."""
    from uge_mpc_ros import kernels
    from uge_mpc_ros.bench.latency import scene
    from uge_mpc_ros.bench.settings import method_settings
    from uge_mpc_ros.controllers import make_controller, uge
    from uge_mpc_ros.cost import CostConfig
    from uge_mpc_ros.dynamics import VehicleConfig

    configs = {"1 thread": (1, True, True), "2 fixed": (2, False, True), "2 adaptive": (2, True, True),
               "2 adaptive, no read-ahead": (2, True, False)}
    world, scenes = scene("mpc_1")
    controller = make_controller(method, VehicleConfig(), CostConfig(),
                                 **{**method_settings(method, budget, 0), "horizon": 80})
    read_ahead_min, adaptive = uge.READ_AHEAD_MIN, kernels.adaptive
    medians: dict[str, list[float]] = {name: [] for name in configs}
    try:
        for _ in range(rounds + 1):  # the first round warms up (compiles) and is not counted
            for name, (threads, adapt, read_ahead) in configs.items():
                kernels.set_threads(threads)
                kernels.set_adaptive(adapt)
                uge.READ_AHEAD_MIN = read_ahead_min if read_ahead else 1 << 62
                times = []
                for pose, costmap in scenes:
                    controller.reset()
                    for _ in range(2):
                        controller.step(pose, costmap, world.goals[0])
                    for _ in range(steps):
                        start = time.perf_counter()
                        controller.step(pose, costmap, world.goals[0])
                        times.append(time.perf_counter() - start)
                medians[name].append(float(np.median(times)) * 1e3)
    finally:
        uge.READ_AHEAD_MIN = read_ahead_min
        kernels.set_adaptive(adaptive)
    one = float(np.median(medians["1 thread"][1:]))
    line = [f"{method} budget {budget}:"]
    for name, values in medians.items():
        m = float(np.median(values[1:]))
        line.append(f"{name} {m:.2f} ms (x{one / m:.2f})")
    return ["  ".join(line)]


def fork_join(repeat: int = 3000) -> list[str]:
    """Median wall time of one call of a trivial prange kernel (64 items), 1 and 2 threads."""
    import numba
    from numba import njit, prange

    from uge_mpc_ros import kernels  # noqa: F401  (its OpenMP defaults, as in a controller)

    @njit(parallel=True, nogil=True)
    def trivial(out):
        for i in prange(out.shape[0]):
            out[i] = i * 0.5

    out = np.empty(64)
    lines = [f"layer {os.environ.get('NUMBA_THREADING_LAYER', 'default')} "
             f"OMP_WAIT_POLICY={os.environ.get('OMP_WAIT_POLICY')} GOMP_SPINCOUNT={os.environ.get('GOMP_SPINCOUNT')}"]
    for gap_us in (0, 50, 300):
        row = []
        for threads in (1, 2):
            numba.set_num_threads(threads)
            trivial(out)
            times = []
            for _ in range(repeat):
                start = time.perf_counter()
                trivial(out)
                times.append(time.perf_counter() - start)
                until = time.perf_counter() + gap_us * 1e-6
                while time.perf_counter() < until:  # Python work between launches, as in a step
                    pass
            row.append(float(np.median(times)) * 1e6)
        lines.append(f"  {gap_us:3d} us between launches: 1 thread {row[0]:7.1f} us, 2 threads {row[1]:7.1f} us "
                     f"(layer in use: {numba.threading_layer()})")
    return lines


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
    parser.add_argument("--launches", action="store_true",
                        help="count the kernel calls and parallel launches per step instead of profiling")
    parser.add_argument("--fork-join", action="store_true", help="time one launch of a trivial prange kernel")
    parser.add_argument("--alternate", type=int, default=0, metavar="ROUNDS",
                        help="wall time per step, alternating 1 thread / 2 fixed / 2 adaptive / 2 adaptive "
                             "without read-ahead in one process for ROUNDS rounds (--steps per scene)")
    parser.add_argument("--kernels", action="store_true",
                        help="CPU time of the pairwise and pipeline kernels alone on a step's inputs (1 thread)")
    parser.add_argument("--scaling", type=int, default=0, metavar="ROUNDS",
                        help="wall time of the captured kernel calls and of a compute-bound reference "
                             "kernel on 1 and 2 threads, alternating for ROUNDS rounds")
    parser.add_argument("--fixed", action="store_true",
                        help="no adaptive choice: every call above the work threshold runs in parallel")
    args = parser.parse_args()
    from uge_mpc_ros import kernels

    kernels.set_adaptive(not args.fixed)
    if args.fork_join:
        print("\n".join(fork_join()))
        return
    if args.kernels:
        for b in args.budgets.split(","):
            print("\n".join(kernel_times(args.method, int(b), min(args.steps, 2))), flush=True)
        print(f"load average at the end: {os.getloadavg()[0]:.1f} (1 min)")
        return
    if args.scaling:
        print("\n".join(scaling(args.method, [int(b) for b in args.budgets.split(",")], args.scaling)))
        print(f"load average at the end: {os.getloadavg()[0]:.1f} (1 min)")
        return
    if args.alternate:
        for b in args.budgets.split(","):
            print("\n".join(alternate(args.method, int(b), args.alternate, args.steps)), flush=True)
        print(f"load average at the end: {os.getloadavg()[0]:.1f} (1 min)")
        return
    if args.launches:
        for b in args.budgets.split(","):
            for t in args.threads.split(","):
                print("\n".join(launches(args.method, int(b), int(t), args.steps)))
        print(f"load average at the end: {os.getloadavg()[0]:.1f} (1 min)")
        return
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
