# Parameters of uge_mpc_node on the 1/5-scale truck (load with --params-file).
# Every parameter the node declares is listed by `ros2 param list /uge_mpc_node` (or, without the
# ros2 CLI, `uge-mpc param list /uge_mpc_node`; offline: `uge-mpc param table`); those not given here keep the defaults of the core dataclasses.
# Floats must be written with a decimal point (ROS parameters are strictly typed).
# Keyed "/**" so that it applies whatever the node's name and namespace (-r __ns:=/truck,
# -r __node:=other): a file keyed by the bare node name is silently ignored by a renamed node.
/**:
  ros__parameters:
    method: uge              # uge | mppi | log_mppi | mog_mppi | svmpc
    # Method settings are "<method>.<field>" (e.g. mppi.include_nominal, log_mppi.lognormal,
    # svmpc.prior, mog_mppi.init, uge.selection); their defaults are each method's reference
    # configuration (docs/algorithms-notes.md names the code).
    sample_budget: 512       # rollouts per cycle
    horizon: 80              # model steps (4 s at 0.05 s)
    model_dt: 0.05           # s
    control_rate: 10.0       # Hz; two model steps per control period
    stale_timeout: 0.5       # s without odometry or scans -> zero command
    latency_compensation: true
    lidar_offset: 0.25       # m, LiDAR ahead of the rear axle
    # The truck's Slamtec LiDAR through sllidar_ros2 / rplidar_ros with `inverted` false (their
    # default) lists each sweep last measured beam first with a positive time_increment: deskew
    # must run its times backwards (posts mapped 0.33-1.29 m off at 4 m/s otherwise, 0.02-0.03 m
    # with it; docs/reliability.md, second bring-up review). false for a driver in time order.
    scan_time_reversed: true
    # Collision monitor (not part of the paper's method; 0 turns it off): if the command, held
    # for 0.3 s (the reaction time) and then braked at vehicle.max_decel, would put the
    # footprint on a mapped obstacle, the truck brakes at emergency_decel (from 4 m/s: 1.2 m of
    # reaction + 2.0 m of braking looked ahead). It counts on max_decel, not emergency_decel:
    # the truck is only known to brake at that (issue 11, command_stage.py).
    safety_time: 0.3         # s
    goal_approach: true      # arrive slow enough to stop at the goal at max_decel
    # Recovery (recovery.py), in the role of Nav2's BackUp: the planner stays forward-only
    # (vehicle.allow_reverse: false) but a truck that stands still in front of an obstacle (no
    # solution, the collision monitor refusing every plan, or a standstill plan, for
    # recovery_after) backs up straight, slowly, the way back checked on the local map with the
    # footprint. Without it the demo's seed 13 stood 0.12 m from the cup's arm to the time limit
    # (docs/results/demo_runs/s5_monitor_fix.md). 2 s at 0.5 m/s (~0.9 m) per attempt, up to 4:
    # the truck needs ~1.2 m in front to turn away from a wall it faces head on (mpc_1, ROS-free,
    # docs/algorithms-notes.md, "Recovery"); 1 s at 0.3 m/s x 2 was not enough.
    recovery_reverse: true
    recovery_on_hold: true
    recovery_after: 1.0      # s
    recovery_time: 2.0       # s per attempt
    recovery_speed: 0.5      # m/s backwards
    recovery_attempts: 4     # per goal, then "stuck"
    # Session 14: the escape may also back up on full lock (the reverse leg of a K-turn) and
    # takes the free way back whose end faces the goal best (recovery.escape_commands). UGE-MPC,
    # training worlds, demo timing, ROS-free, fresh seeds 3-9 (84 runs): 59 -> 76 arrivals
    # (0 lost / 17 gained, exact McNemar p = 1.5e-5); seeds 0-2: 32 -> 34
    # (docs/algorithms-notes.md, "Steered escape").
    recovery_steer: true
    uge:
      num_particles: 6
      iterations: 8
      mppi_samples: 126
      # Not the paper's Alg. 2 (refine: best): when an explored particle is the cheapest, half of
      # the MPPI samples refine it and half the warm start, and the cheaper update wins. Without
      # it a warm start broken by a newly mapped obstacle is replaced by a far particle (a U-turn)
      # and the truck drives full circles: truck + geodesic, budget 512, Table II worlds 20 runs
      # each: 40/100 runs with a loop -> 2/100, success 0.92 -> 0.98, SPL 0.74 -> 0.89; generated
      # test worlds: 0.82 -> 0.97 (docs/algorithms-notes.md, "Loops"). No step-time cost.
      # Only with cost.goal_distance: geodesic. With the straight-line cost use best: there
      # escaping a cup needs the far particle (paper setting: 0.82 with best, 0.70 with this).
      refine: best_and_nominal
    vehicle:
      wheelbase: 0.5
      length: 0.8
      width: 0.5
      footprint_offset: 0.25
      v_min: 0.0
      # 4 m/s as in the paper. A lower limit was tried for the demo world (mpc_1) and made it
      # worse: at 2-3 m/s the 4 s horizon sees less than the LiDAR does, the vehicle enters
      # the cup and hits its inner corners (measured 2026-12-13, commit ce70e78; the figures were not kept).
      v_max: 4.0
      max_steer: 0.5235987756  # 30 deg
      allow_reverse: false
      # Actuator limits (command_stage.py, actuator.py): every plan of every method and every
      # published command obey them. Where the values come from: a 1/5-scale truck's ESC takes
      # it to 4 m/s in ~1.3 s (3 m/s^2) and brakes it in 1 s (4 m/s^2) without wheel slip on
      # tarmac; a standard servo turns lock to lock (60 deg) in ~0.35 s unloaded, derated to
      # 3 rad/s for the front axle's load. Measure yours (step the ESC, time the servo) and set
      # them here; /drive carries them as acceleration and steering_angle_velocity.
      max_accel: 3.0         # m/s^2
      max_decel: 4.0         # m/s^2, plans and ordinary stops
      max_steer_rate: 3.0    # rad/s
      emergency_decel: 8.0   # m/s^2, collision monitor and e-stop only
      actuator_limits: true  # never false on a vehicle (false = the paper's ideal actuator)
    cost:
      lambda_obs: 1000.0     # MPC setting of the paper
      lambda_dist: 10.0
      # Distance to the goal through the local costmap (cost_to_go.py), not the paper's straight
      # line: with the truck's actuator limits the straight line traps every method in cups and
      # pockets (UGE-MPC at 512, mpc_1 + mpc_3, 5 seeds each: 2/10 arrivals straight, 10/10
      # geodesic; docs/algorithms-notes.md, "Geodesic cost-to-go"). ~5 ms per cycle for the field.
      goal_distance: geodesic
      # The search knows no heading: a gap the footprint fits through straight but a truck cannot
      # turn into looked open, and the plan drove to its mouth and stood there (generated training
      # worlds). Cells within 0.4 m of an obstacle are walls to the search (not to collisions), so
      # gaps under 1.37 m close; with monitor_margin 0.1 below, UGE-MPC on the training worlds with
      # the demo's timing: 25 -> 32 of 36 arrivals on seeds 0-2, the seeds it was chosen on; on
      # fresh seeds 3-9 it is level with session 12's file (59 against 61 of 84, p = 0.84:
      # docs/results.md, "Fresh seeds"), as on the test worlds (docs/results.md).
      geodesic_clearance: 0.4  # m
      # Braking clearance in the planner, off: on the training worlds 100 / 1000 cut the collision
      # monitor's stops (58 -> 42 / 29 in 12 runs) and the arrivals (11/12 -> 8/12); the monitor
      # stays the braking check (docs/algorithms-notes.md, "Braking clearance in the planner").
      lambda_brake: 0.0
      # The collision monitor's own rule in the plan (cost.MonitorTerm): a sample whose first
      # command the monitor would brake, or whose stopping path passes within monitor_margin of
      # a mapped obstacle, costs 1000 once, so the plan picks a command the monitor passes with
      # room to spare. Without the margin a plan at the monitor's very edge met a wall once (the
      # servo's lag 0.16 m; log-MPPI, gen_mpc_1016: it arrives at 0.1 and at 0.2); figures in
      # docs/algorithms-notes.md, "The collision monitor's rule in the planner", and
      # docs/results.md, first section. 0.1 rather than session 12's 0.2: on the training worlds
      # 0.2 cost arrivals (UGE-MPC, demo timing: 30 of 36 at 0.1, 25 at 0.2). ~0.5 ms per cycle.
      lambda_monitor: 1000.0
      monitor_margin: 0.1    # m
    goal_radius: 0.25
    local_map:
      size: 20.0             # m, robot-centred window (the LiDAR sees 10 m)
      resolution: 0.1
    diagnostics: true
    # s of steady time without a cycle -> zero commands until cycles resume; as long as the
    # collision monitor looks ahead: a held command is checked for that long, not longer
    watchdog_timeout: 0.3
    # Kernel threads (the node's default: the cores available; plans identical for any value).
    # 1 here: on the 2-core development machine a second thread bought nothing (UGE at 512:
    # 11.3 ms with 1, 11.7 ms with 2; docs/performance.md) and competes with the LiDAR driver
    # and the DDS threads. Raise it on a vehicle computer with spare cores, after measuring
    # with `uge-mpc latency --threads N`.
    threads: 1
    # use_sim_time: true     # for bag play with --clock (README, "Offline evaluation")
    visualize: false
    publish_costmap: false
