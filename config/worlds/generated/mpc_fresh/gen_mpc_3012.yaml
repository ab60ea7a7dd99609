# Generated world, family mpc, seed 3012 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 3012 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_3012
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[2.641, 5.233, 0.402]]
  polygons:
  - [[11.132, 13.4], [14.923, 10.517], [14.621, 10.119], [11.227, 12.699], [9.547, 10.489], [9.149, 10.792]]
  - [[12.9, 6.216], [10.634, 1.852], [7.466, 3.497], [7.697, 3.94], [10.421, 2.526], [12.226, 6.003],
    [9.502, 7.417], [9.732, 7.861]]
  - [[8.236, 18.07], [5.827, 11.589], [2.037, 12.997], [2.211, 13.466], [5.532, 12.232], [7.593, 17.776],
    [4.272, 19.01], [4.446, 19.479]]
  - [[18.947, 9.396], [18.273, 11.599], [17.29, 11.299], [17.965, 9.095]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 3012
  draw: 1
  path_lengths: [23.8]
  circle_kinds: [post]
  polygon_kinds: [L, U, U, post]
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
