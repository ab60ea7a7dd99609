# Generated world, family mpc, seed 2009 (kept at draw 2: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 2009 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_2009
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[5.855, 6.586, 0.466]]
  polygons:
  - [[10.778, 12.749], [13.55, 10.737], [13.256, 10.333], [10.889, 12.051], [8.611, 8.912], [8.206, 9.206]]
  - [[11.72, 2.54], [8.556, 4.11], [8.778, 4.558], [11.494, 3.21], [13.553, 7.361], [14.001, 7.139]]
  - [[7.25, 12.941], [3.088, 17.113], [3.442, 17.467], [7.251, 13.648], [11.49, 17.876], [11.843, 17.522]]
  - [[17.415, 4.432], [16.884, 5.296], [15.224, 4.277], [15.754, 3.413]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 2009
  draw: 2
  path_lengths: [23.4]
  circle_kinds: [post]
  polygon_kinds: [L, L, L, post]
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
