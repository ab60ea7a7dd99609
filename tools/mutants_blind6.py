"""Sixth blind mutation list: the numerical core and the navigator path (issue 15, "Done when").

Written by a helper (session 10, H1) who had not opened, grepped or listed anything under test/
(nor test/README.md, nor docs/results/mutation*.json) when this file was committed: the commit
time of this file is the evidence. Only production code under uge_mpc_ros/ (outside ros/) was
read: trajopt, stats, geometry, path_metrics, lidar, dynamics, gaussian, motion_model, actuator,
plant, world, controllers (base, mppi, uge, noise_ahead), cost, cost_to_go, sim/closed_loop,
navigator, command_stage, progress, input_gate, scan_fusion, local_map, costmap, odometry,
recovery, goal, frames, param_meta; and the earlier lists tools/mutants_blind.py,
mutants_blind2.py, mutants_blind3.py, mutants_blind4a.py, mutants_blind4b.py, mutants_blind5a.py
and mutants_blind5b.py, to avoid repeating them (no line they mutate is mutated here). Each entry
is (id, file, exact old text, new text, rationale); the old text occurs exactly once in its file
(tools/mutation_blind.py refuses the mutant otherwise). 18 in the numerical core, 12 in the
navigator path. Nothing is marked equivalent in advance; candidates judged equivalent (or dead in
production) while writing are listed below and were left out.

    .venv/bin/python tools/mutation_blind.py --list blind6 --check
    .venv/bin/python tools/mutation_blind.py --list blind6 --baseline
    .venv/bin/python tools/mutation_blind.py --list blind6 --jobs 1 --no-dds

Left out as equivalent (or unreachable) while writing: trajopt's success test without ``not
plan.collided`` (cost.py: reached means first_goal < first_hit, and then end = first_goal, so
collided = first_hit <= end is False whenever reached is True); Navigator._predict without the
lower clamp of the latency (a negative latency gives steps <= 0, and range(steps) then integrates
nothing: the pose is returned unchanged either way); Navigator._hold without abs() on the
previous speed (the hold clock runs only while the last published |v| < 0.2, which is that
previous command); _make_stage passing recovery_speed even without recovery_reverse (a forward-only
planner without recovery_reverse never publishes a reverse command, and the stage's motion
vehicle is used only unclipped, for the wheelbase); CostResult.min_goal_distance over all states
(no production reader); RollingCostmap._add without np.unique (fancy-index += adds once per
index anyway) and without the free-length clamp (no free length exceeds range_max); GoalState.sweep
without its track test (the navigator calls restart(), which clears the sweep, on every new track);
leaves_contact without ``if hits[-1]`` (the prefix test that follows refuses such a way too);
PoseHistory.since with side="left" (only a duplicated vertex); clearance() / GoalField.distance
bounding columns by height or rows by width (every local window is square); UgeConfig's budget
counting n instead of n - 1 particles (not silent: every default UGE config then raises
BudgetError at construction).
"""

from __future__ import annotations

from mutants_blind import Mutant

