# Generated world, family to_cluttered, seed 2010 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family to_cluttered --seed 2010 --count 1 --obstacles 7 --max-draws 50 --out DIR
name: gen_to_cluttered_2010
bounds: [-8.0, -6.0, 8.0, 6.0]
start: [0.0, 0.0, 0.0]
goals: [[6.0, 0.0], [6.0, -4.0], [-6.0, -4.0], [-6.0, 0.0], [-6.0, 4.0], [6.0, 4.0]]
goal_radius: 0.25
obstacles:
  circles: [[4.127, 0.0, 0.61], [3.408, -2.272, 0.46], [-3.358, -2.239, 0.602], [-4.299, 0.0, 0.512],
    [-4.128, 2.752, 0.619], [2.915, 5.158, 0.347], [-2.778, -4.899, 0.414], [3.905, -5.332, 0.342], [
      0.677, -2.65, 0.426]]
  polygons:
  - [[4.043, 3.339], [3.642, 2.646], [4.335, 2.245], [4.736, 2.938]]
  - [[0.506, 4.321], [-0.101, 4.084], [-0.064, 3.433], [0.567, 3.268], [0.919, 3.816]]
  - [[-6.718, -2.867], [-6.304, -2.355], [-6.662, -1.803], [-7.299, -1.973], [-7.333, -2.631]]
  - [[7.476, 2.524], [6.925, 3.03], [6.762, 2.299]]
description:
  generator: uge_mpc_ros.world_gen
  family: to_cluttered
  seed: 2010
  draw: 1
  path_lengths: [6.3, 7.4, 9.0, 9.0, 9.2, 7.5]
  circle_kinds: [blocker, blocker, blocker, blocker, blocker, clutter, clutter, clutter, clutter]
  polygon_kinds: [blocker, clutter, clutter, clutter]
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
