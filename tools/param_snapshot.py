"""Snapshot of the node's parameter table: names, defaults, ranges, descriptions, read-only flags
and the refusal reasons at and beyond each range's ends.

test/ros/data/params_before_issue15.json was written once by this script from the hand-written
table that issue 15 replaced (commit f1be2eb, `git archive f1be2eb | tar -x -C /tmp/old`, then
`python tools/param_snapshot.py` there); test/test_param_meta.py runs it on the generated table
and compares. Do not regenerate the file from the current code (that would bless any change):
a deliberate change of a name, default or range is edited into the JSON by hand, in the commit
that makes it.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from uge_mpc_ros.kernels import available_cores  # noqa: E402
from uge_mpc_ros.ros import params  # noqa: E402


def _plain(value):
    return list(value) if isinstance(value, tuple) else value


def _outcome(fn, *args) -> str:
    try:
        fn(*args)
    except ValueError as exc:  # BudgetError is one
        return f"{type(exc).__name__}: {exc}"
    return "ok"


def probes(spec) -> dict[str, object]:
    """Values to try: each end of the range, just beyond it, and a wrong-typed or odd value."""
    d = spec.default
    if isinstance(d, bool):
        return {"flip": not d}
    if isinstance(d, str):
        return {"bogus": "bogus", "empty": ""}
    if isinstance(d, tuple):
        return {"short": list(d[:-1]), "negative": [-1.0] * len(d), "nan": [math.nan] * len(d)}
    out: dict[str, object] = {}
    if spec.low is not None:
        step = 1 if isinstance(d, int) else max(1e-9, 1e-6 * (abs(spec.high) + abs(spec.low)))
        kind = int if isinstance(d, int) else float
        out.update(low=kind(spec.low), high=kind(spec.high), below=kind(spec.low - step),
                   above=kind(spec.high + step))
    return out


def snapshot() -> dict:
    table = {}
    for spec in params.SPECS:
        default = spec.default
        if spec.name == "threads":
            assert default == available_cores()
            default = "available_cores()"
        entry = {"default": _plain(default), "type": type(spec.default).__name__, "low": spec.low,
                 "high": spec.high, "read_only": spec.read_only, "description": spec.description,
                 "refusals": {}}
        for label, value in probes(spec).items():
            checked = _outcome(params.check_value, spec, value)
            built = _outcome(params.settings_from_values, {spec.name: value})
            entry["refusals"][label] = {"value": value, "check_value": checked, "settings": built}
        table[spec.name] = entry
    return table


if __name__ == "__main__":
    json.dump(snapshot(), sys.stdout, indent=1, sort_keys=False, allow_nan=True)
    sys.stdout.write("\n")
