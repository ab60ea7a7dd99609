"""Eleventh blind mutation list: the numerical core and the navigator path (issue 15, "Done when").

Written by a helper (session 15, blind11) who had not opened, grepped or listed anything under
test/ (nor test/README.md, nor docs/results/mutation*.json, nor tools/oracle_mutants.py) when
this file was committed: the commit time of this file is the evidence. Only production code was
read: under uge_mpc_ros/ (outside ros/) bench/paired, bench/backends, bench/tune_space,
bench/settings, stats, controllers/noise_ahead, controllers/mppi (and SamplerConfig's budget check in
controllers/base), plant, world_check, kernels (the
plain/parallel dispatch, AdaptiveChoice and the parallel variants), trajopt, path_metrics,
sim/closed_loop, progress, goal, params_file, param_meta, scan_fusion, frames, input_gate,
command_stage, recovery and navigator; and tools/paired_demo_reports.py; and the earlier lists
tools/mutants_blind.py, mutants_blind2.py, mutants_blind3.py, mutants_blind4a.py,
mutants_blind4b.py, mutants_blind5a.py, mutants_blind5b.py, mutants_blind6.py, mutants_blind7.py,
mutants_blind8.py, mutants_blind9.py and mutants_blind10.py, whose old texts were collected by a
script and marked on every file read (no line they mutate is mutated again), and whose
"left out as equivalent" notes were read so as not to plant one of those. Nothing under
uge_mpc_ros/ros/ is mutated (another helper is editing it). Each entry is (id, file, exact old
text, new text, rationale); the old text occurs exactly once in its file (tools/mutation_blind.py
refuses the mutant otherwise). 17 in the numerical core (bench backends, tuning space, paired
statistics and the kernels' thread choice included), 13 in the navigator path. Nothing is marked
equivalent in advance; candidates judged equivalent (or unobservable, or breaking everything at
the defaults) while writing are listed below and were left out.

    .venv/bin/python tools/mutation_blind.py --list blind11 --check
    .venv/bin/python tools/mutation_blind.py --list blind11 --baseline
    .venv/bin/python tools/mutation_blind.py --list blind11 --jobs 1 --no-dds

Left out as equivalent (or unobservable, or not plausible) while writing: ActuatorPlant.at_rest_with
without its steering test (its one caller is in ros/, as blind7 noted); GoalState.sweep without
the track test (blind3, 5b, 6 and 8 showed it equivalent: restart() voids the sweep on every new
track); wilson's ``max(0.0, centre - half)`` clamp dropped (the Wilson lower end is >= 0 but for
rounding, and k = 0 has its own branch); _predict without the stale_timeout cap (an odometry
older than stale_timeout never reaches _predict: freshness stops the cycle first); NoiseAhead's
``if count > 0`` as ``>= 0`` (an empty chunk is popped and skipped without changing the stream);
kernels._parallel's ``_threads <= 1`` as ``< 1`` (the parallel variant gives the same bits, only
the time differs); tune_space.contains' step test from 0 instead of ``low`` (every int knob's low
is a multiple of its step); world_check's ``f_new > max_length`` pruning as ``g_new`` (only
slower: the goal entry's own test bounds the length); paired_table's pooled key without the
group (blind4a: the pair fields hold the world); NavigatorConfig's safety_time / period check
without ``safety_time > 0`` (every default navigator would be refused: not plausible silently);
with_method taking every field of the old config (a TypeError for any other method); MPPI's
default sample count as the whole budget (SamplerConfig refuses it with BudgetError at every
construction: everything MPPI breaks).
"""

from __future__ import annotations

from mutants_blind import Mutant

