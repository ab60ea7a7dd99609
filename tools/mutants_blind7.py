"""Seventh blind mutation list: the numerical core and the navigator path (issue 15, "Done when").

Written by a helper (session 11, blind7) who had not opened, grepped or listed anything under
test/ (nor test/README.md, nor docs/results/mutation*.json, nor tools/oracle_mutants.py) when
this file was committed: the commit time of this file is the evidence. Only production code
under uge_mpc_ros/ (outside ros/) was read: navigator, command_stage, progress, goal,
input_gate, recovery, scan_fusion, odometry, frames, param_meta, controllers (base, mppi,
__init__, uge, mog_mppi, log_mppi, svmpc, shaped_noise), cost, gaussian, actuator, dynamics,
plant, motion_model, stats, path_metrics, trajopt, costmap, local_map, cost_to_go,
sim/closed_loop and the first part of kernels; and the earlier lists tools/mutants_blind.py,
mutants_blind2.py, mutants_blind3.py, mutants_blind4a.py, mutants_blind4b.py,
mutants_blind5a.py, mutants_blind5b.py and mutants_blind6.py, to avoid repeating them (no line
they mutate is mutated here). Each entry is (id, file, exact old text, new text, rationale); the
old text occurs exactly once in its file (tools/mutation_blind.py refuses the mutant otherwise).
18 in the numerical core, 12 in the navigator path. Nothing is marked equivalent in advance;
candidates judged equivalent (or dead in production) while writing are listed below and were
left out.

    .venv/bin/python tools/mutation_blind.py --list blind7 --check
    .venv/bin/python tools/mutation_blind.py --list blind7 --baseline
    .venv/bin/python tools/mutation_blind.py --list blind7 --jobs 1 --no-dds

Left out as equivalent (or unreachable) while writing: Controller.reset without voiding
``_noise_ahead`` on a reseed (white_noise drops a read-ahead whose generator is not the current
one anyway); loop_count with ``later = j >= i + 1`` (adjacent segments meet only at t = 1, which
the half-open test excludes, or are collinear, denom 0); kernels._footprint_one without ``or k
== 0`` (the padded costs are >= 0 and best starts at 0); trajopt's rollouts_max taken from the
last plan only (every method spends the same rollouts per iteration for a fixed config);
Costmap._padded_circle_cost with ``clearance < 0.0`` (equality is measure-zero on the distance
lattice); Costmap.extent with width and height swapped (the navigator's windows are square;
other callers are plotting); PoseHistory.at without its span test (scans older than
stale_timeout are refused first, and odom_history >= stale_timeout); the local map's own-cell
test without the ``hit`` mask (a no-return beam's end point is the sensor, never within 1.5
cells of its ray's end); overlap_score without the isfinite guard (the mask always leaves N - 1
finite entries); ActuatorPlant.at_rest_with ignoring the steering (its one caller is in ros/);
VehicleConfig.braking_distance ignoring ``decel`` (no production caller); SV-MPC's prior variance
unsquared (the same at the default prior_std_scale 1, and the prior is off by default).
"""

from __future__ import annotations

from mutants_blind import Mutant

