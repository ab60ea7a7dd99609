# Generated world, family mpc, seed 3016 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 3016 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_3016
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[9.054, 8.463, 0.53]]
  polygons:
  - [[13.842, 14.646], [16.272, 8.457], [15.806, 8.275], [13.559, 13.998], [9.01, 12.212], [8.827, 12.677]]
  - [[10.468, 16.681], [11.982, 18.998], [14.171, 17.305], [15.537, 19.395], [15.955, 19.122], [14.294,
      16.578], [12.104, 18.271], [10.591, 15.954], [8.187, 17.813], [8.493, 18.208]]
  - [[15.272, 1.909], [15.113, 4.959], [18.125, 4.452], [17.982, 7.19], [18.482, 7.216], [18.656, 3.856],
    [15.645, 4.362], [15.803, 1.312], [12.485, 1.871], [12.567, 2.364]]
  - [[6.601, 13.496], [5.767, 14.87], [4.825, 14.298], [5.659, 12.924]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 3016
  draw: 1
  path_lengths: [23.9]
  circle_kinds: [post]
  polygon_kinds: [L, zigzag, zigzag, post]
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
