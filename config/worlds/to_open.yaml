# Trajectory-optimisation benchmark, obstacle-free (paper Table I, "Open").
# The paper's "8x8 m" cannot hold goals at x = +-6, so the bounds are 16 x 12 m.
name: to_open
bounds: [-8.0, -6.0, 8.0, 6.0]
start: [0.0, 0.0, 0.0]
goals: [[6.0, 0.0], [6.0, -4.0], [-6.0, -4.0], [-6.0, 0.0], [-6.0, 4.0], [6.0, 4.0]]
goal_radius: 0.25
obstacles:
  circles: []
  polygons: []
