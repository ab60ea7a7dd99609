"""Fifth blind mutation list, half a: the numerical core (issue 15, "Done when").

Written by a helper (session 9, H1) who had not opened, grepped or listed anything under test/
(nor test/README.md, nor docs/results/mutation*.json) when this file was committed: the commit
time of this file is the evidence. Only production code under uge_mpc_ros/ was read
(controllers, kernels, gaussian, cost, cost_to_go, costmap, actuator, dynamics, motion_model,
plant, world, world_check, world_gen, stats, path_metrics, trajopt, bench), and the earlier
lists tools/mutants_blind.py, mutants_blind2.py, mutants_blind3.py, mutants_blind4a.py and
mutants_blind4b.py, to avoid repeating them (no line they mutate is mutated here). Half b (the
navigator path and ROS files) is tools/mutants_blind5b.py, written at the same time by another
helper. Each entry is (id, file, exact old text, new text, rationale); the old text occurs
exactly once in its file (tools/mutation_blind.py refuses the mutant otherwise). Nine in the
controllers and kernels, eight in cost, cost-to-go, costmap and dynamics, seven in plant,
path metrics, world, world check and the bench. Nothing is marked equivalent in advance;
candidates judged equivalent (or dead code) while writing are listed below and were left out.

    .venv/bin/python tools/mutation_blind.py --list blind5a --check
    .venv/bin/python tools/mutation_blind.py --list blind5a --baseline
    .venv/bin/python tools/mutation_blind.py --list blind5a --jobs 1 --no-dds

Left out as equivalent (or dead code) while writing: VehicleConfig.braking_distance ignoring
``decel`` (no production caller); Costmap.from_world / from_shapes not passing ``inflation`` on
(no production caller passes one: the default is used either way); footprint_corners_xy's
``+ cos * body[:, 1]`` sign (the footprint is symmetric about the body x axis: the same corner
set, only the winding changes, which shapely ignores); path_metrics' ``later = j >= i + 2`` as
``i + 1`` (adjacent segments meet only at the shared vertex, t = 1, excluded by the half-open
test; collinear ones have denom 0); GoalField.distance's ``max(width - 2, 0)`` as ``width - 1``
(at the last column fu = 0, the same value); grid_dijkstra without its stale-entry test (a
stale entry re-expands a cell at its final distance: no improvement) or with ``<=`` for the
seeds (duplicates only); world_check's stale-node test removed (only slower); the read-ahead
size ``next_draw`` (the drawn numbers are the same); SV-MPC's prior with the difference's sign
flipped (the particles sit on the mixture's centres: its gradient is ~1e-27); MoG-MPPI's means
without the final projection (a weighted mean of feasible sequences is feasible, actuator.py);
the UGE candidates count using ``iterations`` for ``separation_iterations`` (without
separation no candidate is rolled out, whatever m is); hellinger_sq through 1 - exp instead of
-expm1 (only the rounding of tiny H^2 differs).
"""

from __future__ import annotations

from mutants_blind import Mutant

