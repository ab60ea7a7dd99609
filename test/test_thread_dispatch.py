"""When the kernels launch threads: the work threshold, the adaptive plain/parallel choice and the
OpenMP wait policy (issue 13). Results never depend on the choice (test_threads.py); these tests
check the choice itself, on a scripted clock (no wall-clock assertions)."""

from __future__ import annotations

import numpy as np
import pytest

from uge_mpc_ros import kernels


class ScriptedClock:
    """A clock that advances only when a fake kernel 'runs' for a scripted time."""

    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


def _fake_kernels(clock: ScriptedClock, cost: dict[str, float], calls: list[str]):
    def make(name):
        def kernel(x):
            calls.append(name)
            clock.now += cost[name]
            return name, x
        return kernel
    return make("serial"), make("parallel")


def _choice(explore: int = 8):
    clock = ScriptedClock()
    return kernels.AdaptiveChoice(explore=explore, alpha=0.5, clock=clock), clock


def _positions(calls: list[str], variant: str) -> list[int]:
    return [i + 1 for i, c in enumerate(calls) if c == variant]


def test_the_faster_variant_is_chosen_after_both_were_measured():
    choice, clock = _choice(explore=8)
    cost = {"serial": 100e-6, "parallel": 60e-6}
    calls: list[str] = []
    serial, parallel = _fake_kernels(clock, cost, calls)
    for _ in range(40):
        assert choice.run("pairs", 200.0, serial, parallel, (1,))[1] == 1  # the kernel's own result
    # parallel twice (the first not counted: it may compile), serial twice, then the faster one;
    # the slower one re-tried after 8 calls, then after 16 (it lost again), then after 32
    assert calls[:4] == ["parallel", "parallel", "serial", "serial"]
    assert _positions(calls, "serial") == [3, 4, 5 + 8, 5 + 8 + 16]
    assert choice.parallel_share() == {("pairs", 8): True}


def test_a_slower_parallel_variant_is_dropped_and_retried_ever_less_often():
    choice, clock = _choice(explore=10)
    cost = {"serial": 50e-6, "parallel": 400e-6}  # a loaded machine: the worker waits for a core
    calls: list[str] = []
    serial, parallel = _fake_kernels(clock, cost, calls)
    for _ in range(200):
        choice.run("pipeline", 100.0, serial, parallel, (0,))
    assert _positions(calls, "parallel") == [1, 2, 15, 15 + 20, 35 + 40, 75 + 80]
    assert choice.parallel_share() == {("pipeline", 7): False}
    for _ in range(2000):  # the interval stops growing at max_explore
        choice.run("pipeline", 100.0, serial, parallel, (0,))
    gaps = np.diff(_positions(calls, "parallel"))
    assert gaps.max() == choice.max_explore == 256


