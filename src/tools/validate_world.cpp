// validate_world FILE...: loads each world file and prints "FILE: ok (...)" or every error.
// Exit status: 0 all valid, 1 some file has errors, 2 usage error.
#include <iostream>
#include <string>
#include <vector>

#include "entropy_explorer/core/world/world_loader.h"
#include "entropy_explorer/core/world/world_raster.h"

namespace {

void Usage(std::ostream& out) {
  out << "usage: validate_world FILE.yaml [FILE.yaml ...]\n"
         "Loads every world file (SPEC section 4 format) and prints 'FILE: ok (name, N obstacles,\n"
         "M beacons, grid WxH)' or every problem found. The grid is the mapper's 0.1 m grid with "
         "a\n"
         "1 m margin. Exit status: 0 all valid, 1 some file has errors, 2 usage error.\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      Usage(std::cout);
      return 0;
    }
    if (!arg.empty() && arg[0] == '-') {
      std::cerr << "validate_world: unknown option '" << arg << "'\n";
      Usage(std::cerr);
      return 2;
    }
    files.push_back(arg);
  }
  if (files.empty()) {
    Usage(std::cerr);
    return 2;
  }
  namespace ew = entropy_explorer::world;
  const ew::WorldLoaderConfig config;
  bool all_ok = true;
  for (const std::string& file : files) {
    const ew::WorldLoadResult result = ew::LoadWorldFile(file, config);
    if (!result.ok()) {
      all_ok = false;
      for (const std::string& e : result.errors) std::cout << e << "\n";
      continue;
    }
    const ew::World& w = *result.world;
    const entropy_explorer::GridInfo g =
        ew::WorldGridInfo(w, config.grid_resolution_m, config.grid_margin_m);
    std::cout << file << ": ok (" << (w.name.empty() ? "unnamed" : w.name) << ", "
              << w.obstacles.size() << " obstacles, " << w.beacons.size() << " beacons, grid "
              << g.width << "x" << g.height;
    if (w.raster) std::cout << ", image " << w.raster->info.width << "x" << w.raster->info.height;
    std::cout << ")\n";
  }
  return all_ok ? 0 : 1;
}
