#!/usr/bin/env python3
"""UGE-MPC's candidate selection at equal budget (issue 10 item 3): Hellinger (Alg. 1) against the
farthest mean trajectory (Euclidean) and a random candidate, on the Table I goals behind the robot.

Runs (or resumes) one `uge-mpc bench to` per selection with the same seeds and budget, then prints
a markdown table (rate [95 % Wilson] (k/n) per world and goal) and the exact McNemar test of every
pair over the shared (world, goal, seed) trials:

    .venv/bin/python tools/selection_ablation.py --budget 512 --trials 30 --out results/selection_ablation_512
    .venv/bin/python tools/selection_ablation.py --out DIR --report-only     # the table from DIR only

Every variant spends the same rollouts per iteration (checked from `rollouts_max`, else exit 2).
"""

from __future__ import annotations

import argparse
import itertools
import json
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout without installing
from uge_mpc_ros.stats import mcnemar, success_cell  # noqa: E402

SELECTIONS = ("hellinger", "euclidean", "random")
WORLDS = ("to_open", "to_cluttered")
GOALS_BEHIND = ("2", "3", "4")  # (-6, -4), (-6, 0), (-6, 4): goal indices of the world files


def run(out: Path, budget: int, trials: int, jobs: int) -> None:
    for selection in SELECTIONS:
        cmd = [sys.executable, "-m", "uge_mpc_ros.cli", "bench", "to", "--worlds", *WORLDS, "--goals", *GOALS_BEHIND,
               "--methods", "uge", "--budget", str(budget), "--trials", str(trials), "--jobs", str(jobs),
               "--no-figures", "--set", f"uge.selection={selection}", "--resume", "--out", str(out / selection)]
        subprocess.run(cmd, check=True)


def report(out: Path) -> str:
    outcomes: dict[str, dict[tuple, bool]] = {}
    rollouts, goal_of = set(), {}
    for selection in SELECTIONS:
        trials = json.loads((out / selection / "results.json").read_text())["trials"]
        outcomes[selection] = {(t["world"], t["goal_index"], t["seed"]): bool(t["success"]) for t in trials}
        rollouts |= {t["rollouts_max"] for t in trials}
        goal_of.update({t["goal_index"]: tuple(t["goal"]) for t in trials})
    if len(rollouts) != 1:
        raise SystemExit(f"selection_ablation: the variants spent different rollouts per iteration: {sorted(rollouts)}")
    cells = sorted({(w, g) for w, g, _ in outcomes[SELECTIONS[0]]}, key=lambda c: (WORLDS.index(c[0]), c[1]))
    lines = [f"Rollouts per iteration: {rollouts.pop()} for every selection.", "",
             "| selection | " + " | ".join(f"{w} ({goal_of[g][0]:g}, {goal_of[g][1]:g})" for w, g in cells) + " | all |",
             "|---|" + "---|" * (len(cells) + 1)]
    for selection in SELECTIONS:
        row = []
        for cell in cells:
            solved = [ok for (w, g, _), ok in outcomes[selection].items() if (w, g) == cell]
            row.append(success_cell(sum(solved), len(solved)))
        solved = list(outcomes[selection].values())
        row.append(success_cell(sum(solved), len(solved)))
        lines.append(f"| {selection} | " + " | ".join(row) + " |")
    lines += ["", "| pair (a vs b) | where | only a | only b | exact McNemar p |", "|---|---|---|---|---|"]
    for a, b in itertools.combinations(SELECTIONS, 2):
        shared = outcomes[a].keys() & outcomes[b].keys()
        for where in (*WORLDS, "all"):
            keys = [k for k in shared if where in ("all", k[0])]
            only_a = sum(outcomes[a][k] and not outcomes[b][k] for k in keys)
            only_b = sum(outcomes[b][k] and not outcomes[a][k] for k in keys)
            lines.append(f"| {a} vs {b} | {where} ({len(keys)}) | {only_a} | {only_b} | {mcnemar(only_a, only_b):.2g} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, required=True, help="one sub-folder per selection")
    parser.add_argument("--budget", type=int, default=512)
    parser.add_argument("--trials", type=int, default=30)
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--report-only", action="store_true", help="only print the table of the runs in --out")
    args = parser.parse_args(argv)
    if not args.report_only:
        run(args.out, args.budget, args.trials, args.jobs)
    text = report(args.out)
    (args.out / "summary.md").write_text(text + "\n")
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
