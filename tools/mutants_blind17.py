"""Seventeenth blind mutation list: the numerical core and the navigator path (issue 15, "Done when").

Written by a helper (session 20, blind17) who had not opened, grepped or listed anything under
test/ (nor test/README.md, nor docs/results/mutation*.json, nor tools/oracle_mutants.py, nor
tools/test_*.py) when this file was committed: the commit time of this file is the evidence. No
test was run. Only production code was read, in full this round what round 16 did not: under
uge_mpc_ros/ (outside ros/) dynamics, actuator, motion_model, cost (every term, the rules, the
sum), plant, lidar, trajopt, world, world_gen, world_check, path_metrics, kernels (every kernel),
controllers/__init__, controllers/noise_ahead, controllers/shaped_noise, bench/settings,
bench/paired, bench/to, bench/tune_space, bench/runner, bench/mpc, sim/closed_loop, params_file,
param_meta, the config dataclasses and their __post_init__ checks (VehicleConfig, CostConfig,
PlantConfig, LidarConfig, FamilyParams, SimConfig, NavigatorConfig, NavigatorSettings,
RecoveryConfig, ProgressConfig, TrackConfig), and again the navigator path (navigator,
command_stage, goal, progress, input_gate, recovery, odometry, scan_fusion, frames). Not read:
bench/tune.py, bench/figures.py, bench/plots.py, bench/tables.py, bench/latency.py,
bench/backends.py, sim/fake_lidar_config.py (and this round not cost_to_go, local_map, costmap,
gaussian, stats, heap, the five controllers, which round 16 read). tools/mutants_blind.py (the
Mutant type), the head of tools/mutation_blind.py (the LISTS map), the docstring and entries of
tools/mutants_blind16.py, and the old texts of every earlier list (tools/mutants_blind.py,
mutants_blind2.py, mutants_blind3.py, mutants_blind4a.py, mutants_blind4b.py, mutants_blind5a.py,
mutants_blind5b.py, mutants_blind6.py ... mutants_blind16.py), collected by a script that imports
each list and marks the lines their old texts occupy in the current files; the 21 old texts that
no longer occur were read one by one and their rewritten lines avoided too: no line an earlier
list mutates is mutated again (the script checked each entry below against those marks). Nothing
under uge_mpc_ros/ros/ is mutated. Each entry is (id, file, exact old text, new text, rationale);
the old text occurs exactly once in its file (tools/mutation_blind.py refuses the mutant
otherwise). 16 in the numerical core (actuator: reverse speed cap, zero crossing, stop residue;
cost: the approach term's reverse speeds and its deceleration, the last-state collision; LiDAR
noise at range_max; lowpass noise; SPL's mean and the loop count; the world's second goal; the
feasibility search's steering set; Table I's times; a resume's meta; bench mpc's refused keys; the
simulated plant's reverse), 14 in the navigator path (validation of safety_time against the
period, the arrival radius with goal_margin, the hold test for reversing plans, recovery_steer's
measure and its right lock, the plan's hold, the monitor and the reverse actuator during a
recovery, the progress checker's geodesic switch after a stop, a scan at a jump's stamp,
path_distance at an arc's far end, reverse extrapolation in deskew, a rotation matrix entry used
only by TF chains and inverses, bool settings). This round aims at the asymmetric and non-default
cases: reverse driving (allow_reverse, recovery_reverse), goal_margin, lambda_approach, noise
shape lowpass, LiDAR noise, recovery_steer with geodesic, --resume, method-prefixed --set, second
goals, boundary stamps.

    .venv/bin/python tools/mutation_blind.py --list blind17 --check
    .venv/bin/python tools/mutation_blind.py --list blind17 --baseline
    .venv/bin/python tools/mutation_blind.py --list blind17 --jobs 1 --no-dds

Left out as equivalent (or unobservable) while writing: VehicleConfig.speed_low without the
max(v_min, 0) (v_min < 0 needs allow_reverse, so it is always v_min); the "v_min <= v_max" check
(v_min <= 0 < v_max is enforced by the other checks); speed_bounds' ``pv >= 0`` as ``> 0`` in
either branch (at pv = 0 both give -accel_dv / +accel_dv); speed_bounds' zero-crossing on a
forward-only truck (the range clip at 0 follows; the entry above needs reverse to show);
LidarConfig.full_circle's ``>=`` as ``>`` (2 pi against 2 pi - 1e-9); raycast's ``s <= 1`` as ``<``
(a polygon corner is the next edge's s = 0); MonitorTerm at entry 0 instead of 1 (state 0 always
counts; differs only for a start inside the goal disk); TimeTerm without entry 0 (a constant per
row, the same argmin); the evaluate_terms weight-0 skip (adds exactly nothing); trajopt's
rollouts_max as the last plan's rollouts (a fixed budget spends the same every iteration: the max
is the last); the navigator's stage built with reverse_speed whatever recovery_reverse (a
forward-only truck never requests reverse without it, the stage clamps non-recovery reverse, and
the wider range clips no forward command); _predict without ``max(latency, 0)`` (ceil of a
negative latency is 0 steps: the pose as is); NavigatorConfig's ``0 < stale_timeout`` as ``<=``
(a 0 s timeout fails the period check anyway); the navigator's 0.5 s no-solution window with
floor instead of ceil (0.5 / 0.05 is 10 either way); path_metrics.thin's ``>=`` as ``>`` (equal
spacing only, measure zero); _sweep_poses without the wrap of ``turned`` (more segments, each
fused from its own beam pose: at most the segment boundaries move); scan_fusion's reclassifying
of returns beyond the window (the map's own classes make them no returns at that range_max: the
same cells); the kernels (every compiled kernel is checked against its numpy reference by the
kernels' agreement tests: a mutant there is killed by construction, uninformative);
sim.closed_loop's ``late >= model_dt`` as ``>`` (only at delays summing to exactly one model
step, where a zero-length plant step raises: uninformative). Not chosen (observable, but left for
later rounds): the world's circle gap without abs() on the length axis, BrakingTerm's x with sin,
the bench settings' UGE split at small budgets, the offer log's high stamp as min. Dropped after
the check against the earlier lists' old texts, including those whose lines were rewritten since
(the same line, another form): the navigator's approach cap formula (nav_approach_decel), its
stop flag for RECOVERING (nav_stop_recovering), the retune's stage condition and its rolling
speed (b9, nav_retune_stage_reset), and the stopping path's signed braking (b3).
"""

