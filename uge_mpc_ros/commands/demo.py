"""``uge-mpc demo``: until the ROS nodes land, the trajectory optimisation of the goal behind
the robot with UGE-MPC, printed and drawn to out/demo.png."""

from __future__ import annotations

import argparse
from pathlib import Path

from . import trajopt


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", type=Path, default=Path("out/demo.png"))


def run(args: argparse.Namespace) -> int:
    ns = argparse.Namespace(world="to_open", goal=(-6.0, 0.0), method="uge", budget=512,
                            max_iters=100, seed=0, out=args.out)
    return trajopt.run(ns)
