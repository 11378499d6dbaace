#include "entropy_explorer/core/world/world_loader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "entropy_explorer/core/world/world_raster.h"

namespace entropy_explorer::world {
namespace {

namespace fs = std::filesystem;

const std::string kLabel = "worlds/test.yaml";
const std::string kDataDir = std::string(EE_SOURCE_DIR) + "/test/data";

WorldLoadResult Load(const std::string& text, const WorldLoaderConfig& config = {}) {
  return LoadWorldFromYaml(text, kLabel, kDataDir, config);
}

std::string Join(const std::vector<std::string>& errors) {
  std::string all;
  for (const auto& e : errors) all += "\n  " + e;
  return all;
}

// True when one message contains every one of `parts` (file, entry, reason).
bool HasError(const WorldLoadResult& r, const std::vector<std::string>& parts) {
  return std::any_of(r.errors.begin(), r.errors.end(), [&](const std::string& e) {
    return std::all_of(parts.begin(), parts.end(),
                       [&](const std::string& p) { return e.find(p) != std::string::npos; });
  });
}

#define EXPECT_ERROR(result, ...)                                                  \
  do {                                                                             \
    const auto& r_ = (result);                                                     \
    EXPECT_FALSE(r_.ok());                                                         \
    EXPECT_FALSE(r_.world.has_value());                                            \
    EXPECT_TRUE(HasError(r_, {__VA_ARGS__})) << "errors were:" << Join(r_.errors); \
  } while (0)

const std::string kBoundary = "boundary: {min: [0.0, 0.0], max: [10.0, 8.0]}\n";
const std::string kValid = kBoundary + "start: [1.0, 1.0]\n";

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::path(testing::TempDir()) / ("world_loader_test_" + name);
  fs::create_directories(dir);
  return dir;
}

TEST(WorldLoaderTest, LoadsMinimalWorld) {
  const auto r = Load(kValid + "obstacles:\n  - [[3, 3], [5, 3], [4, 5]]\nbeacons:\n  - [9, 7]\n");
  ASSERT_TRUE(r.ok()) << Join(r.errors);
  EXPECT_EQ(r.world->boundary_max, Vec2(10.0, 8.0));
  EXPECT_EQ(r.world->start, Vec2(1.0, 1.0));
  ASSERT_EQ(r.world->obstacles.size(), 1u);
  EXPECT_EQ(r.world->obstacles[0].vertices[2], Vec2(4.0, 5.0));
  ASSERT_EQ(r.world->beacons.size(), 1u);
  EXPECT_TRUE(r.world->name.empty());
  EXPECT_FALSE(r.world->raster.has_value());
}

TEST(WorldLoaderTest, MissingFile) {
  const auto r = LoadWorldFile("/nonexistent/dir/world.yaml");
  EXPECT_ERROR(r, "/nonexistent/dir/world.yaml", "not found");
}

TEST(WorldLoaderTest, UnreadableFileIsADirectory) {
  const fs::path dir = TempDir("dir_as_file");
  const auto r = LoadWorldFile(dir.string());
  EXPECT_ERROR(r, dir.string(), "not a regular file");
}

TEST(WorldLoaderTest, NotYamlGivesLineNumber) {
  const auto r = Load(kBoundary + "start: [1.0, 1.0\nobstacles: []\n");
  EXPECT_ERROR(r, kLabel + ":", "not valid YAML");
  // The parser error lies on line 2 or 3 (the unterminated flow sequence).
  EXPECT_TRUE(HasError(r, {kLabel + ":2:"}) || HasError(r, {kLabel + ":3:"})) << Join(r.errors);
}

TEST(WorldLoaderTest, TopLevelNotAMap) {
  EXPECT_ERROR(Load("- 1\n- 2\n"), kLabel, "top level must be a map");
  EXPECT_ERROR(Load(""), kLabel, "empty file");
}

TEST(WorldLoaderTest, MissingKeys) {
  EXPECT_ERROR(Load(kBoundary), kLabel, "start", "missing key");
  EXPECT_ERROR(Load("start: [1, 1]\n"), kLabel, "boundary", "missing key");
  const auto r = Load("boundary: {min: [0, 0]}\nstart: [1, 1]\n");
  EXPECT_ERROR(r, kLabel + ":1:", "boundary.max", "missing key");
}

TEST(WorldLoaderTest, MistypedKeys) {
  EXPECT_ERROR(Load(kBoundary + "start: here\n"), kLabel + ":2:", "start",
               "expected a point [x, y]", "a scalar");
  EXPECT_ERROR(Load(kBoundary + "start: [1]\n"), kLabel, "start", "a list of 1 elements");
  EXPECT_ERROR(Load("boundary: {min: [a, 0], max: [10, 8]}\nstart: [1, 1]\n"), kLabel,
               "boundary.min[0]", "expected a number, got 'a'");
  EXPECT_ERROR(Load("boundary: [0, 0, 10, 8]\nstart: [1, 1]\n"), kLabel, "boundary",
               "expected a map");
  EXPECT_ERROR(Load(kValid + "obstacles: {a: 1}\n"), kLabel, "obstacles",
               "expected a list of polygons");
  EXPECT_ERROR(Load(kValid + "obstacles:\n  - 5\n"), kLabel + ":4:", "obstacles[0]",
               "expected a polygon");
  EXPECT_ERROR(Load(kValid + "beacons:\n  - [1, 2]\n  - [x, 2]\n"), kLabel + ":5:", "beacons[1][0]",
               "expected a number");
  EXPECT_ERROR(Load(kValid + "name: [a, b]\n"), kLabel, "name", "expected a string");
}

TEST(WorldLoaderTest, UnknownTopLevelKey) {
  const auto r = Load(kValid + "obstacle:\n  - [[3, 3], [5, 3], [4, 5]]\n");
  EXPECT_ERROR(r, kLabel + ":3:", "obstacle", "unknown key");
  EXPECT_ERROR(Load("boundary: {min: [0, 0], max: [10, 8], mx: 1}\nstart: [1, 1]\n"), kLabel,
               "boundary.mx", "unknown key");
}

TEST(WorldLoaderTest, NonFiniteNumbers) {
  EXPECT_ERROR(Load(kBoundary + "start: [.nan, 1.0]\n"), kLabel, "start[0]",
               "'.nan' is not a finite number");
  EXPECT_ERROR(Load("boundary: {min: [0, 0], max: [.inf, 8]}\nstart: [1, 1]\n"), kLabel,
               "boundary.max[0]", "not a finite number");
  EXPECT_ERROR(Load(kValid + "obstacles:\n  - [[3, 3], [-.inf, 3], [4, 5]]\n"), kLabel,
               "obstacles[0][1][0]", "not a finite number");

  World w;
  w.boundary_max = Vec2(10, 8);
  w.start = Vec2(1, std::numeric_limits<double>::quiet_NaN());
  const auto errors = ValidateWorld(w, "code");
  ASSERT_EQ(errors.size(), 1u) << Join(errors);
  EXPECT_NE(errors[0].find("code: start"), std::string::npos) << errors[0];
  EXPECT_NE(errors[0].find("not a finite point"), std::string::npos) << errors[0];
}

TEST(WorldLoaderTest, EmptyBoundary) {
  EXPECT_ERROR(Load("boundary: {min: [0, 0], max: [10, 0]}\nstart: [1, 1]\n"), kLabel, "boundary",
               "empty", "zero height");
}

TEST(WorldLoaderTest, InvertedBoundary) {
  EXPECT_ERROR(Load("boundary: {min: [10, 0], max: [0, 8]}\nstart: [1, 1]\n"), kLabel, "boundary",
               "inverted", "max.x 0 is less than min.x 10");
}

TEST(WorldLoaderTest, PolygonWithTooFewVertices) {
  const auto r = Load(kValid + "obstacles:\n  - [[3, 3], [5, 3], [4, 5]]\n  - [[6, 6], [7, 7]]\n");
  EXPECT_ERROR(r, kLabel + ":5:", "obstacles[1]", "2 vertices, needs at least 3");
  EXPECT_EQ(r.errors.size(), 1u) << Join(r.errors);
}

TEST(WorldLoaderTest, SelfIntersectingPolygon) {
  // A bow tie: edges 1 and 3 cross at (4, 4).
  EXPECT_ERROR(Load(kValid + "obstacles:\n  - [[3, 3], [5, 3], [3, 5], [5, 5]]\n"), kLabel,
               "obstacles[0]", "self-intersecting", "edge 1", "edge 3", "(5, 3)-(3, 5)");
  // A spike folding back along its own edge.
  EXPECT_ERROR(Load(kValid + "obstacles:\n  - [[3, 3], [6, 3], [4, 3], [4, 5]]\n"), kLabel,
               "obstacles[0]", "self-intersecting");
  EXPECT_ERROR(Load(kValid + "obstacles:\n  - [[3, 3], [4, 4], [5, 5]]\n"), kLabel, "obstacles[0]",
               "zero area");
  EXPECT_ERROR(Load(kValid + "obstacles:\n  - [[3, 3], [3, 3], [5, 5], [3, 5]]\n"), kLabel,
               "obstacles[0]", "zero-length edge");
}

TEST(WorldLoaderTest, ObstacleOutsideBoundary) {
  const auto r =
      Load(kValid + "obstacles:\n  - [[3, 3], [5, 3], [4, 5]]\n  - [[8, 6], [11, 6], [9, 7]]\n");
  EXPECT_ERROR(r, kLabel + ":5:", "obstacles[1]", "vertex 1 (11, 6) lies outside the boundary");
  // Touching the boundary is allowed: walls lie on it.
  EXPECT_TRUE(Load(kValid + "obstacles:\n  - [[8, 0], [10, 0], [10, 2]]\n").ok());
}

TEST(WorldLoaderTest, StartInsideObstacle) {
  const auto r = Load(
      kBoundary +
      "start: [4, 4]\nobstacles:\n  - [[1, 1], [2, 1], [2, 2]]\n  - [[3, 3], [5, 3], [4, 5]]\n");
  EXPECT_ERROR(r, kLabel + ":2:", "start", "(4, 4) is inside obstacles[1]");
}

TEST(WorldLoaderTest, StartOutsideBoundary) {
  EXPECT_ERROR(Load(kBoundary + "start: [12, 4]\n"), kLabel, "start",
               "outside (or on) the boundary");
  EXPECT_ERROR(Load(kBoundary + "start: [0, 4]\n"), kLabel, "start",
               "outside (or on) the boundary");
}

TEST(WorldLoaderTest, BeaconsInsideObstaclesOrOutside) {
  const auto r = Load(kValid +
                      "obstacles:\n  - [[3, 3], [5, 3], [4, 5]]\nbeacons:\n  - [9, 7]\n  - [4, "
                      "3.5]\n  - [-1, 2]\n");
  EXPECT_ERROR(r, kLabel + ":7:", "beacons[1]", "is inside obstacles[0]");
  EXPECT_ERROR(r, kLabel + ":8:", "beacons[2]", "outside (or on) the boundary");
  EXPECT_EQ(r.errors.size(), 2u) << Join(r.errors);
}

TEST(WorldLoaderTest, ReportsEveryProblem) {
  const auto r = Load(
      "boundary: {min: [0, 0], max: [10, 8]}\nstart: [20, 1]\nfoo: 1\n"
      "obstacles:\n  - [[1, 1], [2, 2]]\n  - [[3, 3], [5, 3], [3, 5], [5, 5]]\n"
      "beacons:\n  - [.nan, 1]\n");
  EXPECT_ERROR(r, "start", "outside");
  EXPECT_ERROR(r, "foo", "unknown key");
  EXPECT_ERROR(r, "obstacles[0]", "2 vertices");
  EXPECT_ERROR(r, "obstacles[1]", "self-intersecting");
  EXPECT_ERROR(r, "beacons[0][0]", "not a finite number");
  EXPECT_EQ(r.errors.size(), 5u) << Join(r.errors);
}

TEST(WorldLoaderTest, GridOverCellBudget) {
  // 2000 x 2000 m at 0.1 m with 1 m margin: 20020^2 cells.
  const auto r = Load("boundary: {min: [0, 0], max: [2000, 2000]}\nstart: [1, 1]\n");
  EXPECT_ERROR(r, kLabel, "boundary", "over the budget of 4000000 cells");
  // Just under the budget: (198 + 2) / 0.1 = 2000 cells per axis = 4,000,000.
  EXPECT_TRUE(Load("boundary: {min: [0, 0], max: [198, 198]}\nstart: [1, 1]\n").ok());
  EXPECT_FALSE(Load("boundary: {min: [0, 0], max: [198.1, 198]}\nstart: [1, 1]\n").ok());
  WorldLoaderConfig small;
  small.max_grid_cells = 100;
  EXPECT_ERROR(Load(kValid, small), "boundary", "budget of 100 cells");
}

TEST(WorldLoaderTest, LoaderConfigValidate) {
  EXPECT_TRUE(WorldLoaderConfig{}.Validate().empty());
  WorldLoaderConfig bad;
  bad.grid_resolution_m = 0.0;
  bad.grid_margin_m = -1.0;
  bad.max_grid_cells = 0;
  const auto errors = bad.Validate();
  ASSERT_EQ(errors.size(), 3u) << Join(errors);
  EXPECT_NE(errors[0].find("grid_resolution_m"), std::string::npos);
  EXPECT_NE(errors[1].find("grid_margin_m"), std::string::npos);
  EXPECT_NE(errors[2].find("max_grid_cells"), std::string::npos);
  EXPECT_ERROR(Load(kValid, bad), kLabel, "loader config", "grid_resolution_m");
}

// ---- Occupancy images -------------------------------------------------------------------------

TEST(WorldLoaderTest, ImageWorldOrientation) {
  const auto r = LoadWorldFile(kDataDir + "/tiny_world.yaml");
  ASSERT_TRUE(r.ok()) << Join(r.errors);
  const World& w = *r.world;
  ASSERT_TRUE(w.raster.has_value());
  EXPECT_EQ(w.raster->info.width, 4);
  EXPECT_EQ(w.raster->info.height, 3);
  EXPECT_EQ(w.boundary_min, Vec2(0, 0));
  EXPECT_EQ(w.boundary_max, Vec2(4, 3));
  // Image top-right pixel (black) is the map's top-right cell; image bottom-left (black) is the
  // map's bottom-left; the grey 205 pixel (unknown, p = 0.196...) is solid too.
  EXPECT_TRUE(w.raster->IsSolid(Cell(3, 2)));
  EXPECT_TRUE(w.raster->IsSolid(Cell(0, 0)));
  EXPECT_TRUE(w.raster->IsSolid(Cell(2, 0)));
  int solid = 0;
  for (auto s : w.raster->solid) solid += s;
  EXPECT_EQ(solid, 3);
  EXPECT_FALSE(w.IsFree(Vec2(3.5, 2.5)));
  EXPECT_FALSE(w.IsFree(Vec2(0.5, 0.5)));
  EXPECT_TRUE(w.IsFree(Vec2(0.5, 2.5)));
  EXPECT_TRUE(w.IsFree(Vec2(3.5, 0.5)));
}

TEST(WorldLoaderTest, ImageNegateAndBinaryPgm) {
  const fs::path dir = TempDir("negate");
  {
    std::ofstream f(dir / "map.pgm", std::ios::binary);
    // 2 x 2, row 0 on top: [0 254; 254 254] as binary P5.
    f << "P5\n# comment\n2 2\n255\n";
    const unsigned char px[] = {0, 254, 254, 254};
    f.write(reinterpret_cast<const char*>(px), 4);
  }
  auto yaml = [](int negate) {
    return "image: {file: map.pgm, resolution: 0.5, origin: [1.0, 2.0], negate: " +
           std::to_string(negate) + "}\nstart: [1.75, 2.25]\n";
  };
  const auto plain = LoadWorldFromYaml(yaml(0), "neg.yaml", dir.string());
  ASSERT_TRUE(plain.ok()) << Join(plain.errors);
  EXPECT_EQ(plain.world->boundary_max, Vec2(2.0, 3.0));
  // Black pixel at image (0, 0) = top-left = map cell (0, 1).
  EXPECT_TRUE(plain.world->raster->IsSolid(Cell(0, 1)));
  EXPECT_FALSE(plain.world->raster->IsSolid(Cell(0, 0)));
  EXPECT_FALSE(plain.world->IsFree(Vec2(1.25, 2.75)));
  // Negated: only the black pixel is free, so the start must be there.
  const auto negated = LoadWorldFromYaml(yaml(1), "neg.yaml", dir.string());
  EXPECT_ERROR(negated, "neg.yaml", "start", "solid (occupied or unknown) image pixel");
}

TEST(WorldLoaderTest, ImageFileMissing) {
  const auto r =
      Load("image: {file: no_such.pgm, resolution: 0.05, origin: [0, 0]}\nstart: [1, 1]\n");
  EXPECT_ERROR(r, kLabel + ":1:", "image.file", "no_such.pgm", "not found");
}

TEST(WorldLoaderTest, ImageFileUnreadable) {
  const fs::path dir = TempDir("garbage");
  std::ofstream(dir / "garbage.pgm") << "this is not an image";
  std::ofstream(dir / "short.pgm") << "P5\n10 10\n255\nabc";
  const std::string tail = ", resolution: 0.05, origin: [0, 0]}\nstart: [1, 1]\n";
  EXPECT_ERROR(LoadWorldFromYaml("image: {file: garbage.pgm" + tail, "g.yaml", dir.string()),
               "g.yaml", "image.file", "not a readable image");
  EXPECT_ERROR(LoadWorldFromYaml("image: {file: short.pgm" + tail, "g.yaml", dir.string()),
               "g.yaml", "image.file", "truncated");
}

TEST(WorldLoaderTest, ImageBadResolutionAndThresholds) {
  const std::string file = "image: {file: tiny_map.pgm, origin: [0, 0], ";
  EXPECT_ERROR(Load(file + "resolution: 0}\nstart: [1.5, 1.5]\n"), kLabel, "image.resolution",
               "must be > 0");
  EXPECT_ERROR(Load(file + "resolution: -1}\nstart: [1.5, 1.5]\n"), kLabel, "image.resolution",
               "must be > 0");
  EXPECT_ERROR(Load("image: {file: tiny_map.pgm, origin: [0, 0]}\nstart: [1.5, 1.5]\n"), kLabel,
               "image.resolution", "missing key");
  EXPECT_ERROR(Load(file + "resolution: 1, occupied_thresh: 1.5}\nstart: [1.5, 1.5]\n"), kLabel,
               "image.occupied_thresh", "must lie in [0, 1]");
  EXPECT_ERROR(
      Load(file + "resolution: 1, occupied_thresh: 0.3, free_thresh: 0.5}\nstart: [1.5, 1.5]\n"),
      kLabel, "image.free_thresh", "exceeds occupied_thresh");
  EXPECT_ERROR(Load(file + "resolution: 1, negate: 2}\nstart: [1.5, 1.5]\n"), kLabel,
               "image.negate", "expected 0 or 1");
  EXPECT_ERROR(
      Load("image: {file: tiny_map.pgm, resolution: 1, origin: [0, 0, 0.5]}\nstart: [1.5, 1.5]\n"),
      kLabel, "image.origin[2]", "rotated maps are not supported");
}

TEST(WorldLoaderTest, ImageOverPixelBudget) {
  WorldLoaderConfig small;
  small.max_grid_cells = 10;  // tiny_map.pgm has 12 pixels
  const auto r = Load(
      "image: {file: tiny_map.pgm, resolution: 1, origin: [0, 0]}\nstart: [1.5, 1.5]\n", small);
  EXPECT_ERROR(r, kLabel, "image.file", "4 x 3 pixels, over the budget of 10");
}

// ---- random_beacons ---------------------------------------------------------------------------

const std::string kRandomWorld = kValid +
                                 "obstacles:\n  - [[3, 3], [6, 3], [6, 5], [3, 5]]\n"
                                 "beacons:\n  - [9, 7]\n";

TEST(WorldLoaderTest, RandomBeaconsDeterministicAndClear) {
  const std::string yaml =
      kRandomWorld + "random_beacons: {count: 25, seed: 42, min_wall_distance: 0.7}\n";
  const auto a = Load(yaml);
  const auto b = Load(yaml);
  ASSERT_TRUE(a.ok()) << Join(a.errors);
  ASSERT_EQ(a.world->beacons.size(), 26u);  // added to the listed one
  EXPECT_EQ(a.world->beacons[0], Vec2(9, 7));
  EXPECT_EQ(a.world->beacons, b.world->beacons);
  for (size_t i = 1; i < a.world->beacons.size(); ++i) {
    const Vec2& p = a.world->beacons[i];
    EXPECT_TRUE(a.world->IsFree(p));
    EXPECT_GE(a.world->DistanceToWalls(p), 0.7) << p.transpose();
  }
  const auto c =
      Load(kRandomWorld + "random_beacons: {count: 25, seed: 43, min_wall_distance: 0.7}\n");
  ASSERT_TRUE(c.ok());
  EXPECT_NE(a.world->beacons, c.world->beacons);
}

TEST(WorldLoaderTest, RandomBeaconsErrors) {
  EXPECT_ERROR(Load(kRandomWorld + "random_beacons: {seed: 1}\n"), kLabel, "random_beacons.count",
               "missing key");
  EXPECT_ERROR(Load(kRandomWorld + "random_beacons: {count: 2}\n"), kLabel, "random_beacons.seed",
               "missing key");
  EXPECT_ERROR(Load(kRandomWorld + "random_beacons: {count: 2.5, seed: 1}\n"), kLabel,
               "random_beacons.count", "expected an integer");
  EXPECT_ERROR(Load(kRandomWorld + "random_beacons: {count: 2, seed: -1}\n"), kLabel,
               "random_beacons.seed", "unsigned 64-bit integer");
  EXPECT_ERROR(Load(kRandomWorld + "random_beacons: {count: 2, seed: 1, min_wall_distance: -1}\n"),
               kLabel, "random_beacons.min_wall_distance", "must be >= 0");
  // No point of a 10 x 8 room is 5 m from every wall.
  EXPECT_ERROR(Load(kRandomWorld + "random_beacons: {count: 2, seed: 1, min_wall_distance: 5}\n"),
               kLabel, "random_beacons", "could not place 2 beacons");
}

// ---- Shipped worlds ---------------------------------------------------------------------------

TEST(WorldLoaderTest, EveryShippedWorldLoadsAndIsExplorable) {
  const fs::path dir = fs::path(EE_SOURCE_DIR) / "config" / "worlds";
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    SCOPED_TRACE(entry.path().string());
    const auto r = LoadWorldFile(entry.path().string());
    ASSERT_TRUE(r.ok()) << Join(r.errors);
    const World& w = *r.world;
    EXPECT_FALSE(w.name.empty());
    // Every world has beacons to map, but the one built to have none (LiDAR-only localization).
    if (w.name != "no_beacons") EXPECT_GE(w.beacons.size(), 6u);
    EXPECT_GE(w.DistanceToWalls(w.start), 0.5);
    // A 0.1 m robot with 0.3 m inflation must reach (almost) all of the free space that is
    // 0.4 m from walls: a closed-off room or a doorway under 0.8 m would leave a whole room
    // (> 5 % of the area in every shipped world) unreachable. The 2 % slack is for isolated
    // single cells in corners that pass the clearance test but connect only through cells
    // that do not.
    const GridInfo g = WorldGridInfo(w, 0.1, 1.0);
    const auto reach = ReachableFreeCells(w, g, 0.4);
    const auto clearance = WallClearance(w, g);
    int clear = 0, reached = 0;
    for (int i = 0; i < g.NumCells(); ++i) {
      clear += clearance[i] >= 0.4f - 1e-5f;
      reached += reach[i];
    }
    ASSERT_GT(clear, 0);
    EXPECT_GE(reached, 0.98 * clear) << reached << " of " << clear;
  }
  EXPECT_GE(count, 5);
}

