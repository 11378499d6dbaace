#pragma once

#include "entropy_explorer/core/world/world.h"

namespace entropy_explorer::metrics {

/// The metrics tests' world: a 4 x 3 m empty room, start (1, 1), no beacons.
inline world::World EmptyRoom() {
  world::World w;
  w.name = "room";
  w.boundary_min = Vec2(0.0, 0.0);
  w.boundary_max = Vec2(4.0, 3.0);
  w.start = Vec2(1.0, 1.0);
  return w;
}

}  // namespace entropy_explorer::metrics
