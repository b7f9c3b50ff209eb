#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "nifti_nav/grid_astar.h"

using nifti_nav::GridAstar;
using nifti_nav::GridCell;

namespace {
constexpr float kBlocked = std::numeric_limits<float>::infinity();

std::vector<float> openGrid(int rows, int cols) { return std::vector<float>(rows * cols, 1.0f); }

double length(const std::vector<GridCell>& path) {
  double total = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    total += std::hypot(path[i].row - path[i - 1].row, path[i].col - path[i - 1].col);
  }
  return total;
}
}  // namespace

TEST(GridAstar, StraightAndDiagonalPathsAreShortest) {
  auto grid = openGrid(20, 30);
  const GridAstar search(grid.data(), 20, 30);
  const auto straight = search.search({5, 2}, {5, 25});
  ASSERT_EQ(straight.size(), 24u);
  EXPECT_DOUBLE_EQ(length(straight), 23.0);
  const auto diagonal = search.search({0, 0}, {10, 10});
  EXPECT_NEAR(length(diagonal), 10.0 * std::sqrt(2.0), 1e-9);
  EXPECT_EQ(diagonal.front().row, 0);
  EXPECT_EQ(diagonal.back().col, 10);
}

TEST(GridAstar, GoesAroundAWallAndNeverCutsItsCorner) {
  auto grid = openGrid(20, 20);
  for (int r = 0; r < 15; ++r) grid[r * 20 + 10] = kBlocked;  // a wall down column 10 with a gap below
  const GridAstar search(grid.data(), 20, 20);
  const auto path = search.search({2, 2}, {2, 18});
  ASSERT_FALSE(path.empty());
  for (const auto& c : path) EXPECT_FALSE(c.col == 10 && c.row < 15);
  for (std::size_t i = 1; i < path.size(); ++i) {  // a diagonal step has both sides free
    const auto& a = path[i - 1];
    const auto& b = path[i];
    if (a.row != b.row && a.col != b.col) {
      EXPECT_TRUE(std::isfinite(grid[a.row * 20 + b.col]) && std::isfinite(grid[b.row * 20 + a.col]));
    }
  }
}

TEST(GridAstar, PrefersCheapCellsAndReportsNoPath) {
  auto grid = openGrid(11, 21);
  for (int c = 3; c < 18; ++c) grid[5 * 21 + c] = 50.0f;  // an expensive middle row
  const GridAstar search(grid.data(), 11, 21);
  const auto path = search.search({5, 0}, {5, 20});
  ASSERT_FALSE(path.empty());
  int expensive = 0;
  for (const auto& c : path) expensive += grid[c.row * 21 + c.col] > 1.0f;
  EXPECT_EQ(expensive, 0);

  for (int r = 0; r < 11; ++r) grid[r * 21 + 10] = kBlocked;
  EXPECT_TRUE(GridAstar(grid.data(), 11, 21).search({5, 0}, {5, 20}).empty());
  EXPECT_TRUE(search.search({5, 0}, {5, 10}).empty());  // blocked goal
  EXPECT_TRUE(search.search({-1, 0}, {5, 5}).empty());  // start off the grid
}

TEST(GridAstar, ExpandsOnlyAroundTheWayInALargeOpenGrid) {
  const int n = 2000;
  auto grid = openGrid(n, n);
  const GridAstar search(grid.data(), n, n);
  std::size_t expanded = 0;
  const auto path = search.search({1000, 100}, {1000, 1900}, &expanded);
  ASSERT_EQ(path.size(), 1801u);
  EXPECT_LT(expanded, 20000u);  // the heuristic leads straight there: nothing like the 4 million cells
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
