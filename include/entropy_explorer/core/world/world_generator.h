#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/world/world.h"

namespace entropy_explorer::world {

/// Parameters of a random office-like world: a boundary [0, width] x [0, height] split into a
/// rooms_x x rooms_y grid of rooms (jittered sizes) by thin wall rectangles with doorways, an
/// optional full-width corridor between two room rows, convex clutter polygons and beacons.
struct WorldGeneratorConfig {
  std::uint64_t seed = 0;
  double width_m = 20.0;
  double height_m = 15.0;
  int rooms_x = 3;
  int rooms_y = 2;
  double wall_thickness_m = 0.2;
  /// Free width of every doorway, metres (>= 1.2 m keeps a 0.1 m robot with 0.3 m inflation
  /// able to pass).
  double door_width_m = 1.2;
  /// Width of the corridor between two room rows, wall centre to wall centre; 0 = no corridor.
  /// Needs rooms_y >= 2.
  double corridor_width_m = 1.8;
  /// Probability of a doorway in a wall that the spanning tree of rooms does not need.
  double extra_door_probability = 0.3;
  int clutter_polygons = 6;
  /// Circumradius range of the clutter polygons, metres.
  double clutter_min_radius_m = 0.25;
  double clutter_max_radius_m = 0.6;
  /// Minimum gap between a clutter polygon and any wall, other clutter, a doorway or the start.
  double clutter_clearance_m = 1.0;
  int beacons = 10;
  double beacon_min_wall_distance_m = 0.3;
  double start_clearance_m = 0.5;

  ValidationErrors Validate() const;
};

/// A generated world and its room rectangles (free interior, between wall faces), for tests.
struct GeneratedWorld {
  World world;
  struct Room {
    Vec2 min;
    Vec2 max;
  };
  std::vector<Room> rooms;
  /// The corridor interior, when there is one.
  std::optional<Room> corridor;
};

/// A rooms_x x rooms_y grid of rooms (WorldGeneratorConfig's fields).
struct RoomGrid {
  int rooms_x = 1;
  int rooms_y = 1;
};

/// The room grid for `rooms` rooms on a width_m x height_m floor (generate_world --rooms): of
/// the grids of at most 20 x 20 with at least `rooms` and at most rooms + rooms / 4 rooms, the
/// one whose rooms are closest to square (|log(room width / room height)|), ties by fewer rooms
/// and then fewer columns. nullopt when rooms is not in 1..400 or a size is not finite and > 0.
std::optional<RoomGrid> RoomGridFor(int rooms, double width_m, double height_m);

/// A random world that always passes ValidateWorld(): every room reachable through doorways of
/// door_width_m, clutter never closer than clutter_clearance_m to another wall, doorway or the
/// start, the start and beacons in free space with the configured wall clearances. The same
/// config gives the same world on every platform (std::mt19937_64 streams from DeriveSeed,
/// no std distributions). Throws std::invalid_argument when config.Validate() fails, and
/// std::runtime_error in the (unobserved) case that clutter, start or beacons cannot be placed.
GeneratedWorld GenerateWorldLayout(const WorldGeneratorConfig& config);
World GenerateWorld(const WorldGeneratorConfig& config);

/// `count` points drawn uniformly (rejection sampling) in the boundary rectangle that are free
/// and at least `min_wall_distance_m` from every wall segment, from a std::mt19937_64 seeded
/// with `seed`. Gives up after `max_attempts` draws and returns std::nullopt.
std::optional<std::vector<Vec2>> SampleFreePoints(const World& world, int count, std::uint64_t seed,
                                                  double min_wall_distance_m, long max_attempts);

/// The world in the SPEC section 4 YAML format, numbers with 17 significant digits so
/// LoadWorldFromYaml() reads back exactly the same doubles. A world with a raster needs
/// `image_file`, the path (relative to the YAML file) where the caller writes the raster with
/// WriteRasterPgm(); without it this throws std::invalid_argument rather than drop the raster.
std::string WorldToYaml(const World& world, const std::string& image_file = "");

/// Writes the raster as a binary PGM (P5) in map_server form: solid 0 (black), free 254, row 0
/// of the image at the top (max y). Returns false when the file cannot be written.
bool WriteRasterPgm(const OccupancyRaster& raster, const std::string& path);

}  // namespace entropy_explorer::world
