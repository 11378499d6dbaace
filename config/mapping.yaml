# Mapping nodelet defaults (SPEC section 6). Units are in the names. Loaded into the mapping
# nodelet's private namespace; launch arguments override world_file, frames and saving.

# Grid extent: world_file (set by the launch file) bounds the grid to the world's boundary plus
# margin_m. Without a world, bounds_min / bounds_max ([x, y] in the fixed frame) do, and without
# both the grid grows to fit the data (real robots, bags).
# bounds_min: [0.0, 0.0]
# bounds_max: [20.0, 15.0]
resolution_m: 0.1             # cell size
margin_m: 1.0                 # around the world / bounds / data
grow_slack_m: 5.0             # grow to fit: extra room per growth (fewer grid copies)
max_range_m: 0.0              # integrate returns up to this range; 0 = each scan's range_max

# Log-odds increments and clamps (the report's values).
l_free: -0.4                  # every cell a ray crosses before its endpoint
l_occ: 0.85                   # the endpoint cell of a ray that returned
l_min: -10.0
l_max: 10.0

# Frames: the laser pose is fixed_frame <- base_frame composed with laser_mount_frame <- the
# scan's frame_id ("" = base_frame, i.e. the plain tf pose of the scan's frame).
fixed_frame: map
base_frame: base_link
laser_mount_frame: ""
scan_queue_size: 100          # scans that may wait in the tf filter for their transform

# Output cadence, in scans (steps of the ring). mapping/step goes out every step.
publish_every_n_steps: 10     # latched `map` and `map_entropy`
markers_every_n_steps: 20     # `octomap/occupied_cells`, only while someone subscribes
markers_height_colour: false  # octomap_server's height colours instead of marker_colour
marker_colour: [0.0, 0.0, 1.0, 1.0]
marker_occupied_thresh: 0.5   # cells with P above this are drawn

# Saving (service ~save_map writes <prefix>.pgm/.yaml/.bt; an empty request prefix uses this).
save_prefix: ""
save_on_shutdown: false
