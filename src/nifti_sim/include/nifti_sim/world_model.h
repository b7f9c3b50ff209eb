// ROS-free geometry of a simulated world: an occupancy grid of walls plus solid oriented boxes (objects).
// Provides the two sensor kernels the simulator needs: laser ray casting and equirectangular panorama
// rendering. Angles follow REP 103 (radians, counter-clockwise positive, x forward, z up).
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

namespace nifti_sim {

enum class ObjectClass : int { kBox = 0, kCar = 1, kContainer = 2 };

struct Rgb {
  float r = 0.f, g = 0.f, b = 0.f;  // 0..255
};

// A solid box standing on the floor. Local frame: x along `length` (a car's front at +x), y along `width`.
struct ObjectBox {
  ObjectClass object_class = ObjectClass::kBox;
  double x = 0.0, y = 0.0, yaw = 0.0;
  double length = 1.0, width = 1.0, height = 1.0;
  Rgb color;
  std::uint32_t texture_seed = 0;
};

// Nearest intersection of a 2D ray with the world.
struct RayHit {
  double distance = std::numeric_limits<double>::infinity();
  int object_index = -1;  // -1: wall (or nothing when distance is infinite)
  int face = -1;          // objects: 0 front (+x), 1 back (-x), 2 left (+y), 3 right (-y)
  double face_coordinate = 0.0;  // metres along the hit surface (walls: along the wall)
};

struct PanoramaSettings {
  double camera_height = 0.8;  // metres above the floor
  double wall_height = 3.0;    // metres
  double light_gain = 1.0;     // global brightness factor of this frame
  double pixel_noise = 3.0;    // std-dev of additive sensor noise, 0..255 scale
  std::uint32_t frame_seed = 0;
};

class WorldModel {
 public:
  // `occupied` is row-major, row 0 = top image row (largest y), as in a map image.
  WorldModel(std::vector<std::uint8_t> occupied, int width, int height, double resolution, double origin_x,
             double origin_y, double origin_yaw);

  void addObject(const ObjectBox& box);
  const std::vector<ObjectBox>& objects() const { return objects_; }

  bool isWallAt(double x, double y) const;

  // Nearest hit of the ray from (x, y) along `angle`, up to `max_range` (no hit: distance = inf).
  RayHit castRay(double x, double y, double angle, double max_range) const;
  // Ranges along each angle; +inf where nothing is within max_range (REP 117).
  std::vector<double> castRays(double x, double y, const std::vector<double>& angles, double max_range) const;

  // Renders an RGB panorama (row-major, height x width x 3) seen from (x, y) with heading `yaw`. Column c
  // looks along azimuth `azimuths[c]` (relative to the heading) and row r along elevation `elevations[r]`;
  // the caller's camera model defines both, so this kernel holds no projection convention of its own.
  std::vector<std::uint8_t> renderPanorama(double x, double y, double yaw, const std::vector<double>& azimuths,
                                           const std::vector<double>& elevations,
                                           const PanoramaSettings& settings) const;

 private:
  RayHit castWallRay(double gx, double gy, double dx, double dy, double max_range) const;
  bool cellOccupied(int col, int row_from_bottom) const;
  void toGrid(double x, double y, double* gx, double* gy) const;

  std::vector<std::uint8_t> occupied_;
  int width_, height_;
  double resolution_, origin_x_, origin_y_, origin_cos_, origin_sin_, origin_yaw_;
  std::vector<ObjectBox> objects_;
};

// Intersection of a ray with one box: entry distance, face and face coordinate; distance inf when missed.
RayHit intersectBox(const ObjectBox& box, double x, double y, double dx, double dy);

}  // namespace nifti_sim
