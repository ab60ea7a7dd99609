"""Behaviour pinned by the third blind mutation round (tools/mutants_blind3.py, issue 15).

Each test here kills a mutant of that list that survived the whole suite as it was; the mutant's
id is named in the test's docstring. Every test checks the behaviour against an independent
oracle (the actuator limits checked by ``limits.violations``, a hand-computed value, a geometric
fact), never against output the code itself recorded, and passes on the unmutated code (checked
with ``tools/mutation_blind.py --list blind3 --only ID --tests test/test_pinned_blind3.py``).
"""

from __future__ import annotations

import numpy as np
import pytest

from uge_mpc_ros.controllers import make_controller
from uge_mpc_ros.dynamics import VehicleConfig

from limits import violations


# -- controllers/base.py -----------------------------------------------------------------------
def test_uge_particles_start_from_the_command_in_effect_after_it_changed(open_costmap) -> None:
    """b3_base_optimise_no_reproject: the warm start was made feasible from one command (driving
    at 2 m/s); then the vehicle was stopped (the published command is 0). Every particle UGE
    scores, the warm start itself (particle 0, used as given) included, must be executable from
    the command now in effect: from standstill 2 m/s is not reachable in one period."""
    vehicle = VehicleConfig()
    controller = make_controller("uge", vehicle, seed=3, horizon=30, hold_steps=2)
    controller.set_command_in_effect(np.array([2.0, 0.0]))
    controller.reset(np.tile([2.0, 0.0], (30, 1)))  # feasible from 2 m/s: a constant 2 m/s
    stopped = np.zeros(2)
    controller.set_command_in_effect(stopped)
    plan = controller.optimise(np.zeros(3), open_costmap, np.array([6.0, 0.0]))
    particles = plan.info["particle_controls"]
    for k, controls in enumerate(particles):
        assert violations(controls, stopped, vehicle, controller.config.dt, 2) == [], f"particle {k}"
    assert violations(plan.controls, stopped, vehicle, controller.config.dt, 2) == []


# -- controllers/uge.py ------------------------------------------------------------------------
def test_a_broken_warm_start_gets_no_weight_in_its_own_repair(vehicle, open_costmap) -> None:
    """b3_uge_refine_both_nominal_cost: refine=best_and_nominal splits the samples between the
    cheapest particle and the warm start. The warm start enters its own update at its own cost:
    scored as broken (1e9, a newly mapped obstacle) it must get weight 0 even where the weights
    are nearly uniform (temperature 1e6: exp(-1e9 / 1e6) underflows to 0), not the weight of the
    explored particle's cost."""
    from uge_mpc_ros.controllers import UgeConfig, UgeMpc
    from uge_mpc_ros.cost import CostConfig

    ctrl = UgeMpc(UgeConfig(seed=3, temperature=1e6), vehicle, CostConfig())
    horizon = ctrl.config.horizon
    particles = np.stack([ctrl.feasible(np.tile([2.0, 0.0], (horizon, 1))),
                          ctrl.feasible(np.tile([2.0, vehicle.max_steer], (horizon, 1)))])
    goal = np.array([6.0, 0.0])
    true = ctrl.evaluate(ctrl.rollout(np.zeros(3), particles), particles, open_costmap, goal).total
    out, refined = ctrl._refine_both(np.zeros(3), particles, np.array([1e9, true[1]]), 1, open_costmap, goal)
    assert refined == 0  # the repair around the straight warm start wins
    assert out["costs"][0] == 1e9  # the warm start as the caller scored it
    assert out["weights"][0] == 0.0
    assert abs(out["weights"][1:].sum() - 1.0) < 1e-12  # the weight is the samples'


