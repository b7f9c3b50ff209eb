#include "nifti_nav/grid_astar.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace nifti_nav {
namespace {

constexpr double kSqrt2 = 1.4142135623730951;
constexpr int kRowStep[8] = {-1, 1, 0, 0, -1, -1, 1, 1};
constexpr int kColStep[8] = {0, 0, -1, 1, -1, 1, -1, 1};

struct Open {
  double f, h;
  std::int64_t cell;
  // Smallest f first; ties towards smaller h (deeper nodes), so open areas are not flooded.
  bool operator<(const Open& o) const { return f != o.f ? f > o.f : h > o.h; }
};

double octile(int d_row, int d_col) {
  const int a = std::abs(d_row), b = std::abs(d_col);
  return std::max(a, b) + (kSqrt2 - 1.0) * std::min(a, b);
}

}  // namespace

GridAstar::GridAstar(const float* costs, int rows, int cols) : costs_(costs), rows_(rows), cols_(cols) {}

bool GridAstar::enterable(int row, int col) const {
  if (row < 0 || col < 0 || row >= rows_ || col >= cols_) return false;
  const float c = costs_[static_cast<std::int64_t>(row) * cols_ + col];
  return std::isfinite(c) && c >= 0.0f;
}

std::vector<GridCell> GridAstar::search(GridCell start, GridCell goal, std::size_t* expanded) const {
  if (expanded) *expanded = 0;
  const bool start_inside = start.row >= 0 && start.col >= 0 && start.row < rows_ && start.col < cols_;
  if (!start_inside || !enterable(goal.row, goal.col)) return {};
  const auto index = [this](int row, int col) { return static_cast<std::int64_t>(row) * cols_ + col; };
  const std::int64_t start_index = index(start.row, start.col), goal_index = index(goal.row, goal.col);

  // Flat per-cell arrays: one allocation per search (a few ms for millions of cells), then O(1) access.
  const std::size_t size = static_cast<std::size_t>(rows_) * cols_;
  std::vector<float> best(size, std::numeric_limits<float>::infinity());
  std::vector<std::int32_t> parent(size, -1);
  std::vector<bool> closed(size, false);
  std::priority_queue<Open> open;
  const double h0 = octile(goal.row - start.row, goal.col - start.col);
  best[start_index] = 0.0f;
  open.push({h0, h0, start_index});
  bool found = false;
  while (!open.empty()) {
    const Open top = open.top();
    open.pop();
    if (closed[top.cell]) continue;
    closed[top.cell] = true;
    if (expanded) ++*expanded;
    if (top.cell == goal_index) {
      found = true;
      break;
    }
    const int row = static_cast<int>(top.cell / cols_), col = static_cast<int>(top.cell % cols_);
    const double cost_here = best[top.cell];
    for (int d = 0; d < 8; ++d) {
      const int r = row + kRowStep[d], c = col + kColStep[d];
      if (!enterable(r, c)) continue;
      const bool diagonal = kRowStep[d] != 0 && kColStep[d] != 0;
      if (diagonal && !(enterable(row + kRowStep[d], col) && enterable(row, col + kColStep[d]))) continue;
      const std::int64_t next = index(r, c);
      const double cost = cost_here + (diagonal ? kSqrt2 : 1.0) * costs_[next];
      if (closed[next] || cost >= best[next]) continue;
      best[next] = static_cast<float>(cost);
      parent[next] = static_cast<std::int32_t>(top.cell);
      const double h = octile(goal.row - r, goal.col - c);
      open.push({cost + h, h, next});
    }
  }
  if (!found) return {};
  std::vector<GridCell> path;
  for (std::int64_t cell = goal_index; cell != -1; cell = parent[cell]) {
    path.push_back({static_cast<int>(cell / cols_), static_cast<int>(cell % cols_)});
  }
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace nifti_nav
