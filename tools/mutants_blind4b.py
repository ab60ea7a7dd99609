"""Fourth blind mutation list, half b: the navigator path and the ROS layer (issue 15, "Done when").

Written by a helper (H2) who had not opened, grepped or listed anything under test/ (nor
test/README.md, nor docs/results/mutation*.json) when this file was committed: the commit time
of this file is the evidence. Only production code was read (navigator.py, input_gate.py,
scan_fusion.py, local_map.py, costmap.py, lidar.py, command_stage.py, goal.py, progress.py,
recovery.py, odometry.py, frames.py, geometry.py and ros/*.py), and tools/mutants_blind.py,
mutants_blind2.py and mutants_blind3.py, to avoid repeating the first three lists: no line they
mutate is mutated here (where a function was touched before, a different line is). The other
half of the round (core numerics, tools/mutants_blind4a.py) was written at the same time by
someone else. Each entry is (id, file, exact old text, new text, rationale); the old text occurs
exactly once in its file (tools/mutation_blind.py refuses the mutant otherwise). 13 in the
navigator path (navigator, input gate, scan fusion, local map, costmap, command stage, goal,
progress, recovery, odometry), 11 in ros/ (conversions, parameters, replay, bag reading, node
status, TF listener); ros/ mutants that only the DDS tests (test/ros) can see survive the
non-DDS stage by construction (run ``--dds-only`` for them).

    .venv/bin/python tools/mutation_blind.py --list blind4b --check
    .venv/bin/python tools/mutation_blind.py --list blind4b --baseline
    .venv/bin/python tools/mutation_blind.py --list blind4b --jobs 1 --no-dds

Left out as equivalent (or unobservable) while writing: the latency prediction's lower clamp at 0
(a negative latency gives ceil(...) <= 0 steps: the pose is returned unchanged anyway); its
``not command[0]`` early return (a zero speed moves the bicycle nowhere); the pooled beam angle
not centred on its group (pool_factor makes pooled beams about one cell apart at range_max, so
the shift is below half a cell); ``_grid``'s ``min(before + step, after)`` (the gap exceeds the
step whenever it is used); PoseHistory.append merging against the newest instead of the one
before (its min step is span / capacity = 0.5 ms, below any odometry period); reversing_vehicle's
``min(vehicle.v_min, -speed)`` (v_min >= 0 whenever it applies); goal_from_values' finiteness
check (GoalState.set refuses a non-finite goal with a ValueError too); ``_coerce``'s int -> float
(1 == 1.0 wherever settings are compared); ``int.from_bytes(level, "big")`` (one byte); the
watchdog Gate's ``>`` as ``>=`` (equal steady-clock nanoseconds); local_map's
``np.minimum(free_len, range_max)`` (hits are <= range_max already); the deadline-miss test
(wall-clock only).
"""

from __future__ import annotations

from mutants_blind import Mutant

