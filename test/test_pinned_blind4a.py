"""Regression tests for the survivors of the fourth blind mutation round, half a (core numerics:
tools/mutants_blind4a.py, docs/results/mutation_blind4a.json). Each test asserts a value worked
out by hand or a property the code must have, and fails on the named mutant."""

import math

import numpy as np
import pytest

from uge_mpc_ros.controllers.svmpc import rbf_kernel


class TestCoreSvmpcKernel:
    def test_median_heuristic_bandwidth_is_median_over_log_p_plus_one(self):
        # b4a_svmpc_bandwidth_log: three particles at squared distances 9, 16, 25 from each
        # other: median 16, bandwidth 16 / ln(3 + 1) (the reference's log(P + 1), finite for P = 1).
        z = np.array([[0.0, 0.0], [3.0, 0.0], [0.0, 4.0]])
        kernel, diff, bandwidth = rbf_kernel(z)
        h = 16.0 / math.log(4.0)
        assert bandwidth == pytest.approx(h, rel=1e-12)
        assert kernel[0, 1] == pytest.approx(math.exp(-9.0 / h), rel=1e-12)
        assert kernel[1, 2] == pytest.approx(math.exp(-25.0 / h), rel=1e-12)
        np.testing.assert_allclose(np.diag(kernel), 1.0)
        np.testing.assert_allclose(diff[1, 0], [3.0, 0.0])  # diff[i, k] = z_i - z_k

    def test_one_particle_has_a_finite_bandwidth(self):
        kernel, _, bandwidth = rbf_kernel(np.array([[1.0, -2.0, 0.5]]))
        assert bandwidth == pytest.approx(1.0 / math.log(2.0), rel=1e-12)
        np.testing.assert_array_equal(kernel, [[1.0]])


class TestCoreCostToGoStart:
    """b4a_ctg_start_reached_swapped: the start-unreached test reads the start's own cell (row from
    y, column from x), on a box placed off the diagonal so that the transposed cell differs."""

    RES = 0.1

    def _field(self):
        from uge_mpc_ros import cost_to_go as ctg
        from uge_mpc_ros.costmap import CircleFootprint, Costmap

        occ = np.zeros((50, 50), bool)
        occ[5:16, 30] = occ[5:16, 40] = occ[5, 30:41] = occ[15, 30:41] = True  # closed box, rows 6..14 x cols 31..39
        cm = Costmap(occ, self.RES, (0.0, 0.0), CircleFootprint((0.0,), 1e-3), outside_cost=0.0)
        goal = np.array([0.55, 4.55])  # cell (row 45, col 5), outside the box
        return ctg, ctg.goal_field(cm, goal), goal

    def test_a_start_inside_the_closed_box_falls_back_to_the_straight_line(self):
        ctg, field, goal = self._field()
        start = (3.57, 1.07)  # cell (row 10, col 35): inside the box; (row 35, col 10) is free
        assert not field.reached[10, 35] and field.reached[35, 10]
        d = field.distance(np.array([[[*start, 0.0], [2.0, 2.0, 0.0]]]))
        assert field.fallback == ctg.START_UNREACHED
        np.testing.assert_allclose(d, [[math.dist(start, goal), math.dist((2.0, 2.0), goal)]])

    def test_a_reachable_start_uses_the_geodesic_field(self):
        ctg, field, goal = self._field()
        start = (1.07, 3.57)  # cell (row 35, col 10): free; the transposed (row 10, col 35) is in the box
        d = field.distance(np.array([[[*start, 0.0]]]))
        assert field.fallback == ""
        # Free straight way to the goal: the 16-neighbourhood path, within 3 % above the line.
        assert math.dist(start, goal) - 1e-9 <= d[0, 0] <= 1.03 * math.dist(start, goal) + self.RES


class TestCorePlantMismatch:
    def test_a_weaker_servo_steers_at_the_scaled_rate(self):
        # b4a_plant_steer_rate_unscaled: limit_scale 0.5 halves the steering rate too:
        # 3 rad/s x 0.5 x 0.05 s = 0.075 rad per step (not the vehicle's 0.15).
        from uge_mpc_ros.dynamics import VehicleConfig
        from uge_mpc_ros.plant import ActuatorPlant, PlantConfig

        plant = ActuatorPlant(VehicleConfig(), 0.05, PlantConfig(speed_tau=0.0, steer_tau=0.0, limit_scale=0.5))
        steer = []
        for _ in range(3):
            plant.step(np.array([0.0, 0.5]))
            steer.append(plant.actual[1])
        np.testing.assert_allclose(steer, [0.075, 0.15, 0.225])


