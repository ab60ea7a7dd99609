# Generated world, family mpc, seed 2000 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 2000 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_2000
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[4.406, 18.229, 0.651], [15.62, 9.631, 0.631]]
  polygons:
  - [[11.509, 13.383], [13.479, 10.36], [10.114, 8.167], [9.841, 8.586], [12.787, 10.506], [11.363, 12.691],
    [8.417, 10.771], [8.144, 11.19]]
  - [[11.766, 18.589], [15.003, 14.924], [14.629, 14.593], [11.722, 17.883], [6.779, 13.516], [6.448,
      13.891]]
  - [[17.445, 3.921], [13.995, 1.253], [12.159, 3.627], [12.555, 3.933], [14.084, 1.954], [16.744, 4.011],
    [15.215, 5.989], [15.61, 6.295]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 2000
  draw: 1
  path_lengths: [23.9]
  circle_kinds: [post, post]
  polygon_kinds: [U, L, U]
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
