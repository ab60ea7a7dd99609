"""Thirteenth blind mutation list: the numerical core and the navigator path (issue 15, "Done when").

Written by a helper (session 17, blind13) who had not opened, grepped or listed anything under
test/ (nor test/README.md, nor docs/results/mutation*.json, nor tools/oracle_mutants.py) when
this file was committed: the commit time of this file is the evidence. Only production code was
read: under uge_mpc_ros/ (outside ros/) bench/runner, bench/backends, bench/paired,
bench/settings, bench/tune_space, bench/tune, bench/mpc, bench/to, stats, heap, plant, trajopt,
progress, controllers/mppi, controllers/noise_ahead, kernels (threads, AdaptiveChoice, the
plain/parallel variants), gaussian, world_check, world_gen, sim/closed_loop, path_metrics,
actuator, dynamics, navigator, command_stage, input_gate, goal, params_file, param_meta, recovery,
odometry, scan_fusion and frames; tools/paired_demo_reports.py; and the earlier lists
tools/mutants_blind.py, mutants_blind2.py, mutants_blind3.py, mutants_blind4a.py,
mutants_blind4b.py, mutants_blind5a.py, mutants_blind5b.py, mutants_blind6.py ...
mutants_blind12.py, whose old texts were collected by a script and marked on every file read (no
line they mutate is mutated again). Nothing under uge_mpc_ros/ros/ is mutated; of the files the
lead may edit this session (controllers/noise*.py, kernels.py, the UGE/MPPI step code) only two
kernels.py lines are (set_threads' cap and the parallel footprint variant's call), lines judged
unlikely to change. Each entry is (id, file, exact old text, new text, rationale); the old text
occurs exactly once in its file (tools/mutation_blind.py refuses the mutant otherwise). 18 in the
numerical core (bench runner, backends, tuning space and search, paired statistics, stats
intervals, the kernels' thread choice, closed loop, feasibility search, world generator, plant,
bench to/mpc and tools/paired_demo_reports.py), 12 in the navigator path. Nothing is marked
equivalent in advance; candidates judged equivalent (or unobservable, or not plausible) while
writing are listed below and were left out.

    .venv/bin/python tools/mutation_blind.py --list blind13 --check
    .venv/bin/python tools/mutation_blind.py --list blind13 --baseline
    .venv/bin/python tools/mutation_blind.py --list blind13 --jobs 1 --no-dds

Left out as equivalent (or unobservable, or not plausible) while writing: Navigator.reset_inputs
without ``self.progress.reset()`` (the next cycle has no odometry, so its status is waiting, not
a pursuing one, and cycle() resets the checker before anything reads it; a clock jump back also
restarts the baseline by itself); _predict without its stale_timeout cap (odometry older than
stale_timeout stops the cycle before the prediction runs); _predict's ``not command[0]`` early
return (a zero speed moves no pose); GoalState.sweep without its track test (every new track
calls restart(), which clears the sweep); recovery's leaves_contact ``bool(hits[0])`` in the
all-hits branch (hits.all() implies it); reversing_vehicle's ``min(v_min, -speed)`` as
``-speed`` (v_min >= 0 whenever the branch runs); plant_vehicle's ``min(v_min, -v_max)`` (the
same); trajopt's running max of rollouts as the last iteration's (a controller spends the same
rollouts every iteration); NoiseAhead.schedule without ``if count > 0`` (an empty chunk is
skipped by take's loop); gaussian.wrap_angle's half-open end (only dth squared is used);
_arc_ahead's chord-to-arc factor dropped (1.0004 at 4.6 rad/s over the 20 ms velocity span:
below anything a test could pin without reproducing the code); tune_space.to_overrides' ``or``
of the two noise knobs as ``and`` (every space declares both); settings.describe's seed pop
(describe always uses seed 0); bench/mpc's compare_meta keys dropped (none of them is a RUN_KEY,
so settings_differ compares them anyway); goal._same's ``> tolerance`` as ``>=`` (the docs say
"moved less than this", which the mutant matches as well as the code: no spec decides); the
stats.wilson lower end was checked before listing: ``max(0, centre - half)`` at k = 0 is
2.8e-17 for n = 5 and 10, so that mutant is observable.
"""

