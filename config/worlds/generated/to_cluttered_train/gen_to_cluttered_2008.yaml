# Generated world, family to_cluttered, seed 2008 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family to_cluttered --seed 2008 --count 1 --obstacles 7 --max-draws 50 --out DIR
name: gen_to_cluttered_2008
bounds: [-8.0, -6.0, 8.0, 6.0]
start: [0.0, 0.0, 0.0]
goals: [[6.0, 0.0], [6.0, -4.0], [-6.0, -4.0], [-6.0, 0.0], [-6.0, 4.0], [6.0, 4.0]]
goal_radius: 0.25
obstacles:
  circles: [[-3.884, -2.589, 0.615], [-0.246, -4.44, 0.447], [4.162, 4.16, 0.474], [4.368, -5.292, 0.46],
    [-3.624, 5.094, 0.482]]
  polygons:
  - [[4.324, 0.639], [3.799, -0.336], [4.905, -0.303]]
  - [[4.723, -2.535], [3.667, -2.394], [4.073, -3.38]]
  - [[-4.138, -0.17], [-3.505, -0.701], [-2.805, -0.263], [-3.005, 0.539], [-3.829, 0.596]]
  - [[-4.018, 2.529], [-3.853, 2.063], [-3.359, 2.076], [-3.218, 2.55], [-3.626, 2.83]]
  - [[3.321, 1.558], [3.565, 2.297], [2.826, 2.54], [2.583, 1.802]]
  - [[7.288, -2.6], [7.591, -2.323], [7.421, -1.95], [7.013, -1.996], [6.931, -2.398]]
  - [[7.708, 2.929], [7.493, 3.505], [6.918, 3.29], [7.132, 2.715]]
  - [[0.085, 3.085], [-0.422, 3.678], [-1.016, 3.171], [-0.508, 2.578]]
description:
  generator: uge_mpc_ros.world_gen
  family: to_cluttered
  seed: 2008
  draw: 1
  path_lengths: [6.3, 7.5, 9.0, 9.0, 9.1, 7.4]
  circle_kinds: [blocker, clutter, clutter, clutter, clutter]
  polygon_kinds: [blocker, blocker, blocker, blocker, blocker, clutter, clutter, clutter]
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
