"""Regression tests for the seventeenth blind mutation round (tools/mutants_blind17.py,
docs/results/mutation_blind17.json).

The list was committed (e440394, cherry-picked as c28acfb) by a helper who read nothing under
test/; the round ran on a detached copy of that commit while this file was written in the main
tree. Each test asserts a property a docstring or comment states and fails on the named mutant.
"""

from __future__ import annotations

import math

import numpy as np

from uge_mpc_ros.actuator import ActuatorModel
from uge_mpc_ros.bench.runner import RESULTS_FILE, load_results, run_trials
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.lidar import LidarConfig, simulate_scan
from uge_mpc_ros.navigator import Navigator, Scan
from uge_mpc_ros.odometry import OdometryTracker
from uge_mpc_ros.ros.params import default_values, settings_from_values
from uge_mpc_ros.world import World


class TestSpeedCapBothWays:
    """b17_actuator_cap_reverse_unbounded: ``ActuatorModel.cap_speed`` promises |speed| <= cap
    "in every projected sequence"; a truck that may reverse kept its whole reverse range under
    the cap (the goal-approach cap of a plan that backs towards the goal)."""

    def test_a_reversing_plan_is_held_to_the_cap_too(self):
        vehicle = VehicleConfig(allow_reverse=True, v_min=-1.5)
        model = ActuatorModel(vehicle, 0.05, hold=2)
        model.cap_speed(0.5)
        controls = np.zeros((4, 40, 2))
        controls[..., 0] = np.linspace(-3.0, 3.0, 4)[:, None]  # full reverse .. full ahead
        speeds = model.project(controls)[..., 0]
        assert speeds.min() == -0.5 and speeds.max() == 0.5
        model.cap_speed(None)
        assert model.project(controls)[..., 0].min() < -0.5  # the vehicle's own range again


def half_annulus(start: float, inner: float = 3.99, outer: float = 5.0) -> list[list[float]]:
    angles = np.linspace(start, start + math.pi, 361)
    return ([[inner * math.cos(a), inner * math.sin(a)] for a in angles]
            + [[outer * math.cos(a), outer * math.sin(a)] for a in angles[::-1]])


class TestNoisyHitsStayWithinRange:
    """b17_lidar_noise_above_range_max: ``simulate_scan``'s noise is "on true hits only; a noisy
    hit stays a hit, within the limits". Clipped below only, a hit near range_max read beyond it,
    which the map takes for no return (it clears the cells up to range_max)."""

    def test_a_wall_just_inside_range_max_is_seen_in_every_beam(self):
        config = LidarConfig(num_beams=90, range_max=4.0, noise_std=0.05, mount_x=0.0)
        # an annulus from 3.99 m to 5 m round the sensor (two halves): every beam hits 1 cm inside range_max
        world = World.from_dict({"name": "ring", "bounds": [-6.0, -6.0, 6.0, 6.0], "start": [0.0, 0.0, 0.0],
                                 "goals": [[1.0, 0.0]],
                                 "obstacles": {"circles": [], "polygons": [half_annulus(0.0), half_annulus(math.pi)]}})
        clean = simulate_scan(world, np.zeros(3), LidarConfig(num_beams=90, range_max=4.0, mount_x=0.0))
        assert np.isfinite(clean).all() and np.allclose(clean, 3.99, atol=1e-3)
        noisy = simulate_scan(world, np.zeros(3), config, np.random.default_rng(11))
        assert np.isfinite(noisy).all() and noisy.max() <= 4.0
        assert (noisy == 4.0).sum() >= 20  # about 42 % of the beams drew noise beyond the limit


def _trial(spec: dict) -> dict:
    return {**spec, "success": True}


class TestResumeKeepsThisRunsMeta:
    """b17_runner_resume_meta_old_wins: on ``--resume`` the results file's meta is this run's
    (its command, its trial count, its code version: what the report says produced the file),
    with the first run's start time; the settings were checked equal before. The file's old
    values won with the mutant, so a resumed file named the command and code of the first run."""

    def test_the_resumed_file_names_this_runs_command_and_code(self, tmp_path):
        first = {"command": "bench mpc --runs 1", "code": "aaaa", "runs": 1, "budget": 512}
        run_trials([{"seed": 0}], _trial, tmp_path, ["seed"], dict(first))
        started = load_results(tmp_path / RESULTS_FILE)["meta"]["started"]
        second = {"command": "bench mpc --runs 2 --resume", "code": "bbbb", "runs": 2, "budget": 512}
        data = run_trials([{"seed": 0}, {"seed": 1}], _trial, tmp_path, ["seed"], dict(second), resume=True)
        meta = load_results(tmp_path / RESULTS_FILE)["meta"]
        assert [t["seed"] for t in data["trials"]] == [0, 1]
        assert (meta["command"], meta["code"], meta["runs"]) == (second["command"], "bbbb", 2)
        assert meta["started"] == started


