#include "entropy_explorer/core/world/world_generator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "entropy_explorer/core/world/world_loader.h"
#include "entropy_explorer/core/world/world_raster.h"

namespace entropy_explorer::world {
namespace {

namespace fs = std::filesystem;

std::string Join(const std::vector<std::string>& errors) {
  std::string all;
  for (const auto& e : errors) all += "\n  " + e;
  return all;
}

void ExpectSameWorld(const World& a, const World& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.boundary_min, b.boundary_min);
  EXPECT_EQ(a.boundary_max, b.boundary_max);
  EXPECT_EQ(a.start, b.start);
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (size_t i = 0; i < a.obstacles.size(); ++i)
    EXPECT_EQ(a.obstacles[i].vertices, b.obstacles[i].vertices);
  EXPECT_EQ(a.beacons, b.beacons);
  ASSERT_EQ(a.raster.has_value(), b.raster.has_value());
  if (a.raster) {
    EXPECT_EQ(a.raster->info, b.raster->info);
    EXPECT_EQ(a.raster->solid, b.raster->solid);
  }
}

TEST(WorldGeneratorTest, AlwaysValidAndEveryRoomReachable) {
  // A 0.1 m robot with 0.3 m inflation (clearance 0.4 m) must reach every room and the
  // corridor. A room counts as reached when at least half of its cells are: its clear interior
  // is at least (room size - 0.8 m) per axis, over 60 % of the smallest room, minus clutter.
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    WorldGeneratorConfig c;
    c.seed = seed;
    const GeneratedWorld gw = GenerateWorldLayout(c);
    const World& w = gw.world;
    const auto errors = ValidateWorld(w, "generated");
    ASSERT_TRUE(errors.empty()) << Join(errors);
    ASSERT_TRUE(w.IsFree(w.start));
    ASSERT_GE(w.DistanceToWalls(w.start), c.start_clearance_m);
    ASSERT_EQ(static_cast<int>(w.beacons.size()), c.beacons);
    for (const Vec2& b : w.beacons) ASSERT_GE(w.DistanceToWalls(b), c.beacon_min_wall_distance_m);
    ASSERT_EQ(static_cast<int>(gw.rooms.size()), c.rooms_x * c.rooms_y);
    ASSERT_TRUE(gw.corridor.has_value());

    const GridInfo g = WorldGridInfo(w, 0.1, 1.0);
    const auto reach = ReachableFreeCells(w, g, 0.4);
    auto fraction_reached = [&](const GeneratedWorld::Room& room) {
      int cells = 0, reached = 0;
      for (int i = 0; i < g.NumCells(); ++i) {
        const Vec2 p = g.CellCenter(g.CellOfIndex(i));
        if (p.x() > room.min.x() && p.x() < room.max.x() && p.y() > room.min.y() &&
            p.y() < room.max.y()) {
          ++cells;
          reached += reach[i];
        }
      }
      return cells > 0 ? static_cast<double>(reached) / cells : 0.0;
    };
    for (size_t r = 0; r < gw.rooms.size(); ++r) {
      ASSERT_GE(fraction_reached(gw.rooms[r]), 0.5) << "room " << r;
    }
    ASSERT_GE(fraction_reached(*gw.corridor), 0.5);
  }
}

