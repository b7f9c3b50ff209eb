// 8-connected A* on a grid of entry costs: the ROS-free search behind nifti_nav.planner.
#pragma once

#include <cstdint>
#include <vector>

namespace nifti_nav {

struct GridCell {
  int row;
  int col;
};

// Entering a cell costs the step length in cells (1, or sqrt(2) diagonally) times its entry cost; an infinite
// or negative entry cost blocks the cell. A diagonal step needs both orthogonal neighbours enterable (no
// corner cutting). The octile heuristic is admissible for entry costs >= 1. The work grows with the cells
// expanded, not with the grid; per-cell arrays (9 bytes a cell) are allocated once per search.
class GridAstar {
 public:
  // costs: rows * cols entry costs, row-major; kept by reference, must outlive the searches.
  GridAstar(const float* costs, int rows, int cols);

  // Cells from start to goal, both included; empty when the goal cannot be reached (or either cell is off the
  // grid or blocked; a blocked start is left anyway). expanded, when given, receives the cells expanded.
  std::vector<GridCell> search(GridCell start, GridCell goal, std::size_t* expanded = nullptr) const;

 private:
  bool enterable(int row, int col) const;

  const float* costs_;
  int rows_, cols_;
};

}  // namespace nifti_nav
