# Best setting of mppi from `uge-mpc tune` (study 'fair512', trial 0, the default; 8 trials, budget 512).
# Test: 0.80 [0.58, 0.92] (16/20); default 0.80 [0.58, 0.92] (16/20) (docs/tuning.md).
# Load with --params-file after config/uge_mpc.yaml (later files override).
/**:
  ros__parameters:
    method: mppi
    sample_budget: 512
    temperature: 0.001
    horizon: 80
    noise_std_v: 1.0
    noise_std_steer: 0.17453292519943295
    cost: {goal_distance: geodesic}
    vehicle: {actuator_limits: true}
