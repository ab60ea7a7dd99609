"""Helpers of the replay tests that script a node's inputs (test_pinned_replay.py,
test_replay_exact_inputs.py): scans that name themselves, and a log split per cycle."""

from __future__ import annotations

import math

import numpy as np

from uge_mpc_ros.navigator import Scan

MS = 1_000_000


def scan_at(stamp_ms: int) -> Scan:
    """A 360-beam scan whose only return (1 m + stamp / 1000 behind the truck) names its stamp."""
    ranges = np.full(360, np.inf)
    ranges[0] = 1.0 + stamp_ms / 1000.0
    return Scan(ranges, -math.pi, 2 * math.pi / 360, 0.15, 10.0)


def stamp_of(ranges) -> int | None:
    """The stamp (ms) a scan made by ``scan_at`` names; None for another scan (the warm-up's), or
    when fusion made its return invalid (taken for the body)."""
    marker = float(ranges[0])
    return round((marker - 1.0) * 1000.0) if math.isfinite(marker) else None


def per_cycle(log: list) -> list[list]:
    """A log with "|" after each cycle -> one list per cycle."""
    out, current = [], []
    for item in log:
        if item == "|":
            out.append(current)
            current = []
        else:
            current.append(item)
    return out


def hold_back(arrived: list, held: list, late: bool) -> tuple[list, list]:
    """(delivered now, held back): a late cycle gets nothing, its messages arrive with the next."""
    return ([], arrived) if late else (held + arrived, [])
