# Generated world, family mpc, seed 2011 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 2011 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_2011
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: []
  polygons:
  - [[12.379, 13.667], [15.028, 10.41], [14.64, 10.094], [12.306, 12.964], [8.054, 9.506], [7.738, 9.894]]
  - [[8.533, 13.357], [2.138, 15.816], [2.318, 16.282], [8.246, 14.003], [10.23, 19.161], [10.696, 18.982]]
  - [[9.678, 6.576], [10.882, 3.175], [10.411, 3.008], [9.374, 5.937], [4.607, 4.249], [4.44, 4.72]]
  - [[8.494, 2.622], [8.044, 3.516], [6.782, 2.882], [7.232, 1.988]]
  - [[15.212, 15.945], [15.537, 17.445], [13.447, 17.897], [13.122, 16.397]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 2011
  draw: 1
  path_lengths: [23.7]
  circle_kinds: []
  polygon_kinds: [L, L, L, post, post]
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
