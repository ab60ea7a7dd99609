"""tools/selection_ablation.py: the table and paired tests it prints from three bench-to folders."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tool_module import load_tool


def _tool():
    return load_tool("selection_ablation")


def _write(out: Path, selection: str, solved: dict[tuple[str, int], list[bool]], rollouts: int = 493) -> None:
    goals = {2: [-6.0, -4.0], 3: [-6.0, 0.0]}
    trials = [{"world": w, "goal_index": g, "goal": goals[g], "seed": s, "success": ok, "rollouts_max": rollouts}
              for (w, g), oks in solved.items() for s, ok in enumerate(oks)]
    (out / selection).mkdir(parents=True)
    (out / selection / "results.json").write_text(json.dumps({"trials": trials}))


def test_the_table_counts_each_cell_and_the_pairs_over_shared_seeds(tmp_path):
    tool = _tool()
    # hellinger solves seeds 0-2 of open goal 3, euclidean seeds 1-3, random none; cluttered goal 2: only euclidean seed 0
    _write(tmp_path, "hellinger", {("to_open", 3): [True, True, True, False], ("to_cluttered", 2): [False] * 4})
    _write(tmp_path, "euclidean", {("to_open", 3): [False, True, True, True], ("to_cluttered", 2): [True] + [False] * 3})
    _write(tmp_path, "random", {("to_open", 3): [False] * 4, ("to_cluttered", 2): [False] * 4})
    text = tool.report(tmp_path)
    rows = {line.split(" | ")[0].strip("| "): line for line in text.splitlines() if line.startswith("| ")}
    assert "(3/4)" in rows["hellinger"] and "(3/8)" in rows["hellinger"]
    assert "to_open (-6, 0)" in text and "to_cluttered (-6, -4)" in text
    # open world: only hellinger seed 0, only euclidean seed 3; cluttered: only euclidean seed 0
    assert "| hellinger vs euclidean | to_open (4) | 1 | 1 | 1 |" in text
    assert "| hellinger vs euclidean | all (8) | 1 | 2 | 1 |" in text
    assert "| hellinger vs random | all (8) | 3 | 0 | 0.25 |" in text


def test_variants_that_spent_different_rollouts_are_refused(tmp_path):
    tool = _tool()
    for selection, rollouts in (("hellinger", 493), ("euclidean", 493), ("random", 133)):
        _write(tmp_path, selection, {("to_open", 3): [True]}, rollouts)
    with pytest.raises(SystemExit, match="different rollouts"):
        tool.report(tmp_path)
