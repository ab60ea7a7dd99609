# Generated world, family mpc, seed 3009 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 3009 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_3009
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[18.991, 7.862, 0.439]]
  polygons:
  - [[8.883, 13.943], [11.61, 15.381], [14.659, 9.599], [11.932, 8.161], [11.133, 9.677], [11.576, 9.91],
    [12.142, 8.837], [13.983, 9.808], [11.401, 14.706], [9.559, 13.734], [10.125, 12.661], [9.683, 12.428]]
  - [[13.478, 1.283], [14.504, 3.946], [17.526, 4.008], [17.536, 3.508], [14.85, 3.453], [13.824, 0.79],
    [10.802, 0.729], [10.792, 1.228]]
  - [[5.364, 19.901], [11.669, 19.399], [11.63, 18.9], [5.823, 19.363], [5.325, 13.112], [4.826, 13.151]]
  - [[18.379, 10.388], [18.331, 12.663], [16.26, 12.62], [16.308, 10.344]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 3009
  draw: 1
  path_lengths: [24.8]
  circle_kinds: [post]
  polygon_kinds: [C, zigzag, L, post]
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
