"""Fifth blind mutation list, half b: the navigator path and the ROS layer (issue 15, "Done when").

Written by a helper (H2, session 9) who had not opened, grepped or listed anything under test/
(nor test/README.md, nor docs/results/mutation*.json) when this file was committed: the commit
time of this file is the evidence. Only production code was read (navigator.py, input_gate.py,
scan_fusion.py, command_stage.py, recovery.py, progress.py, goal.py, lidar.py, local_map.py,
odometry.py, frames.py, geometry.py, dynamics.py and actuator.py (to judge equivalence),
sim/*.py, commands/replay.py, ros/*.py), and the five earlier lists (tools/mutants_blind.py,
mutants_blind2.py, mutants_blind3.py, mutants_blind4a.py, mutants_blind4b.py): no line they
mutate is mutated here. The other half of the round (core numerics, tools/mutants_blind5a.py)
was written at the same time by someone else. Each entry is (id, file, exact old text, new text,
rationale); the old text occurs exactly once in its file (tools/mutation_blind.py refuses the
mutant otherwise). 14 in ros/ (conversions, replay, parameters, bag reading, footprint, the
controller node's pure helper ``limited_from``, and two that only the DDS tests can see: the
node's held stop and the TF listener's mount-change test), 10 in the navigator path (navigator,
input gate, scan fusion, recovery, goal, odometry, frames).

    .venv/bin/python tools/mutation_blind.py --list blind5b --check
    .venv/bin/python tools/mutation_blind.py --list blind5b --baseline
    .venv/bin/python tools/mutation_blind.py --list blind5b --jobs 1 --no-dds

Left out as equivalent (or unobservable) while writing:
- the latency prediction rolling out with ``self.settings.vehicle`` instead of the stage's
  ``motion_vehicle`` (BicycleModel.step does not clip, and the two differ only in v_min /
  allow_reverse, never in the wheelbase);
- the command stage choosing the forward actuator while a reverse is braked out (``recovering or
  previous[0] < 0`` without its second half): for a forward-only truck the request is clipped to
  >= 0 first and feasible_step lets a previous command outside the range come back at the rate
  limits, so both actuators give the same step; with allow_reverse the two actuators are one;
- the goal sweep without the track test (``checked[0] != odom.track``): a new track clears the
  history, so path_since of the older checked stamp returns the whole new track, as
  path_since(track_start_ns) does;
- ``leaves_contact``'s ``and bool(hits[0])`` (all hits: hits[0] is True) and its ``hits[-1]``
  return (the prefix test below gives False for a trailing hit too);
- ``_add``'s ``np.unique`` (numpy's buffered fancy ``+=`` adds once per distinct index anyway);
- LocalMapConfig.cells without ``ceil`` (20 / 0.1 and the shipped sizes divide exactly; a
  non-dividing size is a change of grid, not a bug the tests could pin without choosing one);
- ``TransformTree.is_below``'s ``[1:]`` (its only caller excludes frame == ancestor first);
- ``Transform.from_msg_values`` without normalising (within the 1e-2 tolerance a planar yaw is
  scale-free and r[2, 2] moves by < 2e-2 rad of tilt, far below MAX_TILT's effect on the test);
- ``_upgrade_legacy`` overwriting instead of ``setdefault`` (a bag old enough to carry
  ``include_nominal`` cannot name the newer parameters);
- ``unknown = set(values) - set(by_name)`` taken over the merged dict (the defaults add only known names);
- the deadline-miss comparison and the warm-up timing (wall clock only).
"""

from __future__ import annotations

from mutants_blind import Mutant

