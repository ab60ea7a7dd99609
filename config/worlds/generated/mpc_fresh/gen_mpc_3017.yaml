# Generated world, family mpc, seed 3017 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 3017 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_3017
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: []
  polygons:
  - [[11.623, 15.398], [15.371, 11.492], [12.977, 9.194], [12.631, 9.555], [14.664, 11.507], [11.608,
      14.691], [9.575, 12.74], [9.228, 13.1]]
  - [[14.567, 7.279], [16.776, 2.309], [12.245, 0.295], [10.036, 5.265], [11.329, 5.84], [11.532, 5.383],
    [10.696, 5.012], [12.499, 0.955], [16.116, 2.563], [14.313, 6.619], [13.477, 6.248], [13.274, 6.705]]
  - [[8.435, 4.293], [5.073, 4.382], [5.087, 4.881], [7.949, 4.806], [8.028, 7.808], [8.528, 7.795]]
  - [[7.511, 17.535], [5.582, 18.293], [4.83, 16.379], [6.759, 15.621]]
  - [[6.602, 9.5], [6.789, 11.434], [5.428, 11.566], [5.241, 9.632]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 3017
  draw: 1
  path_lengths: [24.5]
  circle_kinds: []
  polygon_kinds: [U, C, L, post, post]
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
