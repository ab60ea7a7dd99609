# Generated world, family to_cluttered, seed 2007 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family to_cluttered --seed 2007 --count 1 --obstacles 7 --max-draws 50 --out DIR
name: gen_to_cluttered_2007
bounds: [-8.0, -6.0, 8.0, 6.0]
start: [0.0, 0.0, 0.0]
goals: [[6.0, 0.0], [6.0, -4.0], [-6.0, -4.0], [-6.0, 0.0], [-6.0, 4.0], [6.0, 4.0]]
goal_radius: 0.25
obstacles:
  circles: [[4.14, 0.0, 0.495], [-3.583, 0.0, 0.551], [4.167, 2.778, 0.423], [-6.632, -1.432, 0.449],
    [-5.964, 1.844, 0.35], [0.273, 4.594, 0.313], [4.583, 5.463, 0.346]]
  polygons:
  - [[4.396, -2.362], [3.832, -2.183], [3.487, -2.663], [3.838, -3.14], [4.399, -2.954]]
  - [[-3.834, -2.227], [-4.38, -2.368], [-4.415, -2.931], [-3.89, -3.138], [-3.531, -2.703]]
  - [[-4.105, 1.972], [-2.936, 2.094], [-3.627, 3.045]]
  - [[-0.645, -3.54], [-1.127, -2.934], [-1.411, -3.655]]
  - [[6.906, -2.58], [7.335, -2.026], [6.64, -1.931]]
  - [[-2.461, 4.311], [-1.617, 3.855], [-1.644, 4.814]]
description:
  generator: uge_mpc_ros.world_gen
  family: to_cluttered
  seed: 2007
  draw: 1
  path_lengths: [6.3, 7.4, 9.0, 8.9, 9.1, 7.4]
  circle_kinds: [blocker, blocker, blocker, clutter, clutter, clutter, clutter]
  polygon_kinds: [blocker, blocker, blocker, clutter, clutter, clutter]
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
