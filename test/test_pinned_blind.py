"""Behaviour pinned by the blind mutation check (tools/mutants_blind.py, issue 15).

Each test names the mutant(s) it kills: the survivors of the whole suite in phase 1 (ctg_wall_gap,
rec_restart_clock, svmpc_repulsion_sign, ...) and among the 28 reserve mutants run in session 5
without this file (lm_occupied_ge, lm_ray_step, nav_clearance_padding, stage_accel_sign, ...; see
test/README.md), and one whose only kill was a wall-clock-dependent test (stage_reaction_dt).
Each fails with its single-line bug planted and passes on the code as it is
(``tools/mutation_blind.py --all --tests test/test_pinned_blind.py``). The expected numbers are
hand-computed from the documented behaviour, not recorded from the code.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from uge_mpc_ros.command_stage import CommandStage
from uge_mpc_ros.controllers import make_config
from uge_mpc_ros.cost import CostConfig
from uge_mpc_ros.costmap import CircleFootprint, Costmap
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.frames import PlanarMount
from uge_mpc_ros.lidar import LidarConfig
from uge_mpc_ros.navigator import NO_SOLUTION, RECOVERING, Navigator, NavigatorConfig, NavigatorSettings, Scan
from uge_mpc_ros.odometry import OdometryTracker, TrackConfig, path_distance, wrap
from uge_mpc_ros.progress import ProgressChecker, ProgressConfig
from uge_mpc_ros.recovery import Recovery, RecoveryConfig

MS = 1_000_000
T0 = 100_000 * MS  # any stamp: the navigator never reads the clock


def open_scan() -> Scan:
    """A full circle without a single return: open space, every beam a no-return."""
    return Scan(np.full(360, np.inf), -math.pi, 2 * math.pi / 360, 0.1, 10.0)


def wall_costmap(vehicle: VehicleConfig, x_wall: float, resolution: float = 0.05) -> Costmap:
    """A free 20 x 20 m window centred on the origin with a wall from x_wall on (0.1 m thick)."""
    n = int(round(20.0 / resolution))
    occupied = np.zeros((n, n), bool)
    c0 = int(round((x_wall + 10.0) / resolution))
    occupied[:, c0:c0 + int(round(0.1 / resolution))] = True
    return Costmap(occupied, resolution, (-10.0, -10.0), CircleFootprint.covering(vehicle), outside_cost=0.0)


# -- navigator: settings -------------------------------------------------------------------------
def test_a_parameter_change_keeps_the_command_executing():
    """nav_retune_stage_reset: a new command stage (changed limits) starts from the command
    published last, so the stop after it brakes from 2 m/s at max_decel (2 - 0.4 = 1.6)."""
    nav = Navigator()
    nav.stage.reset(np.array([2.0, 0.1]))
    settings = replace(nav.settings, navigator=replace(nav.settings.navigator, safety_time=0.5))
    nav.reconfigure(settings)
    out = nav.cycle(T0)  # no data yet: an ordinary stop
    assert nav.settings.navigator.safety_time == 0.5
    np.testing.assert_allclose(out.command_in_effect, [2.0, 0.1])
    np.testing.assert_allclose(out.command, [1.6, 0.1])


def test_the_recovery_reverse_command_is_published_not_replaced_by_a_stop(monkeypatch):
    """nav_stop_recovering: persistent no_solution on a truck that may reverse: the cycles that
    recover publish -0.3 m/s (reachable from standstill in one period at 3 m/s^2), not zero."""
    settings = NavigatorSettings(method="mppi", controller=make_config("mppi", sample_budget=32),
                                 vehicle=VehicleConfig(v_min=-1.0, allow_reverse=True),
                                 navigator=NavigatorConfig(recovery_after=0.2))
    nav = Navigator(settings)
    monkeypatch.setattr(nav, "_no_solution", lambda plan, costmap: "no solution: scripted")
    nav.set_goal(np.array([5.0, 0.0]))
    cycles = []
    for t_ms in range(100, 800, 100):
        nav.on_odom(t_ms * MS, np.zeros(3))
        nav.on_scan(t_ms * MS, open_scan())
        cycles.append(nav.cycle((t_ms + 10) * MS))
    statuses = [c.status for c in cycles]
    assert statuses[:2] == [NO_SOLUTION] * 2 and statuses[2] == RECOVERING  # 0.2 s after the first
    recovering = [c for c in cycles if c.status == RECOVERING]
    assert all(c.requested.tolist() == [-0.3, 0.0] for c in recovering)
    assert all(c.command.tolist() == [-0.3, 0.0] for c in recovering)


# -- command stage -------------------------------------------------------------------------------
def test_the_collision_monitor_holds_the_command_for_the_whole_reaction_time():
    """stage_reaction_dt: at 2 m/s with safety_time 0.5 s the stopping path is 1.0 m held +
    0.5 m braking at max_decel (4 m/s^2, what the monitor counts on since issue 11); the front
    circle (0.517 m ahead, r 0.283) then reaches 2.3 m: a wall at 2.0 m triggers the monitor
    (half the reaction time, 1.8 m, would not)."""
    vehicle = VehicleConfig()
    stage = CommandStage(vehicle, 0.1, 0.05, safety_time=0.5)
    stage.reset(np.array([2.0, 0.0]))
    shaped = stage.shape(np.array([2.0, 0.0]), np.zeros(3), wall_costmap(vehicle, 2.0))
    assert shaped.emergency
    assert shaped.command[0] == pytest.approx(2.0 - 8.0 * 0.1)
    stage = CommandStage(vehicle, 0.1, 0.05, safety_time=0.5)
    stage.reset(np.array([2.0, 0.0]))
    assert not stage.shape(np.array([2.0, 0.0]), np.zeros(3), wall_costmap(vehicle, 2.3)).emergency


# -- odometry ------------------------------------------------------------------------------------
def test_a_yaw_step_beyond_the_turn_rate_and_its_margin_is_a_jump():
    """odom_jump_margin_units: 0.5 rad in 20 ms > 4.6 rad/s x 0.02 s + 0.35 rad (20 deg)."""
    tracker = OdometryTracker(TrackConfig())
    assert tracker.accept(T0, np.zeros(3)).refused is None
    assert tracker.accept(T0 + 20 * MS, np.array([0.0, 0.0, 0.5])).refused is not None
    # 0.1 rad from the last accepted pose in 40 ms is within the limits: accepted, the jump forgotten
    assert tracker.accept(T0 + 40 * MS, np.array([0.0, 0.0, 0.1])).refused is None


def test_the_swept_path_is_the_arc_not_the_chord():
    """odom_arc_centre_sign: a quarter circle of radius 1 to the left (centre (0, 1)): its
    midpoint is on the path, the centre 1 m from it (the chord passes 0.71 m from the centre)."""
    poses = np.array([[0.0, 0.0, 0.0], [1.0, 1.0, math.pi / 2]])
    mid = np.array([math.sin(math.pi / 4), 1.0 - math.cos(math.pi / 4)])
    assert path_distance(mid, poses) == pytest.approx(0.0, abs=1e-9)
    assert path_distance(np.array([0.0, 1.0]), poses) == pytest.approx(1.0)
    # outside the arc: radial distance (the chord is 1.41 m from this point's foot on the arc)
    assert path_distance(np.array([1.5, 0.5]), poses) == pytest.approx(math.hypot(1.5, -0.5) - 1.0)
    assert path_distance(np.array([0.0, 1.5]), poses) == pytest.approx(math.hypot(1.0, 0.5))  # nearest: the end


# -- progress and recovery -----------------------------------------------------------------------
def test_no_progress_is_one_event_however_long_it_lasts():
    """prog_events_repeat."""
    checker = ProgressChecker(ProgressConfig(time_allowance=1.0))
    assert not checker.update(T0, 5.0)
    assert checker.update(T0 + 1500 * MS, 5.0)
    for k in range(2, 6):
        assert checker.update(T0 + 1000 * MS * k, 5.0)
    assert checker.events == 1
    assert not checker.update(T0 + 7000 * MS, 4.0)  # progress: the window starts over
    assert checker.update(T0 + 8500 * MS, 4.0)
    assert checker.events == 2


def _free(vehicle: VehicleConfig) -> Costmap:
    return Costmap(np.zeros((100, 100), bool), 0.1, (-5.0, -5.0), CircleFootprint.covering(vehicle), outside_cost=0.0)


def test_recovery_attempts_are_counted_and_the_wait_restarts_after_each():
    """rec_attempts_off_by_one and rec_restart_clock: after_s 0.1, reverse_s 0.1, 2 attempts:
    wait, reverse, (done) wait again for after_s, reverse, then stuck."""
    vehicle = VehicleConfig(v_min=-1.0, allow_reverse=True)
    config = RecoveryConfig(after_s=0.1, reverse_s=0.1, speed=0.3, attempts=2)
    costmap, pose, rec = _free(vehicle), np.zeros(3), Recovery()
    kinds = {}
    for t_ms in (0, 150, 260, 300, 420, 530, 560, 680):
        kinds[t_ms] = rec.no_solution(T0 + t_ms * MS, config, vehicle, 0.05, pose, costmap).kind
    assert kinds[0] == "wait"
    assert kinds[150] == "reverse"  # attempt 1 until 250 ms
    assert kinds[260] == "wait"  # done: count afresh from 260 ms
    assert kinds[300] == "wait"  # 40 ms < after_s
    assert kinds[420] == "reverse"  # attempt 2 until 520 ms
    assert kinds[530] == "wait"
    assert kinds[560] == "wait"
    assert kinds[680] == "stuck"  # both attempts spent
    assert rec.attempts == 2


# -- frames and lidar ----------------------------------------------------------------------------
def test_a_lidar_left_of_the_axle_is_behind_it_when_the_truck_faces_north():
    """frames_mount_y_sign: mount (0, 0.3) at heading 90 deg is at world (-0.3, 0)."""
    origin = PlanarMount(0.0, 0.3, 0.0).origin(np.array([1.0, 2.0, math.pi / 2]))
    np.testing.assert_allclose(origin, [0.7, 2.0], atol=1e-12)
    origin = PlanarMount(0.2, 0.3, 0.0).origin(np.array([0.0, 0.0, math.pi]))
    np.testing.assert_allclose(origin, [-0.2, -0.3], atol=1e-12)


def test_a_partial_field_of_view_includes_both_ends():
    """lidar_increment_partial: 181 beams over 180 deg are 1 deg apart, the last at +90 deg."""
    config = LidarConfig(num_beams=181, fov=math.pi, angle_min=-math.pi / 2)
    assert config.angle_increment == pytest.approx(math.radians(1.0))
    assert config.angle_max == pytest.approx(math.pi / 2)
    full = LidarConfig(num_beams=360)
    assert full.angle_increment == pytest.approx(math.radians(1.0))


# -- command stage: e-stop -----------------------------------------------------------------------
def test_the_e_stop_brakes_at_the_emergency_deceleration():
    """stage_emergency_decel: from 2 m/s, one 0.1 s period at 8 m/s^2 leaves 1.2 m/s (max_decel
    would leave 1.6), steering held."""
    stage = CommandStage(VehicleConfig(), 0.1, 0.05)
    stage.reset(np.array([2.0, 0.2]))
    shaped = stage.shape(np.array([2.0, 0.2]), e_stop=True)
    assert shaped.emergency
    np.testing.assert_allclose(shaped.command, [1.2, 0.2])
    assert shaped.acceleration == 8.0


# -- cost ------------------------------------------------------------------------------------------
def test_the_collision_latch_starts_at_the_first_colliding_state():
    """cost_latch_first_hit and cost_collided_weight: states x = 0 (free, 10 m from the goal),
    2.9 and 3.0 (both colliding with the wall at 3 m): J = 10 * 10 + 2 * (1e3 * 1e3 + 10 * 7.1)."""
    from uge_mpc_ros.cost import trajectory_cost

    vehicle = VehicleConfig()
    costmap = wall_costmap(vehicle, 3.0)
    states = np.array([[[0.0, 0.0, 0.0], [2.9, 0.0, 0.0], [3.0, 0.0, 0.0]]])
    result = trajectory_cost(states, np.zeros((1, 2, 2)), costmap, np.array([10.0, 0.0]), CostConfig())
    assert result.collided[0] and not result.reached[0]
    assert result.total[0] == pytest.approx(100.0 + 2 * (1e6 + 71.0))


# -- cost-to-go ------------------------------------------------------------------------------------
def test_the_geodesic_field_keeps_growing_inside_a_wall():
    """ctg_wall_gap: inside an obstacle the cost-to-go is the nearest free cell's plus the
    depth, so a rollout that drives deeper into a wall does not look as close to the goal."""
    from uge_mpc_ros import cost_to_go

    vehicle = VehicleConfig()
    n, res = 100, 0.1
    occupied = np.zeros((n, n), bool)
    occupied[:, 60:80] = True  # a 2 m thick wall from x = 1 m (origin -5) to 3 m, the goal left of it
    costmap = Costmap(occupied, res, (-5.0, -5.0), CircleFootprint.covering(vehicle), outside_cost=0.0)
    field = cost_to_go.compute(costmap, np.array([-3.0, 0.0]))
    # both in the goal-side half of the wall (its collision cells start ~0.28 m before x = 1 m)
    depth = np.array([[1.2, 0.05, 0.0], [1.6, 0.05, 0.0]])
    values = field.distance(depth)
    assert values[1] - values[0] == pytest.approx(0.4, abs=res)


# -- costmap -------------------------------------------------------------------------------------
def test_the_covering_circles_cover_the_footprint_corners_and_are_centred_on_it():
    """cm_footprint_start: 0.8 x 0.5 m truck, centre 0.25 m ahead of the axle."""
    vehicle = VehicleConfig()
    fp = CircleFootprint.covering(vehicle)
    offsets = np.asarray(fp.offsets)
    assert offsets.mean() == pytest.approx(vehicle.footprint_offset)
    for cx, cy in vehicle.footprint_corners():
        assert np.hypot(offsets - cx, cy).min() <= fp.radius + 1e-9


# -- local map -----------------------------------------------------------------------------------
def test_a_cell_exactly_at_the_threshold_is_not_an_obstacle():
    """lm_occupied_ge: "an obstacle above this evidence"."""
    from uge_mpc_ros.local_map import LocalMapConfig, RollingCostmap

    rc = RollingCostmap(LocalMapConfig())
    rc.log_odds[:] = rc.config.occupied_log_odds
    assert not rc.occupied.any()
    rc.log_odds[3, 4] = np.nextafter(np.float32(rc.config.occupied_log_odds), np.float32(10))
    assert rc.occupied.sum() == 1


# -- controllers ---------------------------------------------------------------------------------
def test_the_warm_start_shift_repeats_the_last_control():
    """base_shift_zero_tail."""
    from uge_mpc_ros.controllers import make_controller

    controller = make_controller("mppi", VehicleConfig(actuator_limits=False), CostConfig(), horizon=4)
    controller.nominal = np.array([[1.0, 0.1], [2.0, 0.2], [3.0, 0.3], [3.5, -0.2]])
    controller.shift()
    np.testing.assert_array_equal(controller.nominal, [[2.0, 0.2], [3.0, 0.3], [3.5, -0.2], [3.5, -0.2]])


def test_uge_compares_each_candidate_with_the_other_particles_not_its_own():
    """uge_mask_offset: particles at y = 0, 3, 10; particle 1's candidates at y = -3 (3 m from
    particle 0, 6 m from its own) and y = 3.5 (3.5 m from particle 0, 0.5 m from its own): against
    the others (0 and 2) the second overlaps less."""
    from uge_mpc_ros.controllers import make_controller

    uge = make_controller("uge", VehicleConfig(), CostConfig(), horizon=4)

    def line(y: float) -> np.ndarray:
        return np.column_stack([np.linspace(0.0, 1.0, 5), np.full(5, y), np.zeros(5)])

    cov = np.tile([0.2, 0.2, 0.01, 0.0, 0.0, 0.0], (5, 1))
    means = np.stack([line(0.0), line(3.0), line(10.0)])
    c_means = np.stack([[line(-3.0), line(3.5)], [line(10.5), line(-20.0)]])  # (N-1, M, T+1, 3)
    covs = np.broadcast_to(cov, (3, 5, 6)).copy()
    c_covs = np.broadcast_to(cov, (2, 2, 5, 6)).copy()
    best = uge.select(c_means, c_covs, means, covs)
    assert best[0] == 1
    assert best[1] == 1  # particle 2's: y = -20 is farther from particles 0 and 1 than y = 10.5


def test_svmpc_kernel_term_pushes_two_close_particles_apart():
    """svmpc_repulsion_sign: two particles differing only in one steering value, equal weights
    (huge temperature): the SVGD kernel gradient separates them (it would swap them if it
    attracted)."""
    from uge_mpc_ros.controllers import make_controller

    vehicle = VehicleConfig(actuator_limits=False)
    svmpc = make_controller("svmpc", vehicle, CostConfig(), horizon=20, num_particles=2,
                            samples_per_particle=100, temperature=1e9, sample_budget=512, seed=3)
    base = np.tile([1.0, 0.0], (20, 1))
    other = base.copy()
    other[10, 1] = 0.05
    svmpc.particles = np.stack([base, other])
    costmap = Costmap(np.zeros((100, 100), bool), 0.1, (-5.0, -5.0), CircleFootprint.covering(vehicle),
                      outside_cost=0.0)
    svmpc.optimise(np.zeros(3), costmap, np.array([50.0, 0.0]))
    gap = svmpc.particles[1, 10, 1] - svmpc.particles[0, 10, 1]
    assert gap > 0.2


# -- reserve mutants run against the suite in session 5 --------------------------------------------
def test_the_clearance_is_measured_from_the_cell_of_each_footprint_circle():
    """nav_clearance_padding: the truck at the origin, facing +x, res 0.05 m. Front circle
    (0.517 m ahead) in the cell centred at x = 0.525; wall from x = 2.0: 1.475 m to its edge.
    Rear circle (0.017 m behind) in the cell centred at -0.025; wall up to x = -1.9: 1.875 m."""
    from uge_mpc_ros.navigator import clearance

    vehicle = VehicleConfig()
    radius = CircleFootprint.covering(vehicle).radius
    assert clearance(wall_costmap(vehicle, 2.0), np.zeros(3)) == pytest.approx(1.475 - radius, abs=1e-9)
    assert clearance(wall_costmap(vehicle, -2.0), np.zeros(3)) == pytest.approx(1.875 - radius, abs=1e-9)


def test_the_reported_acceleration_limit_when_reversing():
    """stage_accel_sign: speeding up backwards is accelerating (max_accel 3), slowing down
    backwards is braking (max_decel 4); -1.0 -> -1.3 and -1.3 -> -0.9 m/s in one 0.1 s period."""
    vehicle = VehicleConfig(v_min=-2.0, allow_reverse=True)
    stage = CommandStage(vehicle, 0.1, 0.05)
    stage.reset(np.array([-1.0, 0.0]))
    faster = stage.shape(np.array([-2.0, 0.0]))
    assert faster.command[0] == pytest.approx(-1.0 - vehicle.max_accel * 0.1)
    assert faster.acceleration == vehicle.max_accel
    slower = stage.shape(np.array([0.0, 0.0]))
    assert slower.command[0] == pytest.approx(-1.3 + vehicle.max_decel * 0.1)
    assert slower.acceleration == vehicle.max_decel


def test_the_odometry_turn_limit_is_the_trucks_yaw_rate():
    """nav_track_yaw_rate_units: v_max tan(max_steer) / L = 4 x 0.577 / 0.5 = 4.62 rad/s, so a
    0.6 rad turn in 0.1 s (0.46 + 0.35 rad margin = 0.81) is driving, 0.9 rad is a jump."""
    vehicle = VehicleConfig()
    track = NavigatorSettings().track
    assert track.yaw_rate_max == pytest.approx(vehicle.v_max * math.tan(vehicle.max_steer) / vehicle.wheelbase)
    tracker = OdometryTracker(track)
    assert tracker.accept(T0, np.zeros(3)).refused is None
    assert tracker.accept(T0 + 100 * MS, np.array([0.0, 0.0, 0.6])).refused is None
    assert tracker.accept(T0 + 200 * MS, np.array([0.0, 0.0, 1.5])).refused is not None


def test_a_goal_heading_across_plus_minus_pi_is_the_same_goal():
    """nav_same_goal_nowrap: 179 deg and -179 deg are 2 deg apart (< goal_yaw_tolerance 5 deg)."""
    nav = Navigator()
    nav.set_goal(np.array([5.0, 0.0]), yaw=math.radians(179.0))
    nav.set_goal(np.array([5.0, 0.0]), yaw=math.radians(-179.0))
    assert nav.goal_yaw == pytest.approx(math.radians(179.0))
    nav.set_goal(np.array([5.0, 0.0]), yaw=math.radians(-170.0))  # 11 deg: a turned goal
    assert nav.goal_yaw == pytest.approx(math.radians(-170.0))


def test_the_wider_sampling_ends_when_progress_resumes():
    """prog_noise_latched: explore_gain applies while stalled only; the geodesic switch (not
    the noise) is what stays on until the goal changes."""
    checker = ProgressChecker(ProgressConfig(time_allowance=1.0, explore_gain=2.0, switch_to_geodesic=True))
    checker.update(T0, 5.0)
    assert checker.update(T0 + 1500 * MS, 5.0)
    assert checker.noise_scale == 2.0
    assert not checker.update(T0 + 1600 * MS, 4.0)  # 1 m closer: progress
    assert checker.noise_scale == 1.0
    assert checker.use_geodesic


def test_rate_space_noise_is_a_random_walk_ending_at_the_configured_std():
    """base_rate_noise_scale: "a random walk over the steps whose std reaches noise_std at the
    end of the horizon": step k (0-based) has std noise_std sqrt((k + 1) / T)."""
    from uge_mpc_ros.controllers import make_controller

    controller = make_controller("mppi", VehicleConfig(), CostConfig(), horizon=16, noise_space="rate", seed=5)
    noise = controller.noise((20000,))  # (20000, 16, 2)
    std = noise.std(axis=0)
    expected = np.outer(np.sqrt(np.arange(1, 17) / 16), controller.noise_std)
    np.testing.assert_allclose(std, expected, rtol=0.04)