# -- gaussian.py -------------------------------------------------------------------------------
@pytest.mark.parametrize("numba", [True, False])
def test_both_covariance_paths_match_the_finite_difference_recursion(numba: bool, monkeypatch) -> None:
    """b3_gauss_numpy_heading_shift: trajectory_covariances takes the compiled recursion when
    numba is there and the closed form otherwise (UGE_MPC_NO_NUMBA=1, or numba missing). Both
    must linearise each step at the heading *before* it (Euler), as the finite-difference
    Jacobians of the model step say, on random turning rollouts."""
    from test_gaussian import FD_ATOL, random_controls, recursion_with_fd

    from uge_mpc_ros import kernels
    from uge_mpc_ros.dynamics import BicycleModel
    from uge_mpc_ros.gaussian import to_matrix, trajectory_covariances

    monkeypatch.setattr(kernels, "HAVE_NUMBA", numba and kernels.HAVE_NUMBA)
    rng = np.random.default_rng(31)
    model = BicycleModel(VehicleConfig(), 0.05)
    controls = random_controls(rng, model, 3, 60)
    states = model.rollout_numpy(np.array([0.4, -0.2, 1.1]), controls)
    q = np.array([0.05, 0.02, 0.003])
    covs = to_matrix(trajectory_covariances(states, controls, model.dt, q))
    for k in range(controls.shape[0]):
        expected = recursion_with_fd(model, states[k], controls[k], q)
        scale = np.abs(expected).max(axis=(-1, -2), keepdims=True)
        np.testing.assert_allclose(covs[k] / scale, expected / scale, rtol=0, atol=FD_ATOL)


# -- controllers/mog_mppi.py -------------------------------------------------------------------
def test_mog_executes_the_component_whose_samples_are_cheapest(open_costmap) -> None:
    """b3_mog_weights_per_group_min: a component's weight is the mean of exp(-(J - J_min) / lambda)
    over its samples, J_min the minimum over ALL samples, so the component with the cheap samples
    wins. Component 0 turns away from the goal at full lock, component 1 drives straight at it:
    component 1 must be executed (shifting each component by its own minimum would score both
    alike and keep the first)."""
    vehicle = VehicleConfig()
    ctrl = make_controller("mog_mppi", vehicle, seed=5, horizon=30, num_components=2, samples_per_component=32,
                           noise_std=(0.2, 0.05))
    ctrl.means = ctrl.feasible(np.stack([np.tile([2.0, vehicle.max_steer], (30, 1)), np.tile([2.0, 0.0], (30, 1))]))
    plan = ctrl.optimise(np.zeros(3), open_costmap, np.array([6.0, 0.0]))
    assert plan.info["best_component"] == 1
    assert abs(plan.controls[:, 1]).max() < 0.5 * vehicle.max_steer  # the straight component's plan


# -- navigator.py ------------------------------------------------------------------------------
MS = 1_000_000


def _open_scan():
    import math

    from uge_mpc_ros.navigator import Scan

    return Scan(np.full(360, np.inf), -math.pi, 2 * math.pi / 360, 0.15, 10.0)


def test_after_the_clock_jumps_back_no_scan_of_the_old_clock_counts_as_fresh() -> None:
    """b3_nav_reset_keeps_last_scan: reset_inputs (the clock jumped back, e.g. a bag played in a
    loop) voids every stored stamp. With odometry on the new clock but no scan since, the cycle
    must wait for a scan: the newest fused stamp of the old clock (later than every new stamp)
    must not make the scans look fresh."""
    from uge_mpc_ros.navigator import NO_GOAL, WAITING, Navigator

    nav = Navigator()
    nav.on_odom(5000 * MS, np.zeros(3))
    nav.on_scan(5000 * MS, _open_scan())
    assert nav.cycle(5010 * MS).status == NO_GOAL  # fresh inputs, no goal: nothing to plan
    nav.reset_inputs()
    assert nav.last_scan_ns == -1
    nav.on_odom(100 * MS, np.zeros(3))
    out = nav.cycle(110 * MS)
    assert out.status == WAITING and out.command.tolist() == [0.0, 0.0]
    nav.on_scan(105 * MS, _open_scan())  # the first scan of the new clock
    assert nav.cycle(120 * MS).status == NO_GOAL


