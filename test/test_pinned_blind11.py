"""Regression tests for the eleventh blind mutation round (tools/mutants_blind11.py,
docs/results/mutation_blind11.json): the numerical core and the navigator path.

The list was committed (4bb7503, 04:12:14 UTC) before anything under test/ was read; this file
was written afterwards, kept outside the worktree while the round ran (so that it judged no
mutant of the run), and pins the mutants that survived the suite as it was. Each test asserts a
value worked out by hand or a property the documentation (a docstring, a comment, an error
message's promise, a parameter's description or range) states, and fails on the named mutant.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from uge_mpc_ros.bench import tune_space
from uge_mpc_ros.controllers import make_config
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.frames import TransformTree

from tool_module import load_tool


def _tool(name: str):
    return load_tool(name)


# -- numerical core ------------------------------------------------------------------------------
def test_b11_paired_demo_a_tie_in_monitor_stops_is_neither_fewer_nor_more():
    """b11_paired_demo_fewer_ties: the docstring's sign test is over "the runs that had fewer /
    more" stops; a run with as many stops in both reports is neither."""
    tool = _tool("paired_demo_reports")

    def row(world, seed, stops):
        return {"world": world, "seed": seed, "outcome": "arrived", "monitor_stops": stops, "arrival_s": 10.0,
                "recoveries": {"no_solution": 0, "hold": 0}}

    base = {(w, s): row(w, s, n) for w, s, n in (("a", 0, 2), ("a", 1, 3), ("b", 0, 0))}
    other = {(w, s): row(w, s, n) for w, s, n in (("a", 0, 2), ("a", 1, 1), ("b", 0, 0))}
    c = tool.compare(base, other)
    assert (c["fewer_stops"], c["more_stops"]) == (1, 0)  # only ("a", 1) differs
    assert c["p_stops"] == 1.0  # one discordant run: p = min(1, 2 * 1/2)


def test_b11_a_split_that_overspends_by_the_plan_rollout_is_not_offered():
    """b11_tune_splits_plan_not_counted: the splits fit "N particles + K iterations x (N - 1) x M
    candidates + L MPPI samples + 1 plan <= budget" with M >= 1 (bench/tune_space.py). By hand:
    6/8/16 spends 6 + 8 x 5 + 16 + 1 = 63 rollouts and 10/4/16 spends 10 + 4 x 9 + 16 + 1 = 63: both
    fit a budget of 63 (16 = a quarter of it, rounded), neither fits 62 (16 = a quarter of 62)."""
    from uge_mpc_ros.bench.settings import method_settings

    assert {"6/8/16", "10/4/16"} <= set(tune_space.uge_splits(63))
    assert not {"6/8/16", "10/4/16"} & set(tune_space.uge_splits(62))
    for budget in (62, 63, 92, 94, 109, 110, 164):  # budgets where some split lands next to the boundary
        for label in tune_space.uge_splits(budget):
            cfg = make_config("uge", **method_settings("uge", budget,
                                                       overrides=tune_space.to_overrides("uge", {"split": label})))
            assert cfg.candidates >= 1 and cfg.rollouts_per_step()[0] <= budget, (budget, label)


def test_b11_port_65536_is_refused_as_malformed_before_any_connection():
    """b11_backends_port_65536: TCP ports are 1..65535; check_address promises one clear line
    ('expected HOST:PORT') for a malformed address instead of what the socket layer raises."""
    from uge_mpc_ros.bench import backends

    for address in ("127.0.0.1:65536", "ray://127.0.0.1:65536"):
        with pytest.raises(ValueError, match="expected HOST:PORT"):
            backends.check_address(address)


def test_b11_the_ray_backend_gets_the_threads_asked_for():
    """b11_backends_threads_not_passed (the lead's resumed run): ``--threads`` is passed on to the
    backend, whose every trial "is one task of ``threads`` CPUs" (bench/backends.py)."""
    pytest.importorskip("ray")
    from uge_mpc_ros.bench import backends

    backend = backends.make_backend("ray", None, 4, 2)
    assert (backend.num_cpus, backend.threads) == (4, 2)


def test_b11_tuning_a_missing_noise_component_keeps_its_own_default():
    """b11_tune_steer_default_speed (the lead's resumed run): to_overrides fills the component not
    tuned with the shared sampling-noise default of that component (SamplerConfig.noise_std: 1 m/s,
    10 deg)."""
    default_v, default_steer = make_config("mppi").noise_std
    assert default_steer == pytest.approx(math.radians(10.0))
    assert tune_space.to_overrides("mppi", {"noise_std_v": 1.5})["noise_std"] == [1.5, pytest.approx(default_steer)]
    assert tune_space.to_overrides("mppi", {"noise_std_steer": 0.2})["noise_std"] == [pytest.approx(default_v), 0.2]


def _open_world(goal, goal_radius=0.25, circles=()):
    from uge_mpc_ros.world import World

    return World.from_dict({"name": "open", "bounds": [0.0, 0.0, 20.0, 20.0], "start": [5.0, 10.0, 0.0],
                            "goals": [list(goal)], "goal_radius": goal_radius,
                            "obstacles": {"circles": [list(c) for c in circles], "polygons": []}})


