"""Threaded kernels: the parallel variants give bit-identical results for any thread count."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from uge_mpc_ros import kernels
from uge_mpc_ros.actuator import ActuatorModel
from uge_mpc_ros.controllers import make_controller
from uge_mpc_ros.cost import CostConfig
from uge_mpc_ros.costmap import CircleFootprint, Costmap
from uge_mpc_ros.dynamics import BicycleModel, VehicleConfig
from uge_mpc_ros.gaussian import pairwise_log_bhattacharyya, trajectory_covariances

needs_two = pytest.mark.skipif(not kernels.HAVE_NUMBA or kernels.max_threads() < 2,
                               reason="numba with at least 2 threads needed")


@pytest.fixture
def threads():
    """Set the kernels' thread count for one test; back to one thread afterwards."""
    yield kernels.set_threads
    kernels.set_threads(1)


def _inputs():
    rng = np.random.default_rng(11)
    model = BicycleModel(VehicleConfig(), 0.05)
    controls = model.clip(rng.normal([1.5, 0.0], [1.5, 0.4], size=(300, 60, 2)))
    return model, controls, np.array([0.3, -0.2, 2.5])


def _all_kernels() -> dict[str, np.ndarray]:
    """Every per-sample kernel once, through the public functions the controllers call."""
    model, controls, x0 = _inputs()
    vehicle = VehicleConfig()
    states = model.rollout(x0, controls)
    covs = trajectory_covariances(states, controls, model.dt, np.array([0.05, 0.04, 0.002]))
    rng = np.random.default_rng(5)
    occupied = rng.random((120, 160)) < 0.05
    cm = Costmap(occupied, 0.1, (-4.0, -6.0), CircleFootprint.covering(vehicle), outside_cost=1.0)
    actuator = ActuatorModel(vehicle, model.dt, hold=2)
    projected = actuator.project(controls * 1.7, np.array([0.4, 0.1]))
    wrapped = states.copy()
    wrapped[:, :, 2] += np.linspace(0, 3 * math.pi, wrapped.shape[0])[:, None]  # exercise the angle wrap
    c_means, c_covs = wrapped[:48].reshape(6, 8, 61, 3), covs[:48].reshape(6, 8, 61, 6)
    return {"rollout": states, "covariance": covs, "footprint": cm.footprint_cost(states),
            "projection": projected, "pairwise": pairwise_log_bhattacharyya(c_means, c_covs, wrapped[48:80], covs[48:80])}


@needs_two
def test_every_kernel_is_bit_identical_on_one_and_two_threads(threads, monkeypatch):
    monkeypatch.setattr(kernels, "MIN_PARALLEL_ITEMS", 1)
    threads(1)
    one = _all_kernels()
    assert threads(2) == 2
    taken = []
    real = kernels._parallel
    monkeypatch.setattr(kernels, "_parallel", lambda items: taken.append(real(items)) or taken[-1])
    two = _all_kernels()
    assert len(taken) >= 5 and all(taken)  # every kernel went through its prange variant
    for name in one:
        assert np.array_equal(one[name], two[name]), name
        assert np.isfinite(two[name]).all(), name


@needs_two
def test_parallel_variant_equals_serial_variant_of_each_kernel(threads):
    """The two compiled variants directly: same bits (no cross-sample sum inside the prange)."""
    threads(2)
    model, controls, x0 = _inputs()
    for serial, parallel, make_args in (
        (kernels._rollout_serial, kernels._rollout_parallel,
         lambda: (x0, controls, model.dt, model.vehicle.wheelbase, np.empty((300, 61, 3)))),
        (kernels._covariance_serial, kernels._covariance_parallel,
         lambda: (model.rollout(x0, controls), controls, model.dt, 0.05, 0.04, 0.002, np.empty((300, 61, 6)))),
    ):
        assert np.array_equal(serial(*make_args()), parallel(*make_args()))


@pytest.mark.parametrize("method", ["uge", "mppi", "mog_mppi", "svmpc", "log_mppi"])
@needs_two
def test_plans_are_bit_identical_for_one_and_two_threads(threads, open_costmap, method):
    """Fixed seeds: three warm-started steps give the same plans, costs and candidates."""
    def plans(n: int) -> list[np.ndarray]:
        threads(n)
        controller = make_controller(method, VehicleConfig(), CostConfig(lambda_obs=50.0), sample_budget=512,
                                     seed=3, horizon=40)
        out = []
        for _ in range(3):
            plan = controller.step(np.array([0.0, 0.0, 0.3]), open_costmap, np.array([4.0, 2.0]))
            out += [plan.controls, plan.states, np.atleast_1d(plan.cost)]
            if plan.candidates is not None:
                out.append(plan.candidates)
        return out

    one, two = plans(1), plans(2)
    assert len(one) == len(two)
    for a, b in zip(one, two):
        assert np.array_equal(a, b)


def test_thread_count_is_checked_and_capped(threads):
    for bad in (0, -1, 1.5, "2", True, None):
        with pytest.raises(ValueError, match="threads must be an integer >= 1"):
            kernels.check_threads(bad)
    with pytest.raises(ValueError):
        threads(0)
    assert kernels.get_threads() == 1  # the refused value changed nothing
    assert threads(10_000) == kernels.max_threads()
    assert threads(1) == 1


