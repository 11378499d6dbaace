#pragma once

#include <functional>
#include <string>
#include <vector>

namespace entropy_explorer::ros_ring {

/// Topics this process both advertises and subscribes to whose subscription has no connected
/// publisher yet. The master tells a subscriber that registered before its publisher
/// advertised through an asynchronous publisherUpdate, so such in-process links come up some
/// time later.
std::vector<std::string> UnconnectedLocalTopics();

/// The wait before a lockstep run's first step, polling every 10 ms while `keep_waiting()`:
/// until `ready()` (the pipeline's publishers and listeners are there) or `timeout_s` wall
/// seconds; when ready, `settle_s` more for late loaders; then, within the same deadline,
/// until every in-process link is up (else the first steps reach some stages and not others,
/// and same-seed runs differ). Returns the topics still unconnected.
std::vector<std::string> WaitForPipeline(const std::function<bool()>& ready,
                                         const std::function<bool()>& keep_waiting,
                                         double timeout_s, double settle_s);

}  // namespace entropy_explorer::ros_ring
