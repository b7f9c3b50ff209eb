#include "nifti_sim/world_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace nifti_sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

WorldModel::WorldModel(std::vector<std::uint8_t> occupied, int width, int height, double resolution,
                       double origin_x, double origin_y, double origin_yaw)
    : occupied_(std::move(occupied)),
      width_(width),
      height_(height),
      resolution_(resolution),
      origin_x_(origin_x),
      origin_y_(origin_y),
      origin_cos_(std::cos(origin_yaw)),
      origin_sin_(std::sin(origin_yaw)),
      origin_yaw_(origin_yaw) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("grid must have positive width and height");
  if (occupied_.size() != static_cast<size_t>(width) * static_cast<size_t>(height)) {
    throw std::invalid_argument("grid data size does not match width x height");
  }
  if (!(resolution > 0.0)) throw std::invalid_argument("resolution must be positive");
}

void WorldModel::addObject(const ObjectBox& box) {
  if (!(box.length > 0.0 && box.width > 0.0 && box.height > 0.0)) {
    throw std::invalid_argument("object dimensions must be positive");
  }
  objects_.push_back(box);
}

void WorldModel::toGrid(double x, double y, double* gx, double* gy) const {
  const double dx = x - origin_x_, dy = y - origin_y_;
  *gx = origin_cos_ * dx + origin_sin_ * dy;
  *gy = -origin_sin_ * dx + origin_cos_ * dy;
}

bool WorldModel::cellOccupied(int col, int row_from_bottom) const {
  const int row = height_ - 1 - row_from_bottom;
  return occupied_[static_cast<size_t>(row) * width_ + col] != 0;
}

bool WorldModel::isWallAt(double x, double y) const {
  double gx, gy;
  toGrid(x, y, &gx, &gy);
  const int col = static_cast<int>(std::floor(gx / resolution_));
  const int row = static_cast<int>(std::floor(gy / resolution_));
  if (col < 0 || row < 0 || col >= width_ || row >= height_) return false;
  return cellOccupied(col, row);
}

// Amanatides-Woo traversal of the grid cells along the ray, in grid coordinates (metres).
RayHit WorldModel::castWallRay(double gx, double gy, double dx, double dy, double max_range) const {
  RayHit hit;
  const double px = gx / resolution_, py = gy / resolution_;
  int col = static_cast<int>(std::floor(px)), row = static_cast<int>(std::floor(py));
  auto inside = [&](int c, int r) { return c >= 0 && r >= 0 && c < width_ && r < height_; };
  if (inside(col, row) && cellOccupied(col, row)) {
    hit.distance = 0.0;
    return hit;
  }
  const int step_col = dx > 0 ? 1 : -1, step_row = dy > 0 ? 1 : -1;
  const double t_delta_col = dx != 0.0 ? resolution_ / std::fabs(dx) : kInf;
  const double t_delta_row = dy != 0.0 ? resolution_ / std::fabs(dy) : kInf;
  double t_next_col = dx != 0.0 ? ((col + (dx > 0 ? 1 : 0)) - px) * resolution_ / dx : kInf;
  double t_next_row = dy != 0.0 ? ((row + (dy > 0 ? 1 : 0)) - py) * resolution_ / dy : kInf;
  while (true) {
    double t;
    bool crossed_column_boundary;
    if (t_next_col < t_next_row) {
      col += step_col;
      t = t_next_col;
      t_next_col += t_delta_col;
      crossed_column_boundary = true;
    } else {
      row += step_row;
      t = t_next_row;
      t_next_row += t_delta_row;
      crossed_column_boundary = false;
    }
    if (t > max_range) return hit;
    if (!inside(col, row)) {
      // Leaving the grid: nothing beyond it.
      if ((col < 0 && step_col < 0) || (col >= width_ && step_col > 0) || (row < 0 && step_row < 0) ||
          (row >= height_ && step_row > 0)) {
        return hit;
      }
      continue;
    }
    if (cellOccupied(col, row)) {
      hit.distance = t;
      hit.face = crossed_column_boundary ? 0 : 1;
      hit.face_coordinate = crossed_column_boundary ? gy + t * dy : gx + t * dx;
      return hit;
    }
  }
}

RayHit intersectBox(const ObjectBox& box, double x, double y, double dx, double dy) {
  RayHit hit;
  const double c = std::cos(box.yaw), s = std::sin(box.yaw);
  const double ox = x - box.x, oy = y - box.y;
  const double lx = c * ox + s * oy, ly = -s * ox + c * oy;
  const double ldx = c * dx + s * dy, ldy = -s * dx + c * dy;
  const double hl = 0.5 * box.length, hw = 0.5 * box.width;

  double t_enter = -kInf, t_exit = kInf;
  int face = -1;
  auto slab = [&](double origin, double dir, double half, int face_if_positive_dir, int face_if_negative_dir) {
    if (std::fabs(dir) < 1e-12) {
      if (origin < -half || origin > half) t_enter = kInf;  // parallel and outside: no hit
      return;
    }
    double t0 = (-half - origin) / dir, t1 = (half - origin) / dir;
    const int entry_face = dir > 0 ? face_if_positive_dir : face_if_negative_dir;
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > t_enter) {
      t_enter = t0;
      face = entry_face;
    }
    t_exit = std::min(t_exit, t1);
  };
  slab(lx, ldx, hl, 1, 0);  // moving along +x enters through the back face (-x)
  slab(ly, ldy, hw, 3, 2);  // moving along +y enters through the right face (-y)
  if (!(t_enter <= t_exit) || t_exit < 0.0) return hit;
  if (t_enter < 0.0) {  // ray starts inside the box
    hit.distance = 0.0;
    return hit;
  }
  hit.distance = t_enter;
  hit.face = face;
  const double hx = lx + t_enter * ldx, hy = ly + t_enter * ldy;
  // Face coordinate runs left to right as seen by a viewer facing the face from outside.
  switch (face) {
    case 0: hit.face_coordinate = hy + hw; break;
    case 1: hit.face_coordinate = hw - hy; break;
    case 2: hit.face_coordinate = hl - hx; break;
    default: hit.face_coordinate = hx + hl; break;
  }
  return hit;
}

RayHit WorldModel::castRay(double x, double y, double angle, double max_range) const {
  const double dx = std::cos(angle), dy = std::sin(angle);
  double gx, gy;
  toGrid(x, y, &gx, &gy);
  const double gdx = origin_cos_ * dx + origin_sin_ * dy, gdy = -origin_sin_ * dx + origin_cos_ * dy;
  RayHit best = castWallRay(gx, gy, gdx, gdy, max_range);
  for (size_t i = 0; i < objects_.size(); ++i) {
    RayHit h = intersectBox(objects_[i], x, y, dx, dy);
    if (h.distance < best.distance && h.distance <= max_range) {
      best = h;
      best.object_index = static_cast<int>(i);
    }
  }
  return best;
}

std::vector<double> WorldModel::castRays(double x, double y, const std::vector<double>& angles,
                                         double max_range) const {
  std::vector<double> ranges(angles.size());
  for (size_t i = 0; i < angles.size(); ++i) ranges[i] = castRay(x, y, angles[i], max_range).distance;
  return ranges;
}

}  // namespace nifti_sim
