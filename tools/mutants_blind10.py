"""Tenth blind mutation list: the numerical core and the navigator path (issue 15, "Done when").

Written by a helper (session 14, blind10) who had not opened, grepped or listed anything under
test/ (nor test/README.md, nor docs/results/mutation*.json, nor tools/oracle_mutants.py) when
this file was committed: the commit time of this file is the evidence. Only production code was
read: under uge_mpc_ros/ (outside ros/) costmap, cost, cost_to_go, command_stage, recovery,
navigator, progress, params_file, param_meta, stats, path_metrics, local_map, gaussian, kernels (the
covariance step), controllers/uge (and the progress boost of controllers/base), sim/closed_loop,
trajopt, bench/mpc and bench/settings; and tools/paired_bench_results.py; and the earlier lists
tools/mutants_blind.py, mutants_blind2.py, mutants_blind3.py, mutants_blind4a.py,
mutants_blind4b.py, mutants_blind5a.py, mutants_blind5b.py, mutants_blind6.py, mutants_blind7.py,
mutants_blind8.py and mutants_blind9.py, whose old texts were collected by a script and checked
against every line chosen here (no line they mutate is mutated again). Nothing under
uge_mpc_ros/ros/ is mutated (the lead is editing it). Each entry is (id, file, exact old text,
new text, rationale); the old text occurs exactly once in its file (tools/mutation_blind.py
refuses the mutant otherwise). 18 in the numerical core (bench statistics and settings
included), 12 in the navigator path. Nothing is marked equivalent in advance; candidates judged
equivalent (or unobservable, or breaking everything at the defaults) while writing are listed
below and were left out.

    .venv/bin/python tools/mutation_blind.py --list blind10 --check
    .venv/bin/python tools/mutation_blind.py --list blind10 --baseline
    .venv/bin/python tools/mutation_blind.py --list blind10 --jobs 1 --no-dds

Left out as equivalent (or unobservable, or not plausible) while writing: Costmap.near with
``margin >= 0`` for ``margin > 0`` (a margin-0 field of ``clearance < 0`` cells is a subset of the
collision cells, so it equals collides); trajopt's success test without ``not plan.collided``
(cost.trajectory_rules: reached implies the goal came before any hit, so collided is false);
rolling_speed's ``speed * rolling >= 0`` as ``> 0`` (it only matters for speed 0 or rolling 0,
which the other clauses decide alike); the steered escape's ``scores[best] < scores[0]`` as
``<=`` (argmin returns the first minimum, so a tie picks index 0 either way); leaves_contact's
``not end_free and bool(hits[0])`` without ``hits[0]`` (every hit is set in that branch); the
local map's ``np.minimum(free_len, range_max)`` dropped (a hit is within range_max, a no-return
ray is range_max already); loop_count's ``j >= i + 2`` as ``i + 1`` (adjacent segments meet at
t = 1, outside the half-open test); RollingCostmap._recentre's ``and`` as ``or`` (a shift of a
whole window in one axis gives empty slices either way); escape_commands without its
``straight[0] >= 0`` test (_escape refuses a non-reversing escape before it asks); trajopt's
``rollouts_max`` as the last iteration's (a fixed configuration rolls out as many every
iteration); MonitorTerm at entry 0 instead of 1 (both are counted unless the goal is met at the
start state, which the navigator never plans from).
"""

from __future__ import annotations

from mutants_blind import Mutant

