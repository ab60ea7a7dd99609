# Generated world, family mpc, seed 2010 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 2010 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_2010
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[16.431, 3.726, 0.584], [15.232, 15.15, 0.712]]
  polygons:
  - [[13.648, 10.556], [10.872, 10.875], [10.562, 13.651], [7.984, 13.947], [8.041, 14.444], [11.015,
      14.103], [11.325, 11.326], [14.1, 11.007], [14.433, 8.033], [13.936, 7.977]]
  - [[7.785, 7.699], [14.033, 5.886], [12.662, 1.162], [12.182, 1.302], [13.414, 5.545], [8.126, 7.079],
    [6.895, 2.836], [6.415, 2.976]]
  - [[5.273, 11.797], [2.575, 9.705], [0.514, 12.756], [0.928, 13.035], [2.69, 10.427], [5.389, 12.519],
    [7.45, 9.469], [7.035, 9.189]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 2010
  draw: 1
  path_lengths: [26.8]
  circle_kinds: [post, post]
  polygon_kinds: [zigzag, U, zigzag]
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
