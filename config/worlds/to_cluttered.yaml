# Trajectory-optimisation benchmark, cluttered (paper Table I, "Cluttered").
# One circle sits on each straight line from the start to a goal, plus scattered clutter;
# every goal keeps >= 1 m and the start ~2 m of free space (the straight warm start is free),
# and the gaps between circles are >= 1.3 m so that detours exist on both sides; and each goal is reachable by the
# truck (min turning radius 0.866 m) within 16 m (4 s at 4 m/s): see test_worlds_feasible.py.
name: to_cluttered
bounds: [-8.0, -6.0, 8.0, 6.0]
start: [0.0, 0.0, 0.0]
goals: [[6.0, 0.0], [6.0, -4.0], [-6.0, -4.0], [-6.0, 0.0], [-6.0, 4.0], [6.0, 4.0]]
goal_radius: 0.25
obstacles:
  circles:
    # on the direct routes, in goal order (each centre lies on the start-goal line)
    - [3.6, 0.0, 0.5]
    - [4.2, -2.8, 0.5]
    - [-3.9, -2.6, 0.5]
    - [-3.6, 0.0, 0.6]
    - [-3.9, 2.6, 0.5]
    - [4.2, 2.8, 0.5]
    # clutter, off the start's turning circles
    - [0.8, 3.3, 0.4]
    - [0.2, -3.4, 0.5]
    - [-1.8, -4.6, 0.4]
    - [-6.5, 1.8, 0.35]
    - [1.8, -4.2, 0.45]
    - [4.5, 4.8, 0.4]
    - [5.8, -1.8, 0.35]
  polygons: []
