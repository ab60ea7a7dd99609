# Best setting of uge from `uge-mpc tune` (study 'fair512', trial 0, the default; 8 trials, budget 512).
# Test: 0.95 [0.76, 0.99] (19/20); default 0.95 [0.76, 0.99] (19/20) (docs/tuning.md).
# Load with --params-file after config/uge_mpc.yaml (later files override).
/**:
  ros__parameters:
    method: uge
    sample_budget: 512
    horizon: 80
    temperature: 0.001
    uge:
      num_particles: 6
      iterations: 8
      mppi_samples: 126
      refine: best_and_nominal
      process_noise: [0.2, 0.2, 0.01]
    cost: {goal_distance: geodesic}
    vehicle: {actuator_limits: true}