MUTANTS: list[Mutant] = [
    # == numerical core (17) ====================================================================
    Mutant("b11_paired_reference_against_itself", "uge_mpc_ros/bench/paired.py",
           "if other == reference or other not in runs:",
           "if other not in runs:",
           "paired_table compares the reference with itself as well when the method list includes it "
           "(a row 'uge vs uge' with 0 discordant pairs, p = 1): the docstring's rows are the other methods"),
    Mutant("b11_paired_only_columns_swapped", "uge_mpc_ros/bench/paired.py",
           'lines.append(f"| {names.get(other, other)} | {where} | {n} | {a} | {b} | {mcnemar(a, b):.3g} |")',
           'lines.append(f"| {names.get(other, other)} | {where} | {n} | {b} | {a} | {mcnemar(a, b):.3g} |")',
           "paired_table writes the other method's only-successes under 'only uge' and vice versa "
           "(swapped arguments; the p-value is symmetric, so only the columns show it)"),
    Mutant("b11_wilson_empty_not_nan", "uge_mpc_ros/stats.py",
           "return (math.nan, math.nan)",
           "return (0.0, 1.0)",
           "wilson(0, 0) returns the vacuous [0, 1] instead of the NaNs its docstring promises (a "
           "plausible 'no information' default)"),
    Mutant("b11_noise_ahead_chunk_kept", "uge_mpc_ros/controllers/noise_ahead.py",
           "out, self._current = self._current, np.empty(0)",
           "out = self._current",
           "NoiseAhead.take hands out a whole scheduled chunk without consuming it: the next take of "
           "the same size returns the same variates again (the stream is no longer the generator's)"),
    Mutant("b11_plant_decel_not_scaled", "uge_mpc_ros/plant.py",
           "self.accel, self.decel = vehicle.max_accel * scale, vehicle.max_decel * scale",
           "self.accel, self.decel = vehicle.max_accel * scale, vehicle.max_decel",
           "ActuatorPlant scales max_accel by limit_scale but not max_decel (a setting not passed on: "
           "a weaker ESC still brakes at the vehicle's full rate)"),
    Mutant("b11_plant_ideal_rate_limited", "uge_mpc_ros/plant.py",
           "return cls(speed_tau=0.0, steer_tau=0.0, rate_limits=False)",
           "return cls(speed_tau=0.0, steer_tau=0.0)",
           "PlantConfig.ideal() keeps the rate limits on: the paper's plant no longer follows the "
           "command instantly (a dropped argument)"),
    Mutant("b11_backends_port_65536", "uge_mpc_ros/bench/backends.py",
           "if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:",
           "if not sep or not host or not port.isdigit() or not 0 < int(port) <= 65536:",
           "check_address accepts port 65536 (off by one): the socket call then raises OverflowError, "
           "not the one-line ValueError"),
    Mutant("b11_backends_threads_not_passed", "uge_mpc_ros/bench/backends.py",
           "return RayBackend(address, num_cpus=jobs, threads=threads)",
           "return RayBackend(address, num_cpus=jobs)",
           "make_backend does not pass --threads on to the Ray backend: every task runs on one kernel "
           "thread whatever was asked (a setting not passed on)"),
    Mutant("b11_tune_splits_plan_not_counted", "uge_mpc_ros/bench/tune_space.py",
           "spare = budget - n - l - 1",
           "spare = budget - n - l",
           "uge_splits forgets the plan rollout ('+ 1 plan' in its docstring): a split that overspends "
           "the budget by one is offered"),
    Mutant("b11_tune_steer_default_speed", "uge_mpc_ros/bench/tune_space.py",
           'float(params.get("noise_std_steer", _NOISE_STEER))]',
           'float(params.get("noise_std_steer", _NOISE_V))]',
           "to_overrides fills a missing noise_std_steer with the speed noise default (1 m/s read as "
           "1 rad): the wrong default used"),
    Mutant("b11_world_check_start_true_footprint", "uge_mpc_ros/world_check.py",
           "if world.footprint_collides(start, grown):",
           "if world.footprint_collides(start, vehicle):",
           "shortest_feasible_path tests the start with the true footprint, not the one grown by "
           "margin: a start closer than margin to a wall is searched from (the docstring: every sample)"),
    Mutant("b11_world_check_max_length_parent", "uge_mpc_ros/world_check.py",
           "if g_end > max_length:",
           "if g > max_length:",
           "the goal entry tests the parent's length instead of the length at the goal: a path up to "
           "one step longer than max_length is returned"),
    Mutant("b11_kernels_pipeline_parallel_bases", "uge_mpc_ros/kernels.py",
           "for b in prange(feasible.shape[0]):",
           "for b in prange(controls.shape[0]):",
           "the parallel sample pipeline loops over the controls' rows (a copy of the other parallel "
           "kernels): with white noise (G bases, B samples) only the first G samples are filled, so "
           "the result depends on the thread count"),
    Mutant("b11_kernels_adaptive_average_swapped", "uge_mpc_ros/kernels.py",
           "rate[use] = elapsed if old is None else old + self.alpha * (elapsed - old)",
           "rate[use] = elapsed if old is None else elapsed + self.alpha * (old - elapsed)",
           "AdaptiveChoice's moving average weights the newest timing by 1 - alpha instead of alpha "
           "(swapped terms): one slow call decides the variant"),
    Mutant("b11_stats_median_iqr_unpacked_swapped", "uge_mpc_ros/stats.py",
           "q1, med, q3 = np.percentile(x, [25, 50, 75])",
           "med, q1, q3 = np.percentile(x, [25, 50, 75])",
           "median_iqr unpacks the 25th percentile as the median and the median as the first quartile "
           "(swapped names): time_cell prints the first quartile as the median"),
    Mutant("b11_paired_demo_fewer_ties", "tools/paired_demo_reports.py",
           'fewer = sum(stops["other"][k] < stops["base"][k] for k in keys)',
           'fewer = sum(stops["other"][k] <= stops["base"][k] for k in keys)',
           "paired_demo_reports counts ties as runs with fewer monitor stops: the sign test is no longer "
           "over the runs that differ"),
    Mutant("b11_sim_late_step_full_dt", "uge_mpc_ros/sim/closed_loop.py",
           "nxt = plant.step(command, config.model_dt - late)",
           "nxt = plant.step(command)",
           "with a cycle/command delay the plant step in which the command arrives is integrated for "
           "late + model_dt instead of model_dt (the rest of the step given a whole step: a time slip)"),
    # == navigator path (13) ====================================================================
    Mutant("b11_progress_zero_distance", "uge_mpc_ros/progress.py",
           "if not (math.isfinite(self.required_distance) and 0.0 < self.required_distance <= 100.0):",
           "if not (math.isfinite(self.required_distance) and 0.0 <= self.required_distance <= 100.0):",
           "ProgressConfig accepts required_distance = 0 (its message says (0, 100]; any jitter then "
           "counts as progress)"),
    Mutant("b11_params_file_prefix_match", "uge_mpc_ros/params_file.py",
           'return re.fullmatch(regex or "/", fqn) is not None',
           'return re.match(regex or "/", fqn) is not None',
           "params_file.matches matches a prefix of the node name: a section '/uge' (or '/ns') applies "
           "to /uge_mpc_node and /ns/uge_mpc_node/x (rcl matches the whole name)"),
    Mutant("b11_param_meta_high_exclusive", "uge_mpc_ros/param_meta.py",
           "if meta.range is not None and not (meta.range[0] <= value <= meta.range[1]):",
           "if meta.range is not None and not (meta.range[0] <= value < meta.range[1]):",
           "check_setting refuses the upper end of a range the Param field calls inclusive "
           "(e.g. --set progress.explore_gain=10)"),
    Mutant("b11_scan_fusion_invalid_is_blind", "uge_mpc_ros/scan_fusion.py",
           "blind = (self._had_near.get(scan.frame, False) and not hit.any() and bool(no_return.any())",
           "blind = (self._had_near.get(scan.frame, False) and not hit.any()",
           "a scan of only invalid beams after near returns is counted 'blind' (refused) instead of "
           "'without a valid beam' (the docstring: every valid beam reads no return)"),
    Mutant("b11_scan_fusion_pool_unmasked", "uge_mpc_ros/scan_fusion.py",
           "r = np.pad(np.where(hit, ranges, np.inf), (0, pad), constant_values=np.inf).reshape(groups, k)",
           "r = np.pad(ranges, (0, pad), constant_values=np.inf).reshape(groups, k)",
           "_pooled takes the minimum over every beam of a group, not over its returns: a NaN or a "
           "below-range_min value in a group hides the group's nearest return"),
    Mutant("b11_frames_offset_y_ignored", "uge_mpc_ros/frames.py",
           "if max(abs(mount.x), abs(mount.y)) <= MAX_MOUNT_OFFSET:",
           "if abs(mount.x) <= MAX_MOUNT_OFFSET:",
           "_off_the_truck checks only x: a LiDAR (or odometry frame) 250 m to the side passes as a "
           "frame on the truck (the docstring: along x or y)"),
    Mutant("b11_frames_same_stamp_dropped", "uge_mpc_ros/frames.py",
           "if old is not None and not static and stamp_ns < old.stamp_ns:",
           "if old is not None and not static and stamp_ns <= old.stamp_ns:",
           "TransformTree.set drops a dynamic transform stamped the same as the one held (only an "
           "older one should be dropped): an unstamped (0) map -> odom never updates"),
    Mutant("b11_gate_negative_time_increment", "uge_mpc_ros/input_gate.py",
           "if pose is not None and scan.time_increment != 0.0:",
           "if pose is not None and scan.time_increment > 0.0:",
           "a LiDAR that sweeps clockwise (negative time_increment, accepted by scan_problem's abs()) "
           "is no longer deskewed"),
    Mutant("b11_stage_recovery_path_end_free", "uge_mpc_ros/command_stage.py",
           "return not leaves_contact(hits, end_free=False) if recovering else bool(hits.any())",
           "return not leaves_contact(hits) if recovering else bool(hits.any())",
           "the monitor requires a recovery's short stopping path to end free (the wrong default used): "
           "a truck in contact that backs out over more than the stopping path is braked"),
    Mutant("b11_recovery_speed_min", "uge_mpc_ros/recovery.py",
           "return np.array([max(-config.speed, vehicle.speed_low), 0.0])",
           "return np.array([min(-config.speed, vehicle.speed_low), 0.0])",
           "a reversing vehicle's escape backs up at v_min (its fastest reverse) instead of "
           "recovery_speed bounded by v_min (min for max)"),
    Mutant("b11_nav_track_speed_forward_only", "uge_mpc_ros/navigator.py",
           "speed = max(v.v_max, -v.speed_low)",
           "speed = v.v_max",
           "the odometry tracker's jump limits ignore a reverse faster than v_max: a vehicle that "
           "reverses at 3 m/s with v_max 1 m/s has its honest odometry refused as jumps"),
    Mutant("b11_nav_retarget_resets_controller", "uge_mpc_ros/navigator.py",
           "if change == NEW:",
           "if change in (NEW, RETARGETED):",
           "set_goal resets the controller on a goal moved while under way too: the warm start the "
           "docstring keeps is dropped, the truck brakes to a standstill plan at every moved goal"),
    Mutant("b11_nav_dropped_scans_without_fusion", "uge_mpc_ros/navigator.py",
           "return self.gate.scans_refused + self.fusion.refused",
           "return self.gate.scans_refused",
           "Navigator.dropped_scans leaves out the scans the map rejected and the blind ones (its "
           "docstring: rejected by the map included)"),
]

RESERVE: list[Mutant] = []