TEST(WorldLoaderTest, ShippedWorldRequirements) {
  const std::string dir = std::string(EE_SOURCE_DIR) + "/config/worlds/";
  const auto def = LoadWorldFile(dir + "default.yaml");
  ASSERT_TRUE(def.ok()) << Join(def.errors);
  EXPECT_GE(def.world->beacons.size(), 8u);
  EXPECT_NEAR(def.world->boundary_max.x() - def.world->boundary_min.x(), 20.0, 2.0);
  EXPECT_NEAR(def.world->boundary_max.y() - def.world->boundary_min.y(), 15.0, 2.0);
  const auto field = LoadWorldFile(dir + "beacon_field.yaml");
  ASSERT_TRUE(field.ok()) << Join(field.errors);
  EXPECT_GE(field.world->beacons.size(), 12u);
  const auto office = LoadWorldFile(dir + "office.yaml");
  ASSERT_TRUE(office.ok()) << Join(office.errors);
  ASSERT_TRUE(office.world->raster.has_value());
  EXPECT_DOUBLE_EQ(office.world->raster->info.resolution_m, 0.05);
  // The grey margin is solid: just inside the image corner is not free, the corridor is.
  EXPECT_FALSE(office.world->IsFree(Vec2(-0.9, -0.9)));
  EXPECT_TRUE(office.world->IsFree(Vec2(12.0, 7.75)));
  EXPECT_LT(fs::file_size(dir + "office.pgm"), 200u * 1024u);
}

}  // namespace
}  // namespace entropy_explorer::world
