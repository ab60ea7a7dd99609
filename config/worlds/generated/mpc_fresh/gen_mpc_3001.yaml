# Generated world, family mpc, seed 3001 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 3001 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_3001
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[3.313, 7.211, 0.507]]
  polygons:
  - [[6.842, 11.659], [10.332, 14.953], [14.915, 10.098], [11.424, 6.804], [10.363, 7.929], [10.726, 8.272],
    [11.445, 7.511], [14.208, 10.118], [10.312, 14.246], [7.549, 11.639], [8.267, 10.877], [7.904, 10.534]]
  - [[3.373, 12.563], [4.03, 15.356], [6.892, 15.155], [7.549, 17.947], [10.623, 17.731], [10.587, 17.233],
    [7.938, 17.419], [7.281, 14.626], [4.419, 14.827], [3.763, 12.034], [0.689, 12.25], [0.724, 12.749]]
  - [[14.784, 0.453], [14.727, 4.656], [19.738, 4.724], [19.795, 0.521], [18.291, 0.5], [18.285, 1.0],
    [19.289, 1.014], [19.245, 4.217], [15.234, 4.163], [15.278, 0.959], [16.282, 0.973], [16.289, 0.473]]
  - [[18.957, 11.105], [16.811, 11.806], [16.471, 10.764], [18.617, 10.063]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 3001
  draw: 1
  path_lengths: [24.8]
  circle_kinds: [post]
  polygon_kinds: [C, zigzag, C, post]
  params:
    family: mpc
    bounds: [0.0, 0.0, 20.0, 20.0]
    start: [2.0, 2.0, 1.5707963]
    goals:
    - [18.0, 18.0]
    obstacles: 3
    posts: 2
    start_clear: 2.5
    goal_clear: 2.0
    min_gap: 1.5
    feasible_margin: 0.3
    feasible_length: 60.0
    max_draws: 50
    wall: 0.5
