# Generated world, family to_cluttered, seed 2001 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family to_cluttered --seed 2001 --count 1 --obstacles 7 --max-draws 50 --out DIR
name: gen_to_cluttered_2001
bounds: [-8.0, -6.0, 8.0, 6.0]
start: [0.0, 0.0, 0.0]
goals: [[6.0, 0.0], [6.0, -4.0], [-6.0, -4.0], [-6.0, 0.0], [-6.0, 4.0], [6.0, 4.0]]
goal_radius: 0.25
obstacles:
  circles: [[3.636, 0.0, 0.411], [4.443, -2.962, 0.48], [-4.498, -2.998, 0.585], [-3.898, 0.0, 0.647],
    [-3.883, 2.589, 0.61], [-6.586, 2.599, 0.363], [-0.955, -5.233, 0.405], [2.745, -5.249, 0.499]]
  polygons:
  - [[3.756, 2.22], [3.422, 2.64], [2.92, 2.452], [2.944, 1.916], [3.46, 1.773]]
  - [[7.027, -5.235], [7.052, -4.593], [6.484, -4.892]]
  - [[-7.001, -4.671], [-7.26, -3.787], [-7.896, -4.453]]
  - [[-0.268, 5.012], [0.515, 4.828], [0.283, 5.598]]
  - [[7.097, -2.232], [7.423, -2.919], [7.854, -2.293]]
description:
  generator: uge_mpc_ros.world_gen
  family: to_cluttered
  seed: 2001
  draw: 1
  path_lengths: [6.2, 7.6, 9.1, 9.0, 9.2, 7.4]
  circle_kinds: [blocker, blocker, blocker, blocker, blocker, clutter, clutter, clutter]
  polygon_kinds: [blocker, clutter, clutter, clutter, clutter]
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
