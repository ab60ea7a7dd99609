# Generated world, family mpc, seed 3006 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 3006 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_3006
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[12.481, 2.497, 0.646]]
  polygons:
  - [[7.521, 11.67], [11.555, 7.02], [8.829, 4.655], [8.501, 5.033], [10.849, 7.07], [7.471, 10.964],
    [5.123, 8.927], [4.795, 9.305]]
  - [[11.824, 14.589], [17.434, 15.976], [18.555, 11.441], [18.07, 11.321], [17.068, 15.371], [12.429,
      14.223], [13.431, 10.173], [12.946, 10.053]]
  - [[19.281, 5.186], [15.446, 3.583], [13.543, 8.138], [14.004, 8.331], [15.714, 4.237], [18.627, 5.455],
    [16.917, 9.548], [17.378, 9.741]]
  - [[9.019, 19.006], [7.756, 19.216], [7.532, 17.872], [8.795, 17.662]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 3006
  draw: 1
  path_lengths: [24.5]
  circle_kinds: [post]
  polygon_kinds: [U, U, U, post]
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
