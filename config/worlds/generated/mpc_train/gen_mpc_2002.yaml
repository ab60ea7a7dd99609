# Generated world, family mpc, seed 2002 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 2002 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_2002
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[9.255, 4.234, 0.455]]
  polygons:
  - [[13.163, 7.706], [10.514, 9.26], [10.806, 12.318], [8.158, 13.873], [8.465, 17.089], [8.963, 17.041],
    [8.686, 14.143], [11.334, 12.588], [11.042, 9.53], [13.691, 7.975], [13.383, 4.759], [12.885, 4.807]]
  - [[4.225, 9.733], [3.601, 6.671], [0.419, 7.935], [0.603, 8.399], [3.23, 7.356], [3.855, 10.418], [
      7.037, 9.154], [6.852, 8.689]]
  - [[6.112, 14.328], [2.189, 14.39], [2.25, 18.277], [2.75, 18.269], [2.696, 14.882], [5.62, 14.836],
    [5.673, 18.223], [6.173, 18.215]]
  - [[15.562, 10.18], [15.903, 11.965], [13.918, 12.343], [13.578, 10.559]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 2002
  draw: 1
  path_lengths: [28.0]
  circle_kinds: [post]
  polygon_kinds: [zigzag, zigzag, U, post]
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
