# Generated world, family mpc, seed 3005 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 3005 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_3005
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[17.134, 15.253, 0.665], [15.72, 3.551, 0.454]]
  polygons:
  - [[11.205, 14.591], [16.618, 11.757], [16.386, 11.314], [11.416, 13.916], [9.409, 10.083], [8.966,
      10.315]]
  - [[7.753, 18.06], [5.855, 11.527], [2.188, 12.592], [2.328, 13.072], [5.514, 12.146], [7.134, 17.72],
    [3.947, 18.646], [4.087, 19.126]]
  - [[14.677, 8.533], [14.449, 5.039], [10.96, 5.326], [10.732, 1.832], [6.989, 2.141], [7.03, 2.639],
    [10.266, 2.372], [10.494, 5.867], [13.984, 5.579], [14.211, 9.073], [17.954, 8.764], [17.913, 8.266]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 3005
  draw: 1
  path_lengths: [23.9]
  circle_kinds: [post, post]
  polygon_kinds: [L, U, zigzag]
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
