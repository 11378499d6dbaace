# One 10 x 8 m room with a 2 x 1.5 m block near its top-left corner, for driving a loop
# around the block and closing it (1.5 m gaps to the left and top walls).
# The loop in config/routes/round_trip.yaml, counter-clockwise from the start, keeps >= 0.5 m
# from the block's corners: (5.0, 4.2) (5.0, 7.2) (2.5, 7.25) (0.75, 7.25) (0.75, 5.0) (2.5, 3.0)
name: round_trip
boundary: {min: [0.0, 0.0], max: [10.0, 8.0]}
start: [2.5, 3.0]
obstacles:
  - [[1.5, 5.0], [3.5, 5.0], [3.5, 6.5], [1.5, 6.5]]
beacons:
  - [0.5, 0.5]
  - [5.0, 0.5]
  - [9.5, 0.5]
  - [9.5, 4.0]
  - [9.5, 7.5]
  - [5.0, 7.5]
  - [0.5, 7.5]
  - [0.5, 4.0]
  - [6.0, 4.0]
