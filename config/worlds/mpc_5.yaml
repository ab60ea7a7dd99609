# MPC benchmark 5: a small cup mid-way, and the goal inside a C that opens to the north-west
# (3.5 m gap under the top wall): the direct approach from the south-west is walled off.
name: mpc_5
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: []
  polygons:
    # cup opening south-west, inner corner at (10, 10)
    - [[4.5, 10.0], [10.0, 10.0], [10.0, 4.5], [10.5, 4.5], [10.5, 10.5], [4.5, 10.5]]
    # C round the goal: wall south of it from the east wall, then north up to y = 16.5
    - [[20.0, 14.0], [20.0, 14.5], [14.0, 14.5], [14.0, 16.5], [13.5, 16.5], [13.5, 14.0]]
    - [[15.0, 5.0], [17.0, 5.0], [17.0, 8.0], [15.0, 8.0]]
