// generate_world --seed S [options] --out FILE.yaml: writes a random world (rooms, doorways,
// a corridor, clutter, beacons) that passes the world loader; --size W H --rooms N for
// building-scale floors.
// Exit status: 0 written, 1 generation or write failed, 2 usage error.
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <string>

#include "entropy_explorer/core/world/world_generator.h"
#include "entropy_explorer/core/world/world_loader.h"

namespace {

void Usage(std::ostream& out) {
  out << "usage: generate_world --seed S [--width W] [--height H] [--rooms-x N] [--rooms-y N]\n"
         "                      [--size W H] [--rooms N] [--door-width M]\n"
         "                      [--clutter N] [--beacons N] --out FILE.yaml\n"
         "Writes a random world (SPEC section 4 YAML) made from seed S: a rooms-x by rooms-y grid\n"
         "of rooms joined by doorways, a corridor, convex clutter and beacons. Defaults: 20 x 15 "
         "m,\n"
         "3 x 2 rooms, 6 clutter polygons, 10 beacons. --size W H sets width and height (m);\n"
         "--rooms N picks the grid of at least N rooms (at most N + N/4) closest to square rooms\n"
         "(e.g. --size 60 60 --rooms 30 --door-width 1.0: 5 x 6 rooms, a building floor);\n"
         "--door-width sets every doorway's free width (m, default 1.2).\n"
         "Exit status: 0 written, 1 failed, 2 usage.\n";
}

bool ParseDouble(const std::string& s, double* out) {
  char* end = nullptr;
  errno = 0;
  *out = std::strtod(s.c_str(), &end);
  return !s.empty() && end && *end == '\0' && errno == 0;
}

bool ParseInt(const std::string& s, long long* out) {
  char* end = nullptr;
  errno = 0;
  *out = std::strtoll(s.c_str(), &end, 10);
  return !s.empty() && end && *end == '\0' && errno == 0;
}

}  // namespace

int main(int argc, char** argv) {
  namespace ew = entropy_explorer::world;
  ew::WorldGeneratorConfig config;
  std::string out_path;
  bool have_seed = false;
  long long rooms = 0;  // --rooms: resolved against the final size after all options
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      Usage(std::cout);
      return 0;
    }
    if (i + 1 >= argc) {
      std::cerr << "generate_world: " << arg << " needs a value (or is unknown)\n";
      Usage(std::cerr);
      return 2;
    }
    const std::string value = argv[++i];
    double d = 0.0;
    long long n = 0;
    bool ok = true;
    if (arg == "--seed") {
      ok = ParseInt(value, &n) && n >= 0;
      config.seed = static_cast<std::uint64_t>(n);
      have_seed = ok;
    } else if (arg == "--width") {
      ok = ParseDouble(value, &d);
      config.width_m = d;
    } else if (arg == "--height") {
      ok = ParseDouble(value, &d);
      config.height_m = d;
    } else if (arg == "--size") {
      double h = 0.0;
      ok = i + 1 < argc && ParseDouble(value, &d) && ParseDouble(argv[i + 1], &h);
      if (ok) ++i;
      config.width_m = d;
      config.height_m = h;
    } else if (arg == "--rooms") {
      ok = ParseInt(value, &rooms) && rooms >= 1 && rooms <= 400;
    } else if (arg == "--door-width") {
      ok = ParseDouble(value, &d);
      config.door_width_m = d;
    } else if (arg == "--rooms-x" || arg == "--rooms-y" || arg == "--clutter" ||
               arg == "--beacons") {
      ok = ParseInt(value, &n) && n >= -1000000 && n <= 1000000;
      int* field = arg == "--rooms-x"   ? &config.rooms_x
                   : arg == "--rooms-y" ? &config.rooms_y
                   : arg == "--clutter" ? &config.clutter_polygons
                                        : &config.beacons;
      *field = static_cast<int>(n);
    } else if (arg == "--out") {
      out_path = value;
    } else {
      std::cerr << "generate_world: unknown option '" << arg << "'\n";
      Usage(std::cerr);
      return 2;
    }
    if (!ok) {
      std::cerr << "generate_world: bad value '" << value << "' for " << arg
                << (arg == "--size" ? " (needs two numbers: W H)" : "")
                << (arg == "--rooms" ? " (an integer in 1..400)" : "") << "\n";
      return 2;
    }
  }
  if (rooms > 0) {
    const auto grid = ew::RoomGridFor(static_cast<int>(rooms), config.width_m, config.height_m);
    if (!grid) {
      std::cerr << "generate_world: --rooms " << rooms << " does not fit a " << config.width_m
                << " x " << config.height_m << " m floor (1..400 rooms, positive size)\n";
      return 2;
    }
    config.rooms_x = grid->rooms_x;
    config.rooms_y = grid->rooms_y;
  }
  if (!have_seed || out_path.empty()) {
    std::cerr << "generate_world: --seed and --out are required\n";
    Usage(std::cerr);
    return 2;
  }
  const auto errors = config.Validate();
  if (!errors.empty()) {
    for (const auto& e : errors) std::cerr << "generate_world: " << e << "\n";
    return 2;
  }
  try {
    const ew::World world = ew::GenerateWorld(config);
    const std::string yaml = "# Generated by: generate_world --seed " +
                             std::to_string(config.seed) + "\n" + ew::WorldToYaml(world);
    const auto check = ew::LoadWorldFromYaml(yaml, out_path, "");
    if (!check.ok()) {
      for (const auto& e : check.errors)
        std::cerr << "generate_world: generated world invalid: " << e << "\n";
      return 1;
    }
    std::ofstream out(out_path);
    out << yaml;
    out.close();
    if (!out) {
      std::cerr << "generate_world: cannot write " << out_path << "\n";
      return 1;
    }
    std::cout << out_path << ": " << config.rooms_x << " x " << config.rooms_y << " rooms, "
              << world.obstacles.size() << " obstacles, " << world.beacons.size() << " beacons\n";
  } catch (const std::exception& e) {
    std::cerr << "generate_world: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
