"""Fourteenth blind mutation list: the numerical core and the navigator path (issue 15, "Done when").

Written by a helper (session 19, blind14) who had not opened, grepped or listed anything under
test/ (nor test/README.md, nor docs/results/mutation*.json, nor tools/oracle_mutants.py, nor
tools/test_*.py) when this file was committed: the commit time of this file is the evidence. No
test was run. Only production code was read: under uge_mpc_ros/ (outside ros/) cost, gaussian,
kernels (threads, covariance recursion, the pairwise Bhattacharyya kernel), controllers/base,
controllers/uge, controllers/mppi, controllers/log_mppi, controllers/mog_mppi, controllers/svmpc,
controllers/__init__ (make_config), actuator, local_map, costmap, stats, bench/tune_space,
bench/tune, navigator, command_stage, progress, recovery, goal, input_gate, scan_fusion, odometry,
frames, params_file and param_meta; a few grepped lines of dynamics (the rate defaults), bench/mpc
and sim/fake_lidar_config (where with_settings is used); tools/mutants_blind.py (the Mutant type),
the head of tools/mutation_blind.py (the LISTS map), parts of
tools/mutants_blind13.py (its docstring and first and last entries), and the earlier lists
tools/mutants_blind.py, mutants_blind2.py, mutants_blind3.py, mutants_blind4a.py, mutants_blind4b.py,
mutants_blind5a.py, mutants_blind5b.py, mutants_blind6.py ... mutants_blind13.py,
whose old texts were collected by a script (importing each list) and marked on every file read:
no line they mutate is mutated again. Nothing under uge_mpc_ros/ros/ is mutated. Each entry is
(id, file, exact old text, new text, rationale); the old text occurs exactly once in its file
(tools/mutation_blind.py refuses the mutant otherwise). 18 in the numerical core (cost terms and
the trajectory rules, covariance propagation and the Bhattacharyya formula in numpy and in the
kernels, log-MPPI's log-normal parameters, MoG-MPPI's initial grid, SV-MPC's budget, the MPPI
update with a known nominal cost as UGE calls it, the actuator's rates, the local map's marking,
bench/tune), 12 in the navigator path (navigator, command stage, odometry, frames, input gate,
goal, params_file, param_meta). Nothing is marked equivalent in advance; candidates judged
equivalent (or unobservable, or uninformative) while writing are listed below and were left out.

    .venv/bin/python tools/mutation_blind.py --list blind14 --check
    .venv/bin/python tools/mutation_blind.py --list blind14 --baseline
    .venv/bin/python tools/mutation_blind.py --list blind14 --jobs 1 --no-dds

Left out as equivalent (or unobservable, or uninformative) while writing: base.log_mean_exp's
mean as a sum (every MoG component has the same sample count: a constant shift, the same
argmax); SV-MPC's ``kernel.T @ grad`` as ``kernel @ grad`` (the RBF kernel is symmetric);
Navigator._make_stage's ``reverse_speed`` without the recovery_reverse condition (a recovery that
may not reverse commands zero, so the widened range is never used: forward commands clip and
roll out alike); _predict's ``max(latency_s, 0.0)`` (a negative latency gives ceil(<= 0) = 0 steps,
the pose is returned); _check_progress's ``goal_distance != "geodesic"`` (replacing geodesic by
geodesic changes nothing); local_map's ``np.minimum(free_len, range_max)`` (a free length never
exceeds range_max: returns lie within it, less a cell, and no-returns are range_max); costmap's
``np.maximum(clearance, 0.0)`` in the inflation (cells with clearance <= 0 are set to 1 after);
recovery's ``scores[best] < scores[0]`` as ``<=`` (argmin returns the first minimum: equal scores
mean best == 0); leaves_contact without ``if hits[-1]: return False`` (the prefix test after it
covers a hit at the end); rolling_speed's ``speed * self.rolling >= 0.0`` as ``> 0.0`` (a zero
speed or rolling meets the earlier tests); actuator.speed_bounds' ``pv >= 0`` as ``pv > 0`` (at 0
both branches give -accel_dv and +accel_dv); evaluate_terms without the ``weight == 0`` skip (a zero
weight adds zeros); tune.main's reuse of the default's test runs for a best = default (the runs
are deterministic: the same records); SV-MPC's rbf_kernel ``diff`` with the sign flipped (not
equivalent, but with one SVGD step per cycle the repulsion is small against the driving term:
judged unobservable without reproducing the formula); BrakingTerm's x offset along sin (the
term is 0 in CostConfig's defaults; left for another list); NavigatorConfig without the
``safety_time > 0`` guard, UgeConfig's rollout count with n instead of n - 1 particles, and
SamplerConfig's ``used > budget`` as ``>=`` (each makes the default configuration raise: killed by
any test, it proves nothing about the suite).
"""

