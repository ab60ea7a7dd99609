# Best setting of mog_mppi from `uge-mpc tune` (study 'fair512', trial 4; 8 trials, budget 512).
# Test: 0.90 [0.70, 0.97] (18/20); default 0.90 [0.70, 0.97] (18/20) (docs/tuning.md).
# Load with --params-file after config/uge_mpc.yaml (later files override).
/**:
  ros__parameters:
    method: mog_mppi
    sample_budget: 512
    temperature: 0.0016842646352269615
    horizon: 70
    noise_std_v: 1.509398626159602
    noise_std_steer: 0.05338899893543134
    mog_mppi: {num_components: 16}
    cost: {goal_distance: geodesic}
    vehicle: {actuator_limits: true}