# -- input_gate.py -----------------------------------------------------------------------------
def test_the_odometry_frame_stays_the_first_one_seen_after_messages_without_a_frame() -> None:
    """b3_gate_odom_frame_overwritten: the odometry frame is the first one seen. A message without
    a frame (not checked), or odometry held back and taken at the next cycle (whose frame was
    checked at arrival), must not replace it: a later message in another frame is still refused."""
    from uge_mpc_ros.input_gate import GateConfig, InputGate
    from uge_mpc_ros.odometry import TrackConfig

    faults: list[str] = []
    gate = InputGate(GateConfig(TrackConfig(gap_s=0.5), 0.5, 0.1), faults, lambda: None)
    assert gate.on_odom(0, np.zeros(3), "odom") is None
    assert gate.on_odom(10 * MS, np.zeros(3), "") is None  # no frame given: taken, not checked
    assert gate.odom_frame == "odom"
    assert gate.on_odom(20 * MS, np.zeros(3), "map") is not None
    gate.begin_cycle(20 * MS)  # horizon 20 + 100 + 200 ms
    assert gate.on_odom(400 * MS, np.zeros(3), "odom") is None  # held back for the next cycle
    gate.begin_cycle(300 * MS)  # taken now
    assert gate.odom.newest[0] == 400 * MS and gate.odom_frame == "odom"
    assert gate.on_odom(410 * MS, np.zeros(3), "map") is not None
    assert gate.odom_refused == 2 and gate.odom.newest[0] == 400 * MS


# -- local_map.py ------------------------------------------------------------------------------
def test_the_window_is_centred_on_the_robot_in_both_axes() -> None:
    """b3_lm_recentre_row_from_x: the rolling window is centred on the robot in x AND y. A robot
    at (1, 6) facing north sees a return 8 m ahead, at (1, 14): inside its 20 m window (which
    spans y 6 +- 10), so the cell there must be occupied; a window whose rows followed x would
    span y 1 +- 10 and lose it."""
    import math

    from uge_mpc_ros.local_map import RollingCostmap

    local = RollingCostmap()
    ranges = np.full(360, np.inf)
    ranges[180] = 8.0  # the beam at angle 0: straight ahead
    local.update(np.array([1.0, 6.0, math.pi / 2]), ranges, -math.pi, 2 * math.pi / 360, 0.1, 10.0)
    x0, x1, y0, y1 = local.costmap().extent
    assert x0 < 1.0 - 9.9 and x1 > 1.0 + 9.9 and y0 < 6.0 - 9.9 and y1 > 6.0 + 9.9
    assert local.costmap().point_cost(1.0, 14.02) == 1.0


# -- ros/conversions.py ------------------------------------------------------------------------
def test_a_clockwise_listed_scan_keeps_every_beam_at_its_angle() -> None:
    """b3_conv_reversed_scan_first: a LaserScan listed clockwise (angle_increment < 0) is re-listed
    counter-clockwise; every range must stay at the angle it was measured at: beam j of the result
    at angle_min' + j inc' is beam n-1-j of the message, at angle_min + (n-1-j) inc."""
    from types import SimpleNamespace

    from uge_mpc_ros.ros.conversions import scan_of_msg

    n, amin, inc = 9, 1.0, -0.25
    ranges = np.arange(1.0, n + 1.0)  # beam k reads k + 1 m
    msg = SimpleNamespace(ranges=ranges.tolist(), angle_min=amin, angle_increment=inc,
                          angle_max=amin + (n - 1) * inc, range_min=0.1, range_max=20.0)
    scan = scan_of_msg(msg)
    assert scan.angle_increment == 0.25
    for j in range(n):
        k = n - 1 - j
        assert scan.ranges[j] == ranges[k]
        assert abs((scan.angle_min + j * scan.angle_increment) - (amin + k * inc)) < 1e-12
    assert abs(scan.angle_max - (scan.angle_min + (n - 1) * scan.angle_increment)) < 1e-12


