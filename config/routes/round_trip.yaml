# A counter-clockwise loop around the block in round_trip, through the middle of its 1.5 m gaps
# to the left and top walls. The corners (0.75, 7.25) and (0.75, 5.0) keep every leg at least
# 0.5 m from the block's corners: the straight leg (2.5, 7.3) -> (0.75, 5.75) of the first
# version passed 0.06 m from the corner (1.5, 6.5), less than the robot radius, and the robot
# stuck there.
waypoints:
  - [5.0, 4.2]
  - [5.0, 7.2]
  - [2.5, 7.25]
  - [0.75, 7.25]
  - [0.75, 5.0]
  - [2.5, 3.0]
loops: 2
