"""Ninth blind mutation list: the numerical core and the navigator path (issue 15, "Done when").

Written by a helper (session 13, blind9) who had not opened, grepped or listed anything under
test/ (nor test/README.md, nor docs/results/mutation*.json, nor tools/oracle_mutants.py) when
this file was committed: the commit time of this file is the evidence. Only production code
under uge_mpc_ros/ (outside ros/) was read: cost, costmap, world_gen, stats, path_metrics,
gaussian, local_map, trajopt, sim/closed_loop, bench/settings, controllers (base, uge),
navigator, command_stage, input_gate, progress and params_file; and the earlier lists
tools/mutants_blind.py, mutants_blind2.py, mutants_blind3.py, mutants_blind4a.py,
mutants_blind4b.py, mutants_blind5a.py, mutants_blind5b.py, mutants_blind6.py,
mutants_blind7.py and mutants_blind8.py, to avoid repeating them (their old texts were located
in the current files and no line they cover is mutated here). Not mutated, as the brief asked
(the lead is rewriting them): StoppingRule.paths and StoppingRule.collides (command_stage.py),
MonitorTerm.values (cost.py), navigator.clearance and Costmap.footprint_clearance. Each entry is
(id, file, exact old text, new text, rationale); the old text occurs exactly once in its file
(tools/mutation_blind.py refuses the mutant otherwise). 18 in the numerical core, 12 in the
navigator path. Nothing is marked equivalent in advance; candidates judged equivalent (or not
observable, or breaking everything at the defaults) while writing are listed below and were
left out.

    .venv/bin/python tools/mutation_blind.py --list blind9 --check
    .venv/bin/python tools/mutation_blind.py --list blind9 --baseline
    .venv/bin/python tools/mutation_blind.py --list blind9 --jobs 1 --no-dds

Left out as equivalent (or unobservable, or not plausible) while writing: evaluate_terms
without its ``term.weight == 0`` skip (weight 0 times finite values adds exactly 0); the numpy
path of pairwise_log_bhattacharyya with logdet_a and logdet_b swapped (the sum is symmetric);
wrap_angle returning [-pi, pi) instead of (-pi, pi] (only +-pi differ, and dth is squared);
_no_solution's ceil() as floor() (0.5 / 0.05 is whole at the defaults); the non-breakdown
CostResult.collided with ``<`` for ``<=`` (no production caller reads the sample batches'
collided flags: the plan's comes from the breakdown path, which blind earlier lists cover);
UGE's persistent-particle shape check dropped (a retune that changes N rebuilds the
controller); the command stage's reverse actuator used only while recovering (feasible_step
brings a previous command outside the range back at the rate limits either way); the
navigator's geodesic boost without its ``goal_distance != "geodesic"`` test (the boosted cost
is then the same config); wilson's exact 0 and 1 ends without their special cases (rounding
only); the local map's Costmap with outside_cost 1.0 (every plan near the window edge collides:
breaks everything at the defaults); the gate's stale test in seconds against nanoseconds (every
scan refused: everything breaks).
"""

from __future__ import annotations

from mutants_blind import Mutant