def test_the_range_covering_components_span_the_speeds_above_the_lowest_up_to_v_max():
    """mog_range_standstill: 8 components = 2 speeds x 4 steering angles; speeds v_max / 2 and
    v_max (never standstill), steering from -30 to +30 deg; component 0 is the nominal."""
    from uge_mpc_ros.controllers import make_controller
    from uge_mpc_ros.controllers.mog_mppi import cover_range

    vehicle = VehicleConfig(actuator_limits=False)
    controller = make_controller("mog_mppi", vehicle, CostConfig(), horizon=5)
    nominal = np.tile([1.0, 0.05], (5, 1))
    out = cover_range(controller, nominal, 9)
    np.testing.assert_array_equal(out[0], nominal)
    assert np.all(out[1:] == out[1:, :1])  # each a constant control
    first = out[1:, 0]
    assert sorted(set(first[:, 0].tolist())) == [2.0, 4.0]
    s = vehicle.max_steer
    np.testing.assert_allclose(np.unique(first[:, 1]), [-s, -s / 3, s / 3, s], atol=1e-12)


def test_odometry_re_sent_with_the_same_stamp_replaces_the_pose():
    """odom_equal_stamp_refused: only an older stamp is out of order; the newer message with
    an equal stamp wins (PoseHistory keeps one pose per stamp)."""
    tracker = OdometryTracker(TrackConfig())
    assert tracker.accept(T0, np.zeros(3)).refused is None
    assert tracker.accept(T0 + 10 * MS, np.array([0.01, 0.0, 0.0])).refused is None
    assert tracker.accept(T0 + 10 * MS, np.array([0.02, 0.0, 0.0])).refused is None
    stamp, pose = tracker.newest
    assert stamp == T0 + 10 * MS
    np.testing.assert_array_equal(pose, [0.02, 0.0, 0.0])
    assert tracker.accept(T0 + 9 * MS, np.array([0.02, 0.0, 0.0])).refused is not None


