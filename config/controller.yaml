# Controller nodelet defaults (SPEC section 6 "PD controller"). Units are in the names. Loaded
# into the controller's private namespace; the launch argument `controller` overrides the type.
controller: pd                # pd | open_loop
pd:
  kp: 1.0                     # 1/s
  kd: 0.1                     # kp dt + kd <= 1: no overshoot at dt = 0.1 s
  max_speed_mps: 1.0          # v_max, |u| is clamped to it
  waypoint_tolerance_m: 0.2   # advance to the next waypoint when closer than this
open_loop:
  nominal_speed_mps: 1.0      # speed along the path, by timing alone
first_step_dt_s: 0.1          # dt of the first command (the simulator's dt_s)
sync_queue_size: 10           # ExactTime queue of pose + plan
map_frame: map
base_frame: base_link         # frame_id of cmd_vel_stamped
