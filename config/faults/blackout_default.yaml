# Beacon blackout on config/worlds/default.yaml: the camera sees no beacon from 30 s to 60 s,
# so the localization has the LiDAR and odometry only.
# roslaunch entropy_explorer explore.launch faults:=blackout_default results:=/tmp/blackout.json
faults:
  - {kind: beacon_blackout, from_s: 30.0, to_s: 60.0}
