# An open 16 x 16 m area with two small obstacles and many beacons: 12 listed plus 4 placed
# by random_beacons (deterministic from its seed, >= 0.5 m from every wall).
name: beacon_field
boundary: {min: [0.0, 0.0], max: [16.0, 16.0]}
start: [8.0, 2.0]
obstacles:
  - [[5.0, 5.0], [6.0, 5.0], [6.0, 6.0], [5.0, 6.0]]
  - [[10.0, 10.0], [11.5, 10.2], [10.6, 11.4]]
beacons:
  - [2.0, 2.0]
  - [8.0, 0.8]
  - [14.0, 2.0]
  - [1.0, 8.0]
  - [4.5, 8.5]
  - [8.0, 8.0]
  - [11.5, 7.0]
  - [15.0, 8.0]
  - [2.0, 14.0]
  - [8.0, 15.2]
  - [14.0, 14.0]
  - [12.5, 12.0]
random_beacons: {count: 4, seed: 16, min_wall_distance: 0.5}
