# Demo route on the default world (map frame, metres): east along the corridor, into the
# lower-middle office and back, through the upper-right room and the doorway between the upper
# rooms, back down to the corridor and home.
waypoints:
  - [5.0, 7.2]
  - [10.2, 7.2]
  - [10.2, 4.5]
  - [10.2, 7.2]
  - [14.7, 7.2]
  - [14.7, 10.5]
  - [11.5, 11.7]
  - [8.5, 11.7]
  - [5.7, 10.0]
  - [5.7, 7.2]
  - [1.5, 7.2]
loops: 1
