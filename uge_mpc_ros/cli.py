"""The ``uge-mpc`` command. Each subcommand lives in ``uge_mpc_ros.commands.<name>`` and
exposes ``HELP``, ``add_arguments(parser)`` and ``run(args) -> int``; modules are imported
only when their subcommand runs, so ``uge-mpc --help`` needs neither rclpy nor matplotlib."""

from __future__ import annotations

import argparse
import importlib
import os
import sys

# name -> (module, one-line help)
SUBCOMMANDS: dict[str, tuple[str, str]] = {
    "demo": ("demo", "the main job: closed-loop run of fake LiDAR + controller nodes over DDS"),
    "trajopt": ("trajopt", "trajectory optimisation of one goal in a world, printed and drawn"),
    "replay": ("replay", "re-run the controller on a bag offline (deterministic), or play it over DDS (--dds)"),
    "record": ("record", "record the closed-loop topics to a bag (ros2 bag record without rosbag2)"),
    "param": ("param", "list/get/set/describe a node's parameters (ros2 param without the ros2 CLI); table: the docs table"),
    "latency": ("latency", "time one control step per method and budget (--threads: kernel threads)"),
    "bench": ("bench", "paper benchmarks: 'bench to' (Table I) and 'bench mpc' (Table II)"),
    "worlds": ("worlds", "generate seeded benchmark worlds (feasible ones only): 'worlds generate'"),
    "tune": ("tune", "equal-budget tuning with Optuna on training worlds, tested on disjoint worlds"),
}


def build_parser(load: str | None = None) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="uge-mpc", description="UGE-MPC and sampling-based MPC baselines.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, (module, help_text) in SUBCOMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=help_text)
        if name == load:
            importlib.import_module(f"uge_mpc_ros.commands.{module}").add_arguments(p)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    command = next((a for a in argv if not a.startswith("-")), None)
    if command == "latency":  # BLAS single-threaded for timing (the kernels' threads: --threads)
        for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
            os.environ[var] = "1"
    parser = build_parser(command if command in SUBCOMMANDS else None)
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 0
    module = importlib.import_module(f"uge_mpc_ros.commands.{SUBCOMMANDS[args.command][0]}")
    try:
        return int(module.run(args) or 0)
    except KeyboardInterrupt:
        return 130
    except (ValueError, OSError) as exc:  # bad input: one clear line, non-zero exit
        print(f"uge-mpc {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
