# Trajectory-optimisation benchmark, cluttered (paper Table I, "Cluttered").
# One circle sits on each straight line from the start to a goal, plus scattered clutter;
# every goal keeps >= 1 m and the start ~1.2 m of free space, and each goal is reachable by the
# truck (min turning radius 0.866 m) within 16 m (4 s at 4 m/s): see test_worlds_feasible.py.
name: to_cluttered
bounds: [-8.0, -6.0, 8.0, 6.0]
start: [0.0, 0.0, 0.0]
goals: [[6.0, 0.0], [6.0, -4.0], [-6.0, -4.0], [-6.0, 0.0], [-6.0, 4.0], [6.0, 4.0]]
goal_radius: 0.25
obstacles:
  circles:
    # on the direct routes, in goal order
    - [3.0, 0.0, 0.6]
    - [3.3, -2.2, 0.5]
    - [-3.0, -2.0, 0.6]
    - [-3.2, 0.2, 0.7]
    - [-2.7, 1.8, 0.5]
    - [3.0, 2.0, 0.5]
    # clutter
    - [1.0, 2.6, 0.4]
    - [0.0, -2.5, 0.5]
    - [4.8, -1.6, 0.4]
    - [-5.0, 2.2, 0.4]
    - [-1.5, -3.8, 0.5]
    - [5.2, 2.4, 0.3]
    - [-4.8, -1.2, 0.35]
    - [1.8, -4.2, 0.45]
    - [4.5, 4.8, 0.4]
  polygons: []
