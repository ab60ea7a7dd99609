# Generated world, family to_cluttered, seed 2005 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family to_cluttered --seed 2005 --count 1 --obstacles 7 --max-draws 50 --out DIR
name: gen_to_cluttered_2005
bounds: [-8.0, -6.0, 8.0, 6.0]
start: [0.0, 0.0, 0.0]
goals: [[6.0, 0.0], [6.0, -4.0], [-6.0, -4.0], [-6.0, 0.0], [-6.0, 4.0], [6.0, 4.0]]
goal_radius: 0.25
obstacles:
  circles: [[-3.532, -2.355, 0.567], [-4.424, 2.949, 0.591], [3.574, 2.383, 0.52], [2.049, 4.705, 0.475],
    [6.956, -2.082, 0.492], [-2.159, 5.189, 0.315], [2.34, -5.461, 0.481], [-0.623, 2.9, 0.488]]
  polygons:
  - [[4.643, 0.06], [4.017, 0.566], [3.51, -0.06], [4.137, -0.566]]
  - [[4.465, -2.579], [4.054, -2.039], [3.413, -2.262], [3.428, -2.941], [4.078, -3.137]]
  - [[-3.679, 0.594], [-4.517, -0.11], [-3.488, -0.484]]
  - [[-1.707, -5.178], [-1.69, -4.276], [-2.48, -4.712]]
  - [[-5.901, -5.355], [-6.33, -4.958], [-6.727, -5.388], [-6.297, -5.785]]
description:
  generator: uge_mpc_ros.world_gen
  family: to_cluttered
  seed: 2005
  draw: 1
  path_lengths: [6.3, 7.5, 9.0, 9.0, 9.3, 7.4]
  circle_kinds: [blocker, blocker, blocker, clutter, clutter, clutter, clutter, clutter]
  polygon_kinds: [blocker, blocker, blocker, clutter, clutter]
  params:
    family: to_cluttered
    bounds: [-8.0, -6.0, 8.0, 6.0]
    start: [0.0, 0.0, 0.0]
    goals:
    - [6.0, 0.0]
    - [6.0, -4.0]
    - [-6.0, -4.0]
    - [-6.0, 0.0]
    - [-6.0, 4.0]
    - [6.0, 4.0]
    obstacles: 7
    posts: 0
    start_clear: 2.0
    goal_clear: 1.0
    min_gap: 1.3
    feasible_margin: 0.1
    feasible_length: 16.0
    max_draws: 50
    wall: 0.5
