#include "entropy_explorer/core/mapping/map_io.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "entropy_explorer/core/world/world_loader.h"

namespace entropy_explorer::mapping {
namespace {

struct Pgm {
  int width = 0;
  int height = 0;
  int max_value = 0;
  std::vector<uint8_t> pixels;
};

// Minimal P5 reader (header tokens may be separated by comments) to check the bytes written.
Pgm ReadPgm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  in >> magic;
  EXPECT_EQ(magic, "P5");
  Pgm pgm;
  int* fields[3] = {&pgm.width, &pgm.height, &pgm.max_value};
  for (int* field : fields) {
    in >> std::ws;
    while (in.peek() == '#') {
      std::string comment;
      std::getline(in, comment);
      in >> std::ws;
    }
    in >> *field;
  }
  in.get();  // the single whitespace byte after maxval
  pgm.pixels.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return pgm;
}

// A 30 x 20 grid at 0.05 m with known cells: occupied, free, unknown, and values either side
// of both thresholds (logit(0.65) = 0.619, logit(0.196) = -1.412).
OccupancyGrid TestGrid() {
  OccupancyGrid g(GridInfo{30, 20, 0.05, Vec2(-0.5, 1.25)});
  for (int y = 2; y < 18; ++y) {
    for (int x = 2; x < 28; ++x) g.SetLogOdds(Cell(x, y), -3.0f);
  }
  for (int x = 2; x < 28; ++x) g.SetLogOdds(Cell(x, 17), 4.0f);  // a wall along the top
  g.SetLogOdds(Cell(5, 5), 0.63f);    // P = 0.652: occupied
  g.SetLogOdds(Cell(6, 5), 0.60f);    // P = 0.646: unknown
  g.SetLogOdds(Cell(7, 5), -1.40f);   // P = 0.198: unknown
  g.SetLogOdds(Cell(8, 5), -1.43f);   // P = 0.193: free
  g.SetLogOdds(Cell(9, 5), 0.0f);     // unknown
  return g;
}

uint8_t Expected(const OccupancyGrid& g, const Cell& c) {
  const double p = g.Probability(c);
  return p > 0.65 ? 0 : (p < 0.196 ? 254 : 205);
}

TEST(MapIoTest, WritesTrinaryPgmTopRowFirstAndMapServerYaml) {
  const OccupancyGrid g = TestGrid();
  const std::string prefix = testing::TempDir() + "map_io_test";
  std::string error;
  ASSERT_TRUE(SaveMapPgmYaml(g, prefix, &error)) << error;

  const Pgm pgm = ReadPgm(prefix + ".pgm");
  ASSERT_EQ(pgm.width, 30);
  ASSERT_EQ(pgm.height, 20);
  EXPECT_EQ(pgm.max_value, 255);
  ASSERT_EQ(pgm.pixels.size(), 600u);
  for (int row = 0; row < 20; ++row) {
    for (int x = 0; x < 30; ++x) {
      const Cell c(x, 19 - row);
      ASSERT_EQ(pgm.pixels[row * 30 + x], Expected(g, c)) << "row " << row << " x " << x;
    }
  }
  EXPECT_EQ(pgm.pixels[2 * 30 + 10], 0);      // the wall (grid row 17) is image row 2
  EXPECT_EQ(pgm.pixels[14 * 30 + 5], 0);      // cell (5, 5)
  EXPECT_EQ(pgm.pixels[14 * 30 + 6], 205);
  EXPECT_EQ(pgm.pixels[14 * 30 + 7], 205);
  EXPECT_EQ(pgm.pixels[14 * 30 + 8], 254);
  EXPECT_EQ(pgm.pixels[14 * 30 + 9], 205);
  EXPECT_EQ(pgm.pixels[0], 205);

  const YAML::Node yaml = YAML::LoadFile(prefix + ".yaml");
  EXPECT_EQ(yaml["image"].as<std::string>(), "map_io_test.pgm");
  EXPECT_EQ(yaml["resolution"].as<double>(), 0.05);
  ASSERT_EQ(yaml["origin"].size(), 3u);
  EXPECT_EQ(yaml["origin"][0].as<double>(), -0.5);
  EXPECT_EQ(yaml["origin"][1].as<double>(), 1.25);
  EXPECT_EQ(yaml["origin"][2].as<double>(), 0.0);
  EXPECT_EQ(yaml["negate"].as<int>(), 0);
  EXPECT_EQ(yaml["occupied_thresh"].as<double>(), 0.65);
  EXPECT_EQ(yaml["free_thresh"].as<double>(), 0.196);
  EXPECT_EQ(yaml["mode"].as<std::string>(), "trinary");
  std::remove((prefix + ".pgm").c_str());
  std::remove((prefix + ".yaml").c_str());
}

TEST(MapIoTest, SavedMapLoadsBackAsAnImageWorld) {
  const OccupancyGrid g = TestGrid();
  const std::string dir = testing::TempDir();
  const std::string prefix = dir + "map_io_roundtrip";
  std::string error;
  ASSERT_TRUE(SaveMapPgmYaml(g, prefix, &error)) << error;

  // A SPEC section 4 world on the saved image (boundary = image extent), starting in free space.
  const Vec2 start = g.info().CellCenter(Cell(10, 10));
  const std::string world_path = prefix + "_world.yaml";
  {
    std::ofstream w(world_path);
    w << "name: roundtrip\n"
      << "image: {file: map_io_roundtrip.pgm, resolution: 0.05, origin: [-0.5, 1.25]}\n"
      << "start: [" << start.x() << ", " << start.y() << "]\n";
  }
  const world::WorldLoadResult loaded = world::LoadWorldFile(world_path);
  ASSERT_TRUE(loaded.ok()) << (loaded.errors.empty() ? "" : loaded.errors.front());
  ASSERT_TRUE(loaded.world->raster.has_value());
  const world::OccupancyRaster& raster = *loaded.world->raster;
  ASSERT_EQ(raster.info.width, 30);
  ASSERT_EQ(raster.info.height, 20);
  EXPECT_NEAR(raster.info.origin.x(), -0.5, 1e-12);
  EXPECT_NEAR(raster.info.origin.y(), 1.25, 1e-12);
  // Every cell that was not free in the map (occupied or unknown) is solid in the world.
  for (int i = 0; i < g.info().NumCells(); ++i) {
    const Cell c = g.info().CellOfIndex(i);
    ASSERT_EQ(raster.IsSolid(c), Expected(g, c) != 254) << c.x() << ", " << c.y();
  }
  std::remove((prefix + ".pgm").c_str());
  std::remove((prefix + ".yaml").c_str());
  std::remove(world_path.c_str());
}

TEST(MapIoTest, UnwritablePathIsAnErrorNamingTheFile) {
  std::string error;
  EXPECT_FALSE(SaveMapPgmYaml(TestGrid(), "/nonexistent_dir/map", &error));
  EXPECT_NE(error.find("/nonexistent_dir/map.pgm"), std::string::npos) << error;
  EXPECT_FALSE(SaveMapPgmYaml(TestGrid(), "/nonexistent_dir/map", nullptr));
}

}  // namespace
}  // namespace entropy_explorer::mapping
