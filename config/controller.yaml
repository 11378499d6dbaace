# Controller nodelet defaults (SPEC section 6 "PD controller", section 9 "Safe following"). Units
# are in the names. Loaded into the controller's private namespace; the launch argument
# `controller` overrides the type.
controller: pd                # pd | open_loop
pd:
  kp: 1.0                     # 1/s
  kd: 0.1                     # kp dt + kd <= 1: no overshoot at dt = 0.1 s
  max_speed_mps: 1.0          # v_max, |u| is clamped to it
  # progress: next waypoint once the robot's projection on the segment ending at the waypoint
  # has passed it, or when |e| < waypoint_tolerance_m. tolerance: only |e| < waypoint_tolerance_m
  # (the report's rule, 0.2 m). The chord to the next waypoint cuts a corner by at most the
  # tolerance: 0.2 m cuts the corners of plans into the guard's margin, 0.05 m hardly at all, at
  # the price of slowing down at every corner (the PD command falls towards kp * 0.05 m/s):
  # on office and maze, seeds 0-5, 0.05 m took 1.2-1.4x the time to 95 % coverage of 0.2 m.
  advance: progress
  waypoint_tolerance_m: 0.05  # m
  # Without a path (before the first, after the last waypoint): true = hold the position where
  # the robot became idle (u = kp e towards it); false = command zero (the report's rule). The
  # plant's control noise moves a robot at zero command too (a random walk of about 0.1 m in 10 s).
  hold_position: true
# Speed limit by clearance and the last guard of PD commands, against the latest `map` (the
# mapped obstacles only). clearance = distance from the estimated position to the nearest
# mapped obstacle cell's face (distance transform of the map's occupied cells).
safety:
  enabled: true               # false: PD commands pass unchanged (the report's controller)
  robot_radius_m: 0.1         # m, the simulator's robot_radius_m
  occupied_threshold: 0.5     # a known cell is an obstacle when P(occupied) > this
  slow_clearance_m: 0.15      # m; at or below: speed limit = min_speed_mps
  full_speed_clearance_m: 0.35 # m; at or above: pd/max_speed_mps; linear in between
  min_speed_mps: 0.4          # m/s, speed limit at slow_clearance_m
  guard_margin_m: 0.1         # m; the swept disc has radius robot_radius_m + this
  guard_horizon_steps: 5      # the command is checked over this many steps of dt (0.5 s)
  guard_halvings: 3           # tries 1/2, 1/4, 1/8 of the command, then slides, then stops
# The same guard (swept disc, halving, sliding, backing out) against the step's own LiDAR returns,
# after the map's (PD with safety enabled only). The map guard works at the estimated position; a
# robot whose estimate is off drives into walls the map has elsewhere, the scan sees them where
# they are. A last resort against contact: a smaller margin and horizon than the map guard's.
scan_guard:
  enabled: true
  resolution_m: 0.05          # m, cells of the local obstacle grid built from the returns
  radius_m: 1.5               # m, half side of that grid (beyond the guard's reach)
  margin_m: 0.03              # m; the swept disc has radius safety/robot_radius_m + this
  horizon_steps: 2            # the command is checked over this many steps of dt (0.2 s)
  speed_limit: false          # true: the clearance speed limit from the scan too (else the map's alone)
open_loop:
  nominal_speed_mps: 1.0      # speed along the path, by timing alone
# Hold still while localization/status says `recovering` (the estimate is wrong, and so is every
# command steered by it). Off by default: on the kidnap seeds 0-29 it cut FastSLAM's collisions
# from 85 to 25, but the Kalman mapper then recovered within 15 s on 27 seeds instead of 30
# (standing still, the filter sees one view only). README, "Localization that holds". Enabled,
# the controller syncs localization/status with pose and plan by exact stamp.
recovery_hold:
  enabled: false
  max_hold_s: 15.0            # s of sim time per loss of track (recovering after tracking); 0 = no limit
first_step_dt_s: 0.1          # dt of the first command (the simulator's dt_s)
sync_queue_size: 10           # ExactTime queue of pose + plan (+ localization/status)
map_frame: map
base_frame: base_link         # frame_id of cmd_vel_stamped
