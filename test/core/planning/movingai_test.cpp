#include "entropy_explorer/core/planning/movingai.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <fstream>
#include <stdexcept>
#include <string>

#include "test_grids.h"

namespace entropy_explorer::planning {
namespace {

using testing::MovingAiPath;

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(MovingAiTest, LoadsArenaWithColumnXAndRowY) {
  const PlanningGrid grid = LoadMovingAiMap(MovingAiPath("arena.map"));
  EXPECT_EQ(grid.info.width, 49);
  EXPECT_EQ(grid.info.height, 49);
  EXPECT_DOUBLE_EQ(grid.info.resolution_m, 1.0);
  // Row 1 of the file is "TTT............TTTT.TTT...": x = 3 is the first '.', x = 2 a 'T'.
  EXPECT_TRUE(grid.IsBlocked(Cell(2, 1)));
  EXPECT_FALSE(grid.IsBlocked(Cell(3, 1)));
  EXPECT_TRUE(grid.IsBlocked(Cell(15, 1)));
  EXPECT_FALSE(grid.IsBlocked(Cell(19, 1)));
  const std::vector<MovingAiScenario> s = LoadMovingAiScenarios(MovingAiPath("arena.map.scen"));
  ASSERT_EQ(s.size(), 160u);
  EXPECT_EQ(s[0].bucket, 0);
  EXPECT_EQ(s[0].map, "maps/dao/arena.map");
  EXPECT_EQ(s[0].map_width, 49);
  EXPECT_EQ(s[0].start.matrix(), Cell(1, 11).matrix());
  EXPECT_EQ(s[0].goal.matrix(), Cell(1, 12).matrix());
  EXPECT_DOUBLE_EQ(s[0].optimal_length, 1.0);
  for (const MovingAiScenario& row : s) {
    EXPECT_FALSE(grid.IsBlocked(row.start));
    EXPECT_FALSE(grid.IsBlocked(row.goal));
  }
}

TEST(MovingAiTest, AllPassableAndBlockedCharacters) {
  const std::string path =
      WriteTemp("chars.map", "type octile\nheight 2\nwidth 4\nmap\n.GS@\r\nOTW.\n");
  const PlanningGrid grid = LoadMovingAiMap(path);
  EXPECT_EQ(grid.blocked, (std::vector<std::uint8_t>{0, 0, 0, 1, 1, 1, 1, 0}));
}

TEST(MovingAiTest, BadMapFilesNameTheProblem) {
  EXPECT_NE(ErrorOf([] { LoadMovingAiMap("/nonexistent/x.map"); }).find("cannot open"),
            std::string::npos);
  const auto map_error = [](const std::string& text) {
    const std::string path = WriteTemp("bad.map", text);
    return ErrorOf([&] { LoadMovingAiMap(path); });
  };
  EXPECT_NE(map_error("height 2\n").find(":1: expected 'type octile'"), std::string::npos);
  EXPECT_NE(map_error("type octile\nheight x\n").find(":2: expected 'height"), std::string::npos);
  EXPECT_NE(map_error("type octile\nheight 2\nwidth 2\nmap\n..\n.\n").find(":6: row has 1"),
            std::string::npos);
  EXPECT_NE(map_error("type octile\nheight 2\nwidth 2\nmap\n..\n").find("ends after 1 rows"),
            std::string::npos);
  EXPECT_NE(map_error("type octile\nheight 1\nwidth 2\nmap\n.x\n").find("unknown map character 'x'"),
            std::string::npos);
  EXPECT_NE(map_error("type octile\nheight 1\nwidth 2\nmap\n..\n@@\n").find("extra content"),
            std::string::npos);
}

TEST(MovingAiTest, BadScenarioFilesNameTheProblem) {
  EXPECT_NE(ErrorOf([] { LoadMovingAiScenarios("/nonexistent/x.scen"); }).find("cannot open"),
            std::string::npos);
  const auto scen_error = [](const std::string& text) {
    const std::string path = WriteTemp("bad.scen", text);
    return ErrorOf([&] { LoadMovingAiScenarios(path); });
  };
  EXPECT_NE(scen_error("version 2\n").find(":1: expected 'version 1'"), std::string::npos);
  EXPECT_NE(scen_error("version 1\n0\tm\t4\t4\t1\t1\t2\n").find(":2: expected 9"),
            std::string::npos);
  EXPECT_NE(scen_error("version 1\n0\tm\t4\t4\t1\tz\t2\t2\t1.0\n").find("field 6 'z'"),
            std::string::npos);
  EXPECT_NE(scen_error("version 1\n0\tm\t4\t4\t1\t1\t2\t2\tabc\n").find("optimal_length 'abc'"),
            std::string::npos);
  EXPECT_NE(scen_error("version 1\n0\tm\t4\t4\t1\t1\t4\t2\t3\n").find("outside"),
            std::string::npos);
  const std::string ok =
      WriteTemp("ok.scen", "version 1.0\n3\tmaps/a b.map\t4\t4\t1\t2\t3\t0\t2.41421\n\n");
  const std::vector<MovingAiScenario> s = LoadMovingAiScenarios(ok);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].map, "maps/a b.map");
  EXPECT_EQ(s[0].start.matrix(), Cell(1, 2).matrix());
  EXPECT_DOUBLE_EQ(s[0].optimal_length, 2.41421);
}

}  // namespace
}  // namespace entropy_explorer::planning