MUTANTS: list[Mutant] = [
    # == numerical core (18) ====================================================================
    Mutant("b10_costmap_near_border_is_near", "uge_mpc_ros/costmap.py",
           "close = np.pad(self.distance - self.footprint.radius < margin, 1, constant_values=False)",
           "close = np.pad(self.distance - self.footprint.radius < margin, 1, constant_values=True)",
           "Costmap.near counts every off-grid circle as 'near' even where the outside is free "
           "(the rolling map): footprint_clearance is +inf there, so near must be false"),
    Mutant("b10_costmap_clearance_farthest_circle", "uge_mpc_ros/costmap.py",
           "return dist.min(axis=-1) - self.footprint.radius",
           "return dist.max(axis=-1) - self.footprint.radius",
           "footprint_clearance takes the farthest covering circle instead of the nearest "
           "(a wrong reduction: the clearance of the footprint is its nearest circle's)"),
    Mutant("b10_costmap_inflation_radius_nan", "uge_mpc_ros/costmap.py",
           "if not self.inflation_radius >= 0:",
           "if self.inflation_radius < 0:",
           "InflationConfig accepts inflation_radius = NaN (the rewritten test lets NaN through; "
           "the footprint cost is then 0 outside collisions)"),
    Mutant("b10_ctg_goal_field_clearance_not_passed", "uge_mpc_ros/cost_to_go.py",
           "cached = costmap.cost_to_go_cache = (key, compute(costmap, goal, clearance))",
           "cached = costmap.cost_to_go_cache = (key, compute(costmap, goal))",
           "goal_field keys its cache by the clearance but computes the field without it: "
           "cost.geodesic_clearance closes no gap (a setting not passed on)"),
    Mutant("b10_ctg_near_goal_without_radius", "uge_mpc_ros/cost_to_go.py",
           "<= costmap.footprint.radius + clearance",
           "<= clearance",
           "search_walls keeps open only the cells within `clearance` of the goal, not within "
           "radius + clearance as its docstring says: a goal near a wall becomes a wall"),
    Mutant("b10_ctg_close_without_radius", "uge_mpc_ros/cost_to_go.py",
           "close = costmap.distance - costmap.footprint.radius < clearance",
           "close = costmap.distance < clearance",
           "search_walls measures the clearance from the circle's centre, not its rim: gaps up to "
           "2 (radius + clearance) are no longer closed, only 2 clearance"),
    Mutant("b10_cost_terms_geodesic_clearance_not_passed", "uge_mpc_ros/cost.py",
           "GoalDistanceTerm(config.lambda_dist, config.goal_distance, config.geodesic_clearance),",
           "GoalDistanceTerm(config.lambda_dist, config.goal_distance),",
           "cost_terms does not pass cost.geodesic_clearance to the goal term: the controllers' "
           "geodesic search ignores the setting (a setting not passed on)"),
    Mutant("b10_cost_geodesic_clearance_no_upper_bound", "uge_mpc_ros/cost.py",
           "if not (0.0 <= self.geodesic_clearance <= 2.0):",
           "if not (0.0 <= self.geodesic_clearance):",
           "CostConfig accepts geodesic_clearance above 2 m although its message says [0, 2] m "
           "(a dropped upper bound)"),
    Mutant("b10_cost_monitor_per_start_margin_dropped", "uge_mpc_ros/cost.py",
           "hits = np.array([self.rule.collides(s, u[None], inputs.costmap, self.margin)[0]",
           "hits = np.array([self.rule.collides(s, u[None], inputs.costmap)[0]",
           "MonitorTerm's per-sample branch (a batch whose rows start at different states) drops "
           "the monitor margin: the rarely used path judges differently from the batched one"),
    Mutant("b10_kernels_covariance_qy_as_qx", "uge_mpc_ros/kernels.py",
           "yy + 2.0 * c * yt + c * c * tt + qy,",
           "yy + 2.0 * c * yt + c * c * tt + qx,",
           "the compiled covariance step adds Q's x variance to the y entry (a copy-paste slip; "
           "invisible with the default Q, whose x and y variances are equal)"),
    Mutant("b10_bench_cost_flags_unprefixed", "uge_mpc_ros/bench/mpc.py",
           "flagged = sorted(k for k in values if k[len(_COST):] in _COST_FLAGS)",
           "flagged = sorted(k for k in values if k in _COST_FLAGS)",
           "cost_setup compares the prefixed key with the flag names: --set cost.goal_distance=... "
           "is no longer refused and silently overrides --goal-distance"),
    Mutant("b10_bench_cost_overrides_to_controllers", "uge_mpc_ros/bench/mpc.py",
           "controller = {k: v for k, v in overrides.items() if not k.startswith((_PROGRESS, _VEHICLE, _COST))}",
           "controller = {k: v for k, v in overrides.items() if not k.startswith((_PROGRESS, _VEHICLE))}",
           "split_overrides passes cost.* keys on to the controllers' settings as well (the prefix "
           "left out of the exclusion): --set cost.X is refused as an unknown method"),
    Mutant("b10_paired_median_either_arrived", "tools/paired_bench_results.py",
           "both = sorted(ok_base & ok_other)",
           "both = sorted(ok_base | ok_other)",
           "paired_bench_results takes the median arrival time over the trials either run arrived "
           "in, not both (the docstring's paired comparison)"),
    Mutant("b10_uge_negative_candidates", "uge_mpc_ros/controllers/uge.py",
           "if n < 2 or k < 0 or l < 1 or self.candidates_per_particle < 0:",
           "if n < 2 or k < 0 or l < 1:",
           "UgeConfig accepts a negative candidates_per_particle (a dropped check)"),
    Mutant("b10_uge_separation_tau_infinite", "uge_mpc_ros/controllers/uge.py",
           "if not (_numbers((tau,)) and math.isfinite(tau) and tau > 0):",
           "if not (_numbers((tau,)) and tau > 0):",
           "UgeConfig accepts separation_tau = inf (a dropped finiteness check)"),
    Mutant("b10_sim_latency_without_cycle_delay", "uge_mpc_ros/sim/closed_loop.py",
           "latency = config.cycle_delay + config.command_delay",
           "latency = config.command_delay",
           "the simulator holds the previous command only for command_delay, not cycle_delay + "
           "command_delay after the tick (the cycle's own delay not counted)"),
    Mutant("b10_bench_settings_typo_other_method", "uge_mpc_ros/bench/settings.py",
           "if name not in registered(target).config.__dataclass_fields__:",
           "if target == method and name not in registered(target).config.__dataclass_fields__:",
           "method_settings checks METHOD.KEY only for the method being set up: a typo for a method "
           "that is not run passes silently (its comment says it must not)"),
    Mutant("b10_local_map_negative_range_min", "uge_mpc_ros/local_map.py",
           "if not (math.isfinite(range_max) and range_max > 0 and 0 <= range_min < range_max):",
           "if not (math.isfinite(range_max) and range_max > 0 and range_min < range_max):",
           "RollingCostmap.update accepts a negative range_min (a dropped lower bound)"),
    # == navigator path (12) ====================================================================
    Mutant("b10_nav_escape_rank_settings_cost", "uge_mpc_ros/navigator.py",
           "vehicle, goal, cost = self.settings.vehicle, self.goal, self.controller.cost_config",
           "vehicle, goal, cost = self.settings.vehicle, self.goal, self.settings.cost",
           "the steered escape ranks with the configured cost, not the controller's cost in force: "
           "the progress checker's switch to geodesic is ignored (the docstring includes it)"),
    Mutant("b10_nav_escape_rank_behind", "uge_mpc_ros/navigator.py",
           "batch = np.concatenate([np.asarray(pose, float)[None], ahead(ends, reach)])[None]",
           "batch = np.concatenate([np.asarray(pose, float)[None], ahead(ends, -reach)])[None]",
           "the steered escape ranks the point one turning radius behind each way back's end, not "
           "ahead of it (a wrong sign)"),
    Mutant("b10_nav_recovery_steer_not_passed", "uge_mpc_ros/navigator.py",
           "self.recovery_reverse, self.recovery_on_hold, self.recovery_steer)",
           "self.recovery_reverse, self.recovery_on_hold)",
           "NavigatorConfig.recovery does not pass recovery_steer on: the escape always backs "
           "straight (a setting not passed on)"),
    Mutant("b10_nav_monitor_held_cleared_when_still", "uge_mpc_ros/navigator.py",
           "        elif moving:\n            self._monitor_held = False",
           "        else:\n            self._monitor_held = False",
           "the hold clock forgets that the monitor braked at the first cycle it does not brake, "
           "although the truck has not moved on: the hold is reported as a standstill plan"),
    Mutant("b10_nav_goal_yaw_tolerance_unchecked", "uge_mpc_ros/navigator.py",
           "if not (0.0 <= self.goal_tolerance <= 10.0 and 0.0 <= self.goal_yaw_tolerance <= math.pi):",
           "if not (0.0 <= self.goal_tolerance <= 10.0):",
           "NavigatorConfig no longer checks goal_yaw_tolerance (its message says [0, pi])"),
    Mutant("b10_recovery_continue_straight", "uge_mpc_ros/recovery.py",
           "            command = self._command\n",
           "            command = reverse_command(config, vehicle)\n",
           "an escape under way continues with the straight reverse command, not the way back it "
           "chose (a steered escape steers only in its first cycle)"),
    Mutant("b10_recovery_steer_not_validated", "uge_mpc_ros/recovery.py",
           'for name in ("reverse", "on_hold", "steer"):',
           'for name in ("reverse", "on_hold"):',
           "RecoveryConfig does not check that steer is a bool (the new field left out of the "
           "validation)"),
    Mutant("b10_stop_rule_braking_of_slowest", "uge_mpc_ros/command_stage.py",
           "braking = math.ceil(float(np.abs(speed).max()) / (self.decel * self.dt)) if finite and speed.size else 0",
           "braking = math.ceil(float(np.abs(speed).min()) / (self.decel * self.dt)) if finite and speed.size else 0",
           "StoppingRule.paths sizes the braking part by the slowest command of the batch: the "
           "faster commands' stopping paths end before they stop (one command: no change)"),
    Mutant("b10_stage_rule_model_dt", "uge_mpc_ros/command_stage.py",
           "vehicle.max_decel if vehicle.actuator_limits else math.inf, 0.5 * self.model_dt)",
           "vehicle.max_decel if vehicle.actuator_limits else math.inf, self.model_dt)",
           "the monitor's stopping rule rolls out at the controller's step, not half of it "
           "(the comment: finer than the controller, so the footprint does not skip a wall)"),
    Mutant("b10_params_file_earlier_section_wins", "uge_mpc_ros/params_file.py",
           "for key, params in found:",
           "for key, params in reversed(found):",
           "load_node_params applies the matching sections last-to-first: an earlier section "
           "overrides a later one (rcl: later over earlier)"),
    Mutant("b10_progress_reset_forgets_switch", "uge_mpc_ros/progress.py",
           "def reset(self, new_goal: bool = False) -> None:",
           "def reset(self, new_goal: bool = True) -> None:",
           "ProgressChecker.reset defaults to a new goal: every stop or data gap also forgets that "
           "no_progress happened, so switch_to_geodesic no longer holds until the goal changes"),
    Mutant("b10_param_meta_bool_for_int", "uge_mpc_ros/param_meta.py",
           "ok = isinstance(value, int) and not isinstance(value, bool)",
           "ok = isinstance(value, int)",
           "check_setting takes true/false for an integer setting (bool is an int subclass; the "
           "docstring: a bool never for a number)"),
]