from __future__ import annotations

from mutants_blind import Mutant

MUTANTS: list[Mutant] = [
    # == numerical core (16) ====================================================================
    Mutant('b17_actuator_cap_reverse_unbounded', 'uge_mpc_ros/actuator.py',
           'lower, upper = max(lower, -cap), min(upper, cap)',
           'lower, upper = lower, min(upper, cap)',
           'cap_speed bounds forward speeds only: a reversing truck (allow_reverse) keeps its full reverse range under the goal-approach cap in the plan'),
    Mutant('b17_speed_bounds_zero_crossing_full_accel', 'uge_mpc_ros/actuator.py',
           'ahead = np.where(pv - decel_dv < 0, -accel_dv * (1.0 - pv / decel_dv), pv - decel_dv)',
           'ahead = np.where(pv - decel_dv < 0, -accel_dv, pv - decel_dv)',
           "the numpy speed_bounds (plant, feasible_step) lets a forward speed below one span's braking reach -accel_dv in reverse, as if the braking to 0 took no time (the kernel pro-rates it)"),
    Mutant('b17_feasible_step_residue_kept', 'uge_mpc_ros/actuator.py',
           'out[np.abs(out) < 1e-12] = 0.0  # a stop ends at 0.0, not at a rounding residue',
           'out[np.abs(out) < 1e-18] = 0.0  # a stop ends at 0.0, not at a rounding residue',
           'the snap of rounding residues is 1e-18 instead of 1e-12: braking 4 m/s at 4 m/s^2 in 0.1 s steps ends at 5.6e-16 m/s, published as a non-zero speed'),
    Mutant('b17_cost_approach_reverse_free', 'uge_mpc_ros/cost.py',
           'excess = np.maximum(np.abs(inputs.controls[..., 0]) - cap, 0.0)',
           'excess = np.maximum(inputs.controls[..., 0] - cap, 0.0)',
           'ApproachTerm charges only forward speed above the cap: a reversing plan approaches the goal at any speed without cost'),
    Mutant('b17_cost_terms_approach_decel_not_passed', 'uge_mpc_ros/cost.py',
           'ApproachTerm(config.lambda_approach, braking_decel))',
           'ApproachTerm(config.lambda_approach))',
           "cost_terms builds the ApproachTerm without the vehicle's deceleration (inf): lambda_approach > 0 adds nothing"),
    Mutant('b17_cost_collided_last_state_missed', 'uge_mpc_ros/cost.py',
           'return CostResult(total, rules.first_hit <= rules.end, rules.reached, rules.end, min_dist)',
           'return CostResult(total, rules.first_hit < rules.end, rules.reached, rules.end, min_dist)',
           "the sample batches' collided flag misses a collision at the last counted state (first_hit == end == T); the breakdown path keeps <="),
    Mutant('b17_lidar_noise_above_range_max', 'uge_mpc_ros/lidar.py',
           'noisy = np.clip(noisy, config.range_min, config.range_max)',
           'noisy = np.maximum(noisy, config.range_min)',
           'the range noise is clipped below only: a noisy hit near range_max reads beyond it (a no-return to the map)'),
    Mutant('b17_lowpass_noise_sign', 'uge_mpc_ros/controllers/shaped_noise.py',
           'return lfilter([1.0], [1.0, -a], x, axis=-2) * std',
           'return lfilter([1.0], [1.0, a], x, axis=-2) * std',
           'the lowpass AR(1) filter runs with +a: consecutive steps are anti-correlated instead of correlated exp(-dt/tau)'),
    Mutant('b17_mean_spl_drops_failures', 'uge_mpc_ros/path_metrics.py',
           'known = [v for v in values if v is not None]',
           'known = [v for v in values if v]',
           "mean_spl filters with truthiness: failures' SPL 0.0 are dropped with the Nones, the mean and the count exclude them"),
    Mutant('b17_loop_count_skips_next_but_one', 'uge_mpc_ros/path_metrics.py',
           'later = j >= i + 2  # non-adjacent, each pair once',
           'later = j > i + 2  # non-adjacent, each pair once',
           'loop_count skips the pairs of segments two apart (i, i + 2): a tight loop over three segments is not counted'),
    Mutant('b17_world_only_first_goal_checked', 'uge_mpc_ros/world.py',
           'for i, (gx, gy) in enumerate(goals):',
           'for i, (gx, gy) in enumerate(goals[:1]):',
           'World.from_dict checks only the first goal for bounds and obstacles: a second goal inside an obstacle is accepted'),
    Mutant('b17_world_check_no_straight_primitive', 'uge_mpc_ros/world_check.py',
           'kappa = np.linspace(-1.0, 1.0, n_steer)[:, None] / vehicle.min_turn_radius',
           'kappa = np.linspace(-1.0, 1.0, n_steer - 1)[:, None] / vehicle.min_turn_radius',
           'off-by-one in the steering set: n_steer - 1 curvatures, with 5 there is no straight primitive (zig-zag paths, longer lengths)'),
    Mutant('b17_to_summary_time_over_failures', 'uge_mpc_ros/bench/to.py',
           '"time": float(np.mean([r.get("cpu_s", r["wall_s"]) for r in ok])) if ok else None,',
           '"time": float(np.mean([r.get("cpu_s", r["wall_s"]) for r in rows])) if ok else None,',
           "Table I's time averages over every trial (failures' give-up times too), not the successes only"),
    Mutant('b17_runner_resume_meta_old_wins', 'uge_mpc_ros/bench/runner.py',
           'data = {"meta": {**old.get("meta", {}), **meta}, "trials": old["trials"]}',
           'data = {"meta": {**meta, **old.get("meta", {})}, "trials": old["trials"]}',
           "on --resume the file's meta overrides this run's (command, trials, runs...): the oldest kept instead of the newest"),
    Mutant('b17_mpc_trial_own_method_prefix', 'uge_mpc_ros/bench/mpc.py',
           'own = sorted(k for k in controller if k.rpartition(".")[2] in _TRIAL_OWN)',
           'own = sorted(k for k in controller if k in _TRIAL_OWN)',
           'a method-prefixed --set uge.dt / uge.hold_steps is no longer refused (only the bare name): dropped silently by the trial'),
    Mutant('b17_sim_plant_cannot_reverse', 'uge_mpc_ros/sim/closed_loop.py',
           'return replace(vehicle, allow_reverse=True, v_min=min(vehicle.v_min, -vehicle.v_max))',
           'return replace(vehicle, allow_reverse=True, v_min=vehicle.v_min)',
           'plant_vehicle sets allow_reverse but keeps v_min 0: the simulated ESC cannot reverse, a recovery_reverse escape stands still'),
    # == navigator path (14) ====================================================================
    Mutant('b17_nav_safety_period_check_copy', 'uge_mpc_ros/navigator.py',
           'if self.safety_time > 0 and self.period > self.safety_time + 1e-9:',
           'if self.safety_time > 0 and self.period > self.stale_timeout + 1e-9:',
           'copy-paste of the stale_timeout check: a control period longer than safety_time (> 0) is no longer refused'),
    Mutant('b17_nav_arrival_plan_radius', 'uge_mpc_ros/navigator.py',
           'if self.goal_state.arrived(swept, self.settings.cost.goal_radius):',
           'if self.goal_state.arrived(swept, self.settings.cost.plan_goal_radius):',
           "the arrival test uses the plan's goal disk (goal_radius - goal_margin): with goal_margin > 0 the truck must get closer than goal_radius"),
    Mutant('b17_nav_hold_reverse_plan_standstill', 'uge_mpc_ros/navigator.py',
           'elif abs(float(command[0])) < _HOLD_SPEED:',
           'elif float(command[0]) < _HOLD_SPEED:',
           'the hold test drops abs(): a plan reversing at speed (allow_reverse) reads as a standstill and starts a recovery'),
    Mutant('b17_nav_escape_rank_euclidean', 'uge_mpc_ros/navigator.py',
           'term = GoalDistanceTerm(1.0, cost.goal_distance, cost.geodesic_clearance)',
           'term = GoalDistanceTerm(1.0)',
           "recovery_steer's rank uses the straight line whatever cost.goal_distance / geodesic_clearance say"),
    Mutant('b17_nav_controller_hold_one_step', 'uge_mpc_ros/navigator.py',
           'fields = {**_fields(settings.controller), "hold_steps": settings.shifts_per_cycle}',
           'fields = {**_fields(settings.controller), "hold_steps": 1}',
           "the navigator's controller holds each control one model step, not the control period (shifts_per_cycle): the plan assumes faster changes than are published"),
    Mutant('b17_stage_monitor_recovering_not_passed', 'uge_mpc_ros/command_stage.py',
           'and self._monitor_brakes(pose, command, costmap, recovering)):',
           'and self._monitor_brakes(pose, command, costmap)):',
           "the monitor tests a recovery's command as an ordinary one: a reverse out of contact (hits at the start) is braked"),
    Mutant('b17_stage_reverse_actuator_forward_range', 'uge_mpc_ros/command_stage.py',
           'self.reverse_actuator = ActuatorModel(self.motion_vehicle, model_dt)',
           'self.reverse_actuator = ActuatorModel(vehicle, model_dt)',
           "the stage's reverse actuator keeps the forward-only vehicle's range: a recovery_reverse command is clipped to 0"),
    Mutant('b17_progress_geodesic_forgotten_on_stop', 'uge_mpc_ros/progress.py',
           '        if new_goal:\n            self.stalled_this_goal = False',
           '        self.stalled_this_goal = False',
           'every progress reset (a stop, stale input) clears stalled_this_goal: switch_to_geodesic falls back to the straight line before the goal changes'),
    Mutant('b17_rec_steer_left_lock_only', 'uge_mpc_ros/recovery.py',
           'return [straight] + [np.array([straight[0], side * vehicle.max_steer]) for side in (1.0, -1.0)]',
           'return [straight, np.array([straight[0], vehicle.max_steer])]',
           'recovery_steer tries straight back and the left lock only: the right lock is never a way back'),
    Mutant('b17_odom_pose_at_jump_stamp', 'uge_mpc_ros/odometry.py',
           'if pending is not None and stamp_ns >= pending:',
           'if pending is not None and stamp_ns > pending:',
           "pose_at answers at exactly the pending jump's stamp (held old pose): a scan stamped with the jump message is fused at the old place"),
    Mutant('b17_path_distance_arc_far_end', 'uge_mpc_ros/odometry.py',
           'ends = np.minimum(np.hypot(*(a0 - point).T), np.hypot(*(a1 - point).T))',
           'ends = np.hypot(*(a0 - point).T)',
           "path_distance's off-arc fallback measures only the arc's start: a goal beside the end of the last turning segment reads farther"),
    Mutant('b17_gate_extrapolation_reverse_forward', 'uge_mpc_ros/input_gate.py',
           'sign = 1.0 if float(np.dot(chord, [math.cos(mid), math.sin(mid)])) >= 0 else -1.0',
           'sign = 1.0',
           "the arc extrapolation past the newest odometry always runs forward: a reversing truck's deskewed beams are placed ahead instead of behind"),
    Mutant('b17_frames_rotation_r01_sign', 'uge_mpc_ros/frames.py',
           '[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],',
           '[1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z + y * w)],',
           'sign error in R[0, 1] of rotation_matrix: compositions and inverses of yawed transforms (TF chains, base_pose_through) turn the wrong way'),
    Mutant('b17_param_meta_int_for_bool', 'uge_mpc_ros/param_meta.py',
           'ok = isinstance(value, bool)',
           'ok = isinstance(value, (bool, int))',
           'check_setting takes an int for a bool setting (progress/vehicle flags set to 1 pass as 1)'),
]
