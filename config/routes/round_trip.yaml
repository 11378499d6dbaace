# A counter-clockwise loop around the block in round_trip (its 1.5 m gaps to the walls).
waypoints:
  - [5.0, 4.2]
  - [5.0, 7.2]
  - [2.5, 7.3]
  - [0.75, 5.75]
  - [2.5, 3.0]
loops: 2
