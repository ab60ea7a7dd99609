"""Twelfth blind mutation list: the numerical core and the navigator path (issue 15, "Done when").

Written by a helper (session 16, blind12) who had not opened, grepped or listed anything under
test/ (nor test/README.md, nor docs/results/mutation*.json, nor tools/oracle_mutants.py) when
this file was committed: the commit time of this file is the evidence. Only production code was
read: under uge_mpc_ros/ (outside ros/) bench/backends, bench/paired, bench/tune_space,
bench/settings, bench/tune, stats, kernels (the plain/parallel dispatch, AdaptiveChoice, the
parallel variants), controllers/noise_ahead, controllers/base, mppi, log_mppi, mog_mppi, svmpc,
shaped_noise and uge, plant, world_check, path_metrics, trajopt, sim/closed_loop, gaussian,
cost_to_go, progress, goal, odometry, params_file, input_gate, scan_fusion, command_stage,
recovery, navigator and commands/_threads; and tools/paired_demo_reports.py; and the earlier
lists tools/mutants_blind.py, mutants_blind2.py, mutants_blind3.py, mutants_blind4a.py,
mutants_blind4b.py, mutants_blind5a.py, mutants_blind5b.py, mutants_blind6.py,
mutants_blind7.py, mutants_blind8.py, mutants_blind9.py, mutants_blind10.py and
mutants_blind11.py, whose old texts were collected by a script and marked on every file read
(no line they mutate is mutated again). Nothing under uge_mpc_ros/ros/ is mutated, nor cost.py's
trajectory_rules (the lead may be editing it). Each entry is (id, file, exact old text, new
text, rationale); the old text occurs exactly once in its file (tools/mutation_blind.py refuses
the mutant otherwise). 17 in the numerical core (bench backends, tuning space and search,
paired statistics, stats intervals, the kernels' plain/parallel choice, the noise read-ahead and
tools/paired_demo_reports.py included), 13 in the navigator path. Nothing
is marked equivalent in advance; candidates judged equivalent (or unobservable, or breaking
everything at the defaults) while writing are listed below and were left out.

    .venv/bin/python tools/mutation_blind.py --list blind12 --check
    .venv/bin/python tools/mutation_blind.py --list blind12 --baseline
    .venv/bin/python tools/mutation_blind.py --list blind12 --jobs 1 --no-dds

Left out as equivalent (or unobservable, or not plausible) while writing: log_mean_exp with a sum
instead of a mean (MoG-MPPI's components all have the same sample count: a constant shift of
every log weight, the same argmax); optimise_to_goal's success test without ``not
plan.collided`` (Plan.reached means "before any collision", Plan.collided "before reaching the
goal": the two never hold together); path_metrics.loop_count's non-adjacent test ``j >= i + 2``
as ``i + 1`` (adjacent segments meet at t = 1, outside the half-open [0, 1)); recovery's escape
choice ``scores[best] < scores[0]`` as ``<=`` (argmin returns the first of ties, so best is 0
on a tie with straight back); leaves_contact without its ``if hits[-1]`` test (the sum test
after it fails the same runs); ProgressChecker.reset without ``self.stalled = False`` inside the
navigator (the next update starts a new baseline and clears it before noise_scale is read);
closed_loop's cycle offset from cycle_delay + command_delay (only moves the cycle stamps
within the skew and staleness allowances at the delays used); kernels._dispatch's non-adaptive
branch taking the plain variant (the same bits); world_check's octile heuristic as Chebyshev
(still a lower bound: only the search order changes); ScanFusion.reset without clearing
_had_near (the map is cleared with it, and a blind scan needs mapped obstacles); the time-limit
arithmetic of the common limits is exact in float (so the mutant below is judged by limits like
0.3 s, 0.7 s or 2.3 s, which floor to one step fewer without the 1e-9).
"""

from __future__ import annotations

from mutants_blind import Mutant