MUTANTS: list[Mutant] = [
    # == numerical core (18) ====================================================================
    Mutant("b6_stats_mcnemar_unclamped", "uge_mpc_ros/stats.py",
           "return min(1.0, 2 * tail)",
           "return 2 * tail",
           "the two-sided exact McNemar p-value loses its clamp: equal discordant counts (1, 1) give "
           "p = 1.5 instead of 1 (a dropped clamp)"),
    Mutant("b6_spl_unclamped", "uge_mpc_ros/path_metrics.py",
           "return float(shortest / max(driven, shortest))",
           "return float(shortest / driven)",
           "SPL divides by the driven length alone: a run driven shorter than the lattice reference "
           "(an upper bound) scores above 1 (a dropped clamp; Anderson et al. use max(p, l))"),
    Mutant("b6_lidar_range_min_ignored", "uge_mpc_ros/lidar.py",
           "ranges[(ranges > config.range_max) | (ranges < config.range_min)] = np.inf",
           "ranges[ranges > config.range_max] = np.inf",
           "the simulated LiDAR reports returns nearer than range_min as hits instead of inf (the "
           "driver's behaviour the module docstring states; a dropped check)"),
    Mutant("b6_gauss_hellinger_unclamped", "uge_mpc_ros/gaussian.py",
           "return -np.expm1(np.minimum(log_bc, 0.0))",
           "return -np.expm1(log_bc)",
           "H^2 = 1 - BC without clamping log BC at 0: a log BC rounded above 0 gives a negative "
           "squared Hellinger distance (a dropped clamp)"),
    Mutant("b6_gauss_logdet_cofactor_sign", "uge_mpc_ros/gaussian.py",
           "det = xx * (yy * tt - yt * yt) - xy * (xy * tt - yt * xt) + xt * (xy * yt - yy * xt)",
           "det = xx * (yy * tt - yt * yt) + xy * (xy * tt - yt * xt) + xt * (xy * yt - yy * xt)",
           "the 3x3 determinant's second cofactor term added instead of subtracted: log|Sigma| wrong "
           "wherever the xy covariance is non-zero (a wrong sign)"),
    Mutant("b6_mm_jacobian_b_heading_after", "uge_mpc_ros/motion_model.py",
           "heading = states[:, :-1, 2]",
           "heading = states[:, 1:, 2]",
           "BicycleActuatorModel.jacobians builds B_t from the heading after step t instead of before "
           "it (Euler uses theta_t): an off-by-one in a slice"),
    Mutant("b6_act_feasible_step_clips_previous_range", "uge_mpc_ros/actuator.py",
           "np.maximum(self.upper, previous))",
           "self.upper)",
           "feasible_step clips to the (new) range at once: a v_max lowered live below the command "
           "in force steps the speed down in one cycle instead of braking at max_decel (the bug its "
           "docstring describes)"),
    Mutant("b6_plant_steer_lag_speed_tau", "uge_mpc_ros/plant.py",
           "dd = _lag(target[1] - d, self.config.steer_tau, dt)",
           "dd = _lag(target[1] - d, self.config.speed_tau, dt)",
           "the steering servo lags with the ESC's time constant (0.2 s) instead of its own (0.1 s): "
           "the wrong one of two similar variables"),
    Mutant("b6_plant_lag_euler", "uge_mpc_ros/plant.py",
           "return error if tau == 0.0 else error * (1.0 - math.exp(-dt / tau))",
           "return error if tau == 0.0 else error * min(dt / tau, 1.0)",
           "the first-order lag integrated by explicit Euler (dt/tau) instead of exactly: 25 % of the "
           "error per 0.05 s step at tau 0.2 s instead of 22.1 %"),
    Mutant("b6_world_wall_clearance_axis", "uge_mpc_ros/world.py",
           "np.minimum(y - ymin, ymax - y)",
           "np.minimum(y - ymin, ymax - x)",
           "the referee's wall clearance compares x with the upper y bound: a wrong axis in the exact "
           "footprint-in-bounds test"),
    Mutant("b6_world_circle_radius_unsquared", "uge_mpc_ros/world.py",
           "occupied |= np.any(d2 <= c[:, 2] ** 2, axis=-1)",
           "occupied |= np.any(d2 <= c[:, 2], axis=-1)",
           "is_occupied_xy compares the squared distance with the radius, not its square: circles of "
           "radius r != 1 have the wrong extent for start/goal validation (a unit slip)"),
    Mutant("b6_noise_ahead_idle_ignores_buffer", "uge_mpc_ros/controllers/noise_ahead.py",
           "return not self._chunks and self._pos == len(self._current)",
           "return not self._chunks",
           "NoiseAhead counts as idle with drawn-ahead variates still in its buffer: the next take() "
           "draws from the generator and skips them, so the numbers are no longer the stream's (a "
           "stale value dropped)"),
    Mutant("b6_uge_random_selection_never_last", "uge_mpc_ros/controllers/uge.py",
           "return self._select_rng.integers(0, m, size=n - 1)",
           "return self._select_rng.integers(0, m - 1, size=n - 1)",
           "the random-selection ablation never keeps the last candidate (integers' high is "
           "exclusive: an off-by-one), and fails outright with one candidate per particle"),
    Mutant("b6_cost_braking_lateral_cos", "uge_mpc_ros/cost.py",
           "ahead[..., 1] += reach * np.sin(ahead[..., 2])",
           "ahead[..., 1] += reach * np.cos(ahead[..., 2])",
           "the braking-clearance term moves the footprint's y by cos(theta) instead of sin(theta): "
           "the stopping point is wrong except along a diagonal (wrong axis; lambda_brake > 0 only)"),
    Mutant("b6_cost_kept_terms_overwritten", "uge_mpc_ros/cost.py",
           "kept += values",
           "kept = values",
           "with a collision in the batch, a second unlatched term (braking after smoothness) replaces "
           "the first's values instead of adding to them: the smoothness cost vanishes from the sum "
           "(a stale value kept; lambda_u and lambda_brake both > 0 only)"),
    Mutant("b6_ctg_seed_row_from_x_origin", "uge_mpc_ros/cost_to_go.py",
           "row = math.floor((goal[1] - origin[1]) / resolution)",
           "row = math.floor((goal[1] - origin[0]) / resolution)",
           "the geodesic field's goal row is measured from the window's x origin: the seeds land in "
           "the wrong row whenever the origin's x and y differ (wrong axis)"),
    Mutant("b6_sim_command_delay_whole_steps", "uge_mpc_ros/sim/closed_loop.py",
           "nxt = plant.step(applied)",
           "nxt = plant.step(command)",
           "with a cycle + command delay of at least one model step the plant already follows the new "
           "command during the whole steps it should still hold the old one (the delay partly not "
           "applied; non-default timing only)"),
    Mutant("b6_sim_safety_time_not_passed", "uge_mpc_ros/sim/closed_loop.py",
           "safety_time=config.safety_time, latency_compensation=False)",
           "latency_compensation=False)",
           "SimConfig.safety_time is read but not passed to the navigator: the collision monitor of a "
           "simulated run stays off whatever is asked (a config field read but not passed on)"),
    # == navigator path (12) ====================================================================
    Mutant("b6_nav_warm_up_not_reseeded", "uge_mpc_ros/navigator.py",
           "self.controller.reset(seed=self.settings.controller.seed)",
           "self.controller.reset()",
           "warm_up resets the controller without reseeding: the first real cycle draws from a "
           "generator the throw-away cycle advanced, so a replay (which warms up differently) no "
           "longer reproduces the run"),
    Mutant("b6_nav_hold_clock_reset_when_stuck", "uge_mpc_ros/navigator.py",
           "if status in (DRIVING, STUCK) and not moving:",
           "if status == DRIVING and not moving:",
           "the hold clock restarts at every 'stuck' cycle: the time stood still while stuck no longer "
           "counts toward recovery_after once the plan is feasible again (a dropped branch)"),
    Mutant("b6_nav_retune_warm_start_other_dt", "uge_mpc_ros/navigator.py",
           "if nominal.shape == self.controller.nominal.shape and new.controller.dt == old.controller.dt:",
           "if nominal.shape == self.controller.nominal.shape:",
           "a retune that changes model_dt (same horizon) keeps the old warm start, whose controls "
           "were per old step: the new controller starts from a sequence on another time base (a "
           "dropped check)"),
    Mutant("b6_gate_no_scan_not_waiting", "uge_mpc_ros/input_gate.py",
           "if newest is None or last_scan_ns < 0:",
           "if newest is None:",
           "with odometry but no scan fused yet the gate no longer says 'waiting': the -1 stamp is "
           "treated as a scan (stale_scan, or, near t = 0, fresh with an empty map; a dropped check)"),
    Mutant("b6_gate_deskew_segment_first_beam", "uge_mpc_ros/input_gate.py",
           "p = self._beam_pose(stamp + int(float(times[idx[len(idx) // 2]]) * 1e9))",
           "p = self._beam_pose(stamp + int(float(times[idx[0]]) * 1e9))",
           "each deskew segment is fused from the pose at its first beam's time instead of its middle "
           "beam's: half a segment of motion (an off-by-half in the index)"),
    Mutant("b6_fusion_blind_without_map", "uge_mpc_ros/scan_fusion.py",
           "and bool(local_map.occupied.any()))",
           ")",
           "a scan without returns is refused as 'blind' even when the map holds no obstacle (after an "
           "odometry restart cleared it): the truck then stops on stale scans in open space (a dropped "
           "check)"),
    Mutant("b6_lm_body_width_from_length", "uge_mpc_ros/local_map.py",
           "(np.abs(by) < half_w)",
           "(np.abs(by) < half_l)",
           "the own-body test bounds the lateral offset by the half length (0.4 m) instead of the half "
           "width (0.25 m): real returns just beside the truck are ignored (wrong one of two variables)"),
    Mutant("b6_lm_inflation_not_passed", "uge_mpc_ros/local_map.py",
           "self.config.inflation, outside_cost=0.0)",
           "outside_cost=0.0)",
           "the rolling map builds its Costmap without local_map.inflation: a configured inflation "
           "radius or scaling is ignored (a config field read but not passed on; non-default only)"),
    Mutant("b6_odom_slack_across_restart", "uge_mpc_ros/odometry.py",
           "ok = self.track == 1 and first == self.track_start_ns and first - stamp_ns <= slack_ns",
           "ok = first == self.track_start_ns and first - stamp_ns <= slack_ns",
           "the slack before the first odometry also applies after a restart: a scan stamped just "
           "before a new track (the vehicle may have been moved) gets the new track's first pose"),
    Mutant("b6_rec_on_hold_ignored", "uge_mpc_ros/recovery.py",
           "if (config.after_s == 0.0 or not config.on_hold or held_s < config.after_s",
           "if (config.after_s == 0.0 or held_s < config.after_s",
           "recovery_on_hold false is ignored: a hold still starts an escape (a config field read but "
           "not acted on)"),
    Mutant("b6_progress_nan_distance", "uge_mpc_ros/progress.py",
           "if not math.isfinite(distance):",
           "if math.isinf(distance):",
           "the progress checker's guard catches inf but not NaN: a NaN distance becomes the baseline "
           "(every later comparison false) and no_progress follows while the truck progresses (a "
           "dropped NaN guard)"),
    Mutant("b6_frames_inverse_unrotated", "uge_mpc_ros/frames.py",
           "return Transform(-rt @ self.translation, rt)",
           "return Transform(-self.translation, rt)",
           "Transform.inverse negates the translation without rotating it: lookups through an inverse "
           "edge (base seen from a rotated child) are wrong whenever the rotation is not identity"),
]

RESERVE: set[str] = set()  # every mutant of this list is run
