"""fake_lidar_node's parameters come from the simulator's config dataclasses (sim/fake_lidar_config.py)."""

from __future__ import annotations

import re

# (parameter, probe) -> the outcome now, where it differs from the hand-written table on purpose.
DELIBERATE: dict[tuple[str, str], str] = {}


def same_outcome(got: str, expected: str) -> bool:
    """Equal, but for the list of shipped worlds in a world error (it grows with the worlds)."""
    shipped = lambda text: re.sub(r"shipped: [^)]*", "shipped: ...", text)  # noqa: E731
    return shipped(got) == shipped(expected)
