#include "entropy_explorer/core/mapping/map_io.h"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <vector>

namespace entropy_explorer::mapping {
namespace {

bool Fail(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}

std::string Basename(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

/// Shortest decimal text that reads back as exactly `v` (0.1 -> "0.1", not 0.10000000000000001).
std::string Shortest(double v) {
  for (int precision = 6; precision < 17; ++precision) {
    std::ostringstream s;
    s << std::setprecision(precision) << v;
    if (std::stod(s.str()) == v) return s.str();
  }
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

}  // namespace

bool SaveMapPgmYaml(const OccupancyGrid& grid, const std::string& prefix, std::string* error) {
  const GridInfo& info = grid.info();
  // Compare log-odds with the thresholds' logits: the same test as on P, without exp per cell.
  const double occupied_l = std::log(kSaveOccupiedThresh / (1.0 - kSaveOccupiedThresh));
  const double free_l = std::log(kSaveFreeThresh / (1.0 - kSaveFreeThresh));
  std::vector<uint8_t> pixels(static_cast<size_t>(info.NumCells()));
  const std::vector<float>& values = grid.log_odds();
  for (int y = 0; y < info.height; ++y) {
    const size_t row = static_cast<size_t>(info.height - 1 - y) * info.width;
    for (int x = 0; x < info.width; ++x) {
      const double l = values[static_cast<size_t>(y) * info.width + x];
      pixels[row + x] = l > occupied_l ? 0 : (l < free_l ? 254 : 205);
    }
  }

  const std::string pgm_path = prefix + ".pgm";
  {
    std::ofstream pgm(pgm_path, std::ios::binary | std::ios::trunc);
    if (!pgm) return Fail(error, pgm_path + ": cannot open for writing");
    pgm << "P5\n# CREATOR: entropy_explorer " << Shortest(info.resolution_m) << " m/pix\n"
        << info.width << " " << info.height << "\n255\n";
    pgm.write(reinterpret_cast<const char*>(pixels.data()),
              static_cast<std::streamsize>(pixels.size()));
    pgm.flush();
    if (!pgm) return Fail(error, pgm_path + ": write failed");
  }

  const std::string yaml_path = prefix + ".yaml";
  std::ofstream yaml(yaml_path, std::ios::trunc);
  if (!yaml) return Fail(error, yaml_path + ": cannot open for writing");
  yaml << "image: " << Basename(pgm_path) << "\n"
       << "resolution: " << Shortest(info.resolution_m) << "\n"
       << "origin: [" << Shortest(info.origin.x()) << ", " << Shortest(info.origin.y())
       << ", 0.0]\n"
       << "negate: 0\n"
       << "occupied_thresh: " << Shortest(kSaveOccupiedThresh) << "\n"
       << "free_thresh: " << Shortest(kSaveFreeThresh) << "\n"
       << "mode: trinary\n";
  yaml.flush();
  if (!yaml) return Fail(error, yaml_path + ": write failed");
  return true;
}

}  // namespace entropy_explorer::mapping
