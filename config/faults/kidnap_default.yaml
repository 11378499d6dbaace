# Kidnap on config/worlds/default.yaml: at 60 s the true robot is put in the corridor at
# (12, 8), 0.4 m below its upper wall; odometry is not told. Files here are named
# <name>_<world>.yaml after the world they are checked against (a kidnap target must be free).
# roslaunch entropy_explorer explore.launch faults:=kidnap_default results:=/tmp/kidnap.json
faults:
  - {kind: kidnap, at_s: 60.0, to: [12.0, 8.0]}
