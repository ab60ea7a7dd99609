# Generated world, family mpc, seed 2003 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 2003 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_2003
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[18.371, 10.265, 0.788], [17.976, 13.767, 0.503]]
  polygons:
  - [[14.851, 9.252], [11.462, 10.446], [12.544, 13.872], [9.155, 15.065], [10.31, 18.722], [10.787, 18.571],
    [9.778, 15.376], [13.166, 14.183], [12.085, 10.757], [15.473, 9.563], [14.319, 5.907], [13.842, 6.057]]
  - [[5.813, 7.243], [9.408, 7.257], [9.425, 2.942], [5.829, 2.928], [5.825, 4.093], [6.325, 4.095], [
      6.328, 3.43], [8.923, 3.44], [8.91, 6.755], [6.315, 6.745], [6.317, 6.08], [5.817, 6.078]]
  - [[3.55, 15.58], [3.318, 18.215], [6.225, 18.312], [6.242, 17.812], [3.863, 17.732], [4.095, 15.098],
    [1.188, 15.001], [1.171, 15.501]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 2003
  draw: 1
  path_lengths: [27.8]
  circle_kinds: [post, post]
  polygon_kinds: [zigzag, C, zigzag]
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