from __future__ import annotations

from mutants_blind import Mutant

MUTANTS: list[Mutant] = [
    # == numerical core (18) ====================================================================
    Mutant("b13_runner_also_keys_ignored", "uge_mpc_ros/bench/runner.py",
           "keys = [k for k in dict.fromkeys([*new, *old]) if k not in RUN_KEYS or k in also]",
           "keys = [k for k in dict.fromkeys([*new, *old]) if k not in RUN_KEYS]",
           "settings_differ drops the ``also`` keys that are run bookkeeping (e.g. 'seed'): its docstring "
           "says they are always compared (a setting not passed on)"),
    Mutant("b13_runner_trials_not_sorted", "uge_mpc_ros/bench/runner.py",
           '        data["trials"].sort(key=lambda t: trial_key(t, key_fields))  # stable order whatever --jobs\n',
           "",
           "results.json keeps the trials in the order they finished (and a resume appends after the "
           "old ones) instead of the key order: the file depends on --jobs and on resuming"),
    Mutant("b13_backends_port_65536_accepted", "uge_mpc_ros/bench/backends.py",
           "if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:",
           "if not sep or not host or not port.isdigit() or not 0 < int(port) <= 65536:",
           "check_address takes port 65536 as valid (off by one): the socket call then raises an "
           "OverflowError instead of the one-line ValueError naming HOST:PORT"),
    Mutant("b13_paired_counts_not_discordant", "uge_mpc_ros/stats.py",
           "only_a = sum(bool(a[key]) and not b[key] for key in shared)",
           "only_a = sum(bool(a[key]) for key in shared)",
           "paired_counts' first count is every shared success of a, not the discordant 'only a "
           "succeeded' pairs: McNemar p-values far too small"),
    Mutant("b13_wilson_low_not_exact", "uge_mpc_ros/stats.py",
           "low = 0.0 if k == 0 else max(0.0, centre - half)  # exact ends (not 1e-17 of rounding)",
           "low = max(0.0, centre - half)",
           "wilson(0, n) lower end from the formula (2.8e-17 for n = 5 or 10) instead of the exact 0 "
           "the comment promises"),
    Mutant("b13_tune_space_mog_counts_plan", "uge_mpc_ros/bench/tune_space.py",
           "comps = tuple(c for c in (4, 8, 16, 32) if (budget - 1) // c >= 2)",
           "comps = tuple(c for c in (4, 8, 16, 32) if budget // c >= 2)",
           "MoG-MPPI's component choices count the plan rollout as a sample: at budget 2c, c components "
           "are offered with one sample each"),
    Mutant("b13_tune_best_beyond_trials", "uge_mpc_ros/bench/tune.py",
           "done = completed(study)[:trials]",
           "done = completed(study)",
           "best_trial looks at every completed trial, not the first ``trials`` (a study extended earlier "
           "with more trials: equal-budget tuning broken)"),
    Mutant("b13_tune_summary_pairs_swapped", "uge_mpc_ros/bench/tune.py",
           "only_best, only_default, shared = paired_counts(_by_run(test_best), _by_run(test_default))",
           "only_best, only_default, shared = paired_counts(_by_run(test_default), _by_run(test_best))",
           "the test-set comparison reports 'only best' and 'only default' the wrong way round (swapped arguments)"),
    Mutant("b13_tune_disjoint_content_ignored", "uge_mpc_ros/bench/tune.py",
           "    if names or same:",
           "    if names:",
           "check_disjoint refuses shared names only: a test world that is a renamed copy of a training "
           "world passes (the docstring: 'not the same file, name nor content')"),
    Mutant("b13_sim_late_part_new_command", "uge_mpc_ros/sim/closed_loop.py",
           "                plant.step(applied, late)",
           "                plant.step(command, late)",
           "with the demo's delays the part of the step before the command arrives already follows the new "
           "command: no command latency within a model step"),
    Mutant("b13_world_check_path_stops_short", "uge_mpc_ros/world_check.py",
           "nodes.append((samples[j, k], node_id, samples[j, : k + 1]))",
           "nodes.append((samples[j, k], node_id, samples[j, :k]))",
           "the feasible path's states leave out the primitive's sample inside the goal region (off by "
           "one): the returned path ends outside the goal region"),
    Mutant("b13_threads_not_capped", "uge_mpc_ros/kernels.py",
           "_threads = min(check_threads(n), max_threads())",
           "_threads = check_threads(n)",
           "set_threads no longer caps at numba's pool size (its docstring: n capped at max_threads): "
           "a --threads above the cores is recorded as given (a dropped clamp)"),
    Mutant("b13_footprint_parallel_x_y_swapped", "uge_mpc_ros/kernels.py",
           "    for s in prange(states.shape[0]):\n        _footprint_one(s, states, padded, x0, y0, resolution, offsets, out)",
           "    for s in prange(states.shape[0]):\n        _footprint_one(s, states, padded, y0, x0, resolution, offsets, out)",
           "the parallel footprint variant passes the map origin as (y0, x0): costs depend on the thread "
           "count (a copy slip in one variant of two)"),
    Mutant("b13_demo_lost_gained_swapped", "tools/paired_demo_reports.py",
           'lost, gained = len(arrived["base"] - arrived["other"]), len(arrived["other"] - arrived["base"])',
           'lost, gained = len(arrived["other"] - arrived["base"]), len(arrived["base"] - arrived["other"])',
           "the paired report calls the runs OTHER gained 'lost' and vice versa (the sign test is symmetric, "
           "so only the counts show it)"),
    Mutant("b13_to_goal_index_upper", "uge_mpc_ros/bench/to.py",
           "unknown = sorted(g for g in set(config.goals) if not 0 <= g < most)",
           "unknown = sorted(g for g in set(config.goals) if not 0 <= g <= most)",
           "bench to --goals N with N = the goal count is not refused (off by one): no trial for it, an "
           "empty table and exit 0, what the check was written against"),
    Mutant("b13_mpc_params_seed_dropped", "uge_mpc_ros/bench/mpc.py",
           "    return replace(nav, controller=replace(nav.controller, seed=int(seed)),\n",
           "    return replace(nav,\n",
           "bench mpc --params runs every trial with the file's controller seed, not seed + k (a setting "
           "not passed on: the runs of a world are not independent)"),
    Mutant("b13_world_gen_command_no_posts", "uge_mpc_ros/world_gen.py",
           'extra = f" --posts {p.posts}" if p.family == "mpc" else ""',
           'extra = ""',
           "Generated.command() leaves out --posts: the recorded command regenerates another world when "
           "posts is not the default 2"),
    Mutant("b13_plant_at_rest_ignores_steer", "uge_mpc_ros/plant.py",
           "return self.actual[0] == 0.0 and target[0] == 0.0 and self.actual[1] == target[1]",
           "return self.actual[0] == 0.0 and target[0] == 0.0",
           "at_rest_with says 'nothing changes' while the steering servo is still moving toward the "
           "command (the steering lag is skipped at standstill)"),
    # == navigator path (12) ====================================================================
    Mutant("b13_nav_estop_release_resets_always", "uge_mpc_ros/navigator.py",
           "if self.estop and not active:",
           "if not active:",
           "set_estop(False) without a latched e-stop resets the controller (the warm start is thrown away "
           "every time the node reports the e-stop released)"),
    Mutant("b13_nav_retune_stage_motion_lost", "uge_mpc_ros/navigator.py",
           "            self.stage.reset(previous, rolling)\n",
           "",
           "a navigator or vehicle parameter change builds a new command stage from rest: the rate limits "
           "start from zero speed (the truck brakes hard) and the monitor forgets the rolling speed"),
    Mutant("b13_nav_gate_not_reconfigured", "uge_mpc_ros/navigator.py",
           "        self.gate.configure(self._gate_config(new))\n",
           "",
           "a live stale_timeout / odom_history / control_rate change is not passed on to the input gate "
           "(staleness, deferral horizon and track limits keep the old values)"),
    Mutant("b13_nav_no_solution_seconds_early", "uge_mpc_ros/navigator.py",
           "{(int(np.argmax(hits)) + 1) * self.settings.controller.dt:.2f}",
           "{int(np.argmax(hits)) * self.settings.controller.dt:.2f}",
           "the no-solution fault says the plan collides one model step sooner than it does (the states "
           "checked start one step ahead); a first-step collision reads '0.00 s ahead'"),
    Mutant("b13_params_file_empty_section_refused", "uge_mpc_ros/params_file.py",
           "    if not applied:",
           "    if not values:",
           "a file whose matching section is an empty mapping is refused as 'no section applies' (rcl "
           "applies it: the node starts with its defaults)"),
    Mutant("b13_stage_steering_rate_field", "uge_mpc_ros/command_stage.py",
           "return ShapedCommand(command, accel, self.vehicle.max_steer_rate, emergency, reason)",
           "return ShapedCommand(command, accel, self.vehicle.max_steer, emergency, reason)",
           "the published steering_angle_velocity is the steering limit (rad), not the steering rate limit "
           "(rad/s): the wrong field of the vehicle"),
    Mutant("b13_gate_reset_keeps_deferred", "uge_mpc_ros/input_gate.py",
           "self._deferred, self._scans = [], []",
           "self._scans = []",
           "InputGate.reset (the clock jumped back) keeps the odometry held back for the next cycle: it is "
           "decided against the new clock (refused as future, or taken into the new track)"),
    Mutant("b13_gate_odom_stale_at_limit", "uge_mpc_ros/input_gate.py",
           "if now_ns - odom_ns > self.config.stale_ns:",
           "if now_ns - odom_ns >= self.config.stale_ns:",
           "odometry exactly stale_timeout old counts as stale (the parameter: data 'older than this' stops)"),
    Mutant("b13_recovery_rank_needs_three_ways", "uge_mpc_ros/recovery.py",
           "if rank is not None and len(ways) > 1:",
           "if rank is not None and len(ways) > 2:",
           "recovery_steer ranks the ways back only when all three are free: with straight back and one "
           "lock free it always backs straight (off by one)"),
    Mutant("b13_stopping_rule_reaction_truncated", "uge_mpc_ros/command_stage.py",
           "reaction = max(1, math.ceil(self.reaction_time / self.dt))",
           "reaction = max(1, int(self.reaction_time / self.dt))",
           "the monitor's held part truncates the step count: safety_time 0.3 s at dt 0.025 s "
           "(11.999999999999998 steps) holds the command 11 steps, 0.275 s, shorter than the reaction time"),
    Mutant("b13_history_span_not_enforced", "uge_mpc_ros/odometry.py",
           "if stamp_ns < t[0] or stamp_ns > t[-1] or t[-1] - stamp_ns > self.span_ns:",
           "if stamp_ns < t[0] or stamp_ns > t[-1]:",
           "PoseHistory.at answers for stamps older than its span before the newest sample (a scan far "
           "older than odom_history still gets a pose; the docstring says None)"),
    Mutant("b13_odom_same_stamp_refused", "uge_mpc_ros/odometry.py",
           "if stamp_ns < newest_ns:",
           "if stamp_ns <= newest_ns:",
           "odometry with the stamp of the previous message is refused as out of order (PoseHistory: "
           "'same stamp: the newer message wins')"),
]

RESERVE: set[str] = set()