def test_small_batches_stay_on_the_calling_thread(threads):
    threads(2)
    if kernels.max_threads() < 2:
        pytest.skip("one thread only")
    assert not kernels._parallel(kernels.MIN_PARALLEL_ITEMS - 1)
    assert kernels._parallel(kernels.MIN_PARALLEL_ITEMS)
    threads(1)
    assert not kernels._parallel(10 ** 6)


def _python(code: str, **env: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600,
                          env={**os.environ, **env})


@needs_two
def test_parallel_kernels_are_cached_on_disk(tmp_path):
    """cache=True with parallel=True: a second process loads the compiled kernel from the cache."""
    code = ("import json, numpy as np; from uge_mpc_ros import kernels; kernels.set_threads(2);"
            "c = np.zeros((200, 10, 2)); o = np.empty((200, 11, 3));"
            "kernels.rollout_flat(np.zeros(3), c, 0.05, 0.5, o);"
            "s = kernels._rollout_parallel.stats; print(json.dumps([sum(s.cache_hits.values()), sum(s.cache_misses.values())]))")
    first = _python(code, NUMBA_CACHE_DIR=str(tmp_path))
    assert first.returncode == 0, first.stderr
    assert json.loads(first.stdout.splitlines()[-1]) == [0, 1]
    assert any(p.suffix == ".nbc" and "_rollout_parallel" in p.name for p in tmp_path.rglob("*"))
    second = _python(code, NUMBA_CACHE_DIR=str(tmp_path))
    assert second.returncode == 0, second.stderr
    assert json.loads(second.stdout.splitlines()[-1]) == [1, 0]


@needs_two
def test_navigator_warm_up_compiles_every_kernel_the_cycle_uses():
    """A fresh process with 2 threads: after warm_up, a real cycle compiles nothing more."""
    code = """
import json, math, numpy as np
from uge_mpc_ros import kernels
from uge_mpc_ros.navigator import Navigator, NavigatorSettings, Scan
kernels.set_threads(2)
def compiled():
    return {n: len(getattr(kernels, n).signatures) for n in dir(kernels)
            if hasattr(getattr(kernels, n), "signatures")}
nav = Navigator(NavigatorSettings())
nav.warm_up()
after_warm_up = compiled()
nav.set_goal(np.array([5.0, 1.0]))
ranges = np.full(360, np.inf); ranges[170:191] = 2.5
for k in range(3):
    nav.on_odom(k * 100_000_000, np.array([0.05 * k, 0.0, 0.0]))
    nav.on_scan(k * 100_000_000, Scan(ranges, -math.pi, 2 * math.pi / 360, 0.15, 10.0))
    status = nav.cycle(k * 100_000_000 + 20_000_000).status
print(json.dumps([after_warm_up, compiled(), status]))
"""
    run = _python(code)
    assert run.returncode == 0, run.stderr
    warm, cycled, status = json.loads(run.stdout.splitlines()[-1])
    assert status == "driving"
    assert warm == cycled
    assert warm["_pipeline_parallel"] >= 1 and warm["_pairs_parallel"] >= 1  # the threaded paths ran


def test_node_parameter_threads_defaults_to_the_cores_and_refuses_below_one():
    from uge_mpc_ros.ros.params import SPEC_BY_NAME, check_value, settings_from_values

    spec = SPEC_BY_NAME["threads"]
    assert spec.default == len(os.sched_getaffinity(0)) and spec.read_only
    assert check_value(spec, 2) == 2
    for bad in (0, -1, 1.5):
        with pytest.raises(ValueError, match="threads"):
            check_value(spec, bad)
    settings_from_values({"threads": 2})  # a node parameter: not part of the navigator settings


@pytest.mark.parametrize("command", [["latency", "--methods", "mppi", "--budgets", "64", "--repeat", "1"],
                                     ["trajopt", "--max-iters", "1"], ["replay", "no_such_bag"]])
def test_cli_threads_below_one_is_one_line_and_exit_2(command, capsys, tmp_path):
    from uge_mpc_ros import cli

    assert cli.main([*command, "--threads", "0"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "threads must be an integer >= 1, got 0" in err[0]


def test_latency_runs_with_the_requested_threads_and_says_so(tmp_path, threads):
    from uge_mpc_ros import cli

    out = tmp_path / "latency.json"
    assert cli.main(["latency", "--methods", "mppi", "--budgets", "128", "--repeat", "4", "--warmup", "1",
                     "--horizon", "20", "--threads", "2", "--json", str(out)]) == 0
    report = json.loads(out.read_text())
    assert report["config"]["threads"] == min(2, kernels.max_threads()) == kernels.get_threads()


def _forked_rollout(_):
    kernels.set_threads(2)
    model, controls, x0 = _inputs()
    return model.rollout(x0, controls)


@needs_two
def test_a_process_forked_after_the_pool_started_runs_the_plain_variants(threads, monkeypatch):
    """GNU OpenMP aborts a forked child that launches a parallel region ('fork() called from a
    process already using GNU OpenMP'): bench workers forked by a process that ran threaded
    kernels must not, and still give the same results."""
    import multiprocessing

    monkeypatch.setattr(kernels, "MIN_PARALLEL_ITEMS", 1)
    threads(2)
    here = _forked_rollout(None)  # starts the pool in this process
    pool = multiprocessing.get_context("fork").Pool(1)
    try:
        there = pool.map_async(_forked_rollout, [0]).get(timeout=120)[0]
    finally:  # close + join (sentinels), not terminate: SIGTERM may be handled in the child
        pool.close()
        pool.join()
    assert np.array_equal(here, there)
