"""heap.keep_freed_memory: a step's large temporaries reuse freed heap memory (no page faults)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

CODE = """
import json, resource, numpy as np
from uge_mpc_ros import heap
from uge_mpc_ros.controllers import make_controller
make_controller("mppi")  # a controller sets it up
def faults():
    return resource.getrusage(resource.RUSAGE_SELF).ru_minflt
def iteration():  # six 1.2 MB arrays made and freed together, as an iteration's candidates are
    arrays = [np.ones(150_000) for _ in range(6)]
    del arrays
for _ in range(3):
    iteration()
start = faults()
for _ in range(40):
    iteration()
print(json.dumps([heap._state, faults() - start]))
"""


def _run(**env: str) -> tuple[bool, int]:
    clean = {k: v for k, v in os.environ.items() if not k.startswith("MALLOC_") and k != "UGE_MPC_KEEP_HEAP"}
    run = subprocess.run([sys.executable, "-c", CODE], capture_output=True, text=True, timeout=300,
                         env={**clean, **env})
    assert run.returncode == 0, run.stderr
    state, faults = json.loads(run.stdout.splitlines()[-1])
    return state, faults


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc malloc")
def test_freed_blocks_are_reused_without_page_faults_and_the_switch_turns_it_off():
    kept, kept_faults = _run()
    off, off_faults = _run(UGE_MPC_KEEP_HEAP="0")
    env, env_faults = _run(MALLOC_TRIM_THRESHOLD_="131072")
    assert kept is True and off is False and env is False
    # 40 rounds of 7.2 MB in fresh pages are ~70,000 faults; reused heap: (almost) none.
    assert kept_faults < 200 and off_faults > 10_000
    assert env_faults > 10_000  # the environment's own setting is kept
