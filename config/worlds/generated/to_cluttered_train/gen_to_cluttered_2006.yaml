# Generated world, family to_cluttered, seed 2006 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family to_cluttered --seed 2006 --count 1 --obstacles 7 --max-draws 50 --out DIR
name: gen_to_cluttered_2006
bounds: [-8.0, -6.0, 8.0, 6.0]
start: [0.0, 0.0, 0.0]
goals: [[6.0, 0.0], [6.0, -4.0], [-6.0, -4.0], [-6.0, 0.0], [-6.0, 4.0], [6.0, 4.0]]
goal_radius: 0.25
obstacles:
  circles: [[4.308, 0.0, 0.518], [-4.42, -2.947, 0.61], [-1.902, -4.541, 0.312], [-4.44, 5.267, 0.354]]
  polygons:
  - [[3.112, -2.087], [3.515, -2.862], [3.985, -2.126]]
  - [[-3.298, 0.652], [-3.539, -0.513], [-2.41, -0.139]]
  - [[-4.133, 2.091], [-3.436, 2.588], [-3.932, 3.286], [-4.63, 2.789]]
  - [[4.612, 3.453], [3.921, 2.862], [4.778, 2.559]]
  - [[1.369, 4.103], [1.236, 4.736], [0.603, 4.603], [0.735, 3.97]]
  - [[-0.154, -2.263], [-0.886, -1.851], [-0.877, -2.691]]
  - [[-6.345, -1.605], [-6.605, -1.256], [-7.017, -1.396], [-7.012, -1.831], [-6.596, -1.96]]
  - [[1.55, 1.81], [2.334, 2.097], [1.694, 2.632]]
  - [[7.093, -3.143], [7.501, -2.491], [6.732, -2.463]]
description:
  generator: uge_mpc_ros.world_gen
  family: to_cluttered
  seed: 2006
  draw: 1
  path_lengths: [6.3, 7.5, 9.6, 9.0, 9.2, 7.5]
  circle_kinds: [blocker, blocker, clutter, clutter]
  polygon_kinds: [blocker, blocker, blocker, blocker, clutter, clutter, clutter, clutter, clutter]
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
