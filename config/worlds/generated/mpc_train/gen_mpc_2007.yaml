# Generated world, family mpc, seed 2007 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 2007 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_2007
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[15.238, 14.935, 0.725]]
  polygons:
  - [[7.413, 9.799], [9.996, 13.667], [13.628, 11.241], [11.044, 7.374], [10.053, 8.036], [10.33, 8.452],
    [10.906, 8.067], [12.934, 11.103], [10.134, 12.973], [8.106, 9.937], [8.682, 9.553], [8.405, 9.137]]
  - [[5.794, 12.249], [5.366, 15.118], [8.266, 15.191], [7.88, 17.78], [8.374, 17.854], [8.844, 14.705],
    [5.944, 14.633], [6.372, 11.764], [3.19, 11.684], [3.177, 12.184]]
  - [[8.102, 3.495], [2.247, 5.459], [3.266, 8.494], [3.74, 8.335], [2.88, 5.774], [7.787, 4.128], [8.646,
      6.689], [9.12, 6.53]]
  - [[18.391, 2.964], [18.89, 3.98], [17.797, 4.516], [17.299, 3.499]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 2007
  draw: 1
  path_lengths: [25.4]
  circle_kinds: [post]
  polygon_kinds: [C, zigzag, U, post]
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