def test_the_choice_follows_a_change_of_load():
    """Parallel wins while a core is free, loses when the machine gets busy, wins again after."""
    choice, clock = _choice(explore=4)
    cost = {"serial": 100e-6, "parallel": 55e-6}
    calls: list[str] = []
    serial, parallel = _fake_kernels(clock, cost, calls)
    def phase(n):
        start = len(calls)
        for _ in range(n):
            choice.run("footprint", 300.0, serial, parallel, (0,))
        tail = calls[start + n // 2:]
        return tail.count("parallel") / len(tail)
    assert phase(100) > 0.9
    cost["parallel"] = 300e-6
    assert phase(300) < 0.1
    cost["parallel"] = 55e-6
    assert phase(600) > 0.9


def test_the_first_call_of_each_variant_is_not_counted():
    """A first call that compiled (seconds) must not keep a faster variant out for good."""
    choice, clock = _choice()
    cost = {"serial": 100e-6, "parallel": 2.0}  # the first parallel call compiles
    calls: list[str] = []
    serial, parallel = _fake_kernels(clock, cost, calls)
    choice.run("rollout", 100.0, serial, parallel, (0,))
    cost["parallel"] = 40e-6
    for _ in range(20):
        choice.run("rollout", 100.0, serial, parallel, (0,))
    assert choice.parallel_share() == {("rollout", 7): True}


def test_size_classes_and_kernels_are_chosen_separately():
    choice, clock = _choice()
    calls: list[str] = []
    cost = {"serial": 0.0, "parallel": 0.0}
    serial, parallel = _fake_kernels(clock, cost, calls)
    for work, name, s, p in ((100.0, "pairs", 10e-6, 50e-6), (2000.0, "pairs", 2000e-6, 1100e-6),
                             (2000.0, "pipeline", 1000e-6, 1500e-6)):
        for _ in range(12):
            cost.update(serial=s, parallel=p)
            choice.run(name, work, serial, parallel, (0,))
    assert choice.parallel_share() == {("pairs", 7): False, ("pairs", 11): True, ("pipeline", 11): False}


@pytest.fixture
def two_threads(monkeypatch):
    if not kernels.HAVE_NUMBA or kernels.max_threads() < 2:
        pytest.skip("numba with at least 2 threads needed")
    kernels.set_threads(2)
    yield
    kernels.set_threads(1)
    kernels.set_adaptive(True)


def _record_dispatch(monkeypatch) -> list[tuple[str, float, str]]:
    """(kernel, estimated work, variant run) of every call that passed the work threshold."""
    seen: list[tuple[str, float, str]] = []
    real = kernels.AdaptiveChoice.run
    def run(self, name, work, serial, parallel, args):
        out = real(self, name, work, serial, parallel, args)
        seen.append((name, work, "run"))
        return out
    monkeypatch.setattr(kernels.AdaptiveChoice, "run", run)
    return seen


def test_a_plans_footprint_and_small_batches_stay_on_the_calling_thread(two_threads, monkeypatch):
    """The work estimate, not the item count, decides: 81 states of one plan (~2 us) never pay
    for a launch (~80 us here); 2048 MPPI samples x 80 steps do."""
    monkeypatch.setattr(kernels, "_choice", kernels.AdaptiveChoice())
    seen = _record_dispatch(monkeypatch)
    offsets = np.array([-0.2, 0.0, 0.2])
    padded = np.zeros((12, 12))
    kernels.footprint_cost_flat(np.zeros((81, 3)), padded, 0.0, 0.0, 0.1, offsets, np.empty(81))
    assert seen == []
    kernels.footprint_cost_flat(np.zeros((2048 * 81, 3)), padded, 0.0, 0.0, 0.1, offsets, np.empty(2048 * 81))
    assert [s[0] for s in seen] == ["footprint"]
    assert seen[0][1] == pytest.approx(2048 * 81 * 3 * kernels.US_PER_FOOTPRINT_CIRCLE)
    controls = np.zeros((6, 80, 2))
    kernels.rollout_flat(np.zeros(3), controls, 0.05, 0.5, np.empty((6, 81, 3)))  # ~9 us
    assert len(seen) == 1


def test_without_adaptive_every_call_above_the_threshold_runs_in_parallel(two_threads, monkeypatch):
    calls: list[str] = []
    monkeypatch.setattr(kernels, "_rollout_parallel", lambda *a: calls.append("parallel"))
    monkeypatch.setattr(kernels, "_rollout_serial", lambda *a: calls.append("serial"))
    monkeypatch.setattr(kernels, "_choice", kernels.AdaptiveChoice(clock=ScriptedClock()))  # a tie: both 0 s
    kernels.set_adaptive(False)
    for _ in range(6):
        kernels.rollout_flat(np.zeros(3), np.zeros((300, 80, 2)), 0.05, 0.5, None)
    assert calls == ["parallel"] * 6
    kernels.set_adaptive(True)
    calls.clear()
    for _ in range(6):
        kernels.rollout_flat(np.zeros(3), np.zeros((300, 80, 2)), 0.05, 0.5, None)
    assert "serial" in calls and calls[0] == "parallel"


def test_omp_wait_policy_defaults_are_set_before_the_runtime_loads_and_respect_the_environment():
    """kernels.py bounds the OpenMP worker's spin (GOMP_SPINCOUNT) unless the environment chose a
    policy itself; checked in fresh processes (the runtime reads it once)."""
    import json
    import os
    import subprocess
    import sys

    code = "import json, os; import uge_mpc_ros.kernels; print(json.dumps([os.environ.get(k) for k in ('OMP_WAIT_POLICY', 'GOMP_SPINCOUNT')]))"
    env = {k: v for k, v in os.environ.items() if k not in ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT")}
    def run(**extra):
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300,
                             env={**env, **extra})
        assert out.returncode == 0, out.stderr
        return json.loads(out.stdout.splitlines()[-1])
    assert run() == ["PASSIVE", str(kernels.DEFAULT_SPINCOUNT)]
    assert run(OMP_WAIT_POLICY="ACTIVE") == ["ACTIVE", None]  # the user's policy, no spin bound added
    assert run(GOMP_SPINCOUNT="0") == ["PASSIVE", "0"]


def test_adaptive_choice_can_be_switched_off_from_the_environment():
    import os
    import subprocess
    import sys

    code = "from uge_mpc_ros import kernels; print(kernels.adaptive)"
    for value, expected in (("0", "False"), ("off", "False"), ("1", "True"), (None, "True")):
        env = {k: v for k, v in os.environ.items() if k != "UGE_MPC_ADAPTIVE_THREADS"}
        if value is not None:
            env["UGE_MPC_ADAPTIVE_THREADS"] = value
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, env=env)
        assert out.returncode == 0, out.stderr
        assert out.stdout.strip().splitlines()[-1] == expected, value


def test_latency_report_says_how_threads_were_launched(tmp_path, two_threads):
    import json

    from uge_mpc_ros import cli

    out = tmp_path / "latency.json"
    assert cli.main(["latency", "--methods", "mppi", "--budgets", "256", "--repeat", "4", "--warmup", "1",
                     "--horizon", "40", "--threads", "2", "--json", str(out)]) == 0
    threading = json.loads(out.read_text())["threading"]
    assert threading["threads"] == 2 and threading["adaptive"] is True
    assert threading["layer"] in ("omp", "tbb", "workqueue")  # 256 x 40 samples launched a parallel region
    assert threading["OMP_WAIT_POLICY"] is not None  # kernels.py sets one before the runtime loads