@pytest.mark.parametrize("degrees", [31.0, -58.0, 137.0])
def test_a_no_return_ray_clears_every_cell_it_crosses_by_more_than_half_a_cell(degrees):
    """lm_ray_step: the chord of the ray through each 0.1 m cell, measured by sampling the ray
    every 0.1 mm, decides: a cell crossed over more than half a cell is cleared (-0.4), a cell
    the ray does not cross is untouched."""
    from uge_mpc_ros.local_map import LocalMapConfig, RollingCostmap

    config, angle = LocalMapConfig(), math.radians(degrees)
    rc = RollingCostmap(config)
    origin = np.array([0.013, 0.027])
    rc.update(np.array([*origin, 0.0]), np.array([np.inf]), angle, 0.01, 0.1, 3.0)
    s = np.arange(0.0, 3.0, 1e-4)
    col = np.floor((origin[0] + np.cos(angle) * s) / config.resolution).astype(int) - rc.origin_cell[0]
    row = np.floor((origin[1] + np.sin(angle) * s) / config.resolution).astype(int) - rc.origin_cell[1]
    chord = np.zeros(rc.log_odds.shape)
    np.add.at(chord, (row, col), 1e-4)
    crossed = chord > 0.5 * config.resolution + 1e-3
    assert crossed.sum() > 20
    np.testing.assert_allclose(rc.log_odds[crossed], config.miss_log_odds, rtol=1e-6)
    assert np.all(rc.log_odds[chord == 0] == 0.0)


def test_a_return_that_brings_a_cell_exactly_to_the_threshold_does_not_mark_it():
    """lm_occupied_ge through fusion: with hit_log_odds configured equal to occupied_log_odds
    (0.5, a legal setting), one return leaves the cell at exactly the threshold (0.5 is exact
    in float32): not an obstacle ("above this evidence"); a second return marks it."""
    from uge_mpc_ros.local_map import LocalMapConfig, RollingCostmap

    rc = RollingCostmap(LocalMapConfig(hit_log_odds=0.5, occupied_log_odds=0.5))
    ranges = np.array([2.0])  # one beam, straight ahead: its return is the only hit
    rc.update(np.array([0.05, 0.05, 0.0]), ranges, 0.0, 0.01, 0.1, 10.0)
    assert rc.log_odds.max() == 0.5
    assert not rc.occupied.any()
    rc.update(np.array([0.05, 0.05, 0.0]), ranges, 0.0, 0.01, 0.1, 10.0)
    assert rc.occupied.sum() == 1
