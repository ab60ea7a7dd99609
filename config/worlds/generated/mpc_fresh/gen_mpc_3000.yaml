# Generated world, family mpc, seed 3000 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 3000 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_3000
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[8.031, 1.458, 0.605], [4.473, 9.943, 0.542]]
  polygons:
  - [[9.958, 8.178], [7.376, 9.41], [7.807, 12.424], [8.302, 12.353], [7.923, 9.703], [10.505, 8.471],
    [10.073, 5.457], [9.578, 5.527]]
  - [[12.07, 4.609], [15.39, 8.632], [19.986, 4.839], [16.667, 0.816], [15.14, 2.076], [15.458, 2.462],
    [16.599, 1.52], [19.283, 4.772], [15.457, 7.928], [12.774, 4.677], [13.916, 3.735], [13.597, 3.349]]
  - [[6.023, 19.34], [9.056, 17.422], [5.89, 12.414], [2.857, 14.332], [3.942, 16.049], [4.365, 15.782],
    [3.546, 14.488], [5.735, 13.104], [8.367, 17.266], [6.178, 18.65], [5.36, 17.355], [4.937, 17.623]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 3000
  draw: 1
  path_lengths: [24.5]
  circle_kinds: [post, post]
  polygon_kinds: [zigzag, C, C]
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
