# Generated world, family mpc, seed 3007 (kept at draw 2: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 3007 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_3007
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[6.665, 16.779, 0.52]]
  polygons:
  - [[7.284, 12.473], [12.963, 8.959], [11.172, 6.064], [10.747, 6.327], [12.275, 8.797], [7.446, 11.785],
    [5.918, 9.314], [5.493, 9.577]]
  - [[17.41, 11.539], [18.428, 5.968], [15.701, 5.47], [15.611, 5.962], [17.846, 6.37], [17.008, 10.957],
    [14.773, 10.549], [14.683, 11.041]]
  - [[13.952, 18.054], [19.96, 14.084], [19.684, 13.667], [14.094, 17.362], [10.968, 12.632], [10.55,
      12.907]]
  - [[4.829, 5.071], [4.225, 6.263], [2.781, 5.531], [3.385, 4.339]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 3007
  draw: 2
  path_lengths: [26.0]
  circle_kinds: [post]
  polygon_kinds: [U, U, L, post]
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
