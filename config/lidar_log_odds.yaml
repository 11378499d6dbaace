# The LiDAR model on the filter's own map as it was up to stop 23, for comparing: loaded over
# config/localization.yaml with
# localization_params:=$(find entropy_explorer)/config/lidar_log_odds.yaml. A map of 0.1 m
# cells, 30 beams with sigma_hit 0.1 m, obstacles are the cells with log-odds >=
# occupied_log_odds, every endpoint off the known cells scores as if 0.2 m from an obstacle, and
# every beam is scored. On the beaconless worlds the estimate drifts more with it (README,
# "Localization that holds").
lidar:
  beams: 30
  sigma_hit_m: 0.1
  obstacle_hits: 0
  unknown_distance_m: 0.2
  frontier_radius_m: 0.0
  fill_ray_gaps: false
  map_resolution_m: 0.1