# -- ros/params.py -----------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["costmap_every", "uge.num_particles", "horizon"])
def test_an_integer_parameter_refuses_true_and_false(name: str) -> None:
    """b3_params_int_accepts_bool: a bool is an int in Python, but not a value of an integer
    parameter (the ROS descriptor refuses it): true for costmap_every must not read as 1."""
    from uge_mpc_ros.ros.params import SPEC_BY_NAME, check_value, parse_assignment

    spec = SPEC_BY_NAME[name]
    assert type(spec.default) is int
    assert check_value(spec, 3) == 3
    for value in (True, False):
        with pytest.raises(ValueError, match=f"parameter {name}: expected int"):
            check_value(spec, value)
    with pytest.raises(ValueError, match="expected int"):
        parse_assignment(f"{name}:=true")


# -- cost_to_go.py -----------------------------------------------------------------------------
@pytest.mark.parametrize("path", ["search", "search_scipy"])
def test_a_knight_move_may_not_cross_a_wall_cell(path: str) -> None:
    """b3_ctg_knight_one_cell: the knight move between cells (1, 2) and (0, 0) crosses cells
    (1, 1) and (0, 1) (its segment between the centres crosses the row boundary at column 1.5).
    With (0, 1) a wall, the way from (1, 2) to (0, 0) is three orthogonal steps, 3 cells, not
    sqrt(5); the diagonal (1, 1) -> (0, 0) would cut the wall's corner too."""
    from uge_mpc_ros import cost_to_go

    walls = np.array([[False, True, False, False],
                      [False, False, False, False]])
    search = getattr(cost_to_go, path)
    out = search(walls, np.array([1 * 4 + 2], np.int64), np.array([0.0]), 0.5)  # from cell (1, 2)
    assert out[0, 0] == pytest.approx(3 * 0.5)
    assert out[1, 0] == pytest.approx(2 * 0.5)
    assert out[0, 3] == pytest.approx(2 ** 0.5 * 0.5)  # a diagonal with both neighbours free


# -- bench/tables.py ---------------------------------------------------------------------------
def test_table_cells_give_the_exact_success_count() -> None:
    """b3_tables_k_truncated: the cell's k/n is recovered from the rate: 29 successes of 100 give
    a rate 0.29 whose product with 100 is 28.999999999999996 in float64, which must read 29/100."""
    from uge_mpc_ros.bench.tables import mpc_summary, mpc_table

    trials = [{"world": "mpc_1", "method": "uge", "success": i < 29, "reason": "goal" if i < 29 else "timeout",
               "sim_time_s": 10.0 + i} for i in range(100)]
    table = mpc_table(mpc_summary(trials), ["uge"])
    assert "(29/100)" in table and "(28/100)" not in table


# -- ros/replay.py -----------------------------------------------------------------------------
def test_the_replay_report_keeps_the_most_frequent_refusals() -> None:
    """b3_replay_faults_least_first: the report lists the refusals most frequent first, and the
    top ones only: with seven distinct faults the six most frequent are kept, the rarest dropped."""
    from uge_mpc_ros.ros.replay import ReplayCycle, _fault_counts

    faults = [f"fault {k}" for k in range(7) for _ in range(k + 1)]  # fault k occurs k + 1 times
    cycles = [ReplayCycle(i, "driving", np.zeros(2), None, 0.0, False, 1.0, 0, 0.0, 1.0, faults=(f,))
              for i, f in enumerate(faults)]
    counts = _fault_counts(cycles)
    assert list(counts) == [f"fault {k}" for k in range(6, 0, -1)]
    assert counts["fault 6"] == 7 and "fault 0" not in counts


