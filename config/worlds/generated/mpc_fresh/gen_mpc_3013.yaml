# Generated world, family mpc, seed 3013 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 3013 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_3013
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[2.104, 11.79, 0.749]]
  polygons:
  - [[12.727, 9.141], [9.956, 10.284], [10.006, 13.281], [7.392, 14.358], [7.583, 14.82], [10.511, 13.613],
    [10.461, 10.616], [13.232, 9.474], [13.179, 6.307], [12.679, 6.315]]
  - [[7.565, 10.258], [10.916, 6.687], [8.485, 4.407], [8.143, 4.771], [10.209, 6.71], [7.543, 9.551],
    [5.477, 7.612], [5.135, 7.977]]
  - [[15.632, 10.249], [18.319, 14.708], [18.748, 14.45], [16.318, 10.419], [18.823, 8.909], [18.565,
      8.481]]
  - [[10.612, 0.52], [12.478, 1.591], [11.461, 3.362], [9.595, 2.291]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 3013
  draw: 1
  path_lengths: [26.3]
  circle_kinds: [post]
  polygon_kinds: [zigzag, U, L, post]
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
