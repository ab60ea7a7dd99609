# Generated world, family mpc, seed 3019 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 3019 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_3019
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[7.184, 5.229, 0.601], [14.478, 1.558, 0.557]]
  polygons:
  - [[13.937, 8.933], [10.76, 8.899], [10.255, 12.036], [7.078, 12.003], [6.539, 15.352], [7.033, 15.432],
    [7.503, 12.507], [10.681, 12.541], [11.185, 9.404], [14.362, 9.438], [14.901, 6.088], [14.407, 6.009]]
  - [[12.332, 11.743], [13.293, 16.338], [18.646, 15.219], [17.686, 10.624], [16.349, 10.903], [16.451,
      11.392], [17.298, 11.215], [18.054, 14.832], [13.68, 15.747], [12.924, 12.13], [13.771, 11.953],
    [13.669, 11.463]]
  - [[4.018, 10.833], [9.191, 7.691], [8.931, 7.264], [4.186, 10.146], [1.63, 5.937], [1.203, 6.197]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 3019
  draw: 1
  path_lengths: [28.3]
  circle_kinds: [post, post]
  polygon_kinds: [zigzag, C, L]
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
