# Generated world, family mpc, seed 2006 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 2006 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_2006
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[11.128, 14.776, 0.473]]
  polygons:
  - [[7.529, 11.687], [11.919, 9.976], [10.595, 6.58], [10.129, 6.761], [11.271, 9.692], [7.814, 11.039],
    [6.672, 8.109], [6.206, 8.29]]
  - [[3.469, 17.085], [3.954, 14.443], [1.307, 13.985], [1.746, 11.59], [1.254, 11.5], [0.724, 14.391],
    [3.371, 14.849], [2.886, 17.492], [5.782, 17.993], [5.868, 17.501]]
  - [[18.98, 11.43], [17.3, 8.588], [16.87, 8.842], [18.295, 11.254], [14.892, 13.265], [15.146, 13.696]]
  - [[4.274, 4.855], [5.434, 6.389], [4.09, 7.407], [2.929, 5.873]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 2006
  draw: 1
  path_lengths: [24.5]
  circle_kinds: [post]
  polygon_kinds: [U, zigzag, L, post]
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