MUTANTS: list[Mutant] = [
    # == numerical core (18) ====================================================================
    Mutant("b7_stats_wilson_centre_half_denominator", "uge_mpc_ros/stats.py",
           "centre = (p + z * z / (2 * n)) / (1 + z * z / n)",
           "centre = (p + z * z / (2 * n)) / (1 + z * z / (2 * n))",
           "the Wilson centre divided by 1 + z^2/(2n) instead of 1 + z^2/n (the numerator's factor "
           "copied into the denominator): every interval shifted toward 1"),
    Mutant("b7_stats_mcnemar_larger_count", "uge_mpc_ros/stats.py",
           "k = min(only_a, only_b)",
           "k = max(only_a, only_b)",
           "the exact McNemar tail summed up to the larger discordant count: p is then always 1 "
           "(the tail is >= 1/2), so no difference is ever significant (min/max swapped)"),
    Mutant("b7_spl_mean_counts_every_run", "uge_mpc_ros/path_metrics.py",
           "return (float(np.mean(known)) if known else None), len(known)",
           "return (float(np.mean(known)) if known else None), len(values)",
           "mean_spl reports how many runs were given instead of how many have an SPL (arrivals "
           "without a reference are counted): the wrong one of two lists"),
    Mutant("b7_cost_smooth_scale_unsquared", "uge_mpc_ros/cost.py",
           "change = (np.diff(controls, axis=1, prepend=first) / scale) ** 2",
           "change = np.diff(controls, axis=1, prepend=first) ** 2 / scale",
           "C_u = ||du / scale||^2 computed as du^2 / scale: the control scale enters unsquared "
           "(lambda_u > 0 only; a misplaced parenthesis)"),
    Mutant("b7_cost_braking_from_previous_state", "uge_mpc_ros/cost.py",
           "ahead = inputs.states[:, 1:].copy()",
           "ahead = inputs.states[:, :-1].copy()",
           "the braking clearance moves the footprint from the state before x_t (x_{t-1}) by the "
           "stopping distance of u_{t-1}: one step short (an off-by-one in a slice; lambda_brake > 0)"),
    Mutant("b7_cost_breakdown_counted_mask", "uge_mpc_ros/cost.py",
           "values = np.where(self.latched[row], part.frozen[row], values)",
           "values = np.where(self.counted[row], part.frozen[row], values)",
           "CostResult.breakdown replaces a latched term's values by its frozen value on the counted "
           "states instead of the latched ones: the shares no longer add up to the total of a "
           "colliding row (the wrong one of two masks)"),
    Mutant("b7_base_braking_emergency_decel", "uge_mpc_ros/controllers/base.py",
           "breakdown=breakdown, braking_decel=self.vehicle.max_decel)",
           "breakdown=breakdown, braking_decel=self.vehicle.emergency_decel)",
           "the planner's braking clearance assumes the emergency deceleration (8 m/s^2) instead of "
           "max_decel (4): half the stopping distance the truck really needs (lambda_brake > 0)"),
    Mutant("b7_mppi_draws_the_worst", "uge_mpc_ros/controllers/mppi.py",
           "order = np.argsort(out[\"rolled_costs\"])[:DRAWN]",
           "order = np.argsort(out[\"rolled_costs\"])[-DRAWN:]",
           "MPPI's drawn candidates are the most expensive 32 samples instead of the cheapest (the "
           "wrong end of an argsort; diagnostics and pictures only)"),
    Mutant("b7_uge_hellinger_sum_keeps_most_overlap", "uge_mpc_ros/controllers/uge.py",
           "return np.lexsort((tie_break, score), axis=-1)[:, -1]",
           "return np.lexsort((tie_break, score), axis=-1)[:, 0]",
           "selection 'hellinger_sum' keeps the candidate with the smallest summed H^2 (the most "
           "overlap) instead of the largest: the wrong end of a sort, in the legacy ranking bags replay"),
    Mutant("b7_uge_lowpass_dt_tau_swapped", "uge_mpc_ros/controllers/uge.py",
           "return shaped_noise(self.white_noise(shape), kind, std, self.config.dt, self.config.separation_tau)",
           "return shaped_noise(self.white_noise(shape), kind, std, self.config.separation_tau, self.config.dt)",
           "the separation's shaped noise gets dt and separation_tau swapped: lowpass at tau 1 s, dt "
           "0.05 s has correlation exp(-20) (white) instead of exp(-0.05) (swapped arguments)"),
    Mutant("b7_svmpc_norm_total_sum", "uge_mpc_ros/controllers/svmpc.py",
           "norm = kernel.sum(axis=0)  # row sums (symmetric kernel)",
           "norm = kernel.sum()  # row sums (symmetric kernel)",
           "the SVGD step is normalised by the sum of the whole kernel instead of each particle's row "
           "sum: a particle far from the others no longer takes a full step (the docstring's choice)"),
    Mutant("b7_plant_steer_rate_not_per_step", "uge_mpc_ros/plant.py",
           "dd = min(max(dd, -self.steer_rate * dt), self.steer_rate * dt)",
           "dd = min(max(dd, -self.steer_rate), self.steer_rate)",
           "the plant's steering change per step is bounded by the rate in rad/s, not rad/s x dt: the "
           "servo's rate limit never binds (a wrong time unit)"),
    Mutant("b7_vehicle_emergency_equal_refused", "uge_mpc_ros/dynamics.py",
           "if self.emergency_decel < self.max_decel:",
           "if self.emergency_decel <= self.max_decel:",
           "emergency_decel equal to max_decel is refused although the parameter says '>= "
           "max_decel' (a boundary comparison)"),
    Mutant("b7_rasterize_circle_without_margin", "uge_mpc_ros/costmap.py",
           "occupied |= np.hypot(gx - cx, gy - cy) <= r + half_diag",
           "occupied |= np.hypot(gx - cx, gy - cy) <= r",
           "world circles rasterised without the half-diagonal margin: a thin post between cell "
           "centres is lost from the grid (the conservative rule of the docstring dropped)"),
    Mutant("b7_lm_add_column_wraps", "uge_mpc_ros/local_map.py",
           "inside = (col >= 0) & (col < n) & (row >= 0) & (row < n)",
           "inside = (col >= 0) & (col <= n) & (row >= 0) & (row < n)",
           "a point one column right of the window passes the bounds test: its flat index lands in "
           "the first column of the next row (an off-by-one that wraps evidence across the map)"),
    Mutant("b7_lm_body_test_without_mount_x", "uge_mpc_ros/local_map.py",
           "bx = mount.x + ranges * np.cos(angles) - centre",
           "bx = ranges * np.cos(angles) - centre",
           "the own-body test measures returns from the base origin instead of the LiDAR: with the "
           "LiDAR 0.25 m ahead, real obstacles up to ~0.65 m ahead read as the truck's body and are "
           "ignored (an offset dropped)"),
    Mutant("b7_ctg_knight_via_wrong_cell", "uge_mpc_ros/cost_to_go.py",
           "return (dr // 2, 0), (dr // 2, dc)",
           "return (dr // 2, 0), (0, dc)",
           "a (2, 1) knight move checks the cell beside its start instead of the second cell its "
           "segment crosses: the geodesic search cuts the corner of a wall (a wrong index)"),
    Mutant("b7_sim_cycle_delay_ms", "uge_mpc_ros/sim/closed_loop.py",
           "cycle_offset_ns = int(round(config.cycle_delay * 1e9))",
           "cycle_offset_ns = int(round(config.cycle_delay * 1e6))",
           "the simulated cycle runs cycle_delay ms, not s, after the tick: the navigator's clock "
           "(staleness, latency) no longer sees the DDS demo's delay (a wrong time unit; non-default "
           "timing only)"),
    # == navigator path (12) ====================================================================
    Mutant("b7_cmdfig_peak_steer_signed", "uge_mpc_ros/command_stage.py",
           "\"peak_steer_rate\": round(float(np.abs(change[:, 1]).max() / period), 3),",
           "\"peak_steer_rate\": round(float(change[:, 1].max() / period), 3),",
           "the peak steering rate of command_figures takes the largest signed change: a run that "
           "steers only to the right reports 0 (a dropped abs; benchmark and replay figures)"),
    Mutant("b7_progress_switch_not_latched", "uge_mpc_ros/progress.py",
           "self.stalled = self.stalled_this_goal = True",
           "self.stalled = True",
           "no_progress no longer marks the goal: switch_to_geodesic never switches the cost (a "
           "chained assignment cut short)"),
    Mutant("b7_rec_hold_forward_only_stuck", "uge_mpc_ros/recovery.py",
           "or reverse_command(config, vehicle)[0] >= 0.0):",
           "or reverse_command(config, vehicle)[0] > 0.0):",
           "a hold of a truck that cannot reverse (command 0) goes to _escape, which reports 'stuck' "
           "and holds it at zero, instead of letting the plan drive (the module: 'a hold changes "
           "nothing' without a way to reverse; a boundary comparison)"),
    Mutant("b7_rec_escape_time_unit", "uge_mpc_ros/recovery.py",
           "self._reverse_until_ns = now_ns + int(config.reverse_s * _NS)",
           "self._reverse_until_ns = now_ns + int(config.reverse_s * 1e6)",
           "the escape lasts recovery_time ms instead of s: it ends at the next cycle after one "
           "reverse command (a wrong time unit)"),
    Mutant("b7_gate_flood_keeps_oldest", "uge_mpc_ros/input_gate.py",
           "del self._scans[:skipped]",
           "del self._scans[MAX_SCANS_PER_CYCLE:]",
           "a flood of scans keeps the oldest MAX_SCANS_PER_CYCLE arrivals instead of the newest "
           "(the wrong end of the queue)"),
    Mutant("b7_gate_sweep_signed", "uge_mpc_ros/input_gate.py",
           "sweep = abs(scan.time_increment) * (n - 1)",
           "sweep = scan.time_increment * (n - 1)",
           "the sweep-length check loses its abs(): a reversed listing (negative time_increment) "
           "with an absurd increment passes and is deskewed over seconds (a dropped abs)"),
    Mutant("b7_gate_offset_older_newer_swapped", "uge_mpc_ros/input_gate.py",
           "{'older' if d > 0 else 'newer'}",
           "{'newer' if d > 0 else 'older'}",
           "the 'no odometry at its stamp' fault says the newest odometry is newer when it is older "
           "and vice versa (a swapped diagnostic)"),
    Mutant("b7_odom_order_ignores_pending", "uge_mpc_ros/odometry.py",
           "newest_ns = self._pending[-1][0] if self._pending else last_ns  # a pending jump's newest counts too",
           "newest_ns = last_ns  # a pending jump's newest counts too",
           "while a jump awaits confirmation, a message stamped before the newest pending one is not "
           "refused as out of order (a stale value used)"),
    Mutant("b7_pathdist_arc_signed", "uge_mpc_ros/odometry.py",
           "best[arc] = np.where(on_arc, np.abs(r - radius), ends)",
           "best[arc] = np.where(on_arc, r - radius, ends)",
           "path_distance to an arc loses its abs(): a goal inside the turning circle gets a negative "
           "distance, and the swept goal test declares it reached (a dropped abs)"),
    Mutant("b7_fusion_near_without_margin", "uge_mpc_ros/scan_fusion.py",
           "near = bool((hit & (ranges < scan.range_max - BLIND_MARGIN_M)).any())",
           "near = bool((hit & (ranges < scan.range_max)).any())",
           "a return just inside range_max counts as near: the next scan without returns (the "
           "obstacle left the range) is refused as blind (BLIND_MARGIN_M dropped)"),
    Mutant("b7_frames_tilt_signed", "uge_mpc_ros/frames.py",
           "tilt = math.acos(min(1.0, abs(up)))",
           "tilt = math.acos(min(1.0, up))",
           "the scan-plane tilt loses its abs(): an upside-down LiDAR (up = -1) is tilted by 180 deg "
           "and refused instead of mirrored (a dropped abs)"),
    Mutant("b7_param_float_accepts_bool", "uge_mpc_ros/param_meta.py",
           "ok = isinstance(value, (int, float)) and not isinstance(value, bool)",
           "ok = isinstance(value, (int, float))",
           "check_setting takes true/false for a float setting (as 1.0/0.0): the docstring's 'a bool "
           "never for a number' dropped (a missing exclusion)"),
]

RESERVE: set[str] = set()  # every mutant of this list is run