# -- run by the lead after the helper's deadline (the list's remaining mutants) -----------------
@pytest.mark.parametrize("method", ["mppi", "log_mppi", "mog_mppi", "svmpc", "uge"])
@pytest.mark.parametrize("bad", [[float("nan"), 0.0], [1.0, float("inf")]])
def test_a_non_finite_command_in_effect_is_refused_and_the_old_one_kept(method: str, bad: list) -> None:
    """b3_base_command_nan_accepted: every feasible sequence starts from the command in effect, so
    a NaN or infinite one would make every later plan NaN; it is refused with the reason and the
    command set before stays in force."""
    controller = make_controller(method, VehicleConfig(), seed=0, horizon=20)
    controller.set_command_in_effect(np.array([1.0, 0.1]))
    with pytest.raises(ValueError, match="finite"):
        controller.set_command_in_effect(np.array(bad))
    assert controller.command_in_effect.tolist() == [1.0, 0.1]


def test_the_euclidean_ablation_scores_a_candidate_only_against_the_other_particles() -> None:
    """b3_uge_euclid_unmasked: two particles, at (0, 0) and (10, 0); particle 1's candidates at
    (1, 0) and (10, 3). Against particle 0 only (its own particle masked) they score 1 and
    sqrt(109), by hand; counting the own particle too would give 10 and 3 + sqrt(109)."""
    from uge_mpc_ros.controllers.uge import _other_particles, euclidean_score

    means = np.array([[[0.0, 0.0, 0.0]], [[10.0, 0.0, 0.0]]])  # (N=2, T+1=1, 3)
    c_means = np.array([[[[1.0, 0.0, 0.0]], [[10.0, 3.0, 0.0]]]])  # (N-1=1, M=2, T+1=1, 3)
    scores = euclidean_score(c_means, means, _other_particles(2))
    assert scores.shape == (1, 2)
    assert scores[0].tolist() == pytest.approx([1.0, np.sqrt(109.0)], abs=1e-12)


def test_with_the_nominal_cost_known_every_sample_keeps_its_perturbation(open_costmap) -> None:
    """b3_base_nominal_zeroed_twice: UGE's final update passes the nominal's cost, so the mean joins
    the average as an extra entry and all ``num_samples`` rolled samples are perturbed; zeroing
    sample 0 as well would count the mean twice and lose a sample. Oracle: sample 0's rollout is
    the feasible rollout of mean + the given noise[0], and the caller's noise is left as given."""
    from uge_mpc_ros.controllers.base import mppi_update

    controller = make_controller("mppi", VehicleConfig(), seed=1, horizon=20, include_nominal=True)
    controller.set_command_in_effect(np.array([1.0, 0.0]))
    mean = np.tile([1.0, 0.0], (20, 1))
    noise = np.random.default_rng(7).normal(0.0, [0.5, 0.2], (8, 20, 2))
    given = noise.copy()
    out = mppi_update(controller, np.zeros(3), mean, open_costmap, np.array([6.0, 0.0]), 8, noise=noise,
                      nominal_cost=123.0)
    assert np.array_equal(noise, given)
    _, expected = controller.feasible_rollout(np.zeros(3), mean + given[:1])
    assert np.allclose(out["states"][0], expected[0], atol=1e-12)
    assert len(out["costs"]) == 9 and out["costs"][0] == 123.0


def test_the_goal_seed_block_is_the_three_by_three_cells_round_the_goal() -> None:
    """b3_ctg_seed_rows: the geodesic search starts from the goal's cell and its 8 neighbours, each
    at its straight-line distance from the goal (hand-computed on a 1 m grid)."""
    from uge_mpc_ros.cost_to_go import OK, seeds

    walls = np.zeros((10, 10), dtype=bool)
    cells, dist, status = seeds(walls, 1.0, np.zeros(2), np.array([4.5, 4.5]))  # the centre of cell (4, 4)
    assert status == OK
    expected = {r * 10 + c: float(np.hypot(r - 4, c - 4)) for r in (3, 4, 5) for c in (3, 4, 5)}
    assert dict(zip(cells.tolist(), dist.tolist())) == pytest.approx(expected)


