# Generated world, family mpc, seed 3014 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 3014 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_3014
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[18.562, 3.318, 0.553]]
  polygons:
  - [[8.192, 10.044], [10.368, 15.093], [14.964, 13.112], [12.788, 8.063], [11.612, 8.57], [11.81, 9.029],
    [12.527, 8.72], [14.307, 12.851], [10.629, 14.436], [8.849, 10.305], [9.567, 9.996], [9.369, 9.537]]
  - [[0.607, 13.321], [2.219, 19.101], [2.701, 18.967], [1.223, 13.668], [6.964, 12.068], [6.83, 11.586]]
  - [[15.275, 0.667], [12.134, 1.547], [13.134, 5.118], [16.275, 4.238], [15.969, 3.146], [15.488, 3.281],
    [15.659, 3.892], [13.48, 4.502], [12.75, 1.893], [14.929, 1.283], [15.1, 1.894], [15.581, 1.759]]
  - [[8.355, 5.194], [8.15, 6.194], [6.476, 5.851], [6.681, 4.851]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 3014
  draw: 1
  path_lengths: [24.8]
  circle_kinds: [post]
  polygon_kinds: [C, L, C, post]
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
