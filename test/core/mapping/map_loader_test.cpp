#include "entropy_explorer/core/mapping/map_loader.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "entropy_explorer/core/mapping/map_io.h"
#include "entropy_explorer/core/mapping/occupancy_grid.h"

namespace entropy_explorer::mapping {
namespace {

std::string TempDir() {
  char pattern[] = "/tmp/ee_map_loader_XXXXXX";
  const char* dir = mkdtemp(pattern);
  EXPECT_NE(dir, nullptr);
  return dir != nullptr ? std::string(dir) : std::string("/tmp");
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

// A 5 x 4 P5 image whose bytes are the given values (row 0 = top).
void WritePgm(const std::string& path, const std::vector<unsigned char>& pixels) {
  std::ofstream out(path, std::ios::binary);
  out << "P5\n5 4\n255\n";
  out.write(reinterpret_cast<const char*>(pixels.data()),
            static_cast<std::streamsize>(pixels.size()));
}

TEST(MapLoader, ReadsBackWhatSaveMapPgmYamlWrote) {
  OccupancyGrid grid(GridInfo{7, 5, 0.05, Vec2(-0.5, 1.25)});
  grid.SetLogOdds(Cell(0, 0), 3.0f);   // occupied
  grid.SetLogOdds(Cell(6, 4), -3.0f);  // free
  grid.SetLogOdds(Cell(2, 3), 0.5f);   // P = 0.62 < 0.65: unknown in a trinary map
  grid.SetLogOdds(Cell(3, 1), -1.5f);  // P = 0.18 < 0.196: free
  const std::string prefix = TempDir() + "/map";
  std::string error;
  ASSERT_TRUE(SaveMapPgmYaml(grid, prefix, &error)) << error;

  const MapLoadResult r = LoadMapPgmYaml(prefix + ".yaml");
  ASSERT_TRUE(r.map) << r.error;
  EXPECT_EQ(r.map->info, grid.info());
  for (int y = 0; y < 5; ++y) {
    for (int x = 0; x < 7; ++x) {
      const int i = grid.info().Index(Cell(x, y));
      const double p = grid.Probability(Cell(x, y));
      if (p > kSaveOccupiedThresh) {
        EXPECT_EQ(r.map->known[i], 1) << x << "," << y;
        EXPECT_EQ(r.map->probability[i], 1.0f) << x << "," << y;
      } else if (p < kSaveFreeThresh) {
        EXPECT_EQ(r.map->known[i], 1) << x << "," << y;
        EXPECT_EQ(r.map->probability[i], 0.0f) << x << "," << y;
      } else {
        EXPECT_EQ(r.map->known[i], 0) << x << "," << y;
        EXPECT_EQ(r.map->probability[i], 0.5f) << x << "," << y;
      }
    }
  }
  EXPECT_EQ(r.map->known[grid.info().Index(Cell(3, 1))], 1);
  EXPECT_EQ(r.map->known[grid.info().Index(Cell(2, 3))], 0);
}

TEST(MapLoader, ImageRowZeroIsTheTopAndNegateFlips) {
  const std::string dir = TempDir();
  std::vector<unsigned char> pixels(20, 254);
  pixels[0] = 0;  // top-left pixel: cell (0, 3)
  WritePgm(dir + "/m.pgm", pixels);
  WriteText(dir + "/m.yaml", "image: m.pgm\nresolution: 0.5\norigin: [1.0, 2.0, 0.0]\n");
  MapLoadResult r = LoadMapPgmYaml(dir + "/m.yaml");
  ASSERT_TRUE(r.map) << r.error;
  EXPECT_EQ(r.map->info.width, 5);
  EXPECT_EQ(r.map->info.height, 4);
  EXPECT_EQ(r.map->info.origin, Vec2(1.0, 2.0));
  EXPECT_EQ(r.map->probability[r.map->info.Index(Cell(0, 3))], 1.0f);
  EXPECT_EQ(r.map->probability[r.map->info.Index(Cell(0, 0))], 0.0f);

  WriteText(dir + "/n.yaml", "image: m.pgm\nresolution: 0.5\norigin: [1.0, 2.0, 0.0]\nnegate: 1\n");
  r = LoadMapPgmYaml(dir + "/n.yaml");
  ASSERT_TRUE(r.map) << r.error;
  EXPECT_EQ(r.map->probability[r.map->info.Index(Cell(0, 3))], 0.0f);
  EXPECT_EQ(r.map->probability[r.map->info.Index(Cell(0, 0))], 1.0f);
}

TEST(MapLoader, EveryBadInputIsAMessageNamingTheProblem) {
  const std::string dir = TempDir();
  WritePgm(dir + "/m.pgm", std::vector<unsigned char>(20, 254));
  const struct {
    const char* yaml;
    const char* expected;
  } cases[] = {
      {"resolution: 0.1\norigin: [0, 0, 0]\n", "missing key 'image'"},
      {"image: m.pgm\norigin: [0, 0, 0]\n", "missing key 'resolution'"},
      {"image: m.pgm\nresolution: -1\norigin: [0, 0, 0]\n", "'resolution' must be > 0"},
      {"image: m.pgm\nresolution: abc\norigin: [0, 0, 0]\n", "'resolution' is not a number"},
      {"image: m.pgm\nresolution: .nan\norigin: [0, 0, 0]\n", "'resolution' is not finite"},
      {"image: m.pgm\nresolution: 0.1\n", "missing key 'origin'"},
      {"image: m.pgm\nresolution: 0.1\norigin: [0]\n", "'origin' must be"},
      {"image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0.5]\n", "yaw must be 0"},
      {"image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 2\n", "'negate' must be 0 or 1"},
      {"image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nfree_thresh: 0.9\n", "free_thresh"},
      {"image: none.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n", "cannot read the map image"},
      {"[1, 2]\n", "not a map_server YAML"},
      {"image: [m.pgm\n", "not valid YAML"},
  };
  for (const auto& c : cases) {
    WriteText(dir + "/bad.yaml", c.yaml);
    const MapLoadResult r = LoadMapPgmYaml(dir + "/bad.yaml");
    EXPECT_FALSE(r.map) << c.yaml;
    EXPECT_NE(r.error.find(c.expected), std::string::npos) << c.yaml << " -> " << r.error;
  }
  const MapLoadResult missing = LoadMapPgmYaml(dir + "/no_such.yaml");
  EXPECT_FALSE(missing.map);
  EXPECT_NE(missing.error.find("no_such.yaml"), std::string::npos) << missing.error;
}

}  // namespace
}  // namespace entropy_explorer::mapping
