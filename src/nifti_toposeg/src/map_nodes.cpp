#include "nifti_toposeg/map_nodes.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace nifti_toposeg {

namespace {

long floorDiv(long a, long b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

// Integer cell offset of `value` from `anchor` when it lies on the lattice, else false.
bool latticeOffset(double value, double anchor, double resolution, long* offset) {
  const double cells = (value - anchor) / resolution;
  const double rounded = std::round(cells);
  if (std::fabs(cells - rounded) > 1e-3) return false;
  *offset = static_cast<long>(rounded);
  return true;
}

}  // namespace

std::string NodeGridParams::validate() const {
  std::ostringstream err;
  if (!(node_size > 0.0) || !std::isfinite(node_size)) err << "node_size must be > 0; ";
  if (free_threshold < 1 || free_threshold > 101) err << "free_threshold must be in 1..101; ";
  if (occupied_threshold < 0 || occupied_threshold > 100) err << "occupied_threshold must be in 0..100; ";
  if (free_threshold > occupied_threshold) err << "free_threshold must not exceed occupied_threshold; ";
  if (!(min_free_fraction > 0.0 && min_free_fraction <= 1.0)) err << "min_free_fraction must be in (0, 1]; ";
  return err.str();
}

MapNodeGridder::MapNodeGridder(const NodeGridParams& params) : params_(params) {}

void MapNodeGridder::reset() {
  anchored_ = false;
  have_previous_ = false;
  previous_ = NodeGrid();
}

std::string MapNodeGridder::update(const GridView& grid, NodeGrid* out) {
  if (grid.width < 0 || grid.height < 0) return "negative grid size";
  if (!(grid.resolution > 0.0) || !std::isfinite(grid.resolution)) return "resolution must be finite and > 0";
  if (!std::isfinite(grid.origin_x) || !std::isfinite(grid.origin_y)) return "origin must be finite";
  if (grid.width * static_cast<long>(grid.height) > 0 && grid.data == nullptr) return "no cell data";
  const long cells_total = static_cast<long>(grid.width) * grid.height;
  for (long k = 0; k < cells_total; ++k) {
    if (grid.data[k] < -1 || grid.data[k] > 100) return "cell values must be -1 or 0..100";
  }

  long offset_row = 0, offset_col = 0;
  const bool same_resolution = anchored_ && std::fabs(grid.resolution - anchor_resolution_) <= 1e-9 * anchor_resolution_;
  if (!same_resolution || !latticeOffset(grid.origin_y, anchor_y_, grid.resolution, &offset_row) ||
      !latticeOffset(grid.origin_x, anchor_x_, grid.resolution, &offset_col)) {
    reset();
    anchored_ = true;
    anchor_x_ = grid.origin_x;
    anchor_y_ = grid.origin_y;
    anchor_resolution_ = grid.resolution;
    offset_row = offset_col = 0;
  }

  const int s = std::max(1, static_cast<int>(std::lround(params_.node_size / grid.resolution)));
  NodeGrid g;
  g.cells_per_node = s;
  g.resolution = grid.resolution;
  g.first_row = floorDiv(offset_row, s);
  g.first_col = floorDiv(offset_col, s);
  // Cells of padding before the grid's first row / column so that node borders lie on the lattice.
  const int pad_row = static_cast<int>(offset_row - g.first_row * s);
  const int pad_col = static_cast<int>(offset_col - g.first_col * s);
  g.rows = grid.height == 0 ? 0 : (pad_row + grid.height + s - 1) / s;
  g.cols = grid.width == 0 ? 0 : (pad_col + grid.width + s - 1) / s;
  const size_t n = static_cast<size_t>(g.rows) * g.cols;
  g.counts.assign(n, NodeCounts());
  for (int r = 0; r < grid.height; ++r) {
    const int node_row = (r + pad_row) / s;
    const std::int8_t* row = grid.data + static_cast<long>(r) * grid.width;
    for (int c = 0; c < grid.width; ++c) {
      NodeCounts& k = g.counts[g.index(node_row, (c + pad_col) / s)];
      const int v = row[c];
      ++k.cells;
      if (v < 0) {
        ++k.unknown;
      } else {
        if (v < params_.free_threshold) ++k.free;
        if (v >= params_.occupied_threshold) ++k.occupied;
      }
    }
  }

  g.free_fraction.resize(n);
  g.free.resize(n);
  g.updated.resize(n);
  g.centre_x.resize(n);
  g.centre_y.resize(n);
  const long drow = have_previous_ ? g.first_row - previous_.first_row : 0;
  const long dcol = have_previous_ ? g.first_col - previous_.first_col : 0;
  for (int i = 0; i < g.rows; ++i) {
    const int row_lo = std::clamp(i * s - pad_row, 0, grid.height);
    const int row_hi = std::clamp((i + 1) * s - pad_row, 0, grid.height);
    for (int j = 0; j < g.cols; ++j) {
      const int k = g.index(i, j);
      const NodeCounts& c = g.counts[k];
      const int col_lo = std::clamp(j * s - pad_col, 0, grid.width);
      const int col_hi = std::clamp((j + 1) * s - pad_col, 0, grid.width);
      g.centre_x[k] = grid.origin_x + 0.5 * (col_lo + col_hi) * grid.resolution;
      g.centre_y[k] = grid.origin_y + 0.5 * (row_lo + row_hi) * grid.resolution;
      g.free_fraction[k] = c.cells > 0 ? static_cast<float>(c.free) / c.cells : 0.0f;
      g.free[k] = c.cells > 0 && c.free >= params_.min_free_fraction * c.cells;
      bool was_free = false, changed = true;
      const long pi = i + drow, pj = j + dcol;
      if (have_previous_ && pi >= 0 && pi < previous_.rows && pj >= 0 && pj < previous_.cols) {
        const int pk = previous_.index(static_cast<int>(pi), static_cast<int>(pj));
        changed = !(previous_.counts[pk] == c);
        was_free = previous_.free[pk];
      }
      g.updated[k] = changed;
      if (g.free[k]) g.free_area += g.nodeArea();
      if (changed && (g.free[k] || was_free)) g.updated_free_area += g.nodeArea();
    }
  }
  // Free nodes that vanished from the grid altogether (it shrank) are changes too.
  if (have_previous_) {
    for (int pi = 0; pi < previous_.rows; ++pi) {
      for (int pj = 0; pj < previous_.cols; ++pj) {
        const long i = pi - drow, j = pj - dcol;
        const bool inside = i >= 0 && i < g.rows && j >= 0 && j < g.cols;
        if (!inside && previous_.free[previous_.index(pi, pj)]) g.updated_free_area += g.nodeArea();
      }
    }
  }
  previous_ = g;
  have_previous_ = true;
  *out = std::move(g);
  return {};
}

}  // namespace nifti_toposeg
