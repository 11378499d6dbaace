# A loop through beacon_field, counter-clockwise from the start (8, 2), clear of both
# obstacles (the square at [5, 6]^2 and the triangle near (11, 10.5)) and >= 1.5 m from walls.
waypoints:
  - [13.0, 3.5]
  - [14.0, 9.0]
  - [13.0, 13.5]
  - [8.0, 14.0]
  - [3.0, 12.0]
  - [2.5, 7.0]
  - [4.0, 3.5]
  - [8.0, 2.0]
loops: 2
