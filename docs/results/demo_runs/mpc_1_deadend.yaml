# mpc_1 with the start of the demo seed 13 dead end: 0.12 m from the outer side of the left arm, facing it (H3).
# MPC benchmark 1: a cup across the straight line start -> goal, opening towards the start.
# The U (7 m wide inside, 5 m deep, 0.5 m walls) is rotated 45 deg about (10.5, 10.5);
# two blocks narrow the ways round it.
name: mpc_1_deadend
bounds: [0.0, 0.0, 20.0, 20.0]
start: [6.456, 13.201, -0.7854]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: []
  polygons:
    - [[11.207, 5.550], [15.096, 9.439], [9.439, 15.096], [5.550, 11.207],
       [5.904, 10.854], [9.439, 14.389], [14.389, 9.439], [10.854, 5.904]]
    - [[16.5, 3.0], [18.5, 3.0], [18.5, 6.0], [16.5, 6.0]]
    - [[3.0, 16.5], [6.0, 16.5], [6.0, 18.5], [3.0, 18.5]]
