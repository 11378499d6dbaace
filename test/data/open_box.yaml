# A 10 x 10 m box with one obstacle and three beacons, for simulator tests.
name: open_box
boundary: {min: [0.0, 0.0], max: [10.0, 10.0]}
start: [2.0, 2.0]
obstacles:
  - [[6.0, 6.0], [8.0, 6.0], [8.0, 8.0], [6.0, 8.0]]
beacons:
  - [1.0, 1.0]
  - [5.0, 2.0]
  - [9.0, 9.0]