class TestCorePathThinning:
    def test_jitter_after_driving_is_thinned_too(self):
        # b4a_pm_thin_last_stale: the spacing is measured from the last KEPT point, not from the
        # start: a truck that drove 2 m and then stands still (5 mm odometry noise) keeps its
        # 0.2 m-spaced points, at most one jitter point, and makes no loop.
        from uge_mpc_ros.path_metrics import loop_count, thin

        rng = np.random.default_rng(5)
        drive = np.stack([np.arange(0.0, 2.0 + 1e-9, 0.2), np.zeros(11)], axis=1)
        jitter = np.array([2.0, 0.0]) + rng.normal(0.0, 0.005, (300, 2))
        path = np.concatenate([drive, jitter])
        kept = thin(path, 0.1)
        assert len(kept) <= 12
        np.testing.assert_allclose(kept[:11], drive)
        assert loop_count(path) == 0


class TestCoreWorldClearance:
    def test_clearance_is_to_the_nearest_of_several_circles(self):
        # b4a_world_clearance_farthest_circle: rear axle at (8, 10) heading +x, the default
        # footprint spans x in [7.85, 8.65]; circles of radius 0.5 at x = 10 and x = 15 on its
        # axis: gaps 9.5 - 8.65 = 0.85 and 14.5 - 8.65 = 5.85, the walls 7.85 away: 0.85.
        from uge_mpc_ros.dynamics import VehicleConfig
        from uge_mpc_ros.world import World

        world = World.from_dict({"name": "two_circles", "bounds": [0.0, 0.0, 20.0, 20.0], "start": [2.0, 2.0, 0.0],
                                 "goals": [[18.0, 18.0]],
                                 "obstacles": {"circles": [[15.0, 10.0, 0.5], [10.0, 10.0, 0.5]]}})
        np.testing.assert_allclose(world.clearance([8.0, 10.0, 0.0], VehicleConfig()), 0.85, atol=1e-12)
        # Two states at once: each its own nearest circle (the second nearer to the circle at 15).
        np.testing.assert_allclose(world.clearance([[8.0, 10.0, 0.0], [13.0, 10.0, 0.0]], VehicleConfig()),
                                   [0.85, 14.5 - 13.65], atol=1e-12)


def _point_costmap(occupied_cells, shape=(40, 40), res=0.1):
    from uge_mpc_ros.costmap import CircleFootprint, Costmap

    occ = np.zeros(shape, bool)
    for row, col in occupied_cells:
        occ[row, col] = True
    return Costmap(occ, res, (0.0, 0.0), CircleFootprint((0.0,), 1e-3), outside_cost=0.0)


class TestCoreCostRules:
    def test_a_collision_at_the_last_state_is_a_collision_of_the_plan(self):
        # b4a_cost_collided_last_state: states at x = 0.55 .. 2.55 (y = 2.05) with the only
        # occupied cell under the last one; goal far away: not reached, collided at state T = end.
        from uge_mpc_ros.cost import CostConfig, trajectory_cost

        cm = _point_costmap([(20, 25)])
        xs = np.linspace(0.55, 2.55, 5)
        states = np.stack([xs, np.full(5, 2.05), np.zeros(5)], axis=-1)[None]
        controls = np.zeros((1, 4, 2))
        goal = np.array([3.85, 3.85])
        for breakdown in (False, True):
            result = trajectory_cost(states, controls, cm, goal, CostConfig(), breakdown=breakdown)
            assert not result.reached[0] and result.end_index[0] == 4
            assert result.collided[0], breakdown
        # One state earlier the row is free: no collision.
        free = trajectory_cost(states[:, :4], controls[:, :3], cm, goal, CostConfig(), breakdown=True)
        assert not free.collided[0]