MUTANTS: list[Mutant] = [
    # == numerical core (18) ====================================================================
    Mutant("b9_cost_terms_monitor_margin_not_passed", "uge_mpc_ros/cost.py",
           "MonitorTerm(config.lambda_monitor, stopping, config.monitor_margin))",
           "MonitorTerm(config.lambda_monitor, stopping))",
           "cost_terms does not pass cost.monitor_margin on: the monitor term asks no clearance "
           "beyond the monitor's own test whatever the setting (a setting not passed on)"),
    Mutant("b9_cost_monitor_margin_negative", "uge_mpc_ros/cost.py",
           "if not (0.0 <= self.monitor_margin <= 5.0):",
           "if not (self.monitor_margin <= 5.0):",
           "CostConfig accepts a negative monitor_margin although its message says 'in [0, 5] m' "
           "(a dropped lower bound)"),
    Mutant("b9_cost_goal_radius_infinite", "uge_mpc_ros/cost.py",
           "if not (self.goal_radius > 0 and math.isfinite(self.goal_radius)):",
           "if not self.goal_radius > 0:",
           "CostConfig takes goal_radius = inf: every state is 'in the goal' and nothing is costed "
           "(a dropped finiteness check)"),
    Mutant("b9_base_evaluate_monitor_rule_dropped", "uge_mpc_ros/controllers/base.py",
           "                               stopping=self.stopping_rule)",
           "                               )",
           "Controller.evaluate does not pass the navigator's stopping rule to the cost: "
           "lambda_monitor adds nothing for every method (a setting not passed on)"),
    Mutant("b9_base_temperature_infinite", "uge_mpc_ros/controllers/base.py",
           "if not (self.temperature > 0 and math.isfinite(self.temperature)):",
           "if not self.temperature > 0:",
           "SamplerConfig accepts temperature = inf (uniform weights, the update ignores the "
           "costs) although it must be a finite number > 0 (a dropped finiteness check)"),
    Mutant("b9_costmap_empty_grid", "uge_mpc_ros/costmap.py",
           "if occupied.ndim != 2 or occupied.size == 0:",
           "if occupied.ndim != 2:",
           "Costmap accepts an empty (0 x N) grid instead of the ValueError its message promises "
           "('non-empty 2D array'; a dropped check)"),
    Mutant("b9_costmap_outside_cost_negative", "uge_mpc_ros/costmap.py",
           "if not 0.0 <= outside_cost <= 1.0:",
           "if not outside_cost <= 1.0:",
           "Costmap accepts a negative outside_cost (a reward for leaving the grid) instead of "
           "refusing it: 'must be in [0, 1]' (a dropped lower bound)"),
    Mutant("b9_costmap_from_world_inflation_dropped", "uge_mpc_ros/costmap.py",
           "return cls.from_shapes(world.bounds, world.circles, world.polygons, vehicle, resolution, inflation)",
           "return cls.from_shapes(world.bounds, world.circles, world.polygons, vehicle, resolution)",
           "Costmap.from_world ignores its inflation argument: every world map has the default "
           "inflation (a setting not passed on)"),
    Mutant("b9_costmap_extent_swapped", "uge_mpc_ros/costmap.py",
           "return x0, x0 + self.width * self.resolution, y0, y0 + self.height * self.resolution",
           "return x0, x0 + self.height * self.resolution, y0, y0 + self.width * self.resolution",
           "Costmap.extent swaps width and height: a non-square map is drawn stretched (rows are y, "
           "columns are x; a swapped pair)"),
    Mutant("b9_world_gen_draw_zero_based", "uge_mpc_ros/world_gen.py",
           "return Generated(world, seed, k, tuple(found), tuple(d.circle_kinds), tuple(d.polygon_kinds), p)",
           "return Generated(world, seed, k - 1, tuple(found), tuple(d.circle_kinds), tuple(d.polygon_kinds), p)",
           "Generated.draw is 0-based although its comment says 1-based ('how many draws this seed "
           "needed'): the file header says 'kept at draw 0' (an off-by-one)"),
    Mutant("b9_world_gen_one_draw_short", "uge_mpc_ros/world_gen.py",
           "for k in range(1, p.max_draws + 1):",
           "for k in range(1, p.max_draws):",
           "generate_one makes max_draws - 1 draws: with --max-draws 1 it never draws and always "
           "fails (an off-by-one in a range)"),
    Mutant("b9_world_gen_empty_out_refused", "uge_mpc_ros/world_gen.py",
           "if out.is_dir() and any(out.iterdir()) and not force:",
           "if out.is_dir() and not force:",
           "write_worlds refuses an existing empty folder without --force (its docstring: only a "
           "non-empty out is refused; a dropped condition)"),
    Mutant("b9_uge_zero_separation_gain", "uge_mpc_ros/controllers/uge.py",
           "all(math.isfinite(g) and 0 < g <= 100 for g in gain)",
           "all(math.isfinite(g) and 0 <= g <= 100 for g in gain)",
           "UgeConfig accepts a separation_gain of 0 (no perturbation: the separation cannot move a "
           "particle) although the message says (0, 100] (a boundary comparison)"),
    Mutant("b9_path_thin_infinite_spacing", "uge_mpc_ros/path_metrics.py",
           "if not (min_spacing >= 0 and math.isfinite(min_spacing)):",
           "if not min_spacing >= 0:",
           "thin() takes min_spacing = inf and returns the first and last points only (no loops "
           "ever) instead of refusing it: 'a finite number >= 0' (a dropped check)"),
    Mutant("b9_stats_mcnemar_negative_b", "uge_mpc_ros/stats.py",
           "if only_a < 0 or only_b < 0:",
           "if only_a < 0:",
           "mcnemar() accepts a negative second discordant count (math.comb then gives a "
           "meaningless p) instead of the ValueError (one of two checks dropped)"),
    Mutant("b9_bench_empty_override_key", "uge_mpc_ros/bench/settings.py",
           "if not sep or not key.strip():",
           "if not sep:",
           "parse_overrides accepts '--set =1' (an empty key) instead of 'expected KEY=VALUE' "
           "(a dropped check)"),
    Mutant("b9_sim_wrapped_controller_no_rule", "uge_mpc_ros/sim/closed_loop.py",
           "    controller.stopping_rule = navigator.stage.planner_rule()  # as for the navigator's own controller\n",
           "",
           "a Controller handed to simulate() gets no stopping rule: its lambda_monitor term adds "
           "nothing although the navigator's own controller has it (a dropped line)"),
    Mutant("b9_sim_plant_vehicle_allow_reverse", "uge_mpc_ros/sim/closed_loop.py",
           "if vehicle.speed_low < 0.0:",
           "if vehicle.allow_reverse:",
           "plant_vehicle keeps allow_reverse with v_min 0 as it is: that truck's simulated ESC "
           "cannot reverse a recovery (the docstring: it 'counts as forward-only here')"),
    # == navigator path (12) ====================================================================
    Mutant("b9_nav_retune_keeps_old_rule", "uge_mpc_ros/navigator.py",
           "        self.controller.stopping_rule = self.stage.planner_rule()  # a new controller, or a new monitor\n",
           "",
           "after a retune the controller keeps its old stopping rule (a rebuilt controller has "
           "none: lambda_monitor silently off; a new safety_time is not seen; a dropped line)"),
    Mutant("b9_nav_stage_kept_on_navigator_retune", "uge_mpc_ros/navigator.py",
           "if (new.vehicle, new.navigator) != (old.vehicle, old.navigator):",
           "if new.vehicle != old.vehicle:",
           "a change of safety_time, control_rate or recovery_reverse does not rebuild the command "
           "stage: the monitor keeps its old reaction time (one of two settings compared)"),
    Mutant("b9_nav_odom_history_below_stale", "uge_mpc_ros/navigator.py",
           "if not (self.stale_timeout <= self.odom_history <= 60.0):",
           "if not (self.odom_history <= 60.0):",
           "NavigatorConfig accepts odom_history < stale_timeout (scans still fresh have no pose "
           "left) although its message says '[stale_timeout, 60]' (a dropped lower bound)"),
    Mutant("b9_nav_track_gap_from_history", "uge_mpc_ros/navigator.py",
           "gap_s=self.navigator.stale_timeout",
           "gap_s=self.navigator.odom_history",
           "the odometry tracker's gap limit is odom_history (2 s) instead of stale_timeout "
           "(0.5 s): a 1 s dropout keeps the old track and map (the wrong one of two settings)"),
    Mutant("b9_stage_refuses_unlimited_request", "uge_mpc_ros/command_stage.py",
           "command = self.actuator.feasible_step(self.previous, np.asarray(requested, float), self.period)",
           "command = np.asarray(requested, float)",
           "refuses() tests the raw request, not the rate-limited step shape() would publish: the "
           "hold diagnosis blames the monitor for a command it would pass (a dropped step)"),
    Mutant("b9_stage_rule_forward_vehicle", "uge_mpc_ros/command_stage.py",
           "self.rule = StoppingRule(self.motion_vehicle, self.safety_time,",
           "self.rule = StoppingRule(self.vehicle, self.safety_time,",
           "the monitor's rule rolls out on the forward-only vehicle: a recovery's reverse command "
           "is clipped to 0 in its stopping path, so backing into a wall is never braked (the wrong "
           "one of two vehicles)"),
    Mutant("b9_stage_reset_keeps_rolling", "uge_mpc_ros/command_stage.py",
           "self.previous, self.rolling = np.zeros(2), 0.0",
           "self.previous = np.zeros(2)",
           "reset() to rest keeps the old rolling speed: after the watchdog's zeros the monitor "
           "still checks the speed the truck had before (one of two fields reset)"),
    Mutant("b9_stage_emergency_accel_reported", "uge_mpc_ros/command_stage.py",
           "return self.vehicle.emergency_decel",
           "return self.vehicle.max_decel",
           "an emergency stop reports max_decel as the acceleration limit in force (AckermannDrive."
           "acceleration) instead of emergency_decel: the ESC brakes too softly (the wrong setting)"),
    Mutant("b9_stage_planner_rule_monitor_off", "uge_mpc_ros/command_stage.py",
           "return self.rule if self.safety_time > 0 else None",
           "return self.rule",
           "with the monitor off (safety_time 0) the planner still gets a rule: lambda_monitor costs "
           "a 0 s reaction stop (cost.py: 'nothing without safety_time'; a dropped condition)"),
    Mutant("b9_gate_configure_track_dropped", "uge_mpc_ros/input_gate.py",
           "        self.odom.configure(config.track)\n",
           "",
           "a retune's new gap and jump limits do not reach the odometry tracker (the gate keeps "
           "its config, the tracker the old one; a dropped line)"),
    Mutant("b9_gate_infinite_angle_increment", "uge_mpc_ros/input_gate.py",
           "if not (math.isfinite(scan.angle_increment) and scan.angle_increment > 0):",
           "if not scan.angle_increment > 0:",
           "a scan with angle_increment = inf passes the header check (its message: must be > 0 "
           "and finite, every beam angle after the first is inf/NaN; a dropped check)"),
    Mutant("b9_params_star_crosses_slash", "uge_mpc_ros/params_file.py",
           "re.escape(p).replace(r\"\\*\", \"[^/]+\")",
           "re.escape(p).replace(r\"\\*\", \".+\")",
           "a '*' in a params file's node key matches across '/' (several tokens): '/ns/*' applies "
           "to '/ns/a/uge_mpc_node' (the docstring: '*' one token)"),
]