TEST(WorldGeneratorTest, OtherShapesStayValid) {
  struct Shape {
    double w, h;
    int rx, ry;
    double corridor;
  };
  for (const Shape& s : {Shape{8, 6, 1, 1, 1.8}, Shape{30, 10, 5, 1, 1.8}, Shape{20, 20, 3, 4, 0.0},
                         Shape{12, 30, 2, 5, 2.5}}) {
    for (std::uint64_t seed = 0; seed < 10; ++seed) {
      WorldGeneratorConfig c;
      c.seed = seed;
      c.width_m = s.w;
      c.height_m = s.h;
      c.rooms_x = s.rx;
      c.rooms_y = s.ry;
      c.corridor_width_m = s.corridor;
      ASSERT_TRUE(c.Validate().empty()) << Join(c.Validate());
      const GeneratedWorld gw = GenerateWorldLayout(c);
      const auto errors = ValidateWorld(gw.world, "generated");
      ASSERT_TRUE(errors.empty()) << Join(errors);
      EXPECT_EQ(gw.corridor.has_value(), s.ry >= 2 && s.corridor > 0.0);
      const auto reach = ReachableFreeCells(gw.world, WorldGridInfo(gw.world, 0.1, 1.0), 0.4);
      const GridInfo g = WorldGridInfo(gw.world, 0.1, 1.0);
      for (const auto& room : gw.rooms) {
        const Vec2 centre = 0.5 * (room.min + room.max);
        // Some cell within 1.5 m of each room's centre is reachable (clutter may sit on it).
        bool found = false;
        for (int dy = -15; dy <= 15 && !found; ++dy) {
          for (int dx = -15; dx <= 15 && !found; ++dx) {
            const Cell cell = g.WorldToCell(centre) + Cell(dx, dy);
            found = g.Contains(cell) && reach[g.Index(cell)];
          }
        }
        EXPECT_TRUE(found) << "seed " << seed << " room at " << centre.transpose();
      }
    }
  }
}

TEST(RoomGridForTest, KnownAnswersAndBadInputs) {
  // 30 rooms on 60 x 60 m: 5 x 6 and 6 x 5 are equally square; fewer columns wins.
  const std::optional<RoomGrid> building = RoomGridFor(30, 60.0, 60.0);
  ASSERT_TRUE(building.has_value());
  EXPECT_EQ(building->rooms_x, 5);
  EXPECT_EQ(building->rooms_y, 6);
  // 7 rooms on 20 x 10 m: 4 x 2 (8 rooms of 5 x 5 m) beats 7 x 1 and 1 x 7.
  const std::optional<RoomGrid> seven = RoomGridFor(7, 20.0, 10.0);
  ASSERT_TRUE(seven.has_value());
  EXPECT_EQ(seven->rooms_x, 4);
  EXPECT_EQ(seven->rooms_y, 2);
  EXPECT_EQ(RoomGridFor(1, 5.0, 5.0)->rooms_x, 1);
  EXPECT_EQ(RoomGridFor(400, 100.0, 100.0)->rooms_y, 20);
  EXPECT_FALSE(RoomGridFor(0, 60.0, 60.0).has_value());
  EXPECT_FALSE(RoomGridFor(401, 60.0, 60.0).has_value());
  EXPECT_FALSE(RoomGridFor(30, std::nan(""), 60.0).has_value());
  EXPECT_FALSE(RoomGridFor(30, 60.0, -1.0).has_value());
}

// A building-scale world (60 x 60 m, 30 rooms, 1.0 m doors) is valid and every room reachable
// by a 0.1 m robot with 0.3 m inflation.
TEST(WorldGeneratorTest, BuildingScaleWorldIsValidAndReachable) {
  WorldGeneratorConfig c;
  c.seed = 3;
  c.width_m = 60.0;
  c.height_m = 60.0;
  const RoomGrid grid = *RoomGridFor(30, c.width_m, c.height_m);
  c.rooms_x = grid.rooms_x;
  c.rooms_y = grid.rooms_y;
  c.door_width_m = 1.0;
  c.clutter_polygons = 30;
  c.beacons = 40;
  ASSERT_TRUE(c.Validate().empty()) << Join(c.Validate());
  const GeneratedWorld gw = GenerateWorldLayout(c);
  ASSERT_TRUE(ValidateWorld(gw.world, "building").empty());
  EXPECT_EQ(static_cast<int>(gw.rooms.size()), 30);
  const GridInfo g = WorldGridInfo(gw.world, 0.1, 1.0);
  const auto reach = ReachableFreeCells(gw.world, g, 0.4);
  for (size_t r = 0; r < gw.rooms.size(); ++r) {
    const Vec2 centre = 0.5 * (gw.rooms[r].min + gw.rooms[r].max);
    int reached = 0;
    // Some cell within 1 m of the room centre is reached (clutter may cover the centre).
    for (int i = 0; i < g.NumCells() && reached == 0; ++i) {
      if ((g.CellCenter(g.CellOfIndex(i)) - centre).norm() < 1.0) reached += reach[i];
    }
    EXPECT_GT(reached, 0) << "room " << r;
  }
}

