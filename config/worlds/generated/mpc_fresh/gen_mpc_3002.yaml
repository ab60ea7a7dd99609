# Generated world, family mpc, seed 3002 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 3002 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_3002
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[17.362, 15.158, 0.514]]
  polygons:
  - [[8.303, 11.882], [10.543, 15.246], [15.515, 11.937], [13.276, 8.572], [12.047, 9.39], [12.324, 9.806],
    [13.136, 9.265], [14.822, 11.797], [10.682, 14.553], [8.996, 12.021], [9.809, 11.48], [9.532, 11.063]]
  - [[6.387, 12.359], [7.299, 5.992], [3.519, 5.45], [3.449, 5.945], [6.733, 6.416], [5.963, 11.794],
    [2.678, 11.323], [2.607, 11.818]]
  - [[19.576, 7.758], [19.277, 3.827], [16.304, 4.053], [16.341, 4.552], [18.816, 4.364], [19.039, 7.297],
    [16.564, 7.485], [16.602, 7.984]]
  - [[12.591, 5.799], [13.268, 6.63], [12.456, 7.293], [11.778, 6.462]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 3002
  draw: 1
  path_lengths: [25.1]
  circle_kinds: [post]
  polygon_kinds: [C, U, U, post]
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
