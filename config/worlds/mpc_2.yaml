# MPC benchmark 2: the start sits in a C-shaped pocket that opens east below its arm (3 m gap),
# so heading north or straight at the goal runs into walls; near the goal an L forms a corner
# that faces the start, to be passed on either side.
name: mpc_2
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: []
  polygons:
    # C over the start: roof y in [6, 6.5] from the west wall, arm down to y = 3
    - [[0.0, 6.0], [5.0, 6.0], [5.0, 3.0], [5.5, 3.0], [5.5, 6.5], [0.0, 6.5]]
    # L before the goal: its inner corner at (15, 15.5) faces south-west
    - [[8.0, 15.5], [15.0, 15.5], [15.0, 8.0], [15.5, 8.0], [15.5, 16.0], [8.0, 16.0]]
    - [[9.5, 4.0], [11.5, 4.0], [11.5, 6.0], [9.5, 6.0]]
