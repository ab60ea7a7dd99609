"""Fifteenth blind mutation list: the numerical core and the navigator path (issue 15, "Done when").

Written by a helper (session 19, blind15) who had not opened, grepped or listed anything under
test/ (nor test/README.md, nor docs/results/mutation*.json, nor tools/oracle_mutants.py, nor
tools/test_*.py) when this file was committed: the commit time of this file is the evidence. No
test was run. Only production code was read, favouring what the fourteenth round did not read:
under uge_mpc_ros/ (outside ros/) world_gen, world_check, lidar, trajopt, path_metrics, plant,
dynamics, kernels (threads, AdaptiveChoice, the footprint, rollout, covariance, pairwise, speed
bounds, projection and pipeline kernels, grid_dijkstra, mark_rays), heap, cost_to_go,
controllers/shaped_noise, controllers/noise_ahead, sim/closed_loop, bench/settings, bench/paired,
bench/runner, bench/to, a few lines of motion_model (where jacobian_terms is used) and stats
(paired_counts); on the navigator path command_stage, recovery, progress, goal, odometry, the
second half of input_gate, and navigator.py lines 440-600 (the cycle's end, _approach_cap, the
hold clock, _escape_rank, _check_progress, _no_solution, _predict); tools/mutants_blind.py (the
Mutant type), the head of tools/mutation_blind.py (the LISTS map), the docstring and first
entries of tools/mutants_blind14.py, and the old texts of every earlier list (tools/mutants_blind.py,
mutants_blind2.py, mutants_blind3.py, mutants_blind4a.py, mutants_blind4b.py, mutants_blind5a.py,
mutants_blind5b.py, mutants_blind6.py ... mutants_blind14.py), collected by a script that imports
each list: no line they mutate is mutated again. Nothing under uge_mpc_ros/ros/ is mutated. Each
entry is (id, file, exact old text, new text, rationale); the old text occurs exactly once in its
file (tools/mutation_blind.py refuses the mutant otherwise). 18 in the numerical core (world
generation and the feasibility search, the simulated LiDAR, trajectory optimisation, path
metrics, the plant, the bicycle Jacobian, the kernels' adaptive thread choice, shaped noise,
the closed loop's delay bound, bench settings / paired table / Table I summary), 12 in the navigator path (command stage, recovery's escape selection, the navigator's
escape rank and hold clock, odometry's arc distance and path, the input gate's deskew).

    .venv/bin/python tools/mutation_blind.py --list blind15 --check
    .venv/bin/python tools/mutation_blind.py --list blind15 --baseline
    .venv/bin/python tools/mutation_blind.py --list blind15 --jobs 1 --no-dds

Left out as equivalent (or unobservable, or uninformative) while writing: kernels.grid_dijkstra's
bucket width from the dearest move instead of the cheapest (an improvement found inside the
current bucket is pushed to that bucket and expanded again: the search stays exact, only slower)
and its stale-entry skip dropped (a stale entry re-expands a cell at its final distance: nothing
improves); grid_dijkstra's seeding ``d < out[cell]`` as ``<=`` (a duplicate seed, same values);
kernels._footprint_one without ``or k == 0`` (costs are >= 0 and best starts at 0); world_gen's
first-trap heading with atan2's arguments swapped (the mpc family's start -> goal is the diagonal,
dx == dy); path_metrics.loop_count's ``later = j >= i + 2`` as ``i + 1`` (adjacent segments meet at
t = 1, excluded by t < 1; a collinear fold has denom 0) and its ``keep = ... > 0`` as ``>= 0`` (a
zero-length segment has denom 0 with everything, and the segments beside it still meet at t = 1);
PoseHistory.append's compaction keeping ``capacity`` samples instead of ``capacity - 1`` (the
``lo`` bump after the append leaves the same samples); goal.sweep without the track comparison (a
new track's history holds only its own poses, so path_since of an older stamp returns them all);
Navigator._predict without ``not command[0]`` (a step at v = 0 returns the pose) and without the
stale_timeout clamp (older odometry is stale before it is predicted from); recovery.reversing_vehicle's
``min(vehicle.v_min, -speed)`` as ``-speed`` (v_min >= 0 on that branch); escape_commands without
``straight[0] >= 0.0`` (_escape returns stuck before it asks); BicycleModel's lower bound v_min
instead of speed_low (equal for every valid VehicleConfig); NoiseAhead.schedule's ``i < here`` as
``<=`` (the same stream, one chunk drawn on the calling thread); the plant's final clip of the actual
values dropped (they lie between the clipped target and the previous clipped actual); world_check's
heuristic ``+ goal_radius`` instead of ``-`` (a constant shift: the same A* order; only the length
prune moves, by 2 r); VehicleConfig.braking_distance with emergency_decel as the default (no
production caller: uninformative); the first-trap ``if i == 0`` and _draw_to's ``i < len(goals)``
as ``<=`` (the second raises IndexError on every to_cluttered draw: killed by any test, it proves
nothing); lidar's circle ``k`` with ``+ r**2`` and the segment test without ``t >= 0`` (every beam
wrong: killed by any scan test, uninformative); AdaptiveChoice's ``rate[1] <= rate[0]`` (already
mutated by an earlier list); CommandStage._monitor_brakes' ``moving[0] != 0.0`` guard (the line is
an earlier list's); NoiseAhead._next_chunk cancelling the oldest (timing-dependent: not reproducible). Dropped after
the line-overlap check against the earlier lists (their lines were already mutated): cost_to_go's
clearance without the circle radius and its cache key without the clearance, the closed loop's
late part of a step under the new command, and the command stage's stop with straight wheels.
"""

