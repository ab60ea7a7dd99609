"""Fourth blind mutation list, half a: the core numerics (issue 15, "Done when").

Written by a helper who had not opened, grepped or listed anything under test/ (nor
test/README.md, nor docs/results/mutation*.json) when this file was committed: the commit time
of this file is the evidence. Only production code under uge_mpc_ros/ was read (controllers,
kernels, gaussian, dynamics, actuator, motion_model, cost, cost_to_go, trajopt, stats,
path_metrics, world, world_check, plant, bench, sim), and tools/mutants_blind.py,
mutants_blind2.py and mutants_blind3.py, to avoid repeating the earlier lists (no line they
mutate is mutated here). Half b (the navigator path and ROS files) is tools/mutants_blind4b.py,
written at the same time by another helper. Each entry is (id, file, exact old text, new text,
rationale); the old text occurs exactly once in its file (tools/mutation_blind.py refuses the
mutant otherwise). About 10 in the controllers, kernels and gaussian; 7 in cost, cost-to-go,
actuator, dynamics and motion model; 7 in statistics, path metrics, world, world check, plant,
bench tables and the simulator. Nothing is marked equivalent in advance; candidates judged
equivalent (or dead code) while writing are listed below and were left out.

    .venv/bin/python tools/mutation_blind.py --list blind4a --check
    .venv/bin/python tools/mutation_blind.py --list blind4a --baseline
    .venv/bin/python tools/mutation_blind.py --list blind4a --jobs 1 --no-dds

Left out as equivalent (or dead code) while writing: trajopt's success test without ``not
plan.collided`` (``reached`` already means the goal comes before any collision, so ``collided``
is False whenever ``reached``); ``CostResult.min_goal_distance`` unmasked (no production
reader); ActuatorModel.lower from ``v_min`` instead of ``speed_low`` (v_min < 0 needs
allow_reverse, so the two agree); the numpy speed_bounds' ``pv >= 0`` as ``pv > 0`` (both
branches give -accel / +accel at pv = 0); SV-MPC's kernel row sum ``axis=0`` vs ``axis=1`` and
``kernel.T`` (the RBF kernel is symmetric); evaluate_terms' ``first_hit is not None and frozen is
None`` without its first half (with no collision every term is kept and added the same way);
paired_table's pooled key without the group (the pair fields already hold the world);
_pair_sum's chunk test (the log of a product is the same sum of logs, only the rounding
differs); the footprint kernel's ``or k == 0`` (costs are >= 0, best starts at 0);
``feasible_distributions`` passing ``project=True`` always (projection of the already feasible
particles is the identity); the plant stepping ``self.model`` for a custom dt (blind3 already
mutates that choice); ``BicycleActuatorModel.jacobians`` (no production caller).
"""

from __future__ import annotations

from mutants_blind import Mutant

