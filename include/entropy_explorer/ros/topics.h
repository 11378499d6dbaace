#pragma once

#include <cstdint>

namespace entropy_explorer::ros_topics {

/// Outgoing queue, in messages, of every topic the lockstep ring publishes once per step. The
/// ring runs as fast as its in-process links allow and does not wait for remote subscribers
/// (rostest checkers, RViz), so a subscriber starved for a moment falls behind by many steps;
/// 100 steps of slack keep it from losing messages (with 10, a checker on a loaded machine
/// lost `pose` messages). In-process delivery does not use this queue.
inline constexpr std::uint32_t kPerStepQueue = 100;

}  // namespace entropy_explorer::ros_topics