def test_b11_a_start_closer_than_the_margin_has_no_path_with_that_margin():
    """b11_world_check_start_true_footprint: "The footprint keeps at least ``margin`` metres from
    obstacles and walls at every sample", and the path's samples begin at the start: a start
    nearer than ``margin`` to an obstacle has no such path (and a returned path's clearance, the
    true footprint's, is never below the margin)."""
    from uge_mpc_ros.world_check import shortest_feasible_path

    vehicle = VehicleConfig()
    world = _open_world((12.0, 10.0), circles=[(4.2, 10.0, 0.3)])  # a post just behind the truck
    start_clearance = float(world.clearance(np.asarray(world.start, float), vehicle))
    assert 0.2 < start_clearance < 0.5
    loose = shortest_feasible_path(world, vehicle, 0, margin=start_clearance - 0.02)
    assert loose is not None and loose.min_clearance >= start_clearance - 0.02 - 1e-9
    for margin in (start_clearance + 0.02, start_clearance + 0.08):
        found = shortest_feasible_path(world, vehicle, 0, margin=margin)
        assert found is None or found.min_clearance >= margin - 1e-9, (margin, found and found.min_clearance)


# -- navigator path ------------------------------------------------------------------------------


def test_b11_no_path_longer_than_max_length_is_returned():
    """b11_world_check_max_length_parent (the lead's resumed run): "Returns None if no path of at most ``max_length``
    exists": a returned path is never longer than ``max_length``, also when a coarse lattice
    (2 m primitives sampled every metre) enters the goal region well inside its last primitive."""
    from uge_mpc_ros.world_check import shortest_feasible_path

    vehicle = VehicleConfig()
    world = _open_world((7.0, 13.0), goal_radius=1.0)
    coarse = {"step": 2.0, "sample_spacing": 1.0}
    free = shortest_feasible_path(world, vehicle, 0, **coarse)
    assert free is not None
    for cut in (0.05, 0.2, 0.5, 0.8):
        limit = free.length - cut
        found = shortest_feasible_path(world, vehicle, 0, max_length=limit, **coarse)
        assert found is None or found.length <= limit + 1e-9, (limit, found and found.length)


def test_b11_the_adaptive_choice_moves_its_average_by_alpha_toward_a_new_timing():
    """b11_kernels_adaptive_average_swapped (the lead's resumed run): AdaptiveChoice keeps "the moving average of seconds
    per unit of work": a new timing moves the average by ``alpha`` (0.25, the default) of the
    difference. By hand: parallel timed at 1 s per unit, serial at 2; a parallel call of 3 s gives
    1 + 0.25 x 2 = 1.5 (still the faster variant), not 2.5."""
    from uge_mpc_ros import kernels

    class Clock:
        now = 0.0

        def __call__(self):
            return self.now

    clock = Clock()
    choice = kernels.AdaptiveChoice(clock=clock)
    assert choice.alpha == 0.25
    durations = {"serial": [9.0, 2.0, 2.0], "parallel": [9.0, 1.0, 3.0, 1.0]}  # first of each not counted
    calls: list[str] = []

    def kernel(name):
        def run():
            calls.append(name)
            clock.now += durations[name].pop(0)
        return run

    for _ in range(6):
        choice.run("pairs", 1.0, kernel("serial"), kernel("parallel"), ())
    assert calls == ["parallel", "parallel", "serial", "serial", "parallel", "parallel"]
    stats = choice.stats[("pairs", 1)]
    assert stats.rate[0] == pytest.approx(2.0)
    assert stats.rate[1] == pytest.approx(1.5 + 0.25 * (1.0 - 1.5))  # 1.5 after the 3 s call, then 1 s


