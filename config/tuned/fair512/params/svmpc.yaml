# Best setting of svmpc from `uge-mpc tune` (study 'fair512', trial 0, the default; 8 trials, budget 512).
# Test: 0.90 [0.70, 0.97] (18/20); default 0.90 [0.70, 0.97] (18/20) (docs/tuning.md).
# Load with --params-file after config/uge_mpc.yaml (later files override).
/**:
  ros__parameters:
    method: svmpc
    sample_budget: 512
    temperature: 0.001
    horizon: 80
    svmpc: {num_particles: 16, step_size: 1.0}
    cost: {goal_distance: geodesic}
    vehicle: {actuator_limits: true}
