# The LiDAR model on the filter's own map as it was at stop 24, for comparing: loaded over
# config/localization.yaml with
# localization_params:=$(find entropy_explorer)/config/lidar_coarse.yaml. A map of 0.1 m
# cells, 30 beams with sigma_hit 0.1 m, and every beam scored, also those ending at the edge of
# the map, where a particle lagging behind the robot fits better than one at the true pose
# (README, "Localization that holds").
lidar:
  beams: 30
  sigma_hit_m: 0.1
  unknown_distance_m: 0.1
  frontier_radius_m: 0.0
  fill_ray_gaps: false
  map_resolution_m: 0.1