MUTANTS: list[Mutant] = [
    # == numerical core (17) ====================================================================
    Mutant("b12_backends_threads_not_shared", "uge_mpc_ros/bench/backends.py",
           "threads = _threads.apply(args, default=max(1, kernels.available_cores() // max(1, args.jobs)))",
           "threads = _threads.apply(args, default=kernels.available_cores())",
           "bench to|mpc without --threads gives every one of --jobs workers all the cores instead of "
           "cores // jobs (the default not divided among the workers: oversubscription)"),
    Mutant("b12_backends_ipv6_brackets_kept", "uge_mpc_ros/bench/backends.py",
           'with socket.create_connection((host.strip("[]"), int(port)), timeout=timeout):',
           "with socket.create_connection((host, int(port)), timeout=timeout):",
           "check_address connects to '[::1]' with its brackets: a reachable IPv6 Ray cluster given as "
           "[HOST]:PORT is reported unreachable"),
    Mutant("b12_wilson_high_not_exact", "uge_mpc_ros/stats.py",
           "high = 1.0 if k == n else min(1.0, centre + half)",
           "high = min(1.0, centre + half)",
           "wilson(n, n) upper end from the formula (0.9999999999999999 for n = 13, 15, ...) instead "
           "of the exact 1 the comment promises; success_cell still prints 1.00"),
    Mutant("b12_tune_split_counts_nominal", "uge_mpc_ros/bench/tune_space.py",
           "if spare >= k * (n - 1):  # M >= 1 candidate per particle and iteration",
           "if spare >= k * n:  # M >= 1 candidate per particle and iteration",
           "uge_splits counts a candidate for the nominal particle too (which draws none): splits that "
           "fit the budget with M = 1 are left out of the search space"),
    Mutant("b12_tune_contains_high_open", "uge_mpc_ros/bench/tune_space.py",
           "elif v is None or not (knob.low <= v <= knob.high) or",
           "elif v is None or not (knob.low <= v < knob.high) or",
           "contains() treats a knob's upper bound as excluded (Optuna's ranges include it): a point at "
           "the top of a range (horizon 120) is not in the space"),
    Mutant("b12_parse_overrides_key_unstripped", "uge_mpc_ros/bench/settings.py",
           "out[key.strip()] = yaml.safe_load(text)",
           "out[key] = yaml.safe_load(text)",
           "--set 'temperature = 0.01' keeps the key 'temperature ' with its blank (the emptiness check "
           "strips, the stored key does not): refused later as an unknown setting"),
    Mutant("b12_demo_sign_test_tail_short", "tools/paired_demo_reports.py",
           "return min(1.0, 2 * sum(math.comb(n, i) for i in range(min(a, b) + 1)) / 2 ** n)",
           "return min(1.0, 2 * sum(math.comb(n, i) for i in range(min(a, b))) / 2 ** n)",
           "the sign test's tail leaves out P(X = min(a, b)): p-values too small (0 at 5 vs 0)"),
    Mutant("b12_demo_more_stops_ties", "tools/paired_demo_reports.py",
           'more = sum(stops["other"][k] > stops["base"][k] for k in keys)',
           'more = sum(stops["other"][k] >= stops["base"][k] for k in keys)',
           "runs with as many collision-monitor stops count as 'more' (ties are neither fewer nor more)"),
    Mutant("b12_tune_objective_time_limit_dropped", "uge_mpc_ros/bench/tune.py",
           '"runs_per_world": self.runs_per_world, "seed": self.seed, "time_limit": self.time_limit,',
           '"runs_per_world": self.runs_per_world, "seed": self.seed,',
           "objective_attrs leaves out the time limit: a study resumed with another --time-limit is "
           "accepted and mixes trials judged under two limits (a setting not passed on)"),
    Mutant("b12_sim_time_limit_floor", "uge_mpc_ros/sim/closed_loop.py",
           "max_steps = int(math.floor(config.time_limit / config.model_dt + 1e-9))",
           "max_steps = int(math.floor(config.time_limit / config.model_dt))",
           "the step count of the time limit without the rounding allowance: 0.3 s / 0.05 s floors to 5 "
           "steps, a run ends one model step before its time limit"),
    Mutant("b12_pairs_parallel_rows_only", "uge_mpc_ros/kernels.py",
           "for r in prange(c_means.shape[0] * c_means.shape[1]):",
           "for r in prange(c_means.shape[0]):",
           "the parallel pairwise kernel loops over the G particles, not the G x M flattened candidates: "
           "with threads the rest of out is left uninitialised (results depend on the thread count)"),
    Mutant("b12_adaptive_rate_not_per_work", "uge_mpc_ros/kernels.py",
           "elapsed = (self.clock() - start) / max(work, 1e-9)",
           "elapsed = self.clock() - start",
           "AdaptiveChoice averages seconds per call, not per unit of work: calls of one size class (work "
           "within 2x) are compared by their size as much as by their variant"),
    Mutant("b12_noise_ahead_pops_early", "uge_mpc_ros/controllers/noise_ahead.py",
           "if self._pos == len(self._current) and self._chunks:",
           "if self._chunks:",
           "NoiseAhead.take starts the next drawn chunk while the current one still has variates: those "
           "are skipped and the stream differs from the generator's"),
    Mutant("b12_uge_refine_split_drops_one", "uge_mpc_ros/controllers/uge.py",
           "goal, self.config.mppi_samples - half,",
           "goal, half,",
           "refine=best_and_nominal gives the best particle half the MPPI samples rounded down: with odd "
           "mppi_samples one sample of the budget is never rolled out"),
    Mutant("b12_world_check_goal_last_sample", "uge_mpc_ros/world_check.py",
           "k = hits[0]",
           "k = hits[-1]",
           "the feasibility path ends at the last sample of its primitive inside the goal region, not the "
           "first: the length is no longer 'until it enters the goal region'"),
    Mutant("b12_tune_objective_tiebreak_weight", "uge_mpc_ros/bench/tune.py",
           "return rate + spl / (n + 1)",
           "return rate + spl / n",
           "the SPL tie-break weighs 1/n: a setting with one success fewer but better SPL can outrank one "
           "with a higher success rate"),
    Mutant("b12_tune_best_trial_later_tie", "uge_mpc_ros/bench/tune.py",
           "return max(done, key=lambda t: (t.value, -t.number))",
           "return max(done, key=lambda t: (t.value, t.number))",
           "best_trial breaks ties towards the later trial: a tuned setting equal to the default is "
           "reported as the best instead of the default (docstring: ties go to the earlier)"),
    # == navigator path (13) ====================================================================
    Mutant("b12_nav_escape_rank_reach_formula", "uge_mpc_ros/navigator.py",
           "reach = vehicle.wheelbase / math.tan(vehicle.max_steer)",
           "reach = vehicle.wheelbase * math.tan(vehicle.max_steer)",
           "recovery_steer ranks a way back by the point wheelbase x tan(max_steer) ahead instead of one "
           "turning radius (wheelbase / tan(max_steer)) ahead, as its docstring says"),
    Mutant("b12_stage_brake_out_forward_range", "uge_mpc_ros/command_stage.py",
           "actuator = self.reverse_actuator if recovering or self.previous[0] < 0.0 else self.actuator",
           "actuator = self.reverse_actuator if recovering else self.actuator",
           "after a recovery's reverse, the braking-out cycles use the forward-only range: the reverse "
           "speed is clipped to 0 at once instead of braked at max_decel"),
    Mutant("b12_gate_deferred_cap_off_by_one", "uge_mpc_ros/input_gate.py",
           "if len(self._deferred) >= MAX_DEFERRED_ODOM:",
           "if len(self._deferred) > MAX_DEFERRED_ODOM:",
           "the odometry held back for the next cycle may grow to MAX_DEFERRED_ODOM + 1 messages (off by one)"),
    Mutant("b12_command_figures_first_change", "uge_mpc_ros/command_stage.py",
           "np.abs(change[1:, 1]).mean()",
           "np.abs(change[:, 1]).mean()",
           "mean steering change per cycle counts the first command's steering from standstill as a change"),
    Mutant("b12_stopping_rule_extra_full_speed_step", "uge_mpc_ros/command_stage.py",
           "np.abs(speed)[:, None] - self.decel * self.dt * np.arange(1, braking + 1)[None, :], 0.0)",
           "np.abs(speed)[:, None] - self.decel * self.dt * np.arange(braking)[None, :], 0.0)",
           "the braked part of a stopping path starts with one more step at full speed and ends one step "
           "short of the stop (off by one): the monitor checks a path that does not end at rest"),
    Mutant("b12_recovery_wait_not_restarted", "uge_mpc_ros/recovery.py",
           "            self._since_ns = now_ns  # done: try planning again, count afresh\n",
           "",
           "after an escape's reverse ends, the no-solution clock is not restarted: the next escape starts "
           "at once instead of after recovery_after"),
    Mutant("b12_odom_jump_turn_unwrapped", "uge_mpc_ros/odometry.py",
           "turn = abs(wrap(p1[2] - p0[2]))",
           "turn = abs(p1[2] - p0[2])",
           "the jump test's yaw change is not wrapped: a heading crossing +-pi looks like a 2 pi turn "
           "(refused as a jump, then a new track and a cleared map)"),
    Mutant("b12_odom_configure_capacity_ignored", "uge_mpc_ros/odometry.py",
           "if (config.span_s, config.capacity) != (self.config.span_s, self.config.capacity):",
           "if config.span_s != self.config.span_s:",
           "OdometryTracker.configure re-bounds the history only for a new span: a new capacity is not "
           "passed on to the history"),
    Mutant("b12_params_file_earlier_section_wins", "uge_mpc_ros/params_file.py",
           "values.update(flatten(params))",
           "values = {**flatten(params), **values}",
           "of two matching sections the earlier one wins (rcl applies later sections over earlier ones)"),
    Mutant("b12_gate_deferred_within_skew_refused", "uge_mpc_ros/input_gate.py",
           "            if stamp > now_ns + MAX_CLOCK_SKEW_NS:\n                self.refuse_odom(",
           "            if stamp > now_ns:\n                self.refuse_odom(",
           "held-back odometry stamped within the clock-skew allowance of the next cycle's time is "
           "dropped instead of accepted (a late cycle loses its odometry)"),
    Mutant("b12_nav_rate_change_keeps_hold", "uge_mpc_ros/navigator.py",
           "if ((new.method, new.controller, new.vehicle, new.cost, new.shifts_per_cycle)",
           "if ((new.method, new.controller, new.vehicle, new.cost, old.shifts_per_cycle)",
           "a control_rate change no longer rebuilds the controller: its plans keep holding each control "
           "for the old period's model steps"),
    Mutant("b12_nav_approach_cap_ideal_actuator", "uge_mpc_ros/navigator.py",
           "if nav.goal_approach and self.settings.vehicle.actuator_limits:",
           "if nav.goal_approach:",
           "the goal-approach speed cap also applies with the ideal actuator (docs: off there, nothing is "
           "rate limited): the paper's setting slows down before the goal"),
    Mutant("b12_nav_track_restart_progress_kept", "uge_mpc_ros/navigator.py",
           "        self._reset_recovery()\n        self.progress.reset()\n\n    # -- the cycle",
           "        self._reset_recovery()\n\n    # -- the cycle",
           "a new odometry track (confirmed jump) keeps the progress checker's baseline from before the "
           "vehicle was moved"),
]

RESERVE: set[str] = set()
