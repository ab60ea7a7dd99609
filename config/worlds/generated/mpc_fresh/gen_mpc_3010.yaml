# Generated world, family mpc, seed 3010 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 3010 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_3010
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: []
  polygons:
  - [[10.954, 9.152], [8.356, 10.366], [8.519, 13.398], [9.018, 13.371], [8.874, 10.676], [11.471, 9.462],
    [11.309, 6.43], [10.809, 6.456]]
  - [[11.967, 10.898], [13.363, 14.928], [17.997, 13.323], [17.833, 12.851], [13.672, 14.292], [12.603,
      11.207], [16.765, 9.765], [16.601, 9.293]]
  - [[2.487, 5.488], [4.215, 9.929], [4.681, 9.747], [3.134, 5.773], [8.853, 3.546], [8.672, 3.08]]
  - [[4.541, 15.613], [2.186, 16.327], [1.598, 14.384], [3.953, 13.671]]
  - [[12.428, 0.607], [13.363, 2.37], [12.106, 3.037], [11.171, 1.273]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 3010
  draw: 1
  path_lengths: [25.5]
  circle_kinds: []
  polygon_kinds: [zigzag, U, L, post, post]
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
