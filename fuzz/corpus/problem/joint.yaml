robot:
  type: scara
trajectory:
  space: joint
  waypoints:
    - {q: [0, -1, 0.5, 0], t: 0}
    - {q: [0.5, -0.5, 0.6, 1], t: 1}
