"""tools/paired_demo_reports.py: the paired figures of docs/algorithms-notes.md's monitor-term table."""

import json

import pytest

from tool_module import load_tool

tool = load_tool("paired_demo_reports")


def row(world, seed, outcome, stops, arrival=None, hold=0):
    return {"world": world, "seed": seed, "outcome": outcome, "monitor_stops": stops, "arrival_s": arrival,
            "recoveries": {"no_solution": 0, "hold": hold}}


def test_sign_test_is_the_exact_two_sided_binomial() -> None:
    assert tool.sign_test(0, 0) == 1.0
    assert tool.sign_test(0, 5) == pytest.approx(2 / 32)  # 2 * 0.5^5
    assert tool.sign_test(1, 3) == pytest.approx(2 * 5 / 16)
    assert tool.sign_test(3, 1) == tool.sign_test(1, 3)


def test_compare_pairs_runs_on_world_and_seed_only(tmp_path) -> None:
    base = [row("a", 0, "arrived", 5, 10.0), row("a", 1, "timeout", 2, hold=2), row("b", 0, "arrived", 0, 9.0),
            row("c", 0, "arrived", 1, 8.0)]  # c has no partner: left out
    other = [row("b", 0, "arrived", 1, 7.0), row("a", 1, "arrived", 0, 12.0), row("a", 0, "timeout", 0, hold=1)]
    for name, rows in (("base", base), ("other", other)):
        (tmp_path / name).mkdir()
        (tmp_path / name / "report.json").write_text(json.dumps({"rows": rows}))
    c = tool.compare(tool.load(tmp_path / "base"), tool.load(tmp_path / "other" / "report.json"))
    assert c["runs"] == 3 and c["arrived"] == (2, 2) and (c["lost"], c["gained"]) == (1, 1)
    assert c["monitor_stops"] == (7, 1) and (c["fewer_stops"], c["more_stops"]) == (2, 1)
    assert c["hold_recoveries"] == (2, 1)
    assert c["both_arrived"] == 1 and c["median_arrival_s"] == (9.0, 7.0)
