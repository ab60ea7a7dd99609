# Generated world, family mpc, seed 2001 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 2001 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_2001
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[10.258, 2.412, 0.68]]
  polygons:
  - [[10.232, 13.453], [13.453, 9.118], [9.315, 6.043], [9.017, 6.445], [12.754, 9.221], [10.129, 12.753],
    [6.393, 9.977], [6.094, 10.378]]
  - [[8.141, 19.901], [10.65, 15.625], [4.186, 11.833], [1.677, 16.108], [3.299, 17.06], [3.552, 16.628],
    [2.362, 15.93], [4.364, 12.517], [9.965, 15.803], [7.963, 19.216], [6.773, 18.518], [6.52, 18.949]]
  - [[15.029, 8.228], [15.966, 14.444], [19.549, 13.904], [19.474, 13.409], [16.386, 13.875], [15.598,
      8.647], [18.686, 8.182], [18.612, 7.688]]
  - [[4.121, 5.027], [5.061, 7.242], [3.439, 7.93], [2.5, 5.715]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 2001
  draw: 1
  path_lengths: [24.6]
  circle_kinds: [post]
  polygon_kinds: [U, C, U, post]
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
