#!/usr/bin/env python3
"""Paired comparison of `tools/demo_runs.py --ros-free` reports that share worlds and seeds.

    .venv/bin/python tools/paired_demo_reports.py BASE OTHER [OTHER ...]

Each argument is a report.json (or the folder holding one). Per OTHER against BASE, on the
(world, seed) runs both have: arrivals with the lost / gained runs and the exact two-sided
McNemar (sign) test, collision-monitor stops with the runs that had fewer / more and the sign
test over them, hold recoveries, and the median arrival time over the runs both arrived in.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
from pathlib import Path


def load(path: Path) -> dict[tuple[str, int], dict]:
    path = path / "report.json" if path.is_dir() else path
    return {(row["world"], row["seed"]): row for row in json.loads(path.read_text())["rows"]}


def sign_test(a: int, b: int) -> float:
    """Exact two-sided binomial test of a against b (p = 0.5)."""
    n = a + b
    if n == 0:
        return 1.0
    return min(1.0, 2 * sum(math.comb(n, i) for i in range(min(a, b) + 1)) / 2 ** n)


def compare(base: dict, other: dict) -> dict:
    keys = sorted(set(base) & set(other))
    arrived = {name: {k for k in keys if runs[k]["outcome"] == "arrived"} for name, runs in (("base", base), ("other", other))}
    lost, gained = len(arrived["base"] - arrived["other"]), len(arrived["other"] - arrived["base"])
    stops = {name: {k: runs[k]["monitor_stops"] or 0 for k in keys} for name, runs in (("base", base), ("other", other))}
    fewer = sum(stops["other"][k] < stops["base"][k] for k in keys)
    more = sum(stops["other"][k] > stops["base"][k] for k in keys)
    both = sorted(arrived["base"] & arrived["other"])
    return {
        "runs": len(keys), "arrived": (len(arrived["base"]), len(arrived["other"])), "lost": lost, "gained": gained,
        "p_arrivals": sign_test(lost, gained),
        "monitor_stops": (sum(stops["base"].values()), sum(stops["other"].values())), "fewer_stops": fewer,
        "more_stops": more, "p_stops": sign_test(fewer, more),
        "hold_recoveries": tuple(sum(runs[k]["recoveries"]["hold"] for k in keys) for runs in (base, other)),
        "both_arrived": len(both),
        "median_arrival_s": tuple(statistics.median(runs[k]["arrival_s"] for k in both) if both else None
                                  for runs in (base, other)),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("base", type=Path)
    ap.add_argument("others", type=Path, nargs="+")
    args = ap.parse_args(argv)
    base = load(args.base)
    for path in args.others:
        c = compare(base, load(path))
        print(f"{path}: n={c['runs']} arrived {c['arrived'][0]} -> {c['arrived'][1]} (lost {c['lost']} / gained "
              f"{c['gained']}, exact p={c['p_arrivals']:.3g}); monitor stops {c['monitor_stops'][0]} -> "
              f"{c['monitor_stops'][1]} (runs with fewer {c['fewer_stops']}, more {c['more_stops']}, sign "
              f"p={c['p_stops']:.2g}); hold recoveries {c['hold_recoveries'][0]} -> {c['hold_recoveries'][1]}; "
              f"median arrival (both arrived, n={c['both_arrived']}) {c['median_arrival_s'][0]} -> "
              f"{c['median_arrival_s'][1]} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
