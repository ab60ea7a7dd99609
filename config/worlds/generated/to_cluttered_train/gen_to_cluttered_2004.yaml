# Generated world, family to_cluttered, seed 2004 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family to_cluttered --seed 2004 --count 1 --obstacles 7 --max-draws 50 --out DIR
name: gen_to_cluttered_2004
bounds: [-8.0, -6.0, 8.0, 6.0]
start: [0.0, 0.0, 0.0]
goals: [[6.0, 0.0], [6.0, -4.0], [-6.0, -4.0], [-6.0, 0.0], [-6.0, 4.0], [6.0, 4.0]]
goal_radius: 0.25
obstacles:
  circles: [[-3.911, -2.608, 0.6], [4.253, 2.836, 0.445], [0.022, 4.57, 0.326], [7.326, 2.141, 0.32],
    [4.507, -5.307, 0.359], [-6.633, -5.447, 0.485], [1.216, -4.58, 0.388], [-1.239, -5.484, 0.437]]
  polygons:
  - [[3.481, -0.153], [3.957, -0.503], [4.438, -0.158], [4.258, 0.405], [3.667, 0.409]]
  - [[3.992, -1.922], [3.151, -2.15], [3.379, -2.991], [4.22, -2.763]]
  - [[-4.534, -0.685], [-3.625, -0.224], [-4.086, 0.685], [-4.995, 0.224]]
  - [[-3.837, 2.497], [-3.756, 1.976], [-3.236, 1.892], [-2.995, 2.361], [-3.367, 2.735]]
  - [[-7.876, 1.728], [-7.698, 1.283], [-7.22, 1.314], [-7.102, 1.778], [-7.507, 2.035]]
description:
  generator: uge_mpc_ros.world_gen
  family: to_cluttered
  seed: 2004
  draw: 1
  path_lengths: [6.2, 7.4, 9.0, 9.0, 9.1, 7.5]
  circle_kinds: [blocker, blocker, clutter, clutter, clutter, clutter, clutter, clutter]
  polygon_kinds: [blocker, blocker, blocker, blocker, clutter]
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
