# Generated world, family to_cluttered, seed 2009 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family to_cluttered --seed 2009 --count 1 --obstacles 7 --max-draws 50 --out DIR
name: gen_to_cluttered_2009
bounds: [-8.0, -6.0, 8.0, 6.0]
start: [0.0, 0.0, 0.0]
goals: [[6.0, 0.0], [6.0, -4.0], [-6.0, -4.0], [-6.0, 0.0], [-6.0, 4.0], [6.0, 4.0]]
goal_radius: 0.25
obstacles:
  circles: [[4.085, 0.0, 0.382], [-4.194, -2.796, 0.372], [-3.98, 0.0, 0.48], [2.01, -4.078, 0.316], [
      -0.153, 4.675, 0.318], [-5.963, -1.571, 0.335], [-2.852, -5.168, 0.342], [-1.481, -2.307, 0.391],
    [-3.316, 5.174, 0.437]]
  polygons:
  - [[3.761, -2.71], [3.832, -1.849], [2.971, -1.778], [2.9, -2.639]]
  - [[-4.078, 2.04], [-3.416, 2.087], [-3.255, 2.731], [-3.818, 3.083], [-4.327, 2.656]]
  - [[3.957, 3.321], [3.77, 2.678], [4.324, 2.302], [4.853, 2.712], [4.626, 3.342]]
  - [[7.678, -2.334], [7.151, -2.409], [7.226, -2.935], [7.753, -2.86]]
description:
  generator: uge_mpc_ros.world_gen
  family: to_cluttered
  seed: 2009
  draw: 1
  path_lengths: [6.2, 7.4, 9.2, 9.0, 9.1, 7.5]
  circle_kinds: [blocker, blocker, blocker, clutter, clutter, clutter, clutter, clutter, clutter]
  polygon_kinds: [blocker, blocker, blocker, clutter]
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
