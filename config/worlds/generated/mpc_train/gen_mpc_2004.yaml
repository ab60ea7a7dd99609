# Generated world, family mpc, seed 2004 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 2004 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_2004
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[10.486, 18.819, 0.606], [18.121, 10.564, 0.443]]
  polygons:
  - [[12.938, 13.116], [15.142, 7.642], [14.678, 7.456], [12.661, 12.466], [6.71, 10.069], [6.523, 10.533]]
  - [[19.081, 1.841], [13.955, 0.017], [13.787, 0.488], [18.442, 2.144], [16.743, 6.922], [17.214, 7.09]]
  - [[8.655, 5.997], [5.27, 2.684], [0.056, 8.011], [3.441, 11.324], [4.661, 10.077], [4.304, 9.728],
    [3.434, 10.617], [0.763, 8.003], [5.278, 3.391], [7.948, 6.005], [7.078, 6.894], [7.435, 7.244]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 2004
  draw: 1
  path_lengths: [27.3]
  circle_kinds: [post, post]
  polygon_kinds: [L, L, C]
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