TEST(WorldGeneratorTest, DeterministicFromSeed) {
  WorldGeneratorConfig c;
  c.seed = 7;
  const std::string a = WorldToYaml(GenerateWorld(c));
  EXPECT_EQ(a, WorldToYaml(GenerateWorld(c)));
  c.seed = 8;
  EXPECT_NE(a, WorldToYaml(GenerateWorld(c)));
}

TEST(WorldGeneratorTest, ConfigValidateReportsEveryProblem) {
  EXPECT_TRUE(WorldGeneratorConfig{}.Validate().empty());
  WorldGeneratorConfig c;
  c.width_m = -1;
  c.rooms_x = 0;
  c.beacons = -2;
  c.extra_door_probability = 1.5;
  const auto errors = c.Validate();
  ASSERT_EQ(errors.size(), 4u) << Join(errors);
  EXPECT_NE(errors[0].find("width_m"), std::string::npos);
  EXPECT_THROW(GenerateWorld(c), std::invalid_argument);

  WorldGeneratorConfig cramped;
  cramped.rooms_x = 10;  // 2 m rooms cannot hold a 1.2 m doorway away from the corners
  const auto e2 = cramped.Validate();
  ASSERT_EQ(e2.size(), 1u) << Join(e2);
  EXPECT_NE(e2[0].find("too narrow"), std::string::npos);

  WorldGeneratorConfig huge;
  huge.width_m = 500;
  huge.height_m = 500;
  EXPECT_FALSE(huge.Validate().empty());
}

TEST(WorldGeneratorTest, YamlRoundTripIsExact) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    WorldGeneratorConfig c;
    c.seed = seed;
    const World w = GenerateWorld(c);
    const auto back = LoadWorldFromYaml(WorldToYaml(w), "round_trip", "");
    ASSERT_TRUE(back.ok()) << Join(back.errors);
    ExpectSameWorld(w, *back.world);
  }
  World named;
  named.name = "two words: \"quoted\"";
  named.boundary_max = Vec2(1e-3 * 3, 1.0 / 3.0);
  named.start = Vec2(1e-3, 0.1);
  const auto back = LoadWorldFromYaml(WorldToYaml(named), "round_trip", "");
  ASSERT_TRUE(back.ok()) << Join(back.errors);
  ExpectSameWorld(named, *back.world);
}

TEST(WorldGeneratorTest, RasterWorldRoundTrip) {
  const auto office = LoadWorldFile(std::string(EE_SOURCE_DIR) + "/config/worlds/office.yaml");
  ASSERT_TRUE(office.ok()) << Join(office.errors);
  EXPECT_THROW(WorldToYaml(*office.world), std::invalid_argument);
  const fs::path dir = fs::path(testing::TempDir()) / "world_generator_raster";
  fs::create_directories(dir);
  ASSERT_TRUE(WriteRasterPgm(*office.world->raster, (dir / "copy.pgm").string()));
  const auto back =
      LoadWorldFromYaml(WorldToYaml(*office.world, "copy.pgm"), "copy.yaml", dir.string());
  ASSERT_TRUE(back.ok()) << Join(back.errors);
  ExpectSameWorld(*office.world, *back.world);
}

TEST(WorldGeneratorTest, SampleFreePointsGivesUp) {
  World w;
  w.boundary_max = Vec2(2, 2);
  EXPECT_FALSE(SampleFreePoints(w, 1, 1, 1.5, 1000).has_value());
  const auto pts = SampleFreePoints(w, 5, 1, 0.5, 100000);
  ASSERT_TRUE(pts.has_value());
  for (const Vec2& p : *pts) EXPECT_GE(w.DistanceToWalls(p), 0.5);
}

}  // namespace
}  // namespace entropy_explorer::world
