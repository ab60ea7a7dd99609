"""Sixteenth blind mutation list: the numerical core and the navigator path (issue 15, "Done when").

Written by a helper (session 20, blind16) who had not opened, grepped or listed anything under
test/ (nor test/README.md, nor docs/results/mutation*.json, nor tools/oracle_mutants.py, nor
tools/test_*.py) when this file was committed: the commit time of this file is the evidence. No
test was run. Only production code was read: under uge_mpc_ros/ (outside ros/) the navigator
path (navigator.py, command_stage, goal, progress, recovery, input_gate, odometry, scan_fusion,
frames) and of the core cost_to_go, local_map, costmap, controllers/base, controllers/mppi,
controllers/log_mppi, controllers/mog_mppi, controllers/svmpc, controllers/uge, gaussian, stats,
heap, the index of kernels (the function heads and the lines earlier lists mutated), and a few
lines of dynamics (speed_low), actuator (feasible_step's signature) and cost (geodesic_clearance);
tools/mutants_blind.py (the Mutant type), the head of tools/mutation_blind.py (the LISTS map),
the docstring and first entries of tools/mutants_blind15.py, and the old texts of every earlier
list (tools/mutants_blind.py, mutants_blind2.py, mutants_blind3.py, mutants_blind4a.py,
mutants_blind4b.py, mutants_blind5a.py, mutants_blind5b.py, mutants_blind6.py ...
mutants_blind15.py), collected by a script that imports each list and marks the lines their old
texts occupy in the current files: no line they mutate is mutated again (the script checked each
entry below against those marks). Nothing under uge_mpc_ros/ros/ is mutated. Each entry is (id,
file, exact old text, new text, rationale); the old text occurs exactly once in its file
(tools/mutation_blind.py refuses the mutant otherwise). 16 in the numerical core (the geodesic
cost-to-go's walls, seeds, corner rule and fallback, the local map's resampling on a retune,
SV-MPC's weights and kernel differences, MoG-MPPI's init choice, UGE's selection and budget, the
numpy Bhattacharyya form, log-MPPI's authors' parameters, paired counts, the heap's environment
check), 14 in the navigator path (command stage, recovery, goal, progress, input gate, odometry,
frames, the navigator's track restart and in-plan speed cap). This round aims at the later cycles
and the non-default options: a goal after arrival, progress after a stall with
switch_to_geodesic, a local map retune while driving, the second recovery, recovery_steer's
choice, recovery_reverse on a forward-only truck, inconsistent jump messages, right turns, TF
chains, a jump after arrival, goal_approach_in_plan.

    .venv/bin/python tools/mutation_blind.py --list blind16 --check
    .venv/bin/python tools/mutation_blind.py --list blind16 --baseline
    .venv/bin/python tools/mutation_blind.py --list blind16 --jobs 1 --no-dds

Left out as equivalent (or unobservable) while writing: base.log_mean_exp with sum instead of
mean (a constant log S shift for every MoG component, each has the same sample count: the same
argmax); Controller.reset without ``self._noise_ahead = None`` on a reseed (white_noise already
drops a draw ahead whose generator is not the current one); UGE.separate's ``next_draw`` for the
last iteration (read-ahead only: the same numbers in the same order); input_gate._sweep_poses
taking times[0] / times[-1] instead of min / max (moved and turned are symmetric in first and
last: reversed time gives the same segment count); _beam_pose without ``k = min(k, len(t) - 2)``
(searchsorted of t[-1] - span never returns len(t) there); _beam_pose's ``0 < ahead`` as ``<=``
(_arc_ahead of 0 s is the newest pose, which pose_at returns); CommandStage.rolling_speed's
``speed * self.rolling >= 0.0`` as ``>`` and ``abs(speed) >= slowest`` as ``>`` (they differ only
where both branches return the same value); recovery._escape's ``scores[best] < scores[0]`` as
``<=`` (argmin returns the first of equal minima, so best == 0 then); leaves_contact's
``if hits[-1]`` gated on end_free (the prefix test after it fails for such hits too);
leaves_contact's ``and bool(hits[0])`` (inside ``hits.all()`` it is always true);
RollingCostmap._recentre's ``abs(dc) < n and abs(dr) < n`` as ``or`` (a shift beyond the window
gives empty slices: nothing is copied either way); recovery.reverse_command's ``-min(speed,
v_max)`` as ``-speed`` for a forward-only truck (the stage and the escape's rollouts clip to
reversing_vehicle's range, which keeps the min); cost_to_go's knight-move _via (covered by the
scipy reference built from the same table: uninformative); the navigator's set_speed_cap(cap)
whatever goal_approach_in_plan (off, the default, the published command is capped anyway: hardly
observable; b16_nav_plan_speed_cap_inverted also drops the cap when the option is on);
local_map._recentre's copy-paste of dr for dc in the column slices (a shape error on every
sideways scroll: killed by any map test, uninformative); UgeConfig's ``used`` with n instead of
n - 1 (BudgetError at the default config: killed by everything); MogMppiConfig.per_component
without the - 1 (BudgetError at the default: the same); the navigator's progress geodesic switch
without ``goal_distance != "geodesic"`` (a cost already geodesic is replaced by itself);
ScanFusion.reset without clearing _had_near (a clock jump also clears the map, and a blind scan
needs mapped obstacles). Dropped after the check against the earlier lists' old texts, including
those whose lines were rewritten since (the same line, another form): the emergency braking at
max_decel (blind stage_emergency_decel), the stopping path's unsigned braking (b3's line), a
model_dt-only retune keeping the stage (b9's line), a new goal keeping the recovery attempts
(b2_nav_goal_recovery_kept) and a map retune without adopt (b2's line), and the progress reset
on any non-driving status (b2_nav_pursuing_no_solution covers it).
"""

