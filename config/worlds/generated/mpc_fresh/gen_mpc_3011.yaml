# Generated world, family mpc, seed 3011 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 3011 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_3011
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[10.424, 14.643, 0.492]]
  polygons:
  - [[11.257, 8.317], [8.64, 9.445], [9.855, 12.022], [7.476, 13.047], [7.673, 13.506], [10.528, 12.277],
    [9.313, 9.699], [11.93, 8.572], [10.605, 5.761], [10.152, 5.974]]
  - [[17.088, 5.05], [14.131, 7.528], [16.019, 10.893], [13.062, 13.371], [15.052, 16.916], [15.488, 16.672],
    [13.701, 13.488], [16.658, 11.01], [14.77, 7.645], [17.727, 5.167], [15.737, 1.622], [15.301, 1.866]]
  - [[4.878, 6.946], [7.948, 7.619], [8.885, 4.374], [8.404, 4.236], [7.598, 7.03], [4.527, 6.358], [
      3.591, 9.603], [4.071, 9.741]]
  - [[9.25, 17.232], [9.861, 19.375], [8.874, 19.657], [8.263, 17.513]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 3011
  draw: 1
  path_lengths: [25.7]
  circle_kinds: [post]
  polygon_kinds: [zigzag, zigzag, zigzag, post]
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
