# The LiDAR model on the filter's own map as it was at stop 24, for comparing: loaded over
# config/localization.yaml with
# localization_params:=$(find entropy_explorer)/config/lidar_no_frontier.yaml. Every beam is
# scored, also those ending at the edge of the map, where a particle lagging behind the robot
# fits better than one at the true pose (README, "Localization that holds").
lidar:
  frontier_radius_m: 0.0
