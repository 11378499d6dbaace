#include "entropy_explorer/core/mapping/bresenham.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace entropy_explorer::mapping {
namespace {

std::vector<Cell> Cells(std::initializer_list<std::pair<int, int>> list) {
  std::vector<Cell> out;
  for (const auto& p : list) out.emplace_back(p.first, p.second);
  return out;
}

void ExpectSameCells(const std::vector<Cell>& expected, const std::vector<Cell>& actual) {
  ASSERT_EQ(expected.size(), actual.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_TRUE((expected[i] == actual[i]).all())
        << "cell " << i << ": expected (" << expected[i].x() << ", " << expected[i].y()
        << "), got (" << actual[i].x() << ", " << actual[i].y() << ")";
  }
}

// Hand-computed: ideal y = 0.4 x rounds to 0, 0, 1, 1, 2, 2.
const std::vector<Cell> kShallow = Cells({{0, 0}, {1, 0}, {2, 1}, {3, 1}, {4, 2}, {5, 2}});

TEST(BresenhamTest, KnownAnswerInEveryOctant) {
  // The 8 symmetries of the square map the first-octant line onto one line in each octant; the
  // traversal rounds symmetrically, so each result is the mirrored known answer.
  for (int swap = 0; swap < 2; ++swap) {
    for (int sx : {1, -1}) {
      for (int sy : {1, -1}) {
        auto transform = [&](const Cell& c) {
          const Cell s = swap ? Cell(c.y(), c.x()) : c;
          return Cell(sx * s.x(), sy * s.y());
        };
        std::vector<Cell> expected;
        for (const Cell& c : kShallow) expected.push_back(transform(c));
        SCOPED_TRACE(testing::Message() << "swap " << swap << " sx " << sx << " sy " << sy);
        ExpectSameCells(expected, BresenhamLine(Cell(0, 0), transform(Cell(5, 2))));
      }
    }
  }
}

TEST(BresenhamTest, KnownAnswersWrittenOut) {
  ExpectSameCells(Cells({{3, -4}, {3, -5}, {2, -6}, {2, -7}, {1, -8}, {1, -9}}),
                  BresenhamLine(Cell(3, -4), Cell(1, -9)));
  ExpectSameCells(Cells({{-1, 2}, {-2, 2}, {-3, 3}, {-4, 3}, {-5, 4}, {-6, 4}}),
                  BresenhamLine(Cell(-1, 2), Cell(-6, 4)));
  // Ties (ideal line exactly between two cells, y = 0.5 x) step the minor axis.
  ExpectSameCells(Cells({{0, 0}, {1, 1}, {2, 1}, {3, 2}, {4, 2}}),
                  BresenhamLine(Cell(0, 0), Cell(4, 2)));
}

TEST(BresenhamTest, AxesDiagonalsAndSingleCell) {
  ExpectSameCells(Cells({{2, 7}, {3, 7}, {4, 7}, {5, 7}}), BresenhamLine(Cell(2, 7), Cell(5, 7)));
  ExpectSameCells(Cells({{2, 7}, {1, 7}, {0, 7}}), BresenhamLine(Cell(2, 7), Cell(0, 7)));
  ExpectSameCells(Cells({{0, 0}, {0, 1}, {0, 2}}), BresenhamLine(Cell(0, 0), Cell(0, 2)));
  ExpectSameCells(Cells({{0, 0}, {0, -1}, {0, -2}}), BresenhamLine(Cell(0, 0), Cell(0, -2)));
  ExpectSameCells(Cells({{0, 0}, {1, 1}, {2, 2}}), BresenhamLine(Cell(0, 0), Cell(2, 2)));
  ExpectSameCells(Cells({{0, 0}, {-1, 1}, {-2, 2}}), BresenhamLine(Cell(0, 0), Cell(-2, 2)));
  ExpectSameCells(Cells({{0, 0}, {-1, -1}}), BresenhamLine(Cell(0, 0), Cell(-1, -1)));
  ExpectSameCells(Cells({{4, 4}}), BresenhamLine(Cell(4, 4), Cell(4, 4)));
}

TEST(BresenhamTest, InvariantsOnRandomLines) {
  std::mt19937_64 rng(42);
  for (int trial = 0; trial < 2000; ++trial) {
    const Cell a(static_cast<int>(rng() % 201) - 100, static_cast<int>(rng() % 201) - 100);
    const Cell b(static_cast<int>(rng() % 201) - 100, static_cast<int>(rng() % 201) - 100);
    const std::vector<Cell> line = BresenhamLine(a, b);
    const int dx = b.x() - a.x();
    const int dy = b.y() - a.y();
    const int major = std::max(std::abs(dx), std::abs(dy));
    ASSERT_EQ(static_cast<int>(line.size()), major + 1);
    EXPECT_TRUE((line.front() == a).all());
    EXPECT_TRUE((line.back() == b).all());
    for (size_t i = 0; i < line.size(); ++i) {
      if (i > 0) {
        // One step along the major axis per cell, never more than one cell apart.
        const Cell step = line[i] - line[i - 1];
        ASSERT_LE(std::abs(step.x()), 1);
        ASSERT_LE(std::abs(step.y()), 1);
        ASSERT_EQ(std::abs(dx) >= std::abs(dy) ? std::abs(step.x()) : std::abs(step.y()), 1);
      }
      if (major == 0) continue;
      // The minor coordinate is the ideal line's, rounded: off by at most half a cell.
      const double t = static_cast<double>(i) / major;
      const double ideal_x = a.x() + t * dx;
      const double ideal_y = a.y() + t * dy;
      EXPECT_LE(std::abs(line[i].x() - ideal_x), 0.5 + 1e-12);
      EXPECT_LE(std::abs(line[i].y() - ideal_y), 0.5 + 1e-12);
    }
  }
}

TEST(BresenhamTest, VisitorCanStopEarly) {
  int visited = 0;
  const bool reached = TraceLine(Cell(0, 0), Cell(10, 3), [&visited](const Cell& c) {
    ++visited;
    return c.x() < 4;
  });
  EXPECT_FALSE(reached);
  EXPECT_EQ(visited, 5);  // cells x = 0..4; the visitor refuses x = 4
  EXPECT_TRUE(TraceLine(Cell(0, 0), Cell(2, 1), [](const Cell&) { return true; }));
}

}  // namespace
}  // namespace entropy_explorer::mapping
