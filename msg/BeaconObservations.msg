# Beacons seen by the simulated camera at one step (no identities).
# positions: relative to the robot, in header.frame_id (base_link), metres; z = 0.
# covariance: 2x2 row-major measurement noise R_cam of every position, m^2.
std_msgs/Header header
geometry_msgs/Point[] positions
float64[4] covariance