from __future__ import annotations

from mutants_blind import Mutant

MUTANTS: list[Mutant] = [
    # == numerical core (18) ====================================================================
    Mutant("b14_cost_straight_goal_wrong_axis", "uge_mpc_ros/cost.py",
           "self.straight = np.hypot(dx, self.states[..., 1] - self.goal[1], out=dx)",
           "self.straight = np.hypot(dx, self.states[..., 1] - self.goal[0], out=dx)",
           "CostInputs' straight-line goal distance subtracts the goal's x from the states' y (copy-paste "
           "axis slip): every goal cost, the goal stop and min_goal_distance are wrong unless goal x == y"),
    Mutant("b14_cost_plan_radius_margin_added", "uge_mpc_ros/cost.py",
           "return self.goal_radius - self.goal_margin",
           "return self.goal_radius + self.goal_margin",
           "plan_goal_radius widens the plan's goal disk by goal_margin instead of shrinking it (sign): the "
           "plan stops costing outside the navigator's disk"),
    Mutant("b14_cost_never_is_last_state", "uge_mpc_ros/cost.py",
           "never = steps  # index past the last state",
           "never = steps - 1  # index past the last state",
           "trajectory_rules' 'no collision' index is the last state (off by one): every row that does not "
           "reach the goal counts as collided at T and its last state is latched to C_collided"),
    Mutant("b14_cost_first_hit_unclipped", "uge_mpc_ros/cost.py",
           "first_hit = None if rules.latched is None else np.minimum(rules.first_hit, inputs.states.shape[1] - 1)",
           "first_hit = None if rules.latched is None else rules.first_hit",
           "evaluate_terms drops the clip of first_hit to T: in a batch where some rows collide and some do "
           "not, the goal term's frozen value indexes state T+1 (IndexError)"),
    Mutant("b14_cost_approach_cap_next_state", "uge_mpc_ros/cost.py",
           "cap = np.sqrt(2.0 * self.decel * inputs.straight[:, :-1])",
           "cap = np.sqrt(2.0 * self.decel * inputs.straight[:, 1:])",
           "ApproachTerm caps u_{t-1} by the distance of the state it leads to, not the one it is sent from "
           "(the navigator's cap): off by one state, the last control before the goal gets cap 0"),
    Mutant("b14_gauss_closed_xt_sign", "uge_mpc_ros/gaussian.py",
           "cov[..., XT] = qth * (t * ca - s_a)",
           "cov[..., XT] = qth * (t * ca + s_a)",
           "the closed-form x-theta covariance adds the prefix sum instead of subtracting it: differs from "
           "the recursion (and the finite-difference Jacobians) from step 2 on"),
    Mutant("b14_gauss_bc_quad_quarter", "uge_mpc_ros/gaussian.py",
           "per_step = 0.25 * (logdet_a + logdet_b) - 0.5 * np.log(det) - 0.125 * quad",
           "per_step = 0.25 * (logdet_a + logdet_b) - 0.5 * np.log(det) - 0.25 * quad",
           "numpy log BC weighs the Mahalanobis term 1/4 instead of 1/8 (confused with the log-det "
           "factors): differs from the dense textbook formula and the compiled kernel"),
    Mutant("b14_kernel_cov_xx_cross_single", "uge_mpc_ros/kernels.py",
           "return (xx + 2.0 * a * xt + a * a * tt + qx,",
           "return (xx + a * xt + a * a * tt + qx,",
           "the compiled covariance step drops the factor 2 of the symmetric x-theta cross term of A S A^T: "
           "every compiled xx covariance (UGE's distributions) is off once heading and x correlate"),
    Mutant("b14_logmppi_textbook_mu_sign", "uge_mpc_ros/controllers/log_mppi.py",
           "return math.log(mean) - 0.5 * sigma2, math.sqrt(sigma2)",
           "return math.log(mean) + 0.5 * sigma2, math.sqrt(sigma2)",
           "textbook log-normal parameters with mu = log m + sigma^2/2 (sign): the factor's mean is "
           "m e^{sigma^2}, not m ((+0.347, 0.833) instead of (-0.347, 0.833) for mean 1, variance 1)"),
    Mutant("b14_logmppi_authors_sigma_no_exp", "uge_mpc_ros/controllers/log_mppi.py",
           "return math.exp(0.5 * v), math.sqrt(math.exp(v) * math.expm1(v))",
           "return math.exp(0.5 * v), math.sqrt(math.expm1(v))",
           "the authors' effective sigma drops the e^v factor of the log-normal variance (1.199 becomes "
           "0.894 at noise_std (1.0, 10 deg)): not what log-MPPI_ros samples"),
    Mutant("b14_mog_grid_first_others", "uge_mpc_ros/controllers/mog_mppi.py",
           "grid = grid[np.round(np.linspace(0, len(grid) - 1, others)).astype(int)]  # drop spread-out extras",
           "grid = grid[:others]  # drop spread-out extras",
           "cover_range keeps the first grid points instead of spreading the dropped ones: with 16 "
           "components the top speed at full lock one way is never an initial component"),
    Mutant("b14_svmpc_per_particle_counts_no_update", "uge_mpc_ros/controllers/svmpc.py",
           "return self.samples_per_particle or (self.sample_budget - 1 - self.num_particles) // self.num_particles",
           "return self.samples_per_particle or (self.sample_budget - 1) // self.num_particles",
           "SV-MPC's filled sample count forgets the P updated particles it also rolls out: the default "
           "(512, 16 particles) spends 513 rollouts and raises BudgetError"),
    Mutant("b14_mppi_nominal_cost_misaligned", "uge_mpc_ros/controllers/base.py",
           "costs = np.concatenate([[nominal_cost], rolled_costs])",
           "costs = np.concatenate([rolled_costs, [nominal_cost]])",
           "mppi_update with a known nominal cost (UGE's refinement) appends it last while the nominal "
           "sequence is first: every weight is paired with the wrong sample"),
    Mutant("b14_actuator_accel_decel_swapped", "uge_mpc_ros/actuator.py",
           "self.rates = np.array([vehicle.max_accel * period, vehicle.max_decel * period,",
           "self.rates = np.array([vehicle.max_decel * period, vehicle.max_accel * period,",
           "ActuatorModel's projection rates swap accel and decel (3 vs 4 m/s^2): plans may speed up at "
           "4 m/s^2, which the command stage then refuses, and brake at only 3"),
    Mutant("b14_localmap_hit_row_uses_col_origin", "uge_mpc_ros/local_map.py",
           "row = np.floor(y / res).astype(np.int64) - self.origin_cell[1]",
           "row = np.floor(y / res).astype(np.int64) - self.origin_cell[0]",
           "the window row of a return subtracts the origin's column (wrong axis): returns are marked in "
           "the wrong rows (or dropped) whenever the window's origin has x != y"),
    Mutant("b14_tune_between_pairs_swapped", "uge_mpc_ros/bench/tune.py",
           "only_ref, only_other, shared = paired_counts(_by_run(tests[reference][which]), _by_run(runs[which]))",
           "only_ref, only_other, shared = paired_counts(_by_run(runs[which]), _by_run(tests[reference][which]))",
           "between_methods reports 'only reference' and 'only other' the wrong way round (swapped "
           "arguments; McNemar's p is symmetric and hides it)"),
    Mutant("b14_tune_params_dt_key", "uge_mpc_ros/bench/tune.py",
           'top["model_dt"] = float(value)',
           'top["dt"] = float(value)',
           "params_tree writes the config field name 'dt' instead of the node's parameter 'model_dt': the "
           "written params file names no parameter of the node"),
    Mutant("b14_tune_test_runs_ignored", "uge_mpc_ros/bench/tune.py",
           "bench = config.bench(method, config.test_worlds, config.test_runs or config.runs_per_world, overrides)",
           "bench = config.bench(method, config.test_worlds, config.runs_per_world, overrides)",
           "the held-out test ignores --test-runs and runs runs_per_world per test world (the table and the "
           "meta still say test_runs)"),
    # == navigator path (12) ====================================================================
    Mutant("b14_nav_approach_cap_ideal_actuator", "uge_mpc_ros/navigator.py",
           "if not (self.settings.navigator.goal_approach and self.settings.vehicle.actuator_limits):",
           "if not self.settings.navigator.goal_approach:",
           "the goal-approach cap also applies with the ideal actuator (the paper's setting; the parameter "
           "docs say it is off there): published speeds near the goal drop below the plan's"),
    Mutant("b14_nav_with_method_all_fields", "uge_mpc_ros/navigator.py",
           "common = {k: v for k, v in _fields(settings.controller).items() if k in SamplerConfig.__dataclass_fields__}",
           "common = dict(_fields(settings.controller))",
           "with_method passes the old method's own fields (num_particles, ...) to the new one: "
           "make_config refuses them (uge -> mppi raises ValueError)"),
    Mutant("b14_stage_monitor_commanded_speed", "uge_mpc_ros/command_stage.py",
           "moving = np.array([self.rolling_speed(command[0]), command[1]])",
           "moving = np.asarray(command, dtype=float)",
           "the collision monitor tests the commanded speed, not the speed the truck may still have after "
           "emergency braking (the session-11 bug the module docstring describes)"),
    Mutant("b14_stage_figures_not_from_standstill", "uge_mpc_ros/command_stage.py",
           "change = np.diff(np.vstack([np.zeros((1, 2)), commands]), axis=0)",
           "change = np.diff(commands, axis=0)",
           "command_figures forgets the standstill before the first command: the first acceleration and "
           "steering step are not counted, and one command raises on an empty max"),
    Mutant("b14_stage_recovery_reverse_clipped", "uge_mpc_ros/command_stage.py",
           "if not recovering and self.previous[0] < 0.0 and self.vehicle.speed_low >= 0.0:",
           "if self.previous[0] < 0.0 and self.vehicle.speed_low >= 0.0:",
           "a forward-only truck's recovery reverse (recovery_reverse) is clipped to >= 0 from its second "
           "cycle on: the escape alternates between reversing and stopping"),
    Mutant("b14_odom_interp_y_from_x", "uge_mpc_ros/odometry.py",
           "p0[1] + w * (p1[1] - p0[1])",
           "p0[1] + w * (p1[0] - p0[0])",
           "pose interpolation moves y by the x step (copy-paste axis slip): scan poses between odometry "
           "samples are wrong whenever the truck does not move along the diagonal"),
    Mutant("b14_frames_rotation_r10_sign", "uge_mpc_ros/frames.py",
           "[2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],",
           "[2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],",
           "rotation_matrix's R[1, 0] with the sign of R[0, 1]: a yawed LiDAR mount from TF gets its yaw "
           "mirrored (planar_mount reads atan2(R[1, 0], R[0, 0]))"),
    Mutant("b14_frames_compose_no_rotation", "uge_mpc_ros/frames.py",
           "return Transform(self.rotation @ other.translation + self.translation, self.rotation @ other.rotation)",
           "return Transform(other.translation + self.translation, self.rotation @ other.rotation)",
           "Transform composition adds the child's translation unrotated: a chain through a rotated frame "
           "(base -> mount plate -> laser) puts the LiDAR in the wrong place"),
    Mutant("b14_params_key_match_prefix", "uge_mpc_ros/params_file.py",
           "if token and not _KEY_TOKEN.fullmatch(token):",
           "if token and not _KEY_TOKEN.match(token):",
           "key_problem accepts a '*' inside a name ('uge_*'): match only needs a valid prefix, so a file rcl "
           "refuses is read as valid"),
    Mutant("b14_parammeta_nested_path_lost", "uge_mpc_ros/param_meta.py",
           "out[name] = Setting(name, (f.name, *s.path), s.meta, s.default)",
           "out[name] = Setting(name, s.path, s.meta, s.default)",
           "flat_settings forgets the group field in a nested setting's path: with_settings sets "
           "'lidar.range_max' on the root config (TypeError) instead of its group"),
    Mutant("b14_gate_arc_straight_axes_swapped", "uge_mpc_ros/input_gate.py",
           "dx, dy = v * ahead * math.cos(th0), v * ahead * math.sin(th0)",
           "dx, dy = v * ahead * math.sin(th0), v * ahead * math.cos(th0)",
           "deskew extrapolation past the newest odometry on a straight line moves along the wrong axis "
           "(sin/cos swapped): at heading 0 the beams are fused as if the truck slid sideways"),
    Mutant("b14_goal_yaw_anchor_follows", "uge_mpc_ros/goal.py",
           "if self._anchor[1] is None and yaw is not None:  # the first heading: later ones compare to it",
           "if yaw is not None:  # the first heading: later ones compare to it",
           "every re-sent goal's heading replaces the anchor: a goal stream turning a little less than "
           "goal_yaw_tolerance per message stays 'the same goal' however far it turns"),
]

RESERVE: set[str] = set()