from __future__ import annotations

from mutants_blind import Mutant

MUTANTS: list[Mutant] = [
    # == numerical core (16) ====================================================================
    Mutant("b16_ctg_goal_near_wall_blocked", "uge_mpc_ros/cost_to_go.py",
           "return walls | (close & ~near_goal)",
           "return walls | close",
           "with cost.geodesic_clearance > 0 the cells near the goal are no longer exempt from the clearance "
           "walls: a goal within radius + clearance of a wall reads as goal_in_obstacle and the field falls "
           "back to the straight line"),
    Mutant("b16_ctg_outside_goal_seeds_one_row", "uge_mpc_ros/cost_to_go.py",
           "border[[0, -1], :] = True",
           "border[0, :] = True",
           "a goal outside the window seeds the bottom row and the side columns only, not the top row: for a "
           "goal ahead beyond the top edge the field routes to the corners instead of straight on"),
    Mutant("b16_ctg_fallback_not_recorded", "uge_mpc_ros/cost_to_go.py",
           "self.fallback = self.status\n            return np.hypot",
           "return np.hypot",
           "a field that is euclidean (goal inside an obstacle, no free border) no longer records why: "
           "GoalField.message() is empty and the navigator reports no geodesic fallback fault"),
    Mutant("b16_localmap_adopt_rows_from_x", "uge_mpc_ros/local_map.py",
           "rows = np.floor((self.origin_cell[1] * res + centres) / other.config.resolution).astype(np.int64)",
           "rows = np.floor((self.origin_cell[0] * res + centres) / other.config.resolution).astype(np.int64)",
           "resampling the evidence on a live local_map resolution/size change computes the rows from the x "
           "origin (copy-paste of the cols line): off the diagonal x == y the obstacles seen move in y"),
    Mutant("b16_svmpc_weights_over_particles", "uge_mpc_ros/controllers/svmpc.py",
           "weights = softmax_weights(costs, cfg.temperature, axis=1)",
           "weights = softmax_weights(costs, cfg.temperature, axis=0)",
           "the likelihood weights are normalised across particles per sample index instead of over each "
           "particle's own samples: with one particle every weight is 1 and the step is S times the mean shift "
           "(no longer the MPPI update)"),
    Mutant("b16_svmpc_kernel_diff_reversed", "uge_mpc_ros/controllers/svmpc.py",
           "diff = z[:, None, :] - z[None, :, :]  # diff[i, k] = z_i - z_k",
           "diff = z[None, :, :] - z[:, None, :]  # diff[i, k] = z_i - z_k",
           "the kernel differences are z_k - z_i: the SVGD repulsion term attracts, the particles collapse onto "
           "each other instead of spreading (the distances, hence K and the bandwidth, are unchanged)"),
    Mutant("b16_uge_keeps_most_overlapping", "uge_mpc_ros/controllers/uge.py",
           "return np.argmax(overlap_score(log_bc, mask), axis=-1)",
           "return np.argmin(overlap_score(log_bc, mask), axis=-1)",
           "the separation keeps the candidate that overlaps most with the other particles (overlap_score is "
           "larger = less overlap): the particles huddle instead of separating"),
    Mutant("b16_uge_candidates_count_nominal", "uge_mpc_ros/controllers/uge.py",
           "per = self.separation_iterations * (self.num_particles - 1)",
           "per = self.separation_iterations * self.num_particles",
           "the budget fit divides by K x N instead of K x (N - 1) (the nominal draws no candidates): at the "
           "defaults M = 7 instead of 9, 80 rollouts of the 512 left unspent"),
    Mutant("b16_uge_euclidean_keeps_nearest", "uge_mpc_ros/controllers/uge.py",
           "return np.argmax(euclidean_score(c_means, means, mask), axis=-1)",
           "return np.argmin(euclidean_score(c_means, means, mask), axis=-1)",
           "selection=euclidean (the equal-budget ablation) keeps the candidate nearest the other particles' "
           "means instead of the farthest"),
    Mutant("b16_gauss_quad_cross_terms_once", "uge_mpc_ros/gaussian.py",
           "+ 2.0 * (c_xy * dx * dy + c_xt * dx * dth + c_yt * dy * dth)",
           "+ (c_xy * dx * dy + c_xt * dx * dth + c_yt * dy * dth)",
           "the numpy log BC's quadratic form counts the off-diagonal cofactors once instead of twice: wrong "
           "for any correlated covariance (the dense textbook check and the compiled kernel disagree with it)"),
    Mutant("b16_logmppi_authors_variance_squared", "uge_mpc_ros/controllers/log_mppi.py",
           "v = float(np.mean(noise_std))",
           "v = float(np.mean(np.square(noise_std)))",
           "the authors' parameters use the variance where their code uses the std as a variance (a 'fix' of "
           "the quoted quirk): (mu, sigma) at noise_std (1.0, 10 deg) is no longer (1.341, 1.199)"),
    Mutant("b16_stats_only_b_copy_paste", "uge_mpc_ros/stats.py",
           "only_b = sum(bool(b[key]) and not a[key] for key in shared)",
           "only_b = sum(bool(b[key]) and not b[key] for key in shared)",
           "paired_counts' second discordant count tests b against itself (copy-paste): only_b is always 0, "
           "McNemar sees one-sided discordance"),
    Mutant("b16_heap_env_both_needed", "uge_mpc_ros/heap.py",
           "if \"MALLOC_MMAP_THRESHOLD_\" in os.environ or \"MALLOC_TRIM_THRESHOLD_\" in os.environ:",
           "if \"MALLOC_MMAP_THRESHOLD_\" in os.environ and \"MALLOC_TRIM_THRESHOLD_\" in os.environ:",
           "the environment's own malloc settings are kept only when both are set: one of them set alone is "
           "overridden by mallopt (keep_freed_memory returns True)"),
    Mutant("b16_ctg_seed_rows_clipped_one_short", "uge_mpc_ros/cost_to_go.py",
           "np.arange(max(col - 1, 0), min(col + 2, width)), indexing=\"ij\")",
           "np.arange(max(col - 1, 0), min(col + 1, width)), indexing=\"ij\")",
           "the goal's seed neighbourhood loses the column right of the goal cell (off by one): cells east of "
           "the goal read a path around instead of their straight line, the field is asymmetric at the goal"),
    Mutant("b16_ctg_diagonal_cuts_corners", "uge_mpc_ros/cost_to_go.py",
           "return (dr, 0), (0, dc)",
           "return (dr, dc), (dr, dc)",
           "a diagonal move of the geodesic search checks only its target cell, not the two cells beside it: the "
           "field passes between two diagonally touching wall cells, so a sealed pocket reads open"),
    Mutant("b16_mog_init_default_inverted", "uge_mpc_ros/controllers/mog_mppi.py",
           "init = cover_range if self.config.init == \"range\" else spread_around",
           "init = cover_range if self.config.init == \"spread\" else spread_around",
           "the init test is inverted: the default (init: range) draws the components from N(nominal, Sigma_u), "
           "the narrow tube issue 10 measured, and init: spread covers the control range"),
    # == navigator path (14) ====================================================================
    Mutant("b16_goal_new_goal_keeps_reached", "uge_mpc_ros/goal.py",
           "self._anchor = None if goal is None else (goal.copy(), self.yaw)\n        self.reached = False\n",
           "self._anchor = None if goal is None else (goal.copy(), self.yaw)\n",
           "a real goal change no longer clears the reached latch: a goal sent after arrival is reported "
           "reached at once and the truck never drives to it"),
    Mutant("b16_progress_switch_reverts_on_progress", "uge_mpc_ros/progress.py",
           "# progress (or a clock jump back)\n            self.stalled = False",
           "# progress (or a clock jump back)\n            self.stalled = self.stalled_this_goal = False",
           "switch_to_geodesic is left at the first progress after a stall (the module docstring says why it "
           "must hold until the goal changes): the straight-line cost leads the truck back into the trap"),
    Mutant("b16_stage_rolling_is_commanded", "uge_mpc_ros/command_stage.py",
           "accel = self._acceleration_limit(command, emergency)\n        self.rolling = self.rolling_speed(command[0])",
           "accel = self._acceleration_limit(command, emergency)\n        self.rolling = float(command[0])",
           "after emergency braking the stage takes the commanded speed as the truck's speed (the session 11 bug "
           "the docstring names): the monitor checks 1.1 m/s while the truck may still do 2.7 and releases early"),
    Mutant("b16_recovery_rank_argmax", "uge_mpc_ros/recovery.py",
           "best = int(np.argmin(scores))  # ties (and all inf) keep the first: straight back",
           "best = int(np.argmax(scores))  # ties (and all inf) keep the first: straight back",
           "recovery_steer ranks the ways back by the worst goal distance (lower is better); the guard then "
           "refuses it, so a steered escape is never chosen and the truck always backs straight"),
    Mutant("b16_recovery_attempts_not_counted", "uge_mpc_ros/recovery.py",
           "self.attempts += 1\n        self.cause = cause",
           "self.cause = cause",
           "an escape no longer counts as an attempt: recovery_attempts never runs out (no 'stuck' after N "
           "recoveries) and the note reads 'recovery 0/2'"),
    Mutant("b16_recovery_forward_truck_never_reverses", "uge_mpc_ros/recovery.py",
           "if vehicle.speed_low < 0.0:  # allow_reverse with v_min < 0",
           "if vehicle.speed_low <= 0.0:  # allow_reverse with v_min < 0",
           "a forward-only truck (speed_low 0) takes the allow_reverse branch: max(-speed, 0) = 0, so "
           "recovery_reverse never backs up and every escape is 'stuck: reversing is not allowed'"),
    Mutant("b16_gate_instant_scan_held", "uge_mpc_ros/input_gate.py",
           "else self._beam_pose(stamp) if scan.time_increment == 0.0",
           "else self.pose_at(stamp) if scan.time_increment == 0.0",
           "an instantaneous scan stamped after the newest odometry is fused from the held newest pose instead of "
           "the pose moved on at the newest velocity: at 4 m/s and 50 ms later the scan lands 0.2 m behind"),
    Mutant("b16_odom_inconsistent_jump_appends", "uge_mpc_ros/odometry.py",
           "            self._pending = [(stamp_ns, pose)]\n",
           "            self._pending.append((stamp_ns, pose))\n",
           "a jump message inconsistent with the pending ones is appended instead of restarting the count: "
           "three scattered outliers confirm a jump (the map is cleared for noise)"),
    Mutant("b16_odom_right_turn_arc_side", "uge_mpc_ros/odometry.py",
           "on_arc = ((q - mid) * n).sum(axis=1) * np.sign(b) <= 1e-12",
           "on_arc = ((q - mid) * n).sum(axis=1) <= 1e-12",
           "path_distance's on-arc test forgets the turn's sign: for a right turn the swept arc is judged from "
           "its ends (or the wrong half of the circle), a goal passed mid-arc in a right turn can be missed"),
    Mutant("b16_frames_rzz_copy_paste", "uge_mpc_ros/frames.py",
           "1 - 2 * (x * x + y * y)]",
           "1 - 2 * (x * x + z * z)]",
           "R[2, 2] built like R[1, 1] (copy-paste): a yawed transform reads as tilted (90 deg yaw: tilt 90 deg, "
           "refused) or upside down (180 deg: mirrored)"),
    Mutant("b16_frames_chain_order", "uge_mpc_ros/frames.py",
           "out = edge.transform @ out",
           "out = out @ edge.transform",
           "_to_root composes the edges in the wrong order: a lookup through two or more edges (base -> mount -> "
           "laser) gets the wrong translation whenever an inner edge rotates"),
    Mutant("b16_frames_far_mount_not_refused", "uge_mpc_ros/frames.py",
           "return (None, far, True) if far else (mount, \"\", False)",
           "return (None, far, False) if far else (mount, \"\", False)",
           "a TF mount farther than MAX_MOUNT_OFFSET is reported as 'no transform' instead of 'unusable': its "
           "scans are fused from the lidar_* parameters instead of being refused"),
    Mutant("b16_nav_restart_keeps_reached", "uge_mpc_ros/navigator.py",
           "self.goal_state.restart()\n        self.map.clear()",
           "self.map.clear()",
           "a gap or a confirmed jump no longer voids the reached latch: a truck moved away from the goal after "
           "arriving stays 'reached' and is never driven back"),
    Mutant("b16_nav_plan_speed_cap_inverted", "uge_mpc_ros/navigator.py",
           "self.controller.set_speed_cap(cap if nav.goal_approach_in_plan else None)",
           "self.controller.set_speed_cap(None if nav.goal_approach_in_plan else cap)",
           "the goal_approach_in_plan test is inverted: by default every planned speed is held to the cap, and "
           "with the option on the plan no longer knows it drives slower"),
]

RESERVE: set[str] = set()
