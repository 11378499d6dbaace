#pragma once

#include <cstdint>

namespace entropy_explorer::ros_topics {

/// Outgoing queue, in messages, of every topic the lockstep ring publishes once per step. The
/// simulator stays within remote_subscribers/max_lag_messages of what a remote subscriber
/// (rosbag record, a rostest checker, RViz) has read, but a subscriber starved for a moment can
/// still fall behind by the messages of a step; 100 messages of slack keep it from losing any
/// (with 10, before the simulator paced itself, a checker on a loaded machine lost `pose`
/// messages). In-process delivery does not use this queue.
inline constexpr std::uint32_t kPerStepQueue = 100;

}  // namespace entropy_explorer::ros_topics