MUTANTS: list[Mutant] = [
    # == controllers, kernels ===================================================================
    Mutant("b5a_base_boost_compounds", "uge_mpc_ros/controllers/base.py",
           "self.noise_std = noise * boost[0] if boost[0] != 1.0 else noise.copy()",
           "self.noise_std = self.noise_std * boost[0] if boost[0] != 1.0 else noise.copy()",
           "the progress boost scales the current (already boosted) noise instead of the saved "
           "unboosted one: a boost changed from x2 to x3 gives x6 (a stale value kept)"),
    Mutant("b5a_mppi_update_nominal_unconditional", "uge_mpc_ros/controllers/base.py",
           "if cfg.include_nominal and nominal_cost is not None:",
           "if nominal_cost is not None:",
           "mppi_update adds the unperturbed mean with its known cost even when include_nominal is "
           "False: UGE-MPC with include_nominal=False still averages its best particle in (a dropped check)"),
    Mutant("b5a_uge_separation_gain_unboosted", "uge_mpc_ros/controllers/uge.py",
           "return shape, self.noise_std * np.asarray(cfg.separation_gain, dtype=float)",
           "return shape, np.asarray(cfg.noise_std, dtype=float) * np.asarray(cfg.separation_gain, dtype=float)",
           "with a separation_gain the separation's std is built from the config's noise_std, not the "
           "controller's current one: the progress boost no longer widens the separation (the wrong one "
           "of two similar variables)"),
    Mutant("b5a_uge_euclidean_heading", "uge_mpc_ros/controllers/uge.py",
           "diff = c_means[:, :, None, :, :2] - means[None, None, :, :, :2]",
           "diff = c_means[:, :, None, :, :3] - means[None, None, :, :, :3]",
           "the euclidean ablation's distance includes the heading (radians added to metres), not "
           "the positions only (a wrong slice)"),
    Mutant("b5a_uge_refine_both_always", "uge_mpc_ros/controllers/uge.py",
           "if cfg.refine == \"best_and_nominal\" and best != 0:",
           "if cfg.refine == \"best_and_nominal\":",
           "refine=best_and_nominal splits the MPPI samples in two even when the warm start itself is "
           "the cheapest particle: two half-size updates around the same sequence instead of one "
           "full one (a dropped condition)"),
    Mutant("b5a_svmpc_step_size_ignored", "uge_mpc_ros/controllers/svmpc.py",
           "z = z + cfg.step_size * (drive + repulse) / norm[:, None]",
           "z = z + (drive + repulse) / norm[:, None]",
           "the SVGD step size epsilon is read into the config but not used: every step is 1 "
           "(a config field not passed on; the default is 1.0)"),
    Mutant("b5a_shaped_lowpass_gain", "uge_mpc_ros/controllers/shaped_noise.py",
           "gain = math.sqrt(1.0 - a * a)",
           "gain = math.sqrt(1.0 - a)",
           "the AR(1) innovation gain sqrt(1 - a) instead of sqrt(1 - a^2): the lowpass noise is no "
           "longer stationary at std (it decays to ~0.72 std at a = exp(-0.05))"),
    Mutant("b5a_mog_grid_floor", "uge_mpc_ros/controllers/mog_mppi.py",
           "n_s = math.ceil(others / n_v)",
           "n_s = others // n_v",
           "the steering grid rounds down: fewer grid points than components (15 others, 2 speeds: "
           "14 points), so the index spread repeats some and two initial components coincide"),
    Mutant("b5a_registry_uge_bench_2048", "uge_mpc_ros/controllers/__init__.py",
           "if budget >= 2048:",
           "if budget > 2048:",
           "UGE's benchmark settings switch to 16 particles only above 2048: at the paper's own budget "
           "2048 the small-budget proportions (6 particles) are used (< for <=)"),
    Mutant("b5a_kernel_footprint_far_column", "uge_mpc_ros/kernels.py",
           "col = int(min(max(fc, -1.0), float(width))) + 1",
           "col = int(min(max(fc, -1.0), float(width - 1))) + 1",
           "the compiled footprint lookup clamps a circle beyond the last column onto the last "
           "interior column instead of the outside border (an off-by-one: outside_cost ignored there)"),
    # == cost, cost-to-go, costmap, dynamics ====================================================
    Mutant("b5a_cost_braking_no_sign", "uge_mpc_ros/cost.py",
           "reach = np.sign(speed) * speed ** 2 / (2.0 * self.decel)",
           "reach = speed ** 2 / (2.0 * self.decel)",
           "the braking clearance is looked up ahead of the truck even when it reverses (the stop "
           "goes backwards): a dropped sign"),
    Mutant("b5a_cost_breakdown_uncounted", "uge_mpc_ros/cost.py",
           "out[name] = float(np.where(self.counted[row], values, 0.0).sum())",
           "out[name] = float(values.sum())",
           "the per-term breakdown sums the states after the goal too: the shares no longer add up "
           "to the total of a plan that reaches the goal (a dropped mask)"),
    Mutant("b5a_cost_previous_command_dropped", "uge_mpc_ros/cost.py",
           "inputs = CostInputs(states, controls, costmap, goal, previous_command)",
           "inputs = CostInputs(states, controls, costmap, goal)",
           "trajectory_cost does not pass the command in effect on: the smoothness term's first change "
           "u_0 - u_{-1} is free (a parameter read but not passed on)"),
    Mutant("b5a_ctg_lookup_half_cell", "uge_mpc_ros/cost_to_go.py",
           "u = (x - self.origin[0]) / self.resolution - 0.5",
           "u = (x - self.origin[0]) / self.resolution",
           "the bilinear lookup's x coordinate is not shifted to the cell centres: the field is read "
           "half a cell off in x (an off-by-half)"),
    Mutant("b5a_ctg_border_sides_dropped", "uge_mpc_ros/cost_to_go.py",
           "        border[:, [0, -1]] = True\n",
           "",
           "a goal outside the window seeds only the top and bottom rows of the border, not the left "
           "and right columns: a goal beside the window is reached the long way round (a dropped line)"),
    Mutant("b5a_raster_y_bound_xmax", "uge_mpc_ros/costmap.py",
           "occupied = (gx < xmin) | (gx > xmax) | (gy < ymin) | (gy > ymax)",
           "occupied = (gx < xmin) | (gx > xmax) | (gy < ymin) | (gy > xmax)",
           "the outside of the bounds above ymax is tested against xmax: in a non-square world "
           "(to_open, 16 x 12 m) the strip beyond the top wall is free in the costmap (the wrong one of "
           "two similar variables)"),
    Mutant("b5a_raster_half_cell", "uge_mpc_ros/costmap.py",
           "half_diag = 0.5 * math.sqrt(2.0) * resolution",
           "half_diag = 0.5 * resolution",
           "rasterisation marks a cell within half a cell (not half a diagonal) of an obstacle: a thin "
           "wall crossing a cell corner can fall between cell centres (a mis-scaled constant)"),
    Mutant("b5a_dyn_min_turn_radius_sin", "uge_mpc_ros/dynamics.py",
           "return self.wheelbase / math.tan(self.max_steer)",
           "return self.wheelbase / math.sin(self.max_steer)",
           "the minimum turn radius of the rear axle uses sin instead of tan (that is the front "
           "wheel's radius): the feasibility search's arcs are 13 % wider than the truck can turn"),
    # == plant, path metrics, world, world check, bench =========================================
    Mutant("b5a_plant_integrates_target", "uge_mpc_ros/plant.py",
           "self.state = model.step(self.state, self.actual)",
           "self.state = model.step(self.state, target)",
           "the plant integrates the commanded [v, delta] instead of the lagged, rate-limited actual "
           "values (the wrong one of two similar variables: the lag only shows in ``actual``)"),
    Mutant("b5a_loops_last_pair", "uge_mpc_ros/path_metrics.py",
           "i = np.arange(start, min(start + _CHUNK, n - 2))[:, None]",
           "i = np.arange(start, min(start + _CHUNK, n - 3))[:, None]",
           "the crossing test stops one segment early: segment n-3 is never tested against the last "
           "segment, so a loop closed by the final segment is missed (an off-by-one)"),
    Mutant("b5a_world_circle_gap_rotation", "uge_mpc_ros/world.py",
           "by = -sin * rx + cos * ry",
           "by = sin * rx + cos * ry",
           "the circle's lateral offset in the footprint frame has the wrong sign on the sin term: at a "
           "heading other than 0 or pi the exact circle collision test looks at a mirrored rotation"),
    Mutant("b5a_world_check_margin_half_width", "uge_mpc_ros/world_check.py",
           "grown = replace(vehicle, length=vehicle.length + 2 * margin, width=vehicle.width + 2 * margin)",
           "grown = replace(vehicle, length=vehicle.length + 2 * margin, width=vehicle.width + margin)",
           "the feasibility search grows the footprint by only margin/2 on each side: a path with less "
           "lateral clearance than ``margin`` is accepted (a mis-scaled constant)"),
    Mutant("b5a_tables_looped_counts_all", "uge_mpc_ros/bench/tables.py",
           "\"looped\": sum(v > 0 for v in loops)",
           "\"looped\": sum(v >= 0 for v in loops)",
           "Table II's 'runs with a loop' counts every run with a loop count, zero included (>= for >)"),
    # (session 13: the trial's CostConfig comes from cost_setup, which also takes cost.* overrides)
    Mutant("b5a_bench_mpc_lambda_u_dropped", "uge_mpc_ros/bench/mpc.py",
           "cost = cost_setup(spec.get(\"goal_distance\", \"euclidean\"), spec.get(\"lambda_u\", 0.0), spec.get(\"overrides\"))",
           "cost = cost_setup(spec.get(\"goal_distance\", \"euclidean\"), 0.0, spec.get(\"overrides\"))",
           "the MPC benchmark's --lambda-u is recorded in the spec and the meta but not passed to the "
           "trial's CostConfig (a config field read but not passed on)"),
]
