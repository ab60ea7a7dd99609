# Best setting of log_mppi from `uge-mpc tune` (study 'fair512', trial 8; 8 trials, budget 512).
# Test: 0.90 [0.70, 0.97] (18/20); default 1.00 [0.84, 1.00] (20/20) (docs/tuning.md).
# Load with --params-file after config/uge_mpc.yaml (later files override).
/**:
  ros__parameters:
    method: log_mppi
    sample_budget: 512
    temperature: 0.00019760255059321835
    horizon: 120
    noise_std_v: 1.5699248237269527
    noise_std_steer: 0.05721999208305743
    cost: {goal_distance: geodesic}
    vehicle: {actuator_limits: true}
