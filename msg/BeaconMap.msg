# The beacons the localization has mapped so far (header.frame_id = map).
std_msgs/Header header
entropy_explorer/BeaconEstimate[] beacons
