"""Eighth blind mutation list: the numerical core and the navigator path (issue 15, "Done when").

Written by a helper (session 12, blind8) who had not opened, grepped or listed anything under
test/ (nor test/README.md, nor docs/results/mutation*.json, nor tools/oracle_mutants.py) when
this file was committed: the commit time of this file is the evidence. Only production code
under uge_mpc_ros/ (outside ros/) was read: stats, path_metrics, plant, actuator, dynamics,
gaussian, costmap, cost, controllers (base, mppi, uge, mog_mppi, svmpc, log_mppi,
shaped_noise, __init__), local_map, cost_to_go, sim/closed_loop, trajopt, navigator,
command_stage, progress, goal, input_gate, recovery, scan_fusion, odometry, frames and
param_meta; and the earlier lists tools/mutants_blind.py, mutants_blind2.py, mutants_blind3.py,
mutants_blind4a.py, mutants_blind4b.py, mutants_blind5a.py, mutants_blind5b.py,
mutants_blind6.py and mutants_blind7.py, to avoid repeating them (no line they mutate is mutated
here: their old texts were located in the current files and those lines skipped). Each entry is
(id, file, exact old text, new text, rationale); the old text occurs exactly once in its file
(tools/mutation_blind.py refuses the mutant otherwise). 18 in the numerical core, 12 in the
navigator path. (A first commit of this file mutated cost_to_go's start-unreached test, a line
mutants_blind4a.py already mutates; it was replaced by b8_cost_min_goal_distance_uncounted in
the next commit, still before anything under test/ was opened.) Nothing is marked equivalent in advance; candidates judged equivalent (or dead,
or breaking everything at the defaults) while writing are listed below and were left out.

    .venv/bin/python tools/mutation_blind.py --list blind8 --check
    .venv/bin/python tools/mutation_blind.py --list blind8 --baseline
    .venv/bin/python tools/mutation_blind.py --list blind8 --jobs 1 --no-dds

Left out as equivalent (or unreachable, or not plausible) while writing: the navigator's
command stage built with reverse_speed=recovery_speed whatever recovery_reverse says (without
it nothing ever commands a negative speed: the plans stay >= speed_low = 0 and the recovery's
command is 0, so the wider range is never used); optimise_to_goal's success test without ``not
plan.collided`` (reached means the goal state comes before the first hit, and collided is
first_hit <= end = first_goal, so reached implies not collided); MPPI's best_sample_cost from
``out["costs"]`` (the same array as rolled_costs without a known nominal cost, which Mppi never
passes); leaves_contact's ``if hits[-1]`` restricted to end_free (a path ending in contact fails
the prefix test anyway); Costmap.cell_of with ``nan=0.0`` for columns (a NaN state is NaN in
both coordinates and its row still lands on the border); VehicleConfig.speed_low without the
max() (v_min < 0 without allow_reverse is refused at construction); LocalMapConfig.cells with
int() for ceil() (20 / 0.1 is exactly 200.0 in float64); log_mean_exp with a sum for the mean
(MoG-MPPI's groups are all of one size: a constant shift of every log weight); GoalState.sweep
without its track test (the navigator's _restart_track voids _checked on every new track);
Navigator._predict without its lower clamp (a small negative latency gives ceil(...) = 0 steps);
MogMppiConfig.per_component and SvmpcConfig.per_particle without their "- 1" terms (a
BudgetError at the default budget: everything breaks, not a plausible silent bug).
"""

from __future__ import annotations

from mutants_blind import Mutant