def test_point_cost_reads_the_top_row_and_right_column_of_the_grid() -> None:
    """b3_cm_point_cost_last_row: the grid's last row and column are inside the map: an occupied
    cell there reads 1.0 and a free one 0.0, not the outside cost (0.5 here)."""
    from uge_mpc_ros.costmap import CircleFootprint, Costmap

    occupied = np.zeros((4, 5), dtype=bool)
    occupied[3, 1] = True  # top row
    occupied[1, 4] = True  # right column
    grid = Costmap(occupied, 1.0, (0.0, 0.0), CircleFootprint.covering(VehicleConfig()), outside_cost=0.5)
    xs = np.array([1.5, 2.5, 4.5, 4.5, 5.5])
    ys = np.array([3.5, 3.5, 1.5, 0.5, 1.5])
    assert grid.point_cost(xs, ys).tolist() == [1.0, 0.0, 1.0, 0.0, 0.5]


def test_the_replay_report_counts_the_cycles_whose_command_is_identical() -> None:
    """b3_replay_identical_axis: of four compared cycles, one differs in speed and one in
    steering: two are identical (counted per cycle, over both components)."""
    from pathlib import Path

    from uge_mpc_ros.ros.replay import ReplayCycle, ReplayResult

    def cycle(command, recorded) -> ReplayCycle:
        return ReplayCycle(0, "driving", np.array(command), np.array(recorded), 0.01, False, 1.0, 512, 1.0, 5.0)

    cycles = [cycle([1.0, 0.1], [1.0, 0.1]), cycle([1.0, 0.1], [1.2, 0.1]), cycle([1.0, 0.1], [1.0, 0.3]),
              cycle([0.5, 0.0], [0.5, 0.0])]
    result = ReplayResult(Path("bag"), "recorded cycles", "uge", cycles, np.zeros((1, 3)), None, [], 0.1)
    assert result.summary()["identical_commands"] == 2


def test_wall_cells_of_the_geodesic_field_count_as_reached_when_their_free_neighbour_is() -> None:
    """b3_ctg_wall_reached_kept: a wall cell takes its nearest free cell's value and its reached
    flag, so a start in contact with an obstacle (a colliding rollout's states) is not taken for
    "goal unreachable" (the straight-line fallback). One block on an otherwise free 4 x 4 m map:
    every free cell is reached, so every cell, walls included, must be."""
    from uge_mpc_ros.costmap import CircleFootprint, Costmap
    from uge_mpc_ros.cost_to_go import OK, collision_walls, compute

    occupied = np.zeros((40, 40), dtype=bool)
    occupied[15:25, 18:22] = True
    grid = Costmap(occupied, 0.1, (0.0, 0.0), CircleFootprint.covering(VehicleConfig()), outside_cost=0.0)
    walls = collision_walls(grid)
    assert walls.any() and (~walls).any()
    field = compute(grid, np.array([3.5, 2.0]))
    assert field.status == OK
    assert field.reached.all()


def test_a_goal_moved_only_in_y_gets_its_own_geodesic_field() -> None:
    """b3_ctg_cache_key_y: the field is cached per goal; a goal moved 1 m in y alone must not reuse
    the old goal's field (its value at the new goal's cell is ~0, at the old one's ~1 m)."""
    from uge_mpc_ros.costmap import CircleFootprint, Costmap
    from uge_mpc_ros.cost_to_go import goal_field

    grid = Costmap(np.zeros((40, 40), dtype=bool), 0.1, (0.0, 0.0), CircleFootprint.covering(VehicleConfig()),
                   outside_cost=0.0)
    first = goal_field(grid, np.array([3.05, 2.05]))
    second = goal_field(grid, np.array([3.05, 1.05]))
    assert second.goal.tolist() == [3.05, 1.05]
    assert second.values[10, 30] == pytest.approx(0.0, abs=1e-9)  # the new goal's cell (row 10, col 30)
    assert second.values[20, 30] == pytest.approx(1.0, abs=0.05)
    assert first.values[20, 30] == pytest.approx(0.0, abs=1e-9)