MS = 1_000_000


class TestAStopEndsAtZero:
    """b17_feasible_step_residue_kept: ``feasible_step`` snaps "a stop ends at 0.0, not at a
    rounding residue"; with a snap at 1e-18 braking 4 m/s at 4 m/s^2 in 0.1 s steps ended at a
    few 1e-16 m/s, published as a speed that is not zero (a truck that never reports stopped)."""

    def test_braking_to_a_stop_in_steps_ends_at_exactly_zero(self):
        model = ActuatorModel(VehicleConfig(max_decel=4.0), 0.05, hold=2)
        command, speeds = np.array([4.0, 0.0]), []
        for _ in range(12):
            command = model.feasible_step(command, np.zeros(2), 0.1)
            speeds.append(float(command[0]))
        # 4.0 - 10 x 0.4 in floating point is 6e-16, not 0: the tenth step must say stopped
        assert speeds[9] == 0.0 and all(v == 0.0 or v > 1e-9 for v in speeds), speeds


class TestNoPoseAtAPendingJumpsStamp:
    """b17_odom_pose_at_jump_stamp: ``pose_at`` answers nothing from the first message of a jump
    not yet decided on ("the vehicle may have been moved"); at exactly that stamp the mutant held
    the old pose, so a scan stamped with the jump message was fused at the old place."""

    def test_the_jump_messages_own_stamp_has_no_pose_until_it_is_decided(self):
        track = OdometryTracker()
        for t in (0, 50, 100):
            track.accept(t * MS, np.array([0.001 * t, 0.0, 0.0]))
        track.accept(150 * MS, np.array([20.0, 0.0, 0.0]))  # 20 m in 50 ms: a jump, pending
        assert track.jump_pending_since == 150 * MS
        assert track.pose_at(149 * MS, hold_ns=100 * MS) is not None
        assert track.pose_at(150 * MS, hold_ns=100 * MS) is None


class TestExtrapolationFollowsAReversingTruck:
    """b17_gate_extrapolation_reverse_forward: a scan stamped after the newest odometry is placed
    on the arc the truck was driving, at its velocity, which is negative when reversing; always
    forward, the mutant put a reversing truck's scan ahead of where it was."""

    def test_an_instantaneous_scan_after_the_newest_odometry_is_placed_behind(self):
        gate = Navigator(settings_from_values(default_values())).gate
        gate.on_odom(0, np.array([1.0, 0.0, 0.0]))
        gate.on_odom(100 * MS, np.array([0.9, 0.0, 0.0]))  # backing at 1 m/s, heading +x
        ranges = np.full(360, np.inf)
        ranges[0] = 2.0
        gate.on_scan(150 * MS, Scan(ranges, -math.pi, 2 * math.pi / 360, 0.15, 10.0))
        ((stamp, _, pose),) = list(gate.take_scans(160 * MS))
        assert stamp == 150 * MS and np.allclose(pose, [0.85, 0.0, 0.0], atol=1e-9)


class TestAReversingPlanIsNoStandstill:
    """b17_nav_hold_reverse_plan_standstill: the hold test asks whether the plan moves the truck,
    |speed| >= _HOLD_SPEED (navigator.py). Without abs(), a plan backing away at 1 m/s after a
    standstill read as "standing still" and started a recovery instead of driving."""

    def test_after_a_standstill_a_plan_backing_away_drives(self):
        from uge_mpc_ros.costmap import CircleFootprint, Costmap

        values = {**default_values(), "vehicle.allow_reverse": True, "vehicle.v_min": -1.5}
        nav = Navigator(settings_from_values(values))
        nav.set_goal(np.array([-5.0, 0.0]))
        costmap = Costmap(np.zeros((100, 100), bool), 0.1, (-5.0, -5.0), CircleFootprint((0.0,), 0.3), outside_cost=0.0)
        nav._still_since_ns = 0  # the truck stood still for the last 5 s (the hold clock)
        assert nav._hold(5_000 * MS, np.array([0.0, 0.0]), np.zeros(3), costmap) is not None  # a standstill plan: recover
        nav.recovery.reset()
        assert nav._hold(5_000 * MS, np.array([-1.0, 0.0]), np.zeros(3), costmap) is None  # it backs away: drive
