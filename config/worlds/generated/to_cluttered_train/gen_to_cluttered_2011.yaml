# Generated world, family to_cluttered, seed 2011 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family to_cluttered --seed 2011 --count 1 --obstacles 7 --max-draws 50 --out DIR
name: gen_to_cluttered_2011
bounds: [-8.0, -6.0, 8.0, 6.0]
start: [0.0, 0.0, 0.0]
goals: [[6.0, 0.0], [6.0, -4.0], [-6.0, -4.0], [-6.0, 0.0], [-6.0, 4.0], [6.0, 4.0]]
goal_radius: 0.25
obstacles:
  circles: [[-3.697, -2.464, 0.418], [-4.304, 2.87, 0.414], [-0.373, 3.452, 0.358], [3.955, 5.085, 0.303],
    [0.234, -2.558, 0.446]]
  polygons:
  - [[3.845, -0.404], [4.42, -0.388], [4.582, 0.165], [4.107, 0.489], [3.652, 0.138]]
  - [[4.208, -2.26], [3.155, -1.904], [3.373, -2.994]]
  - [[-4.007, -0.251], [-4.043, 0.299], [-4.576, 0.435], [-4.871, -0.03], [-4.519, -0.454]]
  - [[4.019, 2.549], [3.268, 2.689], [3.523, 1.969]]
  - [[3.609, -5.903], [4.014, -5.644], [3.893, -5.18], [3.414, -5.151], [3.239, -5.598]]
  - [[5.623, 2.267], [5.491, 1.539], [6.187, 1.789]]
  - [[-6.983, 2.061], [-6.557, 1.536], [-6.316, 2.167]]
  - [[1.191, -4.376], [1.405, -4.959], [2.026, -4.935], [2.195, -4.338], [1.679, -3.992]]
description:
  generator: uge_mpc_ros.world_gen
  family: to_cluttered
  seed: 2011
  draw: 1
  path_lengths: [6.3, 7.5, 10.6, 9.0, 9.2, 7.3]
  circle_kinds: [blocker, blocker, clutter, clutter, clutter]
  polygon_kinds: [blocker, blocker, blocker, blocker, clutter, clutter, clutter, clutter]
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
