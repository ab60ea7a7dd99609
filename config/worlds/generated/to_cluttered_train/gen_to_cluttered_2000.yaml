# Generated world, family to_cluttered, seed 2000 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family to_cluttered --seed 2000 --count 1 --obstacles 7 --max-draws 50 --out DIR
name: gen_to_cluttered_2000
bounds: [-8.0, -6.0, 8.0, 6.0]
start: [0.0, 0.0, 0.0]
goals: [[6.0, 0.0], [6.0, -4.0], [-6.0, -4.0], [-6.0, 0.0], [-6.0, 4.0], [6.0, 4.0]]
goal_radius: 0.25
obstacles:
  circles: [[3.863, 0.0, 0.547], [3.76, -2.507, 0.544], [-3.551, 2.367, 0.46], [3.857, 2.571, 0.531],
    [-1.52, -2.73, 0.432], [3.575, -5.095, 0.479], [-0.05, 3.507, 0.423], [-2.042, 4.223, 0.348], [1.204,
      -2.536, 0.406]]
  polygons:
  - [[-4.013, -2.627], [-4.628, -2.45], [-4.986, -2.98], [-4.593, -3.484], [-3.992, -3.266]]
  - [[-3.328, 0.007], [-4.064, 0.418], [-4.052, -0.425]]
  - [[-0.601, -5.655], [-0.07, -5.302], [-0.243, -4.687], [-0.88, -4.662], [-1.101, -5.26]]
  - [[-7.598, 2.033], [-7.249, 1.463], [-6.679, 1.812], [-7.028, 2.382]]
description:
  generator: uge_mpc_ros.world_gen
  family: to_cluttered
  seed: 2000
  draw: 1
  path_lengths: [6.3, 7.4, 9.3, 8.9, 9.1, 7.5]
  circle_kinds: [blocker, blocker, blocker, blocker, clutter, clutter, clutter, clutter, clutter]
  polygon_kinds: [blocker, blocker, clutter, clutter]
  params:
    family: to_cluttered
    bounds: [-8.0, -6.0, 8.0, 6.0]
    start: [0.0, 0.0, 0.0]
    goals:
    - [6.0, 0.0]
    - [6.0, -4.0]
    - [-6.0, -4.0]
    - [-6.0, 0.0]
    - [-6.0, 4.0]
    - [6.0, 4.0]
    obstacles: 7
    posts: 0
    start_clear: 2.0
    goal_clear: 1.0
    min_gap: 1.3
    feasible_margin: 0.1
    feasible_length: 16.0
    max_draws: 50
    wall: 0.5
