# Best setting of uge from `uge-mpc tune` (study 'sweep512', trial 10; 12 trials, budget 512).
# Test: 0.80 [0.58, 0.92] (16/20); default 0.75 [0.53, 0.89] (15/20) (docs/tuning.md).
# Load with --params-file after config/uge_mpc.yaml (later files override).
/**:
  ros__parameters:
    method: uge
    sample_budget: 512
    horizon: 110
    temperature: 0.0016629720399563845
    uge:
      num_particles: 6
      iterations: 4
      mppi_samples: 128
      process_noise: [1.7633238195389822, 1.7633238195389822, 0.08816619097694911]
    cost: {goal_distance: geodesic}
    vehicle: {actuator_limits: true}
