# The mapping stage's per-step output in the lockstep ring (stamped with the step's time).
std_msgs/Header header
# Scans integrated so far, and those skipped (no pose at the stamp, bad scan).
uint32 scans_integrated
uint32 scans_skipped
# Normalised map entropy (mean cell entropy / ln 2), 1.0 for an unknown map.
float64 normalized_entropy
# True when the full `map` was (re)published at this step.
bool map_published
