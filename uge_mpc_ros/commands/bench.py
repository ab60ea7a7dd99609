"""``uge-mpc bench to|mpc``: the paper's Tables I and II, as results.json, table.md and PNGs."""

from __future__ import annotations

import argparse
import os
import platform
import shlex
import sys
import time
from pathlib import Path

from ..bench import backends
from ..controllers import METHODS

HELP = "paper benchmarks: 'to' (Table I, trajectory optimisation), 'mpc' (Table II, closed loop)"


def _methods(text: str) -> tuple[str, ...]:
    names = tuple(m.strip() for m in text.split(",") if m.strip())
    unknown = [m for m in names if m not in METHODS]
    if unknown or not names:
        raise argparse.ArgumentTypeError(f"unknown method(s) {', '.join(unknown) or '(none)'}; "
                                         f"choose from {','.join(METHODS)}")
    return names


def _common(p: argparse.ArgumentParser, worlds: str) -> None:
    p.add_argument("--worlds", nargs="+", default=None, metavar="WORLD",
                   help=f"world files, shipped world names or folders of world files (default: {worlds})")
    p.add_argument("--methods", type=_methods, default=METHODS,
                   help=f"comma-separated subset of {','.join(METHODS)} (default all)")
    p.add_argument("--budget", type=int, default=None,
                   help="rollouts per iteration, every method (default 2048; bench mpc --params: the file's)")
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel processes (default: cores)")
    p.add_argument("--seed", type=int, default=0, help="trial k uses seed + k, for every method (default 0)")
    p.add_argument("--resume", action="store_true", help="skip trials already in OUT/results.json")
    p.add_argument("--no-figures", action="store_true", help="write results.json and table.md only")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", dest="overrides",
                   help="controller setting for every method, e.g. temperature=0.01, or of one method "
                        "(uge.selection=random); bench mpc also takes progress.*, vehicle.* (another "
                        "vehicle: vehicle.wheelbase=0.8, vehicle.width=0.7, as the node's parameters) and cost.* "
                        "(cost.geodesic_clearance=0.4) (repeatable)")
    backends.add_arguments(p)


def add_arguments(p: argparse.ArgumentParser) -> None:
    sub = p.add_subparsers(dest="bench", metavar="BENCHMARK", required=True)
    to = sub.add_parser("to", help="Table I: trajectory optimisation to six goals in two worlds")
    _common(to, "to_open to_cluttered")
    to.add_argument("--trials", type=int, default=10, help="seeded trials per goal and method (default 10)")
    to.add_argument("--max-iters", type=int, default=100, help="iterations before a trial fails (default 100)")
    to.add_argument("--goals", nargs="+", type=int, default=(), metavar="INDEX",
                    help="only these goals (0-based index in the world file; default all)")
    to.add_argument("--out", type=Path, default=Path("results/table1"), help="output folder")
    mpc = sub.add_parser("mpc", help="Table II: closed-loop MPC with LiDAR in unknown worlds")
    _common(mpc, "mpc_1 ... mpc_5")
    mpc.add_argument("--runs", type=int, default=10, help="seeded runs per world and method (default 10)")
    mpc.add_argument("--time-limit", type=float, default=60.0, help="simulated seconds before failure (default 60)")
    mpc.add_argument("--out", type=Path, default=Path("results/table2"), help="output folder")
    mpc.add_argument("--actuator", choices=("truck", "ideal"), default="truck",
                     help="truck: actuator limits in the controllers and a lagged, rate-limited plant "
                          "(default); ideal: the paper's instant actuator")
    mpc.add_argument("--lambda-u", type=float, default=None,
                     help="weight of the paper's action regulariser lambda_u C_u (default 0, the paper's tables)")
    mpc.add_argument("--goal-distance", choices=("euclidean", "geodesic"), default=None,
                     help="distance to the goal in every method's cost: euclidean (the paper's, default) "
                          "or geodesic (cost-to-go through the local costmap)")
    mpc.add_argument("--params", metavar="FILE", default=None,
                     help="the node's params file (e.g. config/uge_mpc.yaml): every trial runs the navigator the "
                          "node builds from it (navigator, vehicle, cost, map and method settings; --set NAME=VALUE "
                          "with the node's parameter names on top), budget and cost included; --actuator picks "
                          "the simulated plant")


def machine() -> dict:
    cpu = platform.processor() or ""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "python": platform.python_version(),
            "platform": platform.platform()}


def code_version() -> str | None:
    """The checkout's commit (+ '-dirty' with local changes), or None outside a git checkout."""
    import subprocess

    root = Path(__file__).resolve().parents[2]
    try:
        head = subprocess.run(["git", "-C", str(root), "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True, timeout=5, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=5).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return head + ("-dirty" if dirty else "")


def _kernel_threads() -> int:
    from .. import kernels

    return kernels.get_threads()


def _run_meta(args: argparse.Namespace) -> dict:
    return {"command": "uge-mpc " + " ".join(shlex.quote(a) for a in sys.argv[1:]) if sys.argv[0].endswith("uge-mpc")
            else None, "jobs": args.jobs, "backend": args.backend, "threads": _kernel_threads(), "machine": machine(), "code": code_version(), "date": time.strftime("%Y-%m-%d")}


def run(args: argparse.Namespace) -> int:
    with backends.use(backends.from_args(args)):  # --backend, --address, --threads
        return _run(args)


# bench mpc --params: these come from the file (or --set NAME=VALUE), not from their flags.
_FROM_PARAMS = {"budget": "sample_budget", "goal_distance": "cost.goal_distance", "lambda_u": "cost.lambda_u"}


def _run(args: argparse.Namespace) -> int:
    # The flags given (None: not given; the configs' own defaults apply).
    given = {flag: getattr(args, flag) for flag in _FROM_PARAMS if getattr(args, flag, None) is not None}
    if getattr(args, "params", None) is not None and given:
        flags = [f"--{flag.replace('_', '-')}" for flag in given]
        raise ValueError(f"{', '.join(flags)} with --params: the params file sets it (or "
                         f"{', '.join(f'--set {_FROM_PARAMS[flag]}=V' for flag in given)})")
    if given.get("budget", 1) < 1 or args.jobs < 1:
        raise ValueError(f"--budget ({args.budget}) and --jobs ({args.jobs}) must be >= 1")
    run_meta = _run_meta(args)
    from ..bench.settings import parse_overrides

    overrides = parse_overrides(args.overrides)
    if args.bench == "to":
        from ..bench import to

        config = to.ToBenchConfig(worlds=tuple(args.worlds or to.DEFAULT_WORLDS), methods=args.methods,
                                  trials=args.trials, max_iters=args.max_iters, seed=args.seed,
                                  overrides=overrides, goals=tuple(args.goals), **given)
        to.main(config, args.out, jobs=args.jobs, resume=args.resume, figures=not args.no_figures,
                run_meta=run_meta)
    else:
        from ..bench import mpc

        common = dict(worlds=tuple(args.worlds or mpc.DEFAULT_WORLDS), methods=args.methods, runs=args.runs,
                      time_limit=args.time_limit, seed=args.seed, overrides=overrides, actuator=args.actuator)
        if args.params is not None:
            config = mpc.from_params_file(args.params, **common)
        else:
            config = mpc.MpcBenchConfig(**common, **given)
        mpc.main(config, args.out, jobs=args.jobs, resume=args.resume, figures=not args.no_figures,
                 run_meta=run_meta)
    return 0