class TestCoreProjectionFromAnOutOfRangeCommand:
    """The command in effect can lie outside the planner's range: a recovery reverses (-0.5 m/s)
    while the planner is forward-only (speed range [0, v_max]). Every projection then starts from
    the command clipped to the range, i.e. from 0 m/s: the first held block reaches
    3 m/s^2 x 0.1 s = 0.3 m/s, then +0.15 m/s per 0.05 s step (not 0 m/s, as from -0.5 m/s, which
    can only climb to -0.1 m/s in the block and is then clipped to 0)."""

    EXPECTED_SPEED = [0.3, 0.3, 0.45, 0.6, 0.75, 0.9]

    def _model(self):
        from uge_mpc_ros.dynamics import VehicleConfig
        from uge_mpc_ros.motion_model import BicycleActuatorModel

        return BicycleActuatorModel(VehicleConfig(), 0.05, hold=2)

    def _request(self):
        return np.tile([4.0, 0.0], (3, 6, 1))

    def test_actuator_projection(self):
        # b4a_act_project_start_unclipped
        out = self._model().project(self._request(), np.array([-0.5, 0.0]))
        np.testing.assert_allclose(out[..., 0], np.tile(self.EXPECTED_SPEED, (3, 1)), atol=1e-12)

    def test_fused_projection_and_rollout(self):
        # b4a_mm_pipeline_start_unclipped: the one-pass kernels (the controllers' hot path) start
        # from the same clipped command as ActuatorModel.project.
        model = self._model()
        command = np.array([-0.5, 0.0])
        feasible, states = model.feasible_rollout(np.zeros(3), self._request(), command)
        np.testing.assert_allclose(feasible[..., 0], np.tile(self.EXPECTED_SPEED, (3, 1)), atol=1e-12)
        np.testing.assert_allclose(states[0, -1, 0], 0.05 * sum(self.EXPECTED_SPEED), atol=1e-12)
        feasible, means, _, _ = model.feasible_distributions(np.zeros(3), self._request(), (0.2, 0.2, 0.01), command)
        np.testing.assert_allclose(feasible[..., 0], np.tile(self.EXPECTED_SPEED, (3, 1)), atol=1e-12)


class TestCoreUgeFinalUpdate:
    def test_the_best_particle_enters_its_mppi_update_at_its_own_cost(self, open_costmap, monkeypatch):
        # b4a_uge_final_nominal_cost_warm: UGE-MPC's final MPPI update runs around the cheapest
        # particle, which joins the weighted average (include_nominal) at its cost as already
        # evaluated: that particle's cost, recomputed here from its controls, not the warm
        # start's. Scripted particles: the warm start stands still, particle 1 drives at the goal.
        from uge_mpc_ros.controllers import uge as uge_module
        from uge_mpc_ros.cost import CostConfig, trajectory_cost

        ctrl = uge_module.UgeMpc(uge_module.UgeConfig(seed=2, num_particles=2, iterations=0, mppi_samples=16,
                                                      sample_budget=64, horizon=30))
        start, goal = np.zeros(3), np.array([4.0, 0.0])
        particles = np.stack([np.zeros((30, 2)), ctrl.feasible(np.tile([2.0, 0.0], (30, 1)))])
        means = ctrl.model.rollout(start, particles)
        covs = ctrl.model.covariances(means, particles, np.asarray(ctrl.config.process_noise))
        monkeypatch.setattr(ctrl, "separate", lambda state: (particles.copy(), means.copy(), covs.copy()))
        calls = []
        real = uge_module.mppi_update

        def spy(controller, state, mean, *args, **kwargs):
            calls.append((mean.copy(), kwargs.get("nominal_cost")))
            return real(controller, state, mean, *args, **kwargs)

        monkeypatch.setattr(uge_module, "mppi_update", spy)
        ctrl.optimise(start, open_costmap, goal)
        (mean, nominal_cost), = calls
        np.testing.assert_array_equal(mean, particles[1])  # the cheaper particle
        own = trajectory_cost(means[1:], particles[1:], open_costmap, goal, CostConfig(), ctrl.noise_std,
                              np.zeros(2)).total[0]
        warm = trajectory_cost(means[:1], particles[:1], open_costmap, goal, CostConfig(), ctrl.noise_std,
                               np.zeros(2)).total[0]
        assert own < warm
        assert nominal_cost == pytest.approx(own, rel=1e-12)
