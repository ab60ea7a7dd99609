# Generated world, family mpc, seed 3015 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 3015 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_3015
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[13.925, 2.07, 0.558], [7.554, 3.092, 0.696]]
  polygons:
  - [[10.904, 14.296], [15.039, 12.164], [14.809, 11.719], [11.119, 13.622], [8.114, 7.794], [7.67, 8.024]]
  - [[3.8, 10.857], [5.635, 7.573], [1.915, 5.495], [1.671, 5.931], [4.955, 7.766], [3.608, 10.177], [
      0.324, 8.342], [0.081, 8.779]]
  - [[4.446, 12.452], [0.649, 12.398], [0.552, 19.096], [4.35, 19.151], [4.385, 16.766], [3.885, 16.759],
    [3.858, 18.643], [1.06, 18.603], [1.141, 12.905], [3.939, 12.945], [3.912, 14.83], [4.412, 14.837]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 3015
  draw: 1
  path_lengths: [24.0]
  circle_kinds: [post, post]
  polygon_kinds: [L, U, C]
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
