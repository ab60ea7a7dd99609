# Generated world, family mpc, seed 2005 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 2005 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_2005
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[5.943, 5.114, 0.765]]
  polygons:
  - [[6.207, 10.935], [9.891, 14.666], [14.673, 9.945], [10.99, 6.214], [9.915, 7.274], [10.266, 7.63],
    [10.985, 6.921], [13.966, 9.94], [9.895, 13.959], [6.914, 10.94], [7.633, 10.23], [7.281, 9.875]]
  - [[15.345, 2.666], [12.513, 4.289], [12.762, 4.723], [15.16, 3.348], [17.886, 8.104], [18.32, 7.856]]
  - [[3.589, 13.93], [0.296, 16.875], [0.629, 17.248], [3.55, 14.636], [6.5, 17.935], [6.872, 17.602]]
  - [[1.881, 7.711], [0.879, 8.2], [0.346, 7.107], [1.348, 6.618]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 2005
  draw: 1
  path_lengths: [24.8]
  circle_kinds: [post]
  polygon_kinds: [C, L, L, post]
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
