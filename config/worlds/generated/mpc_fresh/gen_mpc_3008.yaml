# Generated world, family mpc, seed 3008 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family mpc --seed 3008 --count 1 --obstacles 3 --posts 2 --max-draws 50 --out DIR
name: gen_mpc_3008
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: [[12.069, 9.823, 0.555], [17.522, 10.165, 0.636]]
  polygons:
  - [[11.123, 6.799], [8.048, 6.06], [7.389, 9.153], [4.314, 8.415], [3.602, 11.759], [4.091, 11.863],
    [4.697, 9.021], [7.771, 9.759], [8.43, 6.666], [11.505, 7.404], [12.217, 4.061], [11.728, 3.957]]
  - [[4.053, 16.111], [6.369, 18.401], [8.746, 15.809], [8.377, 15.471], [6.352, 17.68], [4.036, 15.39],
    [1.659, 17.982], [2.028, 18.32]]
  - [[15.301, 19.508], [15.769, 13.202], [11.978, 12.921], [11.941, 13.419], [15.234, 13.663], [14.84,
      18.972], [11.547, 18.728], [11.51, 19.227]]
description:
  generator: uge_mpc_ros.world_gen
  family: mpc
  seed: 3008
  draw: 1
  path_lengths: [27.3]
  circle_kinds: [post, post]
  polygon_kinds: [zigzag, zigzag, U]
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
