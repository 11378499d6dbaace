# Simulator defaults (SPEC section 6). Units are in the names. Loaded into the simulator
# nodelet's private namespace; launch arguments override world_file, seed, real_time_factor,
# lockstep and max_sim_time_s.
dt_s: 0.1                     # sim seconds per step
control_noise_std_mps: 0.1    # sigma_u of the plant's control noise
robot_radius_m: 0.1           # swept-disc collision radius
max_command_speed_mps: 5.0    # faster cmd_vel messages are rejected and counted
lidar:
  num_rays: 120               # over 360 degrees, starting at -pi
  min_range_m: 0.1
  max_range_m: 5.0
  range_noise_std_m: 0.02
camera:
  range_m: 10.0               # beacons further away, or behind walls, are not seen
  noise_std_m: 0.1            # sigma_c of each relative position
watchdog_timeout_s: 0.5       # wall seconds without a command before a step is re-sent
watchdog_max_resends: 20      # then the step advances with a zero command (warned, counted)
startup_timeout_s: 30.0       # wall seconds to wait for a cmd_vel publisher in lockstep
startup_settle_s: 1.0         # then wall seconds for the other nodelets to connect before step 0
step_listeners:               # off-ring listeners acking on simulator/step_ack (std_msgs/Header)
  max_lag_steps: 20           # the simulator stays at most this many steps ahead of each
  timeout_s: 5.0              # wall seconds one may hold the simulator before it is dropped
remote_subscribers:           # nodes outside the manager (rosbag record, rostopic, RViz), not acking
  pace: true                  # publish a step only while each has read all but max_lag_messages
  max_lag_messages: 10        # per link; rosbag record drops beyond its queue of 100
  timeout_s: 5.0              # wall seconds one may hold the simulator before it is ignored
start_time_s: 1.0             # sim time of step 0 (tf treats stamp 0 as "latest")
command_timeout_s: 0.5        # free-running: a command older than this (sim s) decays to zero