MUTANTS: list[Mutant] = [
    # == controllers, kernels, gaussian =========================================================
    Mutant("b4a_base_softmax_global_sum", "uge_mpc_ros/controllers/base.py",
           "return w / w.sum(axis=axis, keepdims=True)",
           "return w / w.sum()",
           "softmax_weights normalises over the whole array instead of along ``axis``: for MoG-MPPI and "
           "SV-MPC (per-group weights, axis=1) each group's weights sum to 1/G of what they should, "
           "so every updated mean shrinks towards zero (a wrong reduction)"),
    Mutant("b4a_base_reset_unprojected", "uge_mpc_ros/controllers/base.py",
           "self.nominal = self.feasible(nominal)\n        self._reset_method()",
           "self.nominal = nominal.copy()\n        self._reset_method()",
           "reset keeps the given warm start without projecting it onto the actuator limits: MoG's and "
           "SV-MPC's components are built from an infeasible nominal (a dropped clamp)"),
    Mutant("b4a_uge_persistent_unprojected", "uge_mpc_ros/controllers/uge.py",
           "particles[1:] = self.feasible(self._kept)",
           "particles[1:] = self._kept",
           "persistent particles restart from last cycle's sequences without re-projecting them from the "
           "new command in effect: their covariances/means assume a jump the actuators cannot make "
           "(they are rolled out with project=False)"),
    Mutant("b4a_uge_separation_shape_ignored", "uge_mpc_ros/controllers/uge.py",
           "shape = cfg.noise_space if cfg.separation_noise == \"method\" else cfg.separation_noise",
           "shape = cfg.noise_space",
           "separation_noise is read but not passed on: 'lowpass' / 'rate' separations silently use the "
           "method's own noise shape"),
    Mutant("b4a_uge_final_nominal_cost_warm", "uge_mpc_ros/controllers/uge.py",
           "cfg.mppi_samples,\n                              nominal_cost=float(costs[best]))",
           "cfg.mppi_samples,\n                              nominal_cost=float(costs[0]))",
           "the final MPPI update around the best particle weights that particle with the warm start's "
           "cost (the wrong one of two similar indices) whenever an explored particle is the cheapest"),
    Mutant("b4a_mog_include_nominal_axis", "uge_mpc_ros/controllers/mog_mppi.py",
           "noise[:, 0] = 0.0",
           "noise[0] = 0.0",
           "with include_nominal, the first GROUP is left unperturbed (all its samples equal its mean) "
           "instead of the first sample of every group (wrong axis)"),
    Mutant("b4a_svmpc_bandwidth_log", "uge_mpc_ros/controllers/svmpc.py",
           "bandwidth = max(med / np.log(count + 1.0), 1e-8)",
           "bandwidth = max(med / np.log(count), 1e-8)",
           "the median heuristic divides by log(P) instead of log(P + 1): a different kernel bandwidth "
           "(and division by log 1 = 0 for one particle)"),
    Mutant("b4a_kern_pipeline_steer_std", "uge_mpc_ros/kernels.py",
           "feasible[b, t, 1] = controls[g, t, 1] + white[b, t, 1] * std[1]",
           "feasible[b, t, 1] = controls[g, t, 1] + white[b, t, 1] * std[0]",
           "the fused perturbation scales the steering noise with the speed std (1 m/s -> 1 rad): the "
           "wrong index of a two-element array"),
    Mutant("b4a_kern_adaptive_retry_uncapped", "uge_mpc_ros/kernels.py",
           "min(2 * entry.interval, self.max_explore)",
           "2 * entry.interval",
           "the adaptive thread choice's re-try back-off is no longer capped at max_explore: after a few "
           "lost re-tries the other variant is never tried again (a dropped clamp)"),
    Mutant("b4a_gauss_no_wrap", "uge_mpc_ros/gaussian.py",
           "dth = wrap_angle(d[..., 2])",
           "dth = d[..., 2]",
           "the numpy Bhattacharyya path compares headings without wrapping: two trajectories whose "
           "headings differ by ~2 pi look maximally separated (a dropped wrap)"),
    # == cost, cost-to-go, actuator, motion model, dynamics ===================================
    Mutant("b4a_cost_collided_last_state", "uge_mpc_ros/cost.py",
           "return CostResult(total, rules.first_hit <= rules.end, rules.reached, rules.end, min_dist,\n",
           "return CostResult(total, rules.first_hit < rules.end, rules.reached, rules.end, min_dist,\n",
           "the plan's ``collided`` misses a collision at the last counted state (the horizon's end): "
           "off-by-one in the comparison"),
    Mutant("b4a_cost_after_goal_counted", "uge_mpc_ros/cost.py",
           "    np.copyto(stage, 0.0, where=~rules.counted)\n",
           "",
           "states after the goal state keep costing (obstacle + distance): the goal stop's mask is "
           "dropped, so reaching the goal early no longer ends the accumulation"),
    Mutant("b4a_ctg_seed_cell_corner", "uge_mpc_ros/cost_to_go.py",
           "xs = origin[0] + (cols + 0.5) * resolution",
           "xs = origin[0] + cols * resolution",
           "the seeds' distances to the goal are measured from the cells' corner in x instead of their "
           "centre (half-cell slip): the field is off by up to half a cell near the goal"),
    Mutant("b4a_ctg_search_divmod_height", "uge_mpc_ros/cost_to_go.py",
           "rows, cols = np.divmod(seed_cells, width)",
           "rows, cols = np.divmod(seed_cells, height)",
           "the compiled search unflattens the seed cells with the height (wrong one of two similar "
           "variables): on a non-square map the search starts from the wrong cells"),
    Mutant("b4a_ctg_start_reached_swapped", "uge_mpc_ros/cost_to_go.py",
           "if r0.size and not self.reached[r0.flat[0], c0.flat[0]]:",
           "if r0.size and not self.reached[c0.flat[0], r0.flat[0]]:",
           "the start-unreached test reads the transposed cell (swapped axes): an unreachable goal is "
           "costed with the penalised field, or a reachable one falls back to the straight line"),
    Mutant("b4a_act_project_start_unclipped", "uge_mpc_ros/actuator.py",
           "start = np.zeros(2) if command is None else np.clip(np.asarray(command, float), self.lower, self.upper)",
           "start = np.zeros(2) if command is None else np.asarray(command, float)",
           "ActuatorModel.project rate-limits from a command in effect outside the range limits (a "
           "dropped clamp): from v = 10 m/s the first block cannot drop below 9.6 -> clipped to v_max"),
    Mutant("b4a_mm_pipeline_start_unclipped", "uge_mpc_ros/motion_model.py",
           "start = np.zeros(2) if start_command is None else np.clip(np.asarray(start_command, float), a.lower, a.upper)",
           "start = np.zeros(2) if start_command is None else np.asarray(start_command, float)",
           "the fused projection (the controllers' hot path) starts from the unclipped command in effect, "
           "unlike ActuatorModel.project (a dropped clamp in one of two sibling paths)"),
    # == statistics, path metrics, world, world check, plant, bench, sim ======================
    Mutant("b4a_stats_wilson_half_n", "uge_mpc_ros/stats.py",
           "z * z / (4 * n * n)",
           "z * z / (4 * n)",
           "the Wilson half-width uses z^2 / 4n instead of z^2 / 4n^2 under the root: intervals too wide"),
    Mutant("b4a_pm_thin_last_stale", "uge_mpc_ros/path_metrics.py",
           "            last = xy[i]\n",
           "",
           "thin measures the spacing from the first point forever (stale value kept): once the path is "
           "min_spacing away from its start every jitter point is kept and standing still makes loops"),
    Mutant("b4a_world_clearance_farthest_circle", "uge_mpc_ros/world.py",
           "np.maximum(self._circle_gaps(states, vehicle).min(-1), 0.0)",
           "np.maximum(self._circle_gaps(states, vehicle).max(-1), 0.0)",
           "World.clearance takes the farthest circle instead of the nearest (a wrong reduction): the "
           "feasibility check's min_clearance is too large with two or more circles"),
    Mutant("b4a_wc_goal_primitive_full_step", "uge_mpc_ros/world_check.py",
           "g_end = g + prims[j, k, 3]",
           "g_end = g + step",
           "the path that ends inside a primitive is booked the primitive's whole length instead of the "
           "arc up to the goal sample: shortest-path lengths (SPL's reference) too long by up to a step"),
    Mutant("b4a_plant_steer_rate_unscaled", "uge_mpc_ros/plant.py",
           "self.steer_rate = vehicle.max_steer_rate * scale",
           "self.steer_rate = vehicle.max_steer_rate",
           "PlantConfig.limit_scale is read but not passed on to the steering rate: a weaker servo "
           "(mismatch study) still steers at the vehicle's full rate"),
    Mutant("b4a_sim_goal_endpoint_only", "uge_mpc_ros/sim/closed_loop.py",
           "if segment_point_distance(previous[:2], nxt[:2], goal) <= radius:",
           "if float(np.hypot(*(nxt[:2] - goal))) <= radius:",
           "the simulator's referee tests only the end of each plant step, not the swept segment: a fast "
           "truck passing through the goal disk between two steps is not counted as arriving"),
    Mutant("b4a_tables_path_all_runs", "uge_mpc_ros/bench/tables.py",
           "paths = [r[\"path_length\"] for r in ok if r.get(\"path_length\") is not None]",
           "paths = [r[\"path_length\"] for r in rows if r.get(\"path_length\") is not None]",
           "Table II's mean path length averages every run instead of the arrivals only (the wrong one of "
           "two similar lists)"),
]

RESERVE: set[str] = set()
