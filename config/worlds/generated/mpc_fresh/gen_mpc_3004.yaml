# Generated world, family mpc, seed 3004 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 3004 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_3004
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[10.794, 16.299, 0.458], [1.556, 18.893, 0.652]]
  polygons:
  - [[5.014, 7.537], [6.954, 11.588], [11.793, 9.271], [9.854, 5.22], [8.582, 5.829], [8.798, 6.28], [
      9.619, 5.887], [11.126, 9.036], [7.189, 10.921], [5.681, 7.772], [6.502, 7.379], [6.286, 6.928]]
  - [[15.692, 10.662], [17.197, 8.448], [15.208, 6.655], [16.713, 4.441], [14.562, 2.503], [14.228, 2.874],
    [16.055, 4.521], [14.55, 6.735], [16.539, 8.527], [15.034, 10.742], [17.184, 12.68], [17.519, 12.309]]
  - [[8.111, 18.018], [9.151, 14.956], [2.469, 12.686], [1.429, 15.748], [3.017, 16.287], [3.178, 15.814],
    [2.063, 15.435], [2.782, 13.32], [8.517, 15.269], [7.799, 17.384], [6.684, 17.005], [6.523, 17.478]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 3004
  draw: 1
  path_lengths: [24.3]
  circle_kinds: [post, post]
  polygon_kinds: [C, zigzag, C]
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
