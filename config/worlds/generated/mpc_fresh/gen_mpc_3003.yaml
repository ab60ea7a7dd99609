# Generated world, family mpc, seed 3003 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 3003 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_3003
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[13.508, 1.401, 0.698], [17.062, 11.666, 0.52]]
  polygons:
  - [[11.874, 6.904], [8.587, 6.465], [7.732, 9.669], [4.444, 9.231], [3.532, 12.647], [4.015, 12.776],
    [4.814, 9.785], [8.101, 10.223], [8.957, 7.019], [12.244, 7.458], [13.156, 4.041], [12.673, 3.912]]
  - [[9.242, 17.148], [15.067, 16.611], [14.688, 12.503], [14.19, 12.549], [14.523, 16.159], [9.694, 16.604],
    [9.361, 12.994], [8.863, 13.04]]
  - [[6.523, 16.735], [2.118, 15.666], [1.464, 18.362], [1.95, 18.48], [2.486, 16.27], [5.919, 17.103],
    [5.383, 19.313], [5.868, 19.431]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 3003
  draw: 1
  path_lengths: [28.1]
  circle_kinds: [post, post]
  polygon_kinds: [zigzag, U, U]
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