from __future__ import annotations

from mutants_blind import Mutant

MUTANTS: list[Mutant] = [
    # == numerical core (18) ====================================================================
    Mutant("b15_worldgen_start_clear_uses_goal_clear", "uge_mpc_ros/world_gen.py",
           "if geom.distance(shapely.Point(p.start[:2])) < p.start_clear:",
           "if geom.distance(shapely.Point(p.start[:2])) < p.goal_clear:",
           "Draw.fits keeps obstacles only goal_clear (2.0 / 1.0 m) from the start instead of start_clear "
           "(2.5 / 2.0 m), a copy-paste of the next line: generated worlds crowd the start, other draws are kept"),
    Mutant("b15_worldgen_first_seed_skipped", "uge_mpc_ros/world_gen.py",
           "return [generate_one(p, seed + k) for k in range(count)]",
           "return [generate_one(p, seed + k) for k in range(1, count + 1)]",
           "generate counts worlds from 1 (off by one): world k of --seed S uses seed S + k + 1, the first "
           "world is not the one `--seed S --count 1` (or Generated.command) regenerates"),
    Mutant("b15_worldcheck_path_not_reversed", "uge_mpc_ros/world_check.py",
           "states = np.concatenate(pieces[::-1], axis=0)",
           "states = np.concatenate(pieces, axis=0)",
           "_result walks the parents from the goal and forgets to reverse the pieces: FeasiblePath.states runs "
           "goal -> start in scrambled primitive order (length and clearance unchanged)"),
    Mutant("b15_worldcheck_field_blocks_half_cell_more", "uge_mpc_ros/world_check.py",
           "need = max(inner + margin - res * math.sqrt(0.5), 0.0)",
           "need = max(inner + margin + res * math.sqrt(0.5), 0.0)",
           "the distance field's blocking clearance adds half a cell diagonal instead of subtracting it (sign): "
           "the heuristic is no longer a lower bound, cells near walls read unreachable, paths lengthen or vanish"),
    Mutant("b15_lidar_noise_on_misses", "uge_mpc_ros/lidar.py",
           "ranges = np.where(np.isfinite(ranges), noisy, ranges)",
           "ranges = noisy",
           "with noise_std > 0 the clipped noisy ranges replace misses too: an inf (no return) becomes a hit at "
           "range_max, so open space is mapped as a wall at 10 m"),
    Mutant("b15_lidar_dropout_inverted", "uge_mpc_ros/lidar.py",
           "ranges[rng.random(ranges.shape) < config.dropout_prob] = np.inf",
           "ranges[rng.random(ranges.shape) > config.dropout_prob] = np.inf",
           "dropout comparison reversed: dropout_prob 0.1 drops 90 % of the beams (and 1.0 none)"),
    Mutant("b15_trajopt_success_with_collision", "uge_mpc_ros/trajopt.py",
           "if plan.reached and not plan.collided:",
           "if plan.reached:",
           "optimise_to_goal stops at the first nominal that reaches the goal even through an obstacle: Table I "
           "counts colliding straight warm starts as first-iteration successes"),
    Mutant("b15_plant_rate_limit_clamps_change", "uge_mpc_ros/plant.py",
           "dv = min(max(v + dv, float(low)), float(high)) - v",
           "dv = min(max(dv, float(low)), float(high))",
           "the plant clamps the speed change to speed_bounds' reachable speeds (absolute values) instead of the "
           "new speed: at 2 m/s a lagged change of -0.5 becomes +1.8, the truck leaps ahead"),
    Mutant("b15_dynamics_jacobian_heading_after_step", "uge_mpc_ros/dynamics.py",
           "vdt = controls[..., 0] * self.dt\n        heading = states[:, :-1, 2]",
           "vdt = controls[..., 0] * self.dt\n        heading = states[:, 1:, 2]",
           "jacobian_terms evaluates the heading after each step instead of before (off by one): A_t no longer "
           "linearises the Euler step x_{t+1} = x_t + v cos(theta_t) dt when steering"),
    Mutant("b15_kernels_retry_one_call_late", "uge_mpc_ros/kernels.py",
           "if entry.calls >= entry.next_retry:",
           "if entry.calls > entry.next_retry:",
           "AdaptiveChoice re-tries the other variant one call after it is due (off by one): the re-try cadence "
           "is explore + 1 calls, and a back-off interval one longer"),
    Mutant("b15_worldgen_bounds_intersects", "uge_mpc_ros/world_gen.py",
           "if not shapely.box(xmin, ymin, xmax, ymax).contains(geom):",
           "if not shapely.box(xmin, ymin, xmax, ymax).intersects(geom):",
           "Draw.fits tests the frame with intersects instead of contains: an obstacle may stick out of the "
           "world's bounds (and other draws are kept for every seed)"),
    Mutant("b15_worldcheck_primitive_dy_sign", "uge_mpc_ros/world_check.py",
           "dy = np.where(kappa == 0, 0.0, (1 - np.cos(ks)) / safe)",
           "dy = np.where(kappa == 0, 0.0, (np.cos(ks) - 1) / safe)",
           "the arc primitives' lateral offset has the wrong sign: a left turn's heading rises while the car "
           "moves right, so the found paths are not drivable by the car whose footprint they check"),
    Mutant("b15_shaped_lowpass_coefficient_swapped", "uge_mpc_ros/controllers/shaped_noise.py",
           "return math.exp(-dt / tau)",
           "return math.exp(-tau / dt)",
           "the AR(1) coefficient with dt and tau swapped: tau 0.5 s at dt 0.05 s gives a = e^-10 (white noise) "
           "instead of 0.905; tau < dt gives strong correlation"),
    Mutant("b15_path_metrics_three_segment_loop", "uge_mpc_ros/path_metrics.py",
           "for start in range(0, max(n - 2, 0), _CHUNK):",
           "for start in range(0, max(n - 3, 0), _CHUNK):",
           "loop_count's chunk loop stops one row early (off by one): with exactly 3 segments (or n - 2 just past "
           "a multiple of the chunk) the last row of pairs is never tested, a Z-shaped self-crossing counts 0"),
    Mutant("b15_sim_delays_equal_period_accepted", "uge_mpc_ros/sim/closed_loop.py",
           "sum(delays) < self.control_period):",
           "sum(delays) <= self.control_period):",
           "SimConfig accepts cycle_delay + command_delay equal to the control period (boundary): the command "
           "then reaches the plant only at the next tick, a whole period late, and the loop never applies it on time"),
    Mutant("b15_bench_settings_method_key_inverted", "uge_mpc_ros/bench/settings.py",
           "if target != method:",
           "if target == method:",
           "a METHOD.KEY override (uge.selection) is skipped for that method and applied to every other one "
           "(inverted test): the named method never gets it, the others may refuse it"),
    Mutant("b15_bench_paired_counts_swapped", "uge_mpc_ros/bench/paired.py",
           "a, b, n = paired_counts(runs[reference][g], runs[other][g])",
           "a, b, n = paired_counts(runs[other][g], runs[reference][g])",
           "paired_table's arguments swapped: the 'only <reference>' and 'only the other' columns trade places "
           "(the McNemar p, symmetric, and the shared count do not change)"),
    Mutant("b15_bench_to_iters_over_failures", "uge_mpc_ros/bench/to.py",
           "\"iters\": float(np.mean([r[\"iterations\"] for r in ok])) if ok else None,",
           "\"iters\": float(np.mean([r[\"iterations\"] for r in rows])) if ok else None,",
           "Table I's mean iterations to success averages every trial, failures (max_iters) included"),
    # == navigator path (12) ====================================================================
    Mutant("b15_stage_rolling_sign_of_command", "uge_mpc_ros/command_stage.py",
           "return math.copysign(slowest, self.rolling)",
           "return math.copysign(slowest, speed)",
           "rolling_speed gives the slowest speed the command's sign instead of the truck's: a reversing truck "
           "braked to 0 is taken to roll forwards, the monitor checks the wrong way"),
    Mutant("b15_stage_reset_same_command_recomputes_rolling", "uge_mpc_ros/command_stage.py",
           "elif not np.array_equal(command, self.previous):",
           "else:",
           "CommandStage.reset recomputes the rolling speed for the same command again: each repeated watchdog "
           "zero lowers the speed the truck may still have by another max_decel period"),
    Mutant("b15_stage_stopping_path_straight", "uge_mpc_ros/command_stage.py",
           "controls = np.stack([speeds, np.repeat(commands[:, 1:], speeds.shape[1], axis=1)], axis=-1)",
           "controls = np.stack([speeds, np.zeros_like(speeds)], axis=-1)",
           "the stopping rule rolls the stop out straight instead of with the steering held: the monitor (and the "
           "planner's monitor term) misjudge every command on a curve"),
    Mutant("b15_recovery_continue_one_cycle_long", "uge_mpc_ros/recovery.py",
           "if now_ns < self._reverse_until_ns:",
           "if now_ns <= self._reverse_until_ns:",
           "an escape still reverses in the cycle stamped exactly at its end (boundary): reverse_s 1.0 at 10 Hz "
           "reverses 11 cycles, not 10"),
    Mutant("b15_recovery_way_back_end_is_start", "uge_mpc_ros/recovery.py",
           "return leaves_contact(costmap.collides(states)), states[-1]",
           "return leaves_contact(costmap.collides(states)), states[0]",
           "_way_back returns the start pose as the end of the way back: every way ranks alike, recovery_steer "
           "always backs straight"),
    Mutant("b15_recovery_ahead_axes_swapped", "uge_mpc_ros/recovery.py",
           "np.stack([np.cos(poses[:, 2]), np.sin(poses[:, 2]), np.zeros(len(poses))], axis=1)",
           "np.stack([np.sin(poses[:, 2]), np.cos(poses[:, 2]), np.zeros(len(poses))], axis=1)",
           "ahead() moves poses along (sin, cos) instead of (cos, sin): the rank's look-ahead point is mirrored "
           "about the diagonal, the escape picks the wrong lock"),
    Mutant("b15_recovery_nan_rank_best", "uge_mpc_ros/recovery.py",
           "scores = np.where(np.isnan(scores), np.inf, scores)",
           "scores = np.nan_to_num(scores)",
           "a NaN rank becomes 0 (nan_to_num) instead of inf: a way the measure cannot judge is taken as the best"),
    Mutant("b15_nav_rank_off_by_one", "uge_mpc_ros/navigator.py",
           "costmap, goal))[0, 1:]",
           "costmap, goal))[0, :-1]",
           "_escape_rank drops the last end instead of the truck's own pose: the straight way gets the current "
           "pose's score and each lock its neighbour's"),
    Mutant("b15_nav_hold_only_at_zero", "uge_mpc_ros/navigator.py",
           "if self._still_since_ns is None or abs(float(self.stage.previous[0])) >= _HOLD_SPEED:",
           "if self._still_since_ns is None or abs(float(self.stage.previous[0])) > 0.0:",
           "the hold is only recognised at a published speed of exactly 0: a truck creeping below 0.2 m/s against "
           "a wall never starts a hold escape"),
    Mutant("b15_odom_arc_right_normal", "uge_mpc_ros/odometry.py",
           "n = np.stack([-u[:, 1], u[:, 0]], axis=1)  # left normal of the chord",
           "n = np.stack([u[:, 1], -u[:, 0]], axis=1)  # left normal of the chord",
           "path_distance takes the chord's right normal: each turning arc is mirrored across its chord, a goal "
           "on the swept arc's bulge is missed and one on the other side is hit"),
    Mutant("b15_odom_since_skips_sample", "uge_mpc_ros/odometry.py",
           "return np.vstack([start[None], self.poses[i:]])",
           "return np.vstack([start[None], self.poses[i + 1:]])",
           "PoseHistory.since skips the first sample after the interpolated start (off by one): the goal sweep "
           "cuts that corner of the driven path"),
    Mutant("b15_gate_deskew_ignores_turn", "uge_mpc_ros/input_gate.py",
           "max(math.ceil(moved / DESKEW_STEP_M), math.ceil(turned / DESKEW_STEP_RAD), 1)",
           "max(math.ceil(moved / DESKEW_STEP_M), 1)",
           "the deskew's segment count ignores the turn over the sweep: a slow but fast-turning truck fuses the "
           "whole scan from one pose (0.46 rad at 4.6 rad/s, metres at range)"),
]
