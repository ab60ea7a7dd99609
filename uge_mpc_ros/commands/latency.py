"""``uge-mpc latency``: time one full control step per method and budget (``--threads`` kernel threads)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from ..controllers import METHODS
from . import _threads


def method_list(text: str) -> tuple[str, ...]:
    names = tuple(n.strip() for n in text.split(",") if n.strip())
    unknown = [n for n in names if n not in METHODS]
    if unknown or not names:
        raise argparse.ArgumentTypeError(f"unknown method(s) {unknown}; choose from {','.join(METHODS)}")
    return names


def int_list(text: str) -> tuple[int, ...]:
    try:
        values = tuple(int(v) for v in text.split(",") if v.strip())
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a comma-separated list of integers") from None
    if not values or min(values) < 1:
        raise argparse.ArgumentTypeError(f"{text!r}: budgets must be positive integers")
    return values


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--methods", type=method_list, default=METHODS, help="comma-separated (default all)")
    p.add_argument("--budgets", type=int_list, default=(512, 1024, 2048, 4096), help="default 512,1024,2048,4096")
    p.add_argument("--horizon", type=int, default=80, help="control steps (default 80 = 4 s)")
    p.add_argument("--repeat", type=int, default=50, help="timed steps per method and budget (default 50)")
    p.add_argument("--warmup", type=int, default=5, help="untimed warm-start steps per scene (default 5)")
    p.add_argument("--world", default="mpc_1", help="world whose LiDAR costmap is the scene (default mpc_1)")
    p.add_argument("--period", type=float, default=0.0,
                   help="seconds from one timed step's start to the next, as the node's timer spaces them "
                        "(0.1 at 10 Hz; default 0: back to back)")
    p.add_argument("--json", type=Path, help="write the figures to this JSON file")
    p.add_argument("--horizon-sweep", type=int_list, help="also time these horizons at the first budget")
    p.add_argument("--plot", type=Path, help="draw step time against budget (and horizon) to this PNG")
    _threads.add_argument(p)


def run(args: argparse.Namespace) -> int:
    from ..bench.latency import LatencyConfig, format_table, horizon_scaling, plot_scaling, run_latency

    if args.repeat < 1 or args.horizon < 2 or args.warmup < 0:
        raise ValueError("--repeat must be >= 1, --horizon >= 2, --warmup >= 0")
    threads = _threads.apply(args)
    cfg = LatencyConfig(tuple(args.methods), tuple(args.budgets), args.horizon, args.repeat, args.warmup, args.world,
                        period=args.period)

    def progress(method: str, budget: int, r: dict) -> None:
        print(f"  {method:<10} {budget:>6}: median {r['median_ms']:.2f} ms", flush=True)

    report = run_latency(cfg, progress)
    report["config"]["threads"] = threads
    spacing = f"started every {cfg.period:g} s" if cfg.period else "back to back"
    print(f"one control step, {cfg.horizon} steps horizon, {threads} kernel thread(s), {spacing}, "
          f"{report['machine']['cpu']}")
    print(format_table(report))
    if args.horizon_sweep:
        budget = cfg.budgets[0]
        medians = horizon_scaling(cfg, tuple(args.horizon_sweep), budget)
        report["horizon_scaling"] = {"budget": budget, "medians": medians}
        print(f"median ms by horizon at budget {budget}:")
        for method, per_h in medians.items():
            print(f"  {method:<10} " + "  ".join(f"{h}: {v:.2f}" for h, v in per_h.items()))
    if args.plot:
        plot_scaling(report, args.plot)
        print(f"plot: {args.plot}")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(report, indent=2))
        print(f"figures: {args.json}")
    return 0
