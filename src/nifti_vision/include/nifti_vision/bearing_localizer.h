// Greedy RANSAC localization of objects from bearing detections (Algorithm 3 of the paper), and a map that
// keeps the localized objects across runs with stable ids. ROS-free; the LocalizerNodelet wraps it, the
// Python module nifti_vision._localizer exposes it, and nifti_vision.localizer_numpy implements the same
// specification (same random stream: both draw raw 32-bit numbers from an MT19937 seeded with `seed`).
//
// Algorithm, run per label (labels never mix, processed in sorted order, one RNG for the whole call):
//   while |D| >= min_detections:
//     (p*, D*) <- (none, {})
//     repeat max_iterations times:
//       pick two distinct detections at random; p <- midpoint of the shortest segment between their rays;
//       skip the pair when the rays are within min_pair_angle of parallel, or p lies behind either camera
//       (ray parameter < min_range) or beyond max_range;
//       D_1 <- detections consistent with p; then, while the set grows: p <- least-squares intersection of
//       the set (rejected, and the loop left, when ill-conditioned), D_j+1 <- consistent with p;
//       keep (p, D_j) when |D_j| > |D*| and p is a least-squares solution (at least one refinement
//       succeeded: an accepted object is never a bare two-ray point or an ill-conditioned set)
//     if |D*| >= min_detections: accept the object, D <- D \ D*; else stop.
// Consistent: v = p - o, t = v.d: min_range <= t, |v| <= max_range, and every enabled test holds:
//   angle(d, v) <= angle_threshold and/or |v - t d| <= distance_threshold.
// Least squares: p = argmin sum_i w_i |(I - d_i d_i^T)(p - o_i)|^2, i.e. A p = b with
//   A = sum w_i (I - d_i d_i^T), b = sum w_i (I - d_i d_i^T) o_i; rejected when the smallest eigenvalue of A
//   is below min_condition times the largest. With weight_by_range, w_i = 1 / t_i^2 (t_i at the current p):
//   the residual of a ray is then its angular error, the right weighting for bearing noise that is constant
//   in angle (near rays count more than far ones); else w_i = 1.
// Speed: when |D| > sample_size, a hypothesis is first scored on a random sample of sample_size detections
//   (drawn once per object) and only evaluated on all of D (and refined) when its sample score reaches the
//   best sample score seen so far for this object (at least 1). With |D| <= sample_size every hypothesis is
//   evaluated in full, exactly as in the paper.
//
// 3D or ground plane: the default is full 3D. The camera (0.8 m) and the object centres (~0.75 m for a
//   1.5 m car) are at about the same height, so rays are near-horizontal; the normal matrix A then nearly
//   decouples into the 2D intersection in x, y plus the mean height of the rays in z, so 3D costs no
//   horizontal accuracy, while the elevation keeps rejecting outliers (a random ray passes within 3 deg of
//   a point in 3D several times less often than in the ground projection). ground_plane = true projects
//   rays onto the ground (for detectors whose elevation is unreliable): x, y from the 2D intersection, z the
//   mean height of the consensus rays above (x, y); angles and ranges are then horizontal. Random rays
//   meet more often in the plane: use a tighter angle_threshold and a larger min_detections there.
// Phantoms: min_detections must exceed the largest chance consensus among the outliers (with 3,000
//   random rays over 60 x 40 m and the default cone, sets of up to ~17 occur; tests/bench/localizer_bench.py).
// The distance test alone accepts every ray from a camera within distance_threshold of p: raise min_range
//   with it (or combine it with the angle test).
//
// Covariance of an accepted object (formula): r_i = (I - d_i d_i^T)(p - o_i) the perpendicular residual,
//   sigma^2 = sum w_i |r_i|^2 / (2n - 3) (each ray gives 2 residual components, 3 unknowns) and
//   C = sigma^2 A^-1 (weights and A evaluated at p). Ground plane: sigma^2 = sum w_i |r_i|^2 / (n - 2),
//   C_xy = sigma^2 A_xy^-1, C_zz = var(heights) / n, no xz/yz terms.
// Orientation (facing yaw, REP 103: the object's +x axis): from the detections of the consensus set that
//   carry the side they saw, with u = horizontal direction from the camera to p: back -> yaw(u), front ->
//   yaw(u) + pi, left side -> yaw(u) + pi/2, right side -> yaw(u) - pi/2; circular mean of these. Unknown
//   (yaw_known false, yaw 0) without sided detections or when they disagree (mean resultant length below
//   min_yaw_agreement).
// Bad input: a detection with a non-finite origin, direction or confidence, or a direction of norm below
//   1e-9, is dropped (counted in LocalizeResult::dropped); directions are normalised. Invalid Options throw
//   std::invalid_argument.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace nifti_vision {

