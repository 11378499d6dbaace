# The LiDAR model on the filter's own map as it was up to stop 23, for comparing: loaded over
# config/localization.yaml with
# localization_params:=$(find entropy_explorer)/config/lidar_log_odds.yaml. Obstacles are the
# cells with log-odds >= occupied_log_odds, and every endpoint off the known cells scores as if
# 0.2 m from an obstacle, and every beam is scored. On the beaconless worlds the estimate drifts more with it (README,
# "Localization that holds").
lidar:
  obstacle_hits: 0
  unknown_distance_m: 0.2
  frontier_radius_m: 0.0
