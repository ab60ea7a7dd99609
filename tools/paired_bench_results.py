#!/usr/bin/env python3
"""Paired comparison of `uge-mpc bench mpc` results that share methods, worlds and runs.

    .venv/bin/python tools/paired_bench_results.py BASE OTHER [OTHER ...]

Each argument is a results.json (or the folder holding one). Per method and per OTHER against
BASE, on the (world, run) trials both have: arrivals with the lost / gained trials and the exact
two-sided McNemar test (``stats.mcnemar``), collisions, emergency stops, and the median arrival
time over the trials both arrived in.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from uge_mpc_ros.stats import mcnemar, wilson  # noqa: E402


def load(path: Path) -> dict[tuple[str, str, int], dict]:
    path = path / "results.json" if path.is_dir() else path
    return {(t["method"], t["world"], t["run"]): t for t in json.loads(path.read_text())["trials"]}


def compare(base: dict, other: dict) -> list[dict]:
    rows = []
    for method in sorted({k[0] for k in set(base) & set(other)}):
        keys = sorted(k for k in set(base) & set(other) if k[0] == method)
        ok_base = {k for k in keys if base[k]["success"]}
        ok_other = {k for k in keys if other[k]["success"]}
        lost, gained = len(ok_base - ok_other), len(ok_other - ok_base)
        both = sorted(ok_base & ok_other)
        rows.append({
            "method": method, "n": len(keys), "base": len(ok_base), "other": len(ok_other),
            "other_interval": [round(v, 2) for v in wilson(len(ok_other), len(keys))],
            "lost": lost, "gained": gained, "p": mcnemar(lost, gained),
            "collisions": [sum(runs[k]["reason"] == "collision" for k in keys) for runs in (base, other)],
            "emergency_stops": [sum(runs[k].get("emergency_stops") or 0 for k in keys) for runs in (base, other)],
            "median_arrival_s": [round(statistics.median(runs[k]["sim_time_s"] for k in both), 2) if both else None
                                 for runs in (base, other)],
        })
    return rows


def describe(row: dict) -> str:
    lo, hi = row["other_interval"]
    return (f"{row['method']}: n={row['n']} arrived {row['base']} -> {row['other']} [{lo:.2f}, {hi:.2f}] "
            f"(lost {row['lost']} / gained {row['gained']}, exact McNemar p={row['p']:.3g}); collisions "
            f"{row['collisions'][0]} -> {row['collisions'][1]}; emergency stops {row['emergency_stops'][0]} -> "
            f"{row['emergency_stops'][1]}; median arrival (both arrived) {row['median_arrival_s'][0]} -> "
            f"{row['median_arrival_s'][1]} s")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("base", type=Path)
    parser.add_argument("others", type=Path, nargs="+")
    args = parser.parse_args(argv)
    base = load(args.base)
    for path in args.others:
        rows = compare(base, load(path))
        if not rows:
            print(f"{path}: no trial in common with {args.base}")
        for row in rows:
            print(f"{path}: {describe(row)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