enum class Side { kUnknown, kBack, kFront, kLeft, kRight };

// "back", "front", "left", "right" (any case) or "" / "unknown"; anything else throws std::invalid_argument.
Side parseSide(const std::string& name);
std::string sideName(Side side);

struct Detection {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();     // camera centre, m
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // towards the object (normalised on use)
  std::string label;                                     // object class: detections of one label only mix
  double confidence = 1.0;                               // in [0, 1]
  Side side = Side::kUnknown;                            // side of the object the detection saw
  std::string color;                                     // colour name of the image box, "" unknown
};

struct LocalizerOptions {
  int min_detections = 10;          // D_min: consistent detections needed to accept an object (>= 2)
  int max_iterations = 1000;        // i_max: random pairs tried per object (>= 1)
  double angle_threshold = 0.05;    // rad (~2.9 deg, ~3 sigma of 1 deg bearing noise); <= 0 disables
  double distance_threshold = 0.0;  // m, perpendicular ray-point distance; <= 0 disables
  double min_range = 0.2;           // m: a point must be at least this far in front of a camera
  double max_range = 30.0;          // m: and at most this far from it
  double min_pair_angle = 0.1;      // rad: pairs of rays closer to parallel are skipped
  double min_baseline = 1.0;        // m: a consensus whose camera origins span less is not an object (a
                                    // robot standing still cannot triangulate); its rays stay unused
  double min_condition = 1e-4;      // smallest / largest eigenvalue of A for a least-squares solution
  int max_refinements = 20;         // cap of the refinement loop (>= 1; it stops when the set stops growing)
  int sample_size = 400;            // hypotheses are pre-scored on this many detections when |D| is larger
  bool weight_by_range = true;      // least-squares weights 1 / t^2 (angular residuals)
  bool ground_plane = false;        // 2D intersection on the ground, z from the rays' heights
  double min_yaw_agreement = 0.5;   // mean resultant length of the sided facing votes to trust the yaw
  std::uint32_t seed = 1;           // std::mt19937 seed; every localize() call restarts from it

  std::string validate() const;  // empty when valid, else what is wrong
};

struct LocalizedObject {
  std::string label;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();    // m
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // m^2
  std::vector<std::size_t> support;                      // indices into the input detections, ascending
  double confidence = 0.0;                               // mean confidence of the support
  bool yaw_known = false;
  double yaw = 0.0;           // rad, facing direction when yaw_known
  Side seen_side = Side::kUnknown;  // the side most sided detections saw (when yaw_known)
  double rms_angle = 0.0;     // rad, rms angle between the support rays and the directions to the position
  std::map<std::string, std::size_t> color_votes;  // colour name -> support detections that saw it
};

// The colour most votes name ("" without votes; a tie goes to the name first in alphabetical order).
std::string votedColor(const std::map<std::string, std::size_t>& votes);

// The rays of a sided detection meet on the face it saw, not at the object's centre: the centre of a box of
// `length` x `width` (along its facing axis, across it) seen on `seen_side`. Unchanged when the yaw is unknown.
Eigen::Vector3d faceToCentre(const LocalizedObject& object, double length, double width);

// A row-major occupancy grid as nav_msgs/OccupancyGrid holds it: -1 unknown, 0..100 occupied probability.
struct OccupancyView {
  const std::int8_t* data = nullptr;
  int width = 0, height = 0;
  double resolution = 0.05, origin_x = 0.0, origin_y = 0.0;
  int occupied_threshold = 65, free_threshold = 25;
};

