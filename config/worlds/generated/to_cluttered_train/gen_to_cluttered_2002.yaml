# Generated world, family to_cluttered, seed 2002 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family to_cluttered --seed 2002 --count 1 --obstacles 7 --max-draws 50 --out DIR
name: gen_to_cluttered_2002
bounds: [-8.0, -6.0, 8.0, 6.0]
start: [0.0, 0.0, 0.0]
goals: [[6.0, 0.0], [6.0, -4.0], [-6.0, -4.0], [-6.0, 0.0], [-6.0, 4.0], [6.0, 4.0]]
goal_radius: 0.25
obstacles:
  circles: [[-3.922, -2.614, 0.39], [3.816, 2.544, 0.554], [2.71, -4.969, 0.436], [4.257, 5.188, 0.314],
    [0.446, 5.276, 0.436], [7.251, 2.906, 0.364]]
  polygons:
  - [[4.856, 0.12], [3.985, 0.383], [4.193, -0.502]]
  - [[2.64, -1.957], [2.857, -2.558], [3.496, -2.537], [3.673, -1.923], [3.144, -1.565]]
  - [[-2.835, 0.523], [-3.966, 0.131], [-3.061, -0.653]]
  - [[-4.79, 2.685], [-3.946, 2.631], [-4.322, 3.389]]
  - [[-0.253, -4.902], [-0.797, -4.284], [-1.06, -5.064]]
  - [[-0.486, 3.606], [-0.864, 3.205], [-0.599, 2.721], [-0.057, 2.823], [0.013, 3.371]]
  - [[6.668, -1.607], [6.984, -2.233], [7.611, -1.917], [7.295, -1.29]]
description:
  generator: uge_mpc_ros.world_gen
  family: to_cluttered
  seed: 2002
  draw: 1
  path_lengths: [6.2, 7.4, 9.0, 8.9, 9.2, 7.4]
  circle_kinds: [blocker, blocker, clutter, clutter, clutter, clutter]
  polygon_kinds: [blocker, blocker, blocker, blocker, clutter, clutter, clutter]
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
