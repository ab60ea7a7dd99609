#!/usr/bin/env python3
"""The demo's N-run check (issue 11): `uge-mpc demo` once per seed, then arrivals with a 95 %
Wilson interval, arrival times and paths, as markdown and JSON.

    .venv/bin/python tools/demo_runs.py --seeds 0-9 --out out/demo_runs [--bags] [--resume] [-- demo args]
    .venv/bin/python tools/demo_runs.py --ros-free --seeds 0-19 --out out/demo_rosfree [--set NAME=VALUE]

With --ros-free the same setting runs without DDS (issue 11's dead end, H3): the vehicle params
file's settings in the ROS-free simulator (``sim/closed_loop.py``, the same ``Navigator``), mpc_1
(or ``--worlds``: files, names or folders, e.g. the training set config/worlds/generated/mpc_train),
LiDAR seed 0, controller seed = the run's seed, with the demo's timing (the cycle 50 ms after the
scan, the command 30 ms after the cycle; ``--cycle-delay-ms``, ``--command-delay-ms``). Per run
also the recoveries by trigger (no_solution / hold); ``--set`` overrides a node parameter.

Each run is the real demo (fake LiDAR + controller nodes over DDS, shared memory only), without a
bag unless --bags (then OUT/seed_N/bag, for `uge-mpc replay` of a failure cycle by cycle). Per
run: outcome, times, path, collision-monitor stops and the ground-truth minimum clearance (the
fake LiDAR node's referee). With --resume a seed whose summary.json exists is not run again (the
settings are the same command line: the tool refuses a folder written with other demo arguments).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from success_intervals import cell  # noqa: E402

TARGET_S = 40.0  # issue 11: every arrival within 40 s


def _seeds(text: str) -> list[int]:
    out: list[int] = []
    for part in text.split(","):
        lo, _, hi = part.partition("-")
        out.extend(range(int(lo), int(hi or lo) + 1))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="0-9", help="e.g. 0-9 or 0,3,5")
    ap.add_argument("--out", type=Path, default=Path("out/demo_runs"))
    ap.add_argument("--resume", action="store_true")
    ap.add_argument("--bags", action="store_true", help="record a bag per run (OUT/seed_N/bag)")
    ap.add_argument("--ros-free", action="store_true", help="the ROS-free simulator instead of the DDS demo")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help="--ros-free: a parameter")
    ap.add_argument("--cycle-delay-ms", type=float, default=50.0, help="--ros-free: cycle after the scan")
    ap.add_argument("--command-delay-ms", type=float, default=30.0, help="--ros-free: command after the cycle")
    ap.add_argument("--time-limit", type=float, default=60.0, help="--ros-free: simulated s per run")
    ap.add_argument("--worlds", nargs="+", default=None, metavar="WORLD",
                    help="--ros-free: world files, names or folders (default mpc_1, the demo's); each with every seed")
    ap.add_argument("demo_args", nargs="*", help="after --: passed to uge-mpc demo")
    args = ap.parse_args(argv)
    if args.ros_free:
        return ros_free(args)
    args.out.mkdir(parents=True, exist_ok=True)
    settings = {"demo_args": args.demo_args}
    settings_file = args.out / "settings.json"
    if settings_file.exists() and args.resume and json.loads(settings_file.read_text()) != settings:
        print(f"refusing --resume: {settings_file} was written with {settings_file.read_text().strip()}, "
              f"now {json.dumps(settings)}", file=sys.stderr)
        return 2
    settings_file.write_text(json.dumps(settings))
    exe = Path(sys.executable).with_name("uge-mpc")
    rows = []
    for seed in _seeds(args.seeds):
        run_dir = args.out / f"seed_{seed}"
        summary_file = run_dir / "summary.json"
        if not (args.resume and summary_file.exists()):
            bag = [] if args.bags else ["--no-bag"]
            cmd = [str(exe), "demo", "--seed", str(seed), "--out", str(run_dir), *bag, "--quiet", *args.demo_args]
            proc = subprocess.run(cmd, env=os.environ.copy(), capture_output=True, text=True)
            if not summary_file.exists():
                print(f"seed {seed}: demo exited {proc.returncode} without a summary:\n{proc.stderr[-2000:]}",
                      file=sys.stderr)
                return 1
        s = json.loads(summary_file.read_text())
        row = {"seed": seed, "outcome": s["outcome"], "arrival_s": s.get("arrival_time_s"),
               "path_m": s["status"].get("travelled_m"), "loops": s.get("loops"),
               "spl": s.get("spl"), "median_ms": s["timing"]["median_ms"],
               "late_cycles": s["timing"]["late_cycles"], "monitor_stops": s["timing"].get("safety_stops"),
               "min_clearance_m": s["status"].get("min_clearance_m"), "bag": s.get("bag"),
               "exit_codes": s["exit_codes"]}
        rows.append(row)
        print(json.dumps(row), flush=True)
    arrived = [r for r in rows if r["outcome"] == "arrived"]
    in_time = [r for r in arrived if r["arrival_s"] is not None and r["arrival_s"] <= TARGET_S]
    report = {
        "runs": len(rows), "arrived": len(arrived), "arrived_within_40s": len(in_time),
        "arrival_s_median": statistics.median(r["arrival_s"] for r in arrived) if arrived else None,
        "arrival_s_max": max(r["arrival_s"] for r in arrived) if arrived else None,
        "path_m_median": statistics.median(r["path_m"] for r in arrived) if arrived else None,
        "failures": {r["seed"]: r["outcome"] for r in rows if r["outcome"] != "arrived"},
        "monitor_stops_total": sum(r["monitor_stops"] or 0 for r in rows),
        "min_clearance_m": min((r["min_clearance_m"] for r in rows if r["min_clearance_m"] is not None), default=None),
        "rows": rows,
    }
    (args.out / "report.json").write_text(json.dumps(report, indent=1))
    print(f"\narrived {cell(len(arrived), len(rows))}; within {TARGET_S:g} s {cell(len(in_time), len(rows))}; "
          f"arrival median {report['arrival_s_median']} s, max {report['arrival_s_max']} s; "
          f"path median {report['path_m_median']} m; failures {report['failures'] or 'none'}")
    return 0


def ros_free(args: argparse.Namespace) -> int:
    """The demo's setting in the ROS-free simulator, one run per seed."""
    import numpy as np
    import yaml

    from uge_mpc_ros.navigator import Navigator
    from uge_mpc_ros.params_file import load_node_params
    from uge_mpc_ros.path_metrics import loop_count, path_length, shortest_reference, spl
    from uge_mpc_ros.ros.params import settings_from_values
    from uge_mpc_ros.sim.closed_loop import SimConfig, simulate
    from uge_mpc_ros.world import World, resolve_world_path

    root = Path(__file__).resolve().parents[1]
    values = load_node_params(root / "config/uge_mpc.yaml")  # what the controller node takes from it
    for item in args.set:
        name, _, text = item.partition("=")
        values[name] = yaml.safe_load(text)
    from uge_mpc_ros.bench.runner import world_entries

    worlds = [World.load(path) for path, _ in world_entries(args.worlds or ["mpc_1"])]
    shortest = {w.name: shortest_reference(w) for w in worlds}
    args.out.mkdir(parents=True, exist_ok=True)
    rows = []
    for world, seed in ((w, s) for w in worlds for s in _seeds(args.seeds)):
        settings = settings_from_values({**values, "seed": seed})
        nav = Navigator(settings)
        sim = SimConfig(time_limit=args.time_limit, safety_time=settings.navigator.safety_time,
                        cycle_delay=args.cycle_delay_ms / 1000.0, command_delay=args.command_delay_ms / 1000.0)
        r = simulate(world, nav, config=sim, seed=0)
        driven = path_length(r.states)
        outcome = {"goal": "arrived", "collision": "collided", "time_limit": "timeout"}.get(r.reason, r.reason)
        row = {"world": world.name, "seed": seed, "outcome": outcome, "arrival_s": r.sim_time_s if r.success else None,
               "path_m": round(driven, 2), "loops": loop_count(r.states), "spl": spl(r.success, driven, shortest[world.name]),
               "median_ms": round(1000 * float(np.median(r.compute_s)), 1), "monitor_stops": r.emergency_stops,
               "recoveries": dict(nav.recoveries), "stuck_cycles": r.statuses.count("stuck"),
               "min_clearance_m": round(float(world.clearance(r.states, settings.vehicle).min()), 3)}
        rows.append(row)
        print(json.dumps(row), flush=True)
    arrived = [r for r in rows if r["outcome"] == "arrived"]
    in_time = [r for r in arrived if r["arrival_s"] <= TARGET_S]
    report = {"settings": {"ros_free": True, "set": args.set, "worlds": [w.name for w in worlds], "cycle_delay_ms": args.cycle_delay_ms,
                           "command_delay_ms": args.command_delay_ms, "time_limit_s": args.time_limit},
              "runs": len(rows), "arrived": len(arrived), "arrived_within_40s": len(in_time),
              "arrival_s_median": statistics.median(r["arrival_s"] for r in arrived) if arrived else None,
              "arrival_s_max": max(r["arrival_s"] for r in arrived) if arrived else None,
              "failures": {f"{r['world']}/{r['seed']}": r["outcome"] for r in rows if r["outcome"] != "arrived"},
              "spl_median": statistics.median(r["spl"] for r in rows) if rows else None,
              "runs_with_loops": sum(r["loops"] > 0 for r in rows),
              "monitor_stops_total": sum(r["monitor_stops"] for r in rows),
              "recoveries_total": {k: sum(r["recoveries"][k] for r in rows) for k in ("no_solution", "hold")},
              "min_clearance_m": min(r["min_clearance_m"] for r in rows), "rows": rows}
    (args.out / "report.json").write_text(json.dumps(report, indent=1))
    print(f"\narrived {cell(len(arrived), len(rows))}; within {TARGET_S:g} s {cell(len(in_time), len(rows))}; "
          f"arrival median {report['arrival_s_median']} s, max {report['arrival_s_max']} s; "
          f"failures {report['failures'] or 'none'}; monitor stops {report['monitor_stops_total']}; "
          f"recoveries {report['recoveries_total']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
