"""fake_lidar_node's parameters, end to end: the node built in a process of its own with each probe
value (tools/fake_lidar_param_snapshot.py, about 500 starts) declares and refuses exactly what the
hand-written table did (test/ros/data/fake_lidar_params_before.json, recorded from it), apart from
the deliberate changes listed in test/test_fake_lidar_params.py."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from uge_mpc_ros.ros import dds_env

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "test"))

from test_fake_lidar_params import DELIBERATE, same_outcome  # noqa: E402

SNAPSHOT = ROOT / "test/ros/data/fake_lidar_params_before.json"


def test_the_node_declares_and_refuses_what_the_hand_written_table_did(domain_id, tmp_path):
    run = subprocess.run([sys.executable, str(ROOT / "tools/fake_lidar_param_snapshot.py")], cwd=ROOT,
                         env=dds_env.child_env(domain_id), capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr[-2000:]
    old, new = json.loads(SNAPSHOT.read_text()), json.loads(run.stdout)
    assert set(new) == set(old), (sorted(set(old) - set(new)), sorted(set(new) - set(old)))
    for name, was in old.items():
        now = new[name]
        for key in ("default", "type", "low", "high", "read_only", "description"):
            assert now[key] == was[key], (name, key, was[key], now[key])
        assert now["refusals"].keys() == was["refusals"].keys(), name
        for label, probe in was["refusals"].items():
            expected = DELIBERATE.get((name, label), probe["outcome"])
            assert same_outcome(now["refusals"][label]["outcome"], expected), (name, label, now["refusals"][label])
