# An office floor from an occupancy image in map_server form (drawn by
# scripts/draw_office_map.py): 24 x 16 m building, 0.05 m/pixel, grey unknown margin of 1 m
# around it. Unknown pixels count as solid, so the building is a closed world; the boundary is
# the image extent [-1, 25] x [-1, 17]. Four offices below a 2.35 m corridor, three rooms above,
# doorways 1.4 m wide.
name: office
image: {file: office.pgm, resolution: 0.05, origin: [-1.0, -1.0, 0.0], occupied_thresh: 0.65, free_thresh: 0.196, negate: 0}
start: [2.0, 7.75]
beacons:
  - [0.6, 3.0]
  - [9.0, 0.6]
  - [15.0, 5.5]
  - [23.4, 3.0]
  - [12.0, 7.75]
  - [22.5, 7.75]
  - [0.6, 12.0]
  - [6.0, 15.4]
  - [12.0, 10.0]
  - [20.0, 15.4]
  - [23.4, 11.0]
random_beacons: {count: 3, seed: 5, min_wall_distance: 0.4}
