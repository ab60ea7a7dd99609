# Generated world, family mpc, seed 2008 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 2008 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_2008
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[16.112, 14.585, 0.472], [13.586, 8.048, 0.649]]
  polygons:
  - [[9.733, 12.295], [12.565, 10.586], [12.307, 10.158], [9.903, 11.609], [6.732, 6.354], [6.304, 6.612]]
  - [[16.45, 10.416], [19.149, 8.156], [17.004, 5.364], [19.704, 3.104], [17.412, 0.122], [17.015, 0.427],
    [19.015, 3.029], [16.315, 5.289], [18.461, 8.08], [15.761, 10.341], [18.053, 13.322], [18.449, 13.018]]
  - [[5.566, 11.199], [5.181, 14.408], [7.934, 16.1], [7.567, 19.15], [8.064, 19.21], [8.469, 15.842],
    [5.715, 14.15], [6.101, 10.941], [3.211, 9.164], [2.95, 9.59]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 2008
  draw: 1
  path_lengths: [23.6]
  circle_kinds: [post, post]
  polygon_kinds: [L, zigzag, zigzag]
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