def test_b11_a_dynamic_transform_with_the_same_stamp_replaces_the_one_held():
    """b11_frames_same_stamp_dropped (the lead's resumed run): the tree keeps the latest transform of each child frame and
    drops only an older dynamic one ("an older dynamic transform: the newer one stays"); the same
    stamp again is not older (an unstamped publisher sends 0 every time)."""
    tree = TransformTree()
    tree.set("odom", "base_link", (1.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0), 5)
    tree.set("odom", "base_link", (2.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0), 5)
    np.testing.assert_allclose(tree.lookup("odom", "base_link").translation, [2.0, 0.0, 0.0])
    tree.set("odom", "base_link", (3.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0), 4)  # older: ignored
    np.testing.assert_allclose(tree.lookup("odom", "base_link").translation, [2.0, 0.0, 0.0])
    unstamped = TransformTree()
    for x in (1.0, 2.0, 3.0):
        unstamped.set("map", "odom", (x, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
    np.testing.assert_allclose(unstamped.lookup("map", "odom").translation, [3.0, 0.0, 0.0])


def test_b11_a_scan_of_only_invalid_beams_is_empty_not_blind():
    """b11_scan_fusion_invalid_is_blind: a blind scan is one whose every *valid* beam reads "no
    return" after near returns; a scan without a single valid beam (all NaN) is counted as
    "without a valid beam" (empty_scans), not as blind, and neither is fused nor fresh."""
    from uge_mpc_ros.frames import PlanarMount
    from uge_mpc_ros.input_gate import Scan
    from uge_mpc_ros.local_map import LocalMapConfig, RollingCostmap
    from uge_mpc_ros.scan_fusion import ScanFusion

    inc = 2 * math.pi / 360

    def scan(ranges):
        return Scan(np.asarray(ranges, float), -math.pi, inc, 0.15, 10.0, -math.pi + 359 * inc)

    wall = np.full(360, np.inf)
    wall[170:191] = 3.0
    faults: list[str] = []
    fusion, local = ScanFusion(faults), RollingCostmap(LocalMapConfig(), VehicleConfig())
    mount = PlanarMount.forward(0.0)
    assert fusion.fuse([(k * 1_000_000, scan(wall), np.zeros(3)) for k in range(3)], 10_000_000, local, mount) == 3
    assert local.occupied.any()
    assert fusion.fuse([(5_000_000, scan(np.full(360, np.nan)), np.zeros(3))], 10_000_000, local, mount) == 0
    assert (fusion.empty_scans, fusion.blind_scans) == (1, 0)
    assert faults[-1] == "scan without a valid beam (360 beams)"
    assert fusion.last_scan_ns == 2_000_000  # not fresh


def test_b11_a_pooled_beam_is_its_groups_nearest_return_whatever_else_the_group_holds():
    """b11_scan_fusion_pool_unmasked (the lead's resumed run): "Groups of ``k`` beams -> one: its nearest return
    (conservative), else no return (inf) if any beam had none, else invalid (NaN)": an invalid
    beam (NaN, or below range_min) beside a return does not hide the return."""
    from uge_mpc_ros.scan_fusion import _classes, _pooled

    ranges = np.array([math.nan, 2.0, math.inf,   # a return beside an invalid beam and a no-return
                       0.05, 3.0, 12.0,           # below range_min, a return, beyond range_max
                       math.nan, math.nan, math.inf,
                       math.nan, 0.0, math.nan])
    hit, no_return = _classes(ranges, 0.15, 10.0)
    pooled = _pooled(ranges, hit, no_return, 3)
    assert pooled[:3].tolist() == [2.0, 3.0, math.inf] and math.isnan(pooled[3])


def test_b11_a_scan_listed_with_a_negative_time_increment_is_deskewed_too():
    """b11_gate_negative_time_increment: a sweep's beams are fused from the poses of their own
    times whichever way the scan is listed (scan_problem takes |time_increment|; beam_times runs a
    negative one backwards): admitted at speed, a reversed listing gets segment poses, its first
    entry's from the end of the sweep."""
    from dataclasses import replace

    from uge_mpc_ros.input_gate import GateConfig, InputGate, Scan
    from uge_mpc_ros.odometry import TrackConfig

    ms, n, sweep = 1_000_000, 360, 0.1
    gate = InputGate(GateConfig(TrackConfig(gap_s=0.5), 0.5, 0.1), [], lambda: None)
    for k in range(31):  # 4 m/s straight ahead, odometry at 100 Hz
        gate.on_odom(k * 10 * ms, np.array([0.04 * k, 0.0, 0.0]))
    forward = Scan(np.full(n, 5.0), -math.pi, 2 * math.pi / n, 0.15, 10.0, time_increment=sweep / n)
    admitted = {}
    for name, s in (("forward", forward), ("reversed", replace(forward, time_increment=-sweep / n))):
        gate.begin_cycle(250 * ms)
        gate.on_scan(100 * ms, s)
        [(_, _, poses)] = list(gate.take_scans(250 * ms))
        admitted[name] = np.asarray(poses)
    assert admitted["forward"].ndim == 2 and admitted["reversed"].shape == admitted["forward"].shape
    np.testing.assert_allclose(admitted["reversed"][0], admitted["forward"][-1], atol=2e-3)
    np.testing.assert_allclose(admitted["reversed"][-1], admitted["forward"][0], atol=2e-3)
    assert admitted["reversed"][0][0] == pytest.approx(0.4 + 4.0 * sweep, abs=0.01)  # the sweep's end


def test_b11_the_odometry_jump_limit_counts_a_reverse_faster_than_forward():
    """b11_nav_track_speed_forward_only: the tracker's jump limits are "by what the vehicle can
    do": its fastest speed either way, here 3 m/s backwards with v_max 1 m/s."""
    from uge_mpc_ros.navigator import NavigatorSettings

    vehicle = VehicleConfig(allow_reverse=True, v_min=-3.0, v_max=1.0)
    track = NavigatorSettings(vehicle=vehicle).track
    assert track.speed_max == pytest.approx(3.0)
    assert track.yaw_rate_max == pytest.approx(3.0 * math.tan(vehicle.max_steer) / vehicle.wheelbase)


