# Per-step report of the controller nodelet, stamped t_k like `cmd_vel_stamped` (topic
# controller/status).
Header header
bool has_map                     # a `map` has arrived: commands are guarded against it
uint32 path_poses                # poses of the plan being followed
uint32 waypoint_index            # the waypoint driven to (= path_poses when done)
float64 clearance_m              # estimated position to the nearest mapped obstacle; +inf = none
float64 speed_limit_mps          # the clearance speed limit at this step
# What the guard did to this step's command: "none", "slowed", "slid", "stopped".
string guard_action
bool guard_backed_off_now        # inside the margin: the command got an outward component
float64 guard_scale              # |command sent| / |command after the speed limit|
uint32 guarded_commands          # non-zero PD commands checked against a map so far
uint32 guard_interventions       # of which changed by the guard (slowed, slid, stopped or
                                 # backed off; each command counted once)
uint32 guard_slowed
uint32 guard_slid
uint32 guard_stopped
uint32 guard_backed_off
uint32 speed_limited             # commands shortened by the clearance speed limit
uint32 rejected_messages         # pose / plan / map / scan messages refused
# The scan guard (~scan_guard/*, after the map's): a scan guarded this step, the clearance to its
# nearest return, what it did ("none", "slowed", "slid", "stopped"), and its counts so far.
bool has_scan
float64 scan_clearance_m
string scan_guard_action
uint32 scan_guarded_commands
uint32 scan_guard_interventions
uint32 scan_guard_stopped
# The hold while the localization recovers (~recovery_hold/*): this step's command is zero
# because localization/status of the step said `recovering`; steps held so far; losses of track
# (`recovering` after `tracking`) seen so far. All false / 0 with recovery_hold/enabled false.
bool held_for_recovery
uint32 recovery_hold_steps
uint32 recovery_hold_episodes
