# MPC benchmark 4: two staggered L corners along the diagonal, each a pocket facing the start,
# with a 3-4 m passage at either end and a post between them.
name: mpc_4
bounds: [0.0, 0.0, 20.0, 20.0]
start: [2.0, 2.0, 1.5707963]
goals: [[18.0, 18.0]]
goal_radius: 0.25
obstacles:
  circles:
    - [11.0, 6.0, 0.6]
    - [6.0, 12.0, 0.6]
  polygons:
    - [[3.0, 8.0], [8.0, 8.0], [8.0, 4.0], [8.5, 4.0], [8.5, 8.5], [3.0, 8.5]]
    - [[9.0, 14.0], [14.0, 14.0], [14.0, 9.0], [14.5, 9.0], [14.5, 14.5], [9.0, 14.5]]