MUTANTS: list[Mutant] = [
    # == numerical core (18) ====================================================================
    Mutant("b8_stats_wilson_k_above_n", "uge_mpc_ros/stats.py",
           "if n < 0 or not 0 <= k <= max(n, 0):",
           "if n < 0 or not 0 <= k:",
           "wilson() accepts more successes than trials (k > n) and returns an interval instead of "
           "the ValueError its check promises (a dropped bound)"),
    Mutant("b8_stats_median_iqr_accepts_inf", "uge_mpc_ros/stats.py",
           "if not np.all(np.isfinite(x)):",
           "if np.isnan(x).any():",
           "median_iqr refuses NaN only: an infinite time passes into the table's median and IQR "
           "(the docstring's 'times must be finite' checked as 'not NaN')"),
    Mutant("b8_spl_failure_without_reference", "uge_mpc_ros/path_metrics.py",
           "    if not success:\n",
           "    if not success and shortest is not None:\n",
           "a failed run without a shortest-path reference gets SPL None (left out of mean_spl) "
           "instead of 0: S = 0 makes SPL 0 whatever l is (Anderson et al.), the order of two tests "
           "swapped"),
    Mutant("b8_plant_speed_lag_steer_tau", "uge_mpc_ros/plant.py",
           "dv = _lag(target[0] - v, self.config.speed_tau, dt)",
           "dv = _lag(target[0] - v, self.config.steer_tau, dt)",
           "the simulated ESC lags with the servo's time constant (0.1 s instead of 0.2 s): the wrong "
           "one of two settings"),
    Mutant("b8_actuator_step_lower_clips_previous", "uge_mpc_ros/actuator.py",
           "out = np.clip(_limited(previous, target, rates), np.minimum(self.lower, previous),",
           "out = np.clip(_limited(previous, target, rates), self.lower,",
           "feasible_step clips a previous command below the (live-lowered) range straight into it "
           "in one step instead of bringing it back at the rate limits (the docstring's 'comes back "
           "into it at the rate limits'; only the lower side)"),
    Mutant("b8_cost_config_infinite_weight", "uge_mpc_ros/cost.py",
           "if not (value >= 0 and math.isfinite(value)):",
           "if not value >= 0:",
           "CostConfig takes an infinite weight (lambda_obs = inf, ...) although its message says "
           "'a finite number >= 0': inf * 0 = NaN costs later (a dropped finiteness check)"),
    Mutant("b8_cost_terms_scale_not_passed", "uge_mpc_ros/cost.py",
           "SmoothnessTerm(config.lambda_u, control_scale),",
           "SmoothnessTerm(config.lambda_u),",
           "cost_terms does not pass control_scale on: C_u is the unscaled ||du||^2 (the controllers "
           "pass noise_std as the scale; lambda_u > 0 only)"),
    Mutant("b8_braking_term_infinite_decel", "uge_mpc_ros/cost.py",
           "if not (math.isfinite(self.decel) and self.decel > 0):",
           "if not self.decel > 0:",
           "without a braking limit (decel inf, trajectory_cost's default) the braking term adds "
           "lambda_brake C_obs(x_t) at every state instead of nothing (the docstring's 'adds nothing')"),
    Mutant("b8_base_step_keeps_old_command", "uge_mpc_ros/controllers/base.py",
           "        self.command_in_effect = np.asarray(plan.command, dtype=float).copy()\n",
           "",
           "Controller.step no longer makes the returned command the command in effect: a caller "
           "that does not set it (MPC without the navigator) projects every plan from standstill "
           "(a dropped line; the docstring says it becomes the command in effect)"),
    Mutant("b8_uge_gain_ignored_with_method_noise", "uge_mpc_ros/controllers/uge.py",
           "if kind == self.config.noise_space and std is self.noise_std:",
           "if kind == self.config.noise_space:",
           "with separation_noise 'method' the separation uses noise() itself whatever "
           "separation_gain says: the gain is silently ignored (a setting not passed on)"),
    Mutant("b8_uge_budget_counts_unseparated", "uge_mpc_ros/controllers/uge.py",
           "return self.iterations if self.separation else 0",
           "return self.iterations",
           "the ablation without separation is budgeted (and reported) as if it rolled out the K "
           "iterations' candidates it never draws (the docstring: 'runs none')"),
    Mutant("b8_svmpc_prior_responsibility_sign", "uge_mpc_ros/controllers/svmpc.py",
           "resp = softmax_weights(-log_resp, 1.0, axis=1)",
           "resp = softmax_weights(log_resp, 1.0, axis=1)",
           "the mixture prior's responsibilities favour the farthest component instead of the "
           "nearest (softmax_weights takes costs: a sign; prior 'mixture' only)"),
    Mutant("b8_costmap_cell_right_edge", "uge_mpc_ros/costmap.py",
           "col = np.clip(col, -1, self.width).astype(np.intp) + 1",
           "col = np.clip(col, -1, self.width - 1).astype(np.intp) + 1",
           "points right of the grid land on its last column instead of the border: they cost that "
           "column's value, not outside_cost (an off-by-one in a clamp)"),
    Mutant("b8_rasterize_polygon_without_margin", "uge_mpc_ros/costmap.py",
           "occupied |= shapely.dwithin(union, points, half_diag).reshape(gx.shape)",
           "occupied |= shapely.dwithin(union, points, 0.0).reshape(gx.shape)",
           "polygons rasterised by cell centres only: a thin wall between centres is lost (the "
           "docstring's half-diagonal rule dropped for polygons; blind7 did circles)"),
    Mutant("b8_lm_zero_range_is_a_return", "uge_mpc_ros/local_map.py",
           "hit = finite & (ranges >= max(range_min, 1e-6)) & (ranges <= range_max)",
           "hit = finite & (ranges >= range_min) & (ranges <= range_max)",
           "with range_min 0 a beam reading 0 (a driver's invalid value) is a return at the sensor "
           "and marks the LiDAR's own cell (ScanStats: 'zero' is invalid; a dropped floor)"),
    Mutant("b8_cost_min_goal_distance_uncounted", "uge_mpc_ros/cost.py",
           "min_dist = np.where(rules.counted, inputs.straight, np.inf).min(axis=1)",
           "min_dist = inputs.straight.min(axis=1)",
           "CostResult.min_goal_distance is taken over every state instead of the counted ones "
           "(its comment: 'over the counted states'): states after the goal stop count (a dropped mask)"),
    Mutant("b8_trajopt_nominal_ignored", "uge_mpc_ros/trajopt.py",
           "controller.reset(nominal)",
           "controller.reset()",
           "optimise_to_goal starts from standstill instead of the given (or straight 0.5 m/s) "
           "nominal: the paper's TO initialisation not passed on"),
    Mutant("b8_sim_plant_controller_range", "uge_mpc_ros/sim/closed_loop.py",
           "plant = ActuatorPlant(plant_vehicle(vehicle), config.model_dt, config.plant,",
           "plant = ActuatorPlant(vehicle, config.model_dt, config.plant,",
           "the simulated plant gets the controller's range: a forward-only truck's ESC cannot "
           "reverse, so a recovery_reverse escape stands still (plant_vehicle's docstring)"),
    # == navigator path (12) ====================================================================
    Mutant("b8_nav_new_goal_keeps_stall_latch", "uge_mpc_ros/navigator.py",
           "self.progress.reset(new_goal=True)",
           "self.progress.reset()",
           "a new goal does not clear the no-progress latch: switch_to_geodesic stays on for the next "
           "goal ('until the goal changes'; a keyword not passed on)"),
    Mutant("b8_nav_approach_reverse_uncapped", "uge_mpc_ros/navigator.py",
           "command = np.array([min(max(command[0], -cap), cap), command[1]])",
           "command = np.array([min(command[0], cap), command[1]])",
           "the goal approach cap applies forwards only: a reversing truck arrives at full reverse "
           "speed (the comment says min() alone did exactly that)"),
    Mutant("b8_nav_predict_planner_range", "uge_mpc_ros/navigator.py",
           "model = BicycleModel(self.stage.motion_vehicle, latency_s / steps)  # a recovery may reverse",
           "model = BicycleModel(self.settings.vehicle, latency_s / steps)  # a recovery may reverse",
           "latency prediction clips a recovery's reverse command to the forward-only planner's range: "
           "the predicted pose stands still while the truck backs up (the wrong one of two vehicles)"),
    Mutant("b8_stage_rolling_emergency_decel", "uge_mpc_ros/command_stage.py",
           "slowest = max(abs(self.rolling) - self.vehicle.max_decel * self.period, 0.0)",
           "slowest = max(abs(self.rolling) - self.vehicle.emergency_decel * self.period, 0.0)",
           "the speed the truck may still have assumes it slowed at emergency_decel: the monitor "
           "checks a speed too low after emergency braking (the module's session-11 MPPI wall hit)"),
    Mutant("b8_stage_refuses_with_monitor_off", "uge_mpc_ros/command_stage.py",
           "if self.safety_time <= 0:",
           "if self.safety_time < 0:",
           "refuses() runs the monitor's test with safety_time 0 (off): a hold is blamed on the "
           "collision monitor that never brakes (a boundary comparison)"),
    Mutant("b8_goal_first_heading_not_anchored", "uge_mpc_ros/goal.py",
           "                    self._anchor = (self._anchor[0], float(yaw))\n",
           "",
           "the first heading of a goal sent without one is not anchored: later goals at the same "
           "place count as the same goal whatever their heading (a dropped line)"),
    Mutant("b8_gate_flood_at_exactly_the_cap", "uge_mpc_ros/input_gate.py",
           "if len(self._scans) > MAX_SCANS_PER_CYCLE:  # keep the newest arrivals",
           "if len(self._scans) >= MAX_SCANS_PER_CYCLE:  # keep the newest arrivals",
           "exactly MAX_SCANS_PER_CYCLE scans report '0 scans skipped' as a fault (a boundary "
           "comparison)"),
    Mutant("b8_fusion_pooled_angle_first_beam", "uge_mpc_ros/scan_fusion.py",
           "amin, inc = amin + 0.5 * (k - 1) * inc, k * inc",
           "amin, inc = amin, k * inc",
           "a pooled beam is traced at its group's first angle instead of the group's centre: dense "
           "scans are rotated by (k-1)/2 beams (a dropped offset)"),
    Mutant("b8_odom_pending_need_not_agree", "uge_mpc_ros/odometry.py",
           "if self._pending and self._jump(*self._pending[-1], stamp_ns, pose) is None:",
           "if self._pending:",
           "messages after a jump count toward its confirmation even when they jump among "
           "themselves: 'confirm consistent messages' becomes any three (a dropped check)"),
    Mutant("b8_rec_no_solution_after_zero_escapes", "uge_mpc_ros/recovery.py",
           "if config.after_s == 0.0 or waited < config.after_s:",
           "if waited < config.after_s:",
           "recovery_after 0 ('= never') makes a no_solution escape start at once instead of never "
           "(the held() twin keeps the test; a dropped special case)"),
    Mutant("b8_frames_is_below_itself", "uge_mpc_ros/frames.py",
           "return ancestor.lstrip(\"/\") in self._ancestors(frame.lstrip(\"/\"))[1:]",
           "return ancestor.lstrip(\"/\") in self._ancestors(frame.lstrip(\"/\"))",
           "is_below counts a frame as below itself (the docstring: 'a frame is not below itself'; an "
           "off-by-one slice)"),
    Mutant("b8_param_flat_name_override_ignored", "uge_mpc_ros/param_meta.py",
           "name = meta.name if meta.name is not None else prefix + f.name",
           "name = prefix + f.name",
           "flat_settings ignores a field's own parameter name (param(name=...)): e.g. a nested "
           "goal_radius is listed under its prefixed name (a setting not passed on)"),
]
