# Generated world, family mpc, seed 3018 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 3018 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_3018
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[4.772, 18.464, 0.777], [4.051, 12.704, 0.651]]
  polygons:
  - [[8.883, 10.782], [12.291, 6.983], [11.919, 6.649], [8.845, 10.076], [6.142, 7.651], [5.808, 8.023]]
  - [[18.778, 3.012], [14.205, 4.461], [15.421, 8.3], [19.994, 6.851], [19.693, 5.9], [19.216, 6.051],
    [19.366, 6.525], [15.747, 7.672], [14.832, 4.787], [18.452, 3.64], [18.602, 4.114], [19.079, 3.963]]
  - [[8.96, 12.773], [9.16, 16.617], [15.706, 16.277], [15.506, 12.432], [13.713, 12.526], [13.739, 13.025],
    [15.032, 12.958], [15.18, 15.804], [9.634, 16.092], [9.485, 13.246], [10.778, 13.179], [10.752, 12.68]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 3018
  draw: 1
  path_lengths: [25.3]
  circle_kinds: [post, post]
  polygon_kinds: [L, C, C]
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
