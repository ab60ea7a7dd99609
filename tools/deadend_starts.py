#!/usr/bin/env python3
"""Issue 11 / H3: the dead ends of the demo's seeds 13 and 2 as scripted starts, ROS-free.

    .venv/bin/python tools/deadend_starts.py --out docs/results/demo_runs/deadend_starts.json [--set NAME=VALUE]

The truck starts standing in front of an obstacle of mpc_1, facing it, as the collision monitor
left it in the DDS demo: the outer side of the cup's left arm (seed 13) and the top wall beside
the goal (seed 2), head on and 25 deg either side, with the footprint 0.12 / 0.3 / 0.6 / 1.0 m
from it. The vehicle params file's settings (``--set`` overrides a node parameter, e.g.
``recovery_reverse=false`` for the code before the fix), the demo's timing (the cycle 50 ms after
the scan, the command 30 ms after it), 30 s per case. Per case: outcome, time, recoveries by
trigger, monitor stops, the ground-truth minimum clearance.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import sys
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from uge_mpc_ros.commands.tune import flatten  # noqa: E402
from uge_mpc_ros.navigator import Navigator  # noqa: E402
from uge_mpc_ros.ros.params import settings_from_values  # noqa: E402
from uge_mpc_ros.sim.closed_loop import SimConfig, simulate  # noqa: E402
from uge_mpc_ros.world import World, resolve_world_path  # noqa: E402

# (name, a point on the obstacle's face, its outward normal, the heading facing it head on)
FACES = (("left_arm", (7.0, 12.657), (-1.0, 1.0), -45.0),  # seed 13
         ("top_wall", (16.5, 20.0), (0.0, -1.0), 90.0))  # seed 2
CLEARANCES = (0.12, 0.3, 0.6, 1.0)
TURNS = (0.0, -25.0, 25.0)


def start_pose(world: World, vehicle, point, normal, heading_deg: float, clearance: float) -> np.ndarray:
    n = np.asarray(normal, float) / np.hypot(*normal)
    for d in np.arange(0.2, 3.0, 0.005):
        pose = np.array([*(np.asarray(point, float) + n * d), math.radians(heading_deg)])
        if float(world.clearance(pose[None], vehicle)[0]) >= clearance:
            return pose
    raise ValueError("no start pose")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=None)
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    ap.add_argument("--seconds", type=float, default=30.0)
    args = ap.parse_args(argv)
    values = flatten(yaml.safe_load((ROOT / "config/uge_mpc.yaml").read_text())["/**"]["ros__parameters"])
    for item in args.set:
        name, _, text = item.partition("=")
        values[name] = yaml.safe_load(text)
    settings = settings_from_values(values)
    world = World.load(resolve_world_path("mpc_1"))
    sim = SimConfig(time_limit=args.seconds, safety_time=settings.navigator.safety_time,
                    cycle_delay=0.05, command_delay=0.03)
    rows = []
    for (face, point, normal, facing), turn, clearance in itertools.product(FACES, TURNS, CLEARANCES):
        start = start_pose(world, settings.vehicle, point, normal, facing + turn, clearance)
        nav = Navigator(settings)
        r = simulate(world, nav, config=sim, seed=0, start=start)
        outcome = {"goal": "arrived", "collision": "collided", "time_limit": "timeout"}.get(r.reason, r.reason)
        row = {"face": face, "turn_deg": turn, "clearance_m": clearance, "outcome": outcome,
               "time_s": r.sim_time_s, "recoveries": dict(nav.recoveries), "monitor_stops": r.emergency_stops,
               "stuck_cycles": r.statuses.count("stuck"),
               "min_clearance_m": round(float(world.clearance(r.states, settings.vehicle).min()), 3)}
        rows.append(row)
        print(json.dumps(row), flush=True)
    arrived = [r for r in rows if r["outcome"] == "arrived"]
    report = {"set": args.set, "cases": len(rows), "arrived": len(arrived),
              "collided": sum(r["outcome"] == "collided" for r in rows),
              "arrival_s_median": float(np.median([r["time_s"] for r in arrived])) if arrived else None,
              "recoveries_total": {k: sum(r["recoveries"][k] for r in rows) for k in ("no_solution", "hold")},
              "min_clearance_m": min(r["min_clearance_m"] for r in rows), "rows": rows}
    print(f"{len(arrived)} of {len(rows)} arrived, {report['collided']} collided; recoveries "
          f"{report['recoveries_total']}; min clearance {report['min_clearance_m']} m")
    if args.out is not None:
        args.out.write_text(json.dumps(report, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
