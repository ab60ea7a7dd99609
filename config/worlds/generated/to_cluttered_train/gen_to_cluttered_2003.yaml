# Generated world, family to_cluttered, seed 2003 (kept at draw 1: the feasibility search passed).
# uge-mpc worlds generate --family to_cluttered --seed 2003 --count 1 --obstacles 7 --max-draws 50 --out DIR
name: gen_to_cluttered_2003
bounds: [-8.0, -6.0, 8.0, 6.0]
start: [0.0, 0.0, 0.0]
goals: [[6.0, 0.0], [6.0, -4.0], [-6.0, -4.0], [-6.0, 0.0], [-6.0, 4.0], [6.0, 4.0]]
goal_radius: 0.25
obstacles:
  circles: [[3.751, 0.0, 0.466], [-3.577, 0.0, 0.514], [-3.47, 2.313, 0.352], [0.336, 5.116, 0.403], [
      7.057, 5.195, 0.475], [6.321, -2.5, 0.403], [6.647, 2.302, 0.396], [-2.467, 4.702, 0.433], [4.99,
      -5.376, 0.469]]
  polygons:
  - [[4.13, -2.504], [3.864, -1.971], [3.276, -2.06], [3.178, -2.647], [3.706, -2.921]]
  - [[-3.645, -3.105], [-3.87, -2.25], [-4.726, -2.475], [-4.5, -3.331]]
  - [[2.944, 1.627], [4.049, 2.183], [3.016, 2.862]]
  - [[-6.748, 3.109], [-7.204, 3.039], [-7.278, 2.584], [-6.868, 2.373], [-6.541, 2.698]]
description:
  generator: uge_mpc_ros.world_gen
  family: to_cluttered
  seed: 2003
  draw: 1
  path_lengths: [6.2, 7.4, 9.0, 8.9, 9.1, 7.4]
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
