"""``uge-mpc tune``: equal-budget Optuna tuning on training worlds, checked on disjoint test worlds."""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from ..bench import backends
from ..params_file import flatten

HELP = "equal-budget tuning with Optuna: the same trials per method, best settings tested on other worlds"


def add_arguments(p: argparse.ArgumentParser) -> None:
    from .bench import _methods

    p.add_argument("--methods", type=_methods, required=True, help="comma-separated methods to tune, e.g. uge,mppi")
    p.add_argument("--trials", type=int, required=True, help="Optuna trials per method (the same for every method)")
    p.add_argument("--train-worlds", nargs="+", required=True, metavar="WORLD",
                   help="world files or folders the objective runs on (never the test set)")
    p.add_argument("--test-worlds", nargs="+", required=True, metavar="WORLD",
                   help="world files or folders the best settings are tested on (disjoint from training)")
    p.add_argument("--runs-per-world", type=int, default=1, help="seeded runs per training world (default 1)")
    p.add_argument("--test-runs", type=int, default=None, help="seeded runs per test world (default: --runs-per-world)")
    p.add_argument("--budget", type=int, default=512, help="rollouts per control step, every method (default 512)")
    p.add_argument("--time-limit", type=float, default=60.0, help="simulated seconds before a run fails (default 60)")
    p.add_argument("--actuator", choices=("truck", "ideal"), default="truck",
                   help="truck: the vehicle's actuator limits and lagged plant (default); ideal: the paper's")
    p.add_argument("--goal-distance", choices=("euclidean", "geodesic"), default="geodesic",
                   help="distance to the goal in the cost (default geodesic, the vehicle setting)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", dest="overrides",
                   help="a fixed (not tuned) setting of every trial, as in bench mpc (repeatable)")
    p.add_argument("--storage", default=None, metavar="URL",
                   help="Optuna storage (default sqlite:///OUT/study.db); rerunning continues its studies")
    p.add_argument("--study", default="tune", help="study name prefix; one study NAME/METHOD each (default tune)")
    p.add_argument("--seed", type=int, default=0, help="sampler seed and first run seed (run k: seed + k)")
    p.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1),
                   help="parallel processes (or Ray CPUs) for a trial's runs (default: up to 2)")
    p.add_argument("--out", type=Path, default=Path("results/tune"), help="output folder")
    backends.add_arguments(p)


def validate_params(tree: dict) -> None:
    """The node's own loader accepts the file (types, ranges and the budget arithmetic)."""
    from ..ros.params import SPEC_BY_NAME, check_value, settings_from_values

    values = flatten(tree["/**"]["ros__parameters"])
    for name, value in values.items():
        if name not in SPEC_BY_NAME:
            raise ValueError(f"tuned parameter {name!r} is not a node parameter")
        check_value(SPEC_BY_NAME[name], value)
    settings_from_values(values)


def run(args: argparse.Namespace) -> int:
    from ..bench import tune
    from ..bench.settings import parse_overrides
    from .bench import _run_meta

    if args.jobs < 1:
        raise ValueError(f"--jobs ({args.jobs}) must be >= 1")
    config = tune.TuneConfig(methods=args.methods, train_worlds=tuple(args.train_worlds),
                             test_worlds=tuple(args.test_worlds), trials=args.trials,
                             runs_per_world=args.runs_per_world, test_runs=args.test_runs, budget=args.budget,
                             seed=args.seed, time_limit=args.time_limit, actuator=args.actuator,
                             goal_distance=args.goal_distance, study=args.study,
                             extra=parse_overrides(args.overrides))
    backend = backends.from_args(args)  # --backend, --address (checked now), --threads
    with backends.use(backend):
        # One Ray session for the whole sweep (not one per trial); a session the caller holds is reused.
        session = backend._session() if backend is not None else _null()
        with session:
            data = tune.main(config, args.out, storage=args.storage, jobs=args.jobs, run_meta=_run_meta(args),
                             validate_params=validate_params)
    for m, s in data["methods"].items():
        print(f"{m}: best trial {s['best']['number']}{' (the default)' if s['best']['is_default'] else ''}, "
              f"test {s['test']['best']['successes']}/{s['test']['best']['runs']} "
              f"(default {s['test']['default']['successes']}/{s['test']['default']['runs']}) -> {s['params_file']}")
    print(f"wrote {args.out / 'results.json'} and {args.out / 'table.md'}")
    return 0


def _null():
    import contextlib

    return contextlib.nullcontext()
