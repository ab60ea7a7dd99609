#!/usr/bin/env python3
"""Issue 11: scripted approaches to the cup's arm tip of mpc_1, the collision monitor alone
against a blind controller, with the demo's timing and without DDS.

    .venv/bin/python tools/monitor_approaches.py [--out docs/results/demo_runs/monitor_approaches.json]

The truck starts 5 m from the middle of the arm's end face, facing it at 0-75 deg, and the
controller asks for 2, 3 or 4 m/s with the steering at -0.15, 0 or 0.15 rad whatever the map
says; the navigator (safety_time 0.3 s, the truck plant behind it) cycles 0, 50 or 90 ms after
each scan and its command reaches the plant 0, 40 or 60 ms later (``drive_like_the_demo`` of
``test/test_collision_monitor.py``). Reports, per case and in total: collisions, monitor stops
and the ground-truth minimum clearance. About a minute on one core.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "test"))
from test_collision_monitor import ARM_TIP, VEHICLE, drive_like_the_demo  # noqa: E402

from uge_mpc_ros.world import World, resolve_world_path  # noqa: E402

SPEEDS = (2.0, 3.0, 4.0)
HEADINGS_DEG = (0, 15, 30, 45, 60, 75)
STEERS = (0.0, 0.15, -0.15)
TIMINGS_MS = ((0, 0), (50, 40), (90, 60))  # (cycle after the scan, command delivered after the cycle)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=None, help="JSON report (default: print only)")
    ap.add_argument("--seconds", type=float, default=7.0, help="simulated time per case")
    args = ap.parse_args(argv)
    world = World.load(resolve_world_path("mpc_1"))
    rows = []
    for speed, heading_deg, steer, (phase, delay) in itertools.product(SPEEDS, HEADINGS_DEG, STEERS, TIMINGS_MS):
        heading = math.radians(heading_deg)
        start = np.array([*(ARM_TIP - 5.0 * np.array([math.cos(heading), math.sin(heading)])), heading])
        if float(world.clearance(start[None], VEHICLE)[0]) <= 0.3:
            continue
        outcome, fired, clearance = drive_like_the_demo(world, start, (speed, steer), phase, delay, args.seconds)
        row = {"speed": speed, "heading_deg": heading_deg, "steer": steer, "phase_ms": phase, "delay_ms": delay,
               "outcome": outcome, "monitor_stops": fired, "min_clearance_m": round(clearance, 4)}
        rows.append(row)
        if outcome == "collision":
            print(json.dumps(row), flush=True)
    collided = [r for r in rows if r["outcome"] == "collision"]
    report = {"cases": len(rows), "collisions": len(collided),
              "min_clearance_m": min(r["min_clearance_m"] for r in rows),
              "min_clearance_m_without_collision": min((r["min_clearance_m"] for r in rows
                                                        if r["outcome"] != "collision"), default=None),
              "rows": rows}
    print(f"{len(collided)} of {len(rows)} approaches hit the arm tip; "
          f"min clearance {report['min_clearance_m']} m")
    if args.out is not None:
        args.out.write_text(json.dumps(report, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
