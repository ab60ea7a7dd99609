# MPC benchmark 3: a wall across the map with one 4 m door that continues as a corridor.
# An L-shaped lip under the wall makes a corner pocket on the straight line start -> goal;
# the way out is back south, east along the wall, then north through the door corridor.
name: mpc_3
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles: []
  polygons:
    # west wall part with the lip hanging down at x in [10, 10.5]
    - [[0.0, 9.0], [10.0, 9.0], [10.0, 4.0], [10.5, 4.0], [10.5, 9.0], [13.0, 9.0],
       [13.0, 13.0], [12.5, 13.0], [12.5, 9.5], [0.0, 9.5]]
    # east wall part; door and corridor between x = 13 and x = 17
    - [[17.0, 9.0], [20.0, 9.0], [20.0, 9.5], [17.5, 9.5], [17.5, 13.0], [17.0, 13.0]]
    - [[5.0, 12.5], [8.0, 12.5], [8.0, 15.5], [5.0, 15.5]]