// Uses the laser map where the camera's rays cannot: depth and the face's direction. Each support ray of a
// sided object is marched through the map from its origin to the first occupied cell within `depth_window`
// (m) of the triangulated point; the median of those hits is the seen face's centre (rays from a robot
// driving towards an object triangulate depth poorly). The occupied cells within `face_radius` of it give
// the face's direction (principal axis, when at least min_cells and elongated by `min_elongation`), whose
// normal pointing away from the cameras replaces the yaw for back views (front: towards; left/right views
// turn it by -+90 deg). Returns the number of rays that hit; the object is unchanged when fewer than
// min_hits did.
struct MapRefineOptions {
  // m: each supporting ray is searched for the face this far before and beyond the triangulated range (a
  // short baseline can put the face 2 m short: seen in vision_sim.test with 1.5 m)
  double depth_window = 3.0;
  double face_radius = 0.8, min_elongation = 3.0;
  int min_hits = 5, min_cells = 8;
};
int refineWithMap(const OccupancyView& map, const std::vector<Detection>& detections, const MapRefineOptions& options,
                  LocalizedObject* object);

// Whether the laser map allows an object centred at `centre` (x, y). Refuted when more than
// max_free_fraction of the cells within centre_radius are known free: the laser has seen through the place, so
// the rays met where nothing stands (rays that all pass one doorway on their way to an object beyond it, or
// a robot driving straight at an object: its rays fix no depth). A real object's inside stays unknown or
// occupied: the laser stops at its faces. Unseen when no occupied cell lies within outline_radius (the laser has
// not mapped the place yet: decide later). Otherwise consistent.
enum class MapSupport { kConsistent, kRefuted, kUnseen };
struct MapCheckOptions {
  double centre_radius = 0.6;      // m; below the half width of the objects checked (a car: 0.9 m)
  double max_free_fraction = 0.5;  // of the cells within centre_radius
  double outline_radius = 2.5;     // m; about the half length of the objects checked, plus their error
};
MapSupport checkOnMap(const OccupancyView& map, const Eigen::Vector2d& centre, const MapCheckOptions& options);

struct LocalizeResult {
  std::vector<LocalizedObject> objects;  // in acceptance order (per label, sorted labels)
  std::vector<std::size_t> unused;       // valid detections not used by any object, ascending
  std::size_t dropped = 0;               // detections dropped for bad numbers
};

class BearingLocalizer {
 public:
  explicit BearingLocalizer(const LocalizerOptions& options = LocalizerOptions());  // throws on invalid
  LocalizeResult localize(const std::vector<Detection>& detections) const;
  const LocalizerOptions& options() const { return options_; }

 private:
  LocalizerOptions options_;
};

// An object kept across localizer runs.
struct MapObject {
  std::string id;  // <label>_<k>, k = 1, 2, ... per label, never reused
  std::string label;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  std::size_t support = 0;  // detections merged into it over all runs
  double confidence = 0.0;  // support-weighted mean
  bool yaw_known = false;
  double yaw = 0.0;
  int updates = 0;  // estimates merged into it (1 when created)
  std::map<std::string, std::size_t> color_votes;  // summed over the merged estimates
  std::string color() const { return votedColor(color_votes); }
};

// Association: an estimate updates the nearest object of its label within association_distance (3D), else
// it becomes a new object. Update: support-weighted means (position, confidence; yaw as a circular mean of
// the known yaws), support and colour votes summed, covariance of the weighted mean of two independent estimates,
// C = (n1^2 C1 + n2^2 C2) / (n1 + n2)^2.
class ObjectMap {
 public:
  explicit ObjectMap(double association_distance = 2.0);  // throws unless > 0 and finite
  // Merges estimates in order (an estimate may merge into an object created earlier in the same call);
  // returns the id each one was given. Estimates with non-finite positions or zero support throw.
  std::vector<std::string> update(const std::vector<LocalizedObject>& estimates);
  const std::vector<MapObject>& objects() const { return objects_; }
  double associationDistance() const { return association_distance_; }
  // Objects of `label` with a known yaw also take estimates whose centre lies in their length x width
  // footprint grown by `margin` (a depth error along a car is larger than between two parked cars).
  void setFootprint(const std::string& label, double length, double width, double margin = 0.3);
  void clear();

 private:
  double association_distance_;
  std::vector<MapObject> objects_;
  std::vector<std::pair<std::string, int>> counters_;  // label -> last id number
  std::map<std::string, std::array<double, 3>> footprints_;  // label -> half length, half width (with margin)
};

}  // namespace nifti_vision
