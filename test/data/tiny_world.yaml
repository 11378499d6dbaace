# Uses tiny_map.pgm; boundary is the image extent [0, 4] x [0, 3].
name: tiny
image: {file: tiny_map.pgm, resolution: 1.0, origin: [0.0, 0.0], occupied_thresh: 0.65, free_thresh: 0.196, negate: 0}
start: [1.5, 1.5]
beacons:
  - [0.5, 2.5]
