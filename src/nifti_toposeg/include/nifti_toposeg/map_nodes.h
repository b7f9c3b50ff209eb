// Down-sampling of an occupancy grid into square nodes on a lattice that stays fixed while the map grows,
// with change detection between outputs. ROS-free; the map_nodes nodelet wraps it. The Python core
// (nifti_toposeg.grid) implements the same specification.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace nifti_toposeg {

struct NodeGridParams {
  double node_size = 0.5;          // m, side of a node
  int free_threshold = 25;         // a cell is free when 0 <= value < this
  int occupied_threshold = 65;     // occupied when value >= this
  double min_free_fraction = 0.5;  // a node is free when this fraction of its cells is free

  std::string validate() const;  // empty when valid, else what is wrong
};

// A row-major occupancy grid in ROS convention: cell (0, 0) at the origin, rows along +y, -1 unknown.
struct GridView {
  int width = 0, height = 0;
  double resolution = 0.0, origin_x = 0.0, origin_y = 0.0;
  const std::int8_t* data = nullptr;
};

struct NodeCounts {
  int free = 0, occupied = 0, unknown = 0, cells = 0;
  bool operator==(const NodeCounts& o) const {
    return free == o.free && occupied == o.occupied && unknown == o.unknown && cells == o.cells;
  }
};

struct NodeGrid {
  int cells_per_node = 1;
  double resolution = 0.0;
  long first_row = 0, first_col = 0;  // lattice index of node (0, 0)
  int rows = 0, cols = 0;
  std::vector<NodeCounts> counts;     // rows * cols, row-major
  std::vector<float> free_fraction;
  std::vector<std::uint8_t> free, updated;
  std::vector<double> centre_x, centre_y;  // m, centre of the node's cells inside the grid
  double updated_free_area = 0.0;    // m^2: updated nodes that are free now or were free before
  double free_area = 0.0;            // m^2 of free nodes

  double nodeArea() const { return cells_per_node * cells_per_node * resolution * resolution; }
  int index(int row, int col) const { return row * cols + col; }
};

class MapNodeGridder {
 public:
  explicit MapNodeGridder(const NodeGridParams& params);

  // Down-samples `grid` into `out`; change flags are relative to the previous successful call. The lattice
  // is anchored at the first grid's origin; a grid whose origin is off it by a fraction of a cell, or with
  // another resolution, re-anchors it (every node then counts as updated). Returns an empty string, or why
  // the grid was rejected (then `out` and the history are untouched).
  std::string update(const GridView& grid, NodeGrid* out);
  void reset();
  const NodeGridParams& params() const { return params_; }

 private:
  NodeGridParams params_;
  bool anchored_ = false;
  double anchor_x_ = 0.0, anchor_y_ = 0.0, anchor_resolution_ = 0.0;
  NodeGrid previous_;
  bool have_previous_ = false;
};

}  // namespace nifti_toposeg