MUTANTS: list[Mutant] = [
    # == the navigator path =====================================================================
    Mutant("b4b_nav_infinite_cost_driven", "uge_mpc_ros/navigator.py",
           "if not math.isfinite(plan.cost):",
           "if math.isnan(plan.cost):",
           "the no-solution check catches a NaN plan cost but drives a plan whose cost is +inf "
           "(a NaN guard that forgets infinity)"),
    Mutant("b4b_nav_standstill_signed_speed", "uge_mpc_ros/navigator.py",
           "moving = abs(float(published[0])) >= _HOLD_SPEED",
           "moving = float(published[0]) >= _HOLD_SPEED",
           "the hold clock forgets abs(): a truck driving backwards (allow_reverse) at any speed counts as "
           "standing still, and after recovery_after s a hold recovery starts while it is moving"),
    Mutant("b4b_nav_retune_footprint_kept", "uge_mpc_ros/navigator.py",
           "if (new.local_map, new.vehicle) != (old.local_map, old.vehicle):",
           "if new.local_map != old.local_map:",
           "a live change of the vehicle (length, width, footprint_offset) keeps the local map's old "
           "footprint: costmaps, the collision monitor and the clearance use the old size"),
    Mutant("b4b_gate_extrapolation_unbounded", "uge_mpc_ros/input_gate.py",
           "min(ahead, MAX_EXTRAPOLATION_NS) * 1e-9)",
           "ahead * 1e-9)",
           "deskew extrapolates a beam's pose past the newest odometry without the 0.2 s bound (dropped clamp)"),
    Mutant("b4b_gate_reversed_times_forward", "uge_mpc_ros/input_gate.py",
           "order = np.arange(n) if ti >= 0 else np.arange(n)[::-1]",
           "order = np.arange(n)",
           "a negative time_increment (a reversed listing) is timed as if its first entry were measured "
           "first: each deskew segment takes the pose of the wrong end of the sweep"),
    Mutant("b4b_fusion_pool_farthest", "uge_mpc_ros/scan_fusion.py",
           "return np.where(h, r.min(axis=1), np.where(nr, np.inf, np.nan))",
           "return np.where(h, r.max(axis=1), np.where(nr, np.inf, np.nan))",
           "pooled beams keep the farthest instead of the nearest return (wrong reduction): a group with "
           "one non-return becomes a no-return that clears, and near obstacles are cleared away"),
    Mutant("b4b_lm_clear_keeps_cache", "uge_mpc_ros/local_map.py",
           "        self.log_odds[:] = 0.0\n        self._cached = None",
           "        self.log_odds[:] = 0.0",
           "clear() zeroes the evidence but keeps the cached costmap: after a track restart the old "
           "obstacles are planned against until the next scan is fused"),
    Mutant("b4b_cm_radius_half_width", "uge_mpc_ros/costmap.py",
           "return cls(offsets, math.hypot(spacing / 2, vehicle.width / 2))",
           "return cls(offsets, vehicle.width / 2)",
           "the covering circles get the half width as radius: their union no longer covers the "
           "rectangle's corners (the footprint under-approximated)"),
    Mutant("b4b_stage_monitor_recovering_dropped", "uge_mpc_ros/command_stage.py",
           "self.stopping_path_collides(pose, moving, costmap, recovering))",
           "self.stopping_path_collides(pose, moving, costmap))",
           "the monitor is not told a recovery is reversing: a truck stopped against an obstacle cannot back "
           "out of the contact (argument not passed on)"),
    Mutant("b4b_goal_in_obstacle_strict", "uge_mpc_ros/goal.py",
           "costmap.point_cost(goal[0], goal[1]) >= 1.0 else GOAL_OK",
           "costmap.point_cost(goal[0], goal[1]) > 1.0 else GOAL_OK",
           "point_cost is 1.0 at most: a goal on an occupied cell is never reported in_obstacle (< for <=)"),
    Mutant("b4b_progress_clock_back_kept", "uge_mpc_ros/progress.py",
           "if base is None or distance <= base[1] - self.config.required_distance or now_ns < base[0]:",
           "if base is None or distance <= base[1] - self.config.required_distance:",
           "after the clock goes back the baseline keeps its future stamp: no_progress cannot be detected "
           "until the clock has caught up with it"),
    Mutant("b4b_rec_continue_forward_model", "uge_mpc_ros/recovery.py",
           "                             reversing_vehicle(vehicle, config.speed), dt, costmap):",
           "                             vehicle, dt, costmap):",
           "a recovery under way re-checks the rest of its way back with the forward-only vehicle: the "
           "reverse command is clipped to a standstill, so an obstacle appearing behind never stops it"),
    Mutant("b4b_odom_arc_radius_signed", "uge_mpc_ros/odometry.py",
           "radius = 0.5 * dd / np.abs(np.sin(b))",
           "radius = 0.5 * dd / np.sin(b)",
           "the swept-arc goal test loses abs(): a right turn has a negative radius and the distance to its "
           "arc is r + |radius| (a goal passed on a right turn is missed)"),
    # == ros/ ===================================================================================
    Mutant("b4b_conv_yaw_norm_squared", "uge_mpc_ros/ros/conversions.py",
           "x, y, z, w = x / n, y / n, z / n, w / n",
           "x, y, z, w = x / n2, y / n2, z / n2, w / n2",
           "a non-normalised quaternion is divided by its squared norm (the wrong one of two similar "
           "variables): its yaw comes out wrong instead of normalised"),
    Mutant("b4b_conv_twist_steer_unclamped", "uge_mpc_ros/ros/conversions.py",
           "return np.array([v, min(max(delta, -max_steer), max_steer)])",
           "return np.array([v, delta])",
           "command_of_twist no longer clamps the recovered steering angle to max_steer (dropped clamp)"),
    Mutant("b4b_conv_reversed_ti_sign", "uge_mpc_ros/ros/conversions.py",
           "ti = -ti  # the first entry now is the last beam measured",
           "ti = ti  # the first entry now is the last beam measured",
           "a reversed scan keeps its time_increment sign: deskew times the reversed listing forwards"),
    Mutant("b4b_params_range_low_exclusive", "uge_mpc_ros/ros/params.py",
           "if spec.low is not None and not (spec.low <= value <= spec.high):",
           "if spec.low is not None and not (spec.low < value <= spec.high):",
           "the offline range check refuses the lower bound although the ranges are inclusive "
           "(e.g. safety_time 0, recovery_attempts 0)"),
    Mutant("b4b_params_note_stale_not_safety", "uge_mpc_ros/ros/params.py",
           "elif float(v[\"watchdog_timeout\"]) > float(v[\"safety_time\"]) + 1e-9:",
           "elif float(v[\"watchdog_timeout\"]) > float(v[\"stale_timeout\"]) + 1e-9:",
           "the safety note compares the watchdog with stale_timeout instead of safety_time (wrong variable)"),
    Mutant("b4b_replay_nearest_drive_full_step", "uge_mpc_ros/ros/replay.py",
           "if abs(stamps[best] - ns) <= step // 2 else (None, None)",
           "if abs(stamps[best] - ns) <= step else (None, None)",
           "grid replay pairs a cycle with a /drive up to a whole period away (the neighbouring cycle's command)"),
    Mutant("b4b_replay_monotonic_last_not_newest", "uge_mpc_ros/ros/replay.py",
           "last[topic] = ns if newest is None else max(newest, ns)",
           "last[topic] = ns",
           "the restart check compares with the last stamp instead of the newest: a log that steps back "
           "in pieces of less than 1 s each is never called restarted"),
    Mutant("b4b_replay_tf_odom_yaw_transposed", "uge_mpc_ros/ros/replay.py",
           "yaw = math.atan2(t.rotation[1, 0], t.rotation[0, 0])",
           "yaw = math.atan2(t.rotation[0, 1], t.rotation[0, 0])",
           "odometry taken from /tf reads the transposed rotation: the heading has the wrong sign"),
    Mutant("b4b_bag_active_not_ros1", "uge_mpc_ros/ros/bag.py",
           "return name.endswith(\".bag\") or name.endswith(\".bag.active\")",
           "return name.endswith(\".bag\")",
           "a ROS 1 .bag.active (recorder died) is opened as a rosbag2: the error loses the reindex hint"),
    Mutant("b4b_status_faults_ok", "uge_mpc_ros/ros/node_status.py",
           "if status in WARN_STATUSES or deadline_miss or faults:",
           "if status in WARN_STATUSES or deadline_miss:",
           "a driving cycle with refused input reports OK instead of WARN (dropped condition)"),
    Mutant("b4b_tf_base_pose_y_sign", "uge_mpc_ros/frames.py",
           "return np.array([x + c * offset.x - s * offset.y, y + s * offset.x + c * offset.y, th + offset.yaw]), \"\"",
           "return np.array([x + c * offset.x + s * offset.y, y + s * offset.x + c * offset.y, th + offset.yaw]), \"\"",
           "the base pose from an odometry of another child frame rotates the lateral offset with the wrong sign"),
]

RESERVE: set[str] = set()
