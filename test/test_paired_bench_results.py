"""tools/paired_bench_results.py: paired figures of two `bench mpc` results files (docs/results.md)."""

import json
from pathlib import Path

import pytest

from tool_module import load_tool

tool = load_tool("paired_bench_results")


def trial(method, world, run, reason, time=None, stops=0):
    return {"method": method, "world": world, "run": run, "success": reason == "goal", "reason": reason,
            "sim_time_s": time if time is not None else 60.0, "emergency_stops": stops}


def write(path: Path, trials) -> Path:
    path.mkdir()
    (path / "results.json").write_text(json.dumps({"meta": {}, "trials": trials}))
    return path


def test_trials_pair_on_method_world_and_run_only(tmp_path) -> None:
    base = write(tmp_path / "base", [
        trial("uge", "w1", 0, "goal", 9.0, stops=2), trial("uge", "w1", 1, "time_limit", stops=1),
        trial("uge", "w2", 0, "goal", 11.0), trial("uge", "w3", 0, "goal", 5.0),  # w3 has no partner
        trial("mppi", "w1", 0, "collision")])
    other = write(tmp_path / "other", [
        trial("uge", "w2", 0, "goal", 10.0), trial("uge", "w1", 1, "goal", 12.0),
        trial("uge", "w1", 0, "time_limit", stops=5), trial("mppi", "w1", 0, "goal", 8.0)])
    rows = {r["method"]: r for r in tool.compare(tool.load(base), tool.load(other / "results.json"))}
    uge, mppi = rows["uge"], rows["mppi"]
    assert (uge["n"], uge["base"], uge["other"], uge["lost"], uge["gained"]) == (3, 2, 2, 1, 1)
    assert uge["p"] == pytest.approx(1.0) and uge["emergency_stops"] == [3, 5]
    assert uge["median_arrival_s"] == [11.0, 10.0]  # w2 run 0 only: the one both arrived in
    assert mppi["collisions"] == [1, 0] and (mppi["lost"], mppi["gained"]) == (0, 1)
    assert mppi["median_arrival_s"] == [None, None]
    assert "lost 1 / gained 1" in tool.describe(uge)


def test_the_test_is_exact_mcnemar(tmp_path) -> None:
    """Five trials gained, none lost: p = 2 * 0.5^5."""
    base = write(tmp_path / "b", [trial("uge", f"w{i}", 0, "time_limit") for i in range(5)])
    other = write(tmp_path / "o", [trial("uge", f"w{i}", 0, "goal", 9.0) for i in range(5)])
    (row,) = tool.compare(tool.load(base), tool.load(other))
    assert row["p"] == pytest.approx(2 / 32) and row["other_interval"][0] > 0.5