MUTANTS: list[Mutant] = [
    # == ros/: what the non-DDS suite can judge =================================================
    Mutant("b5b_conv_twist_atan2_reverse", "uge_mpc_ros/ros/conversions.py",
           "delta = math.atan(w * wheelbase / v) if abs(v) > 1e-6 else 0.0",
           "delta = math.atan2(w * wheelbase, v) if abs(v) > 1e-6 else 0.0",
           "command_of_twist inverts the yaw rate with atan2 (the 'safer' arctangent): forward it agrees, but "
           "reversing (v < 0) the steering comes out near +-pi and is clamped to the opposite full lock"),
    Mutant("b5b_conv_reversed_ranges_kept", "uge_mpc_ros/ros/conversions.py",
           "ranges = ranges[::-1].copy()",
           "ranges = ranges.copy()",
           "a scan with angle_increment < 0 gets its angles flipped to increasing but its ranges are not "
           "reversed: every return is fused at the mirror image of its bearing"),
    Mutant("b5b_conv_drive_limits_swapped", "uge_mpc_ros/ros/conversions.py",
           "msg.drive.acceleration, msg.drive.steering_angle_velocity = float(acceleration), float(steering_rate)",
           "msg.drive.acceleration, msg.drive.steering_angle_velocity = float(steering_rate), float(acceleration)",
           "drive_msg swaps the two limit fields: the drive is told to brake at the steering rate (3 rad/s read "
           "as 3 m/s^2) and to steer at the acceleration limit"),
    Mutant("b5b_conv_yaw_roll_term", "uge_mpc_ros/ros/conversions.py",
           "return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))",
           "return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (x * x + z * z))",
           "yaw_of's cosine term uses x^2 instead of y^2 (a transcription slip of the ZYX formula): planar "
           "quaternions (x = y = 0) are unaffected, an odometry with roll (x != 0, e.g. an upside-down "
           "estimator frame) gets a yaw off by up to pi"),
    Mutant("b5b_replay_mount_cache_unversioned", "uge_mpc_ros/ros/replay.py",
           "key = (frame, tree.version)",
           "key = (frame, 0)",
           "replay caches each scan frame's mount without the TF tree's version: a mount that changes on /tf "
           "later in the bag is never seen (stale value kept), so the map is not cleared and the scans are "
           "fused with the first mount"),
    Mutant("b5b_replay_prev_delta_from_speed", "uge_mpc_ros/ros/replay.py",
           'nav.stage.reset(np.array([data.cycles[k]["prev_v"], data.cycles[k]["prev_delta"]]))',
           'nav.stage.reset(np.array([data.cycles[k]["prev_v"], data.cycles[k]["prev_v"]]))',
           "replay restores the command in effect with the recorded speed as the steering too (the wrong one "
           "of two similar keys): the steering rate limit then starts from the wrong angle"),
    Mutant("b5b_replay_goal_log_clock", "uge_mpc_ros/ros/replay.py",
           "data.goals.append((log_ns - delay, np.asarray(goal, dtype=float)))",
           "data.goals.append((log_ns, np.asarray(goal, dtype=float)))",
           "a /goal_pose of a foreign bag is timed by its log time instead of on the stamps' clock (log less "
           "the scans' delay): on a sim-time bag the goal lands far from the cycles that should use it"),
    Mutant("b5b_params_float_accepts_bool", "uge_mpc_ros/ros/params.py",
           "ok = isinstance(value, (int, float, np.floating)) and not isinstance(value, bool)",
           "ok = isinstance(value, (int, float, np.floating))",
           "check_value accepts a bool for a double parameter (bool is an int): --set safety_time:=true "
           "silently becomes 1.0 s instead of a type error (b3 mutated the int branch, not this one)"),
    Mutant("b5b_params_safety_off_strict", "uge_mpc_ros/ros/params.py",
           'if float(v["safety_time"]) <= 0.0:',
           'if float(v["safety_time"]) < 0.0:',
           "safety_notes tests the monitor being off with < instead of <=: safety_time 0 (the monitor OFF) "
           "no longer says so, and falls through to the watchdog-vs-safety_time note instead"),
    Mutant("b5b_bag_topics_ros1_alias", "uge_mpc_ros/ros/bag.py",
           "return {t: (ros2_type(info.msgtype), info.msgcount) for t, info in reader.topics.items()}",
           "return {t: (info.msgtype, info.msgcount) for t, info in reader.topics.items()}",
           "bag_topics reports a ROS 1 topic's own type instead of the ROS 2 type it is read as: an old "
           "tf/tfMessage /tf then fails replay's type check ('ignored'), so the mount and TF odometry are lost"),
    Mutant("b5b_footprint_full_width", "uge_mpc_ros/ros/footprint.py",
           "half = vehicle.width / 2",
           "half = vehicle.width",
           "the RViz footprint polygon uses the full width as the half width: drawn twice as wide"),
    Mutant("b5b_node_limited_from_steer_unlimited", "uge_mpc_ros/ros/controller_node.py",
           "return np.array([v, min(max(d, d0 - dd), d0 + dd)])",
           "return np.array([v, d])",
           "limited_from (a cycle's command re-limited from a zero the watchdog sent meanwhile) limits the "
           "speed but drops the steering-rate clamp: the steering may jump after a watchdog stop"),
    # -- ros/: only the DDS tests (test/ros) can see these ---------------------------------------
    Mutant("b5b_node_held_stop_straightens", "uge_mpc_ros/ros/controller_node.py",
           "return np.array([0.0, self._last_sent[1]])",
           "return np.zeros(2)",
           "the node's held stop (watchdog, e-stop, deactivate, a failed cycle) zeroes the steering too: a "
           "steering snap to straight while braking, off the arc being driven"),
    Mutant("b5b_tf_changed_against_tf_mount", "uge_mpc_ros/ros/tf_listener.py",
           "changed = seen is not None and effective != seen[0]",
           "changed = seen is not None and mount != seen[0]",
           "scan_mount compares the TF mount (None while TF gives none) with the effective one of the previous "
           "scan (the lidar_* fallback): without TF every scan reads as a mount change and clears the map"),
    # == the navigator path =====================================================================
    Mutant("b5b_nav_standstill_from_request", "uge_mpc_ros/navigator.py",
           "self._track_standstill(now_ns, out.status, shaped.command, shaped.emergency and out.status != E_STOP)",
           "self._track_standstill(now_ns, out.status, out.command, shaped.emergency and out.status != E_STOP)",
           "the hold clock reads the requested command instead of the published one: a truck the collision "
           "monitor brakes to a standstill (request fast, published zero) never counts as held, so the hold "
           "recovery never starts"),
    Mutant("b5b_nav_hold_seconds_unit", "uge_mpc_ros/navigator.py",
           "held_s = (now_ns - self._still_since_ns) * 1e-9",
           "held_s = (now_ns - self._still_since_ns) * 1e-6",
           "the hold duration converted from ns with 1e-6 (ms taken for s): a hold recovery starts 1000x "
           "early, one cycle after the truck stops"),
    Mutant("b5b_nav_progress_config_not_applied", "uge_mpc_ros/navigator.py",
           "self.progress.config = new.navigator.progress",
           "self.progress.config = old.navigator.progress",
           "a live retune keeps the progress checker's old config (the wrong one of two similar variables): "
           "progress.* parameter changes are accepted and reported but never take effect"),
    Mutant("b5b_gate_arc_dy_sign", "uge_mpc_ros/input_gate.py",
           "dx, dy = v / w * (math.sin(th1) - math.sin(th0)), -v / w * (math.cos(th1) - math.cos(th0))",
           "dx, dy = v / w * (math.sin(th1) - math.sin(th0)), v / w * (math.cos(th1) - math.cos(th0))",
           "the deskew extrapolation beyond the newest odometry puts the arc on the wrong side (dy sign): "
           "while turning, the end of a sweep is fused from a pose that curves the other way"),
    Mutant("b5b_fusion_reach_half_window", "uge_mpc_ros/scan_fusion.py",
           "reach = cfg.size / math.sqrt(2.0) + math.hypot(mount.x, mount.y) + 2 * cfg.resolution",
           "reach = cfg.size / 2.0 + math.hypot(mount.x, mount.y) + 2 * cfg.resolution",
           "the tracing reach is the window's half edge instead of its half diagonal: when range_max exceeds "
           "half the window, returns toward the corners are cut to 'no return' and never marked"),
    Mutant("b5b_rec_solved_wrong_cause", "uge_mpc_ros/recovery.py",
           "if self.cause != HOLD_CAUSE:",
           "if self.cause != NO_SOLUTION_CAUSE:",
           "solved() tests the wrong one of the two causes: a feasible plan ends a hold escape at once (it "
           "should run its reverse_s) and leaves a no_solution escape armed"),
    Mutant("b5b_goal_status_axis", "uge_mpc_ros/goal.py",
           "if not (x0 <= goal[0] < x1 and y0 <= goal[1] < y1):",
           "if not (x0 <= goal[0] < x1 and y0 <= goal[0] < y1):",
           "goal_status tests the goal's x against the window's y range (wrong axis): away from the origin a "
           "goal inside the window reads outside_window (and the in-obstacle check is skipped)"),
    Mutant("b5b_odom_hold_unbounded", "uge_mpc_ros/odometry.py",
           "return last.copy() if stamp_ns - last_ns <= hold_ns else None",
           "return last.copy()",
           "pose_at holds the newest pose for any later stamp (the hold bound dropped): scans that arrive "
           "after the odometry stopped are fused from the last pose instead of refused"),
    Mutant("b5b_odom_path_distance_unclamped", "uge_mpc_ros/odometry.py",
           "s = np.clip(((point - p0) * chord).sum(axis=1) / denom, 0.0, 1.0)",
           "s = ((point - p0) * chord).sum(axis=1) / denom",
           "path_distance's straight segments lose their clamp: the distance is to the infinite line, so a "
           "goal anywhere on the extension of a driven segment reads as swept"),
    Mutant("b5b_frames_base_pose_lookup_swapped", "uge_mpc_ros/frames.py",
           "offset = planar_mount(tree.lookup(child_frame, base_frame))  # the base, seen from the child",
           "offset = planar_mount(tree.lookup(base_frame, child_frame))  # the base, seen from the child",
           "base_pose_through looks the transform up the wrong way round (the child seen from the base): an "
           "odometry of an offset child frame is moved by the offset in the wrong direction"),
]

RESERVE: set[str] = set()  # every mutant of this list is run
