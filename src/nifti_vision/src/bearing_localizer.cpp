// Greedy RANSAC localization from bearings; see bearing_localizer.h for the specification.
#include "nifti_vision/bearing_localizer.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>

namespace nifti_vision {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Rays of one label in structure-of-arrays form (vectorisable consistency tests).
struct Rays {
  std::vector<double> ox, oy, oz, dx, dy, dz;
  std::vector<std::size_t> input;  // index into the caller's detections
  std::vector<double> tan_elevation;  // ground plane: d_z / |d_xy| of the original ray
  std::size_t size() const { return ox.size(); }
  void push(const Rays& from, std::size_t k) {
    ox.push_back(from.ox[k]);
    oy.push_back(from.oy[k]);
    oz.push_back(from.oz[k]);
    dx.push_back(from.dx[k]);
    dy.push_back(from.dy[k]);
    dz.push_back(from.dz[k]);
    input.push_back(from.input[k]);
    tan_elevation.push_back(from.tan_elevation[k]);
  }
};

// The consistency test, shared by counting and collecting (same arithmetic order as the numpy version).
struct Test {
  double min_range, max_range2, cos2, dist2;
  bool use_angle, use_dist;

  bool operator()(const Rays& r, std::size_t i, const Eigen::Vector3d& p) const {
    const double vx = p.x() - r.ox[i], vy = p.y() - r.oy[i], vz = p.z() - r.oz[i];
    const double t = vx * r.dx[i] + vy * r.dy[i] + vz * r.dz[i];
    const double n2 = vx * vx + vy * vy + vz * vz;
    bool ok = (t >= min_range) & (n2 <= max_range2);
    if (use_angle) ok &= (t * t >= cos2 * n2);
    if (use_dist) ok &= (n2 - t * t <= dist2);
    return ok;
  }

  std::size_t count(const Rays& r, const Eigen::Vector3d& p) const {
    std::size_t c = 0;
    const std::size_t n = r.size();
    for (std::size_t i = 0; i < n; ++i) c += (*this)(r, i, p) ? 1 : 0;
    return c;
  }

  void collect(const Rays& r, const Eigen::Vector3d& p, std::vector<std::size_t>* out) const {
    out->clear();
    const std::size_t n = r.size();
    for (std::size_t i = 0; i < n; ++i)
      if ((*this)(r, i, p)) out->push_back(i);
  }
};

// Uniform integer in [0, n) from one raw 32-bit draw (multiply-shift; mirrored in numpy).
std::size_t draw(std::mt19937& rng, std::size_t n) {
  return static_cast<std::size_t>((static_cast<std::uint64_t>(rng()) * n) >> 32);
}

double weight(const LocalizerOptions& o, double t) {
  if (!o.weight_by_range) return 1.0;
  const double r = std::max(t, std::max(o.min_range, 1e-3));
  return 1.0 / (r * r);
}

// Normal equations of the (weighted) least-squares intersection of the rays `set` around position `p`.
void normalEquations(const Rays& r, const std::vector<std::size_t>& set, const Eigen::Vector3d& p,
                     const LocalizerOptions& o, Eigen::Matrix3d* a, Eigen::Vector3d* b) {
  a->setZero();
  b->setZero();
  for (std::size_t i : set) {
    const Eigen::Vector3d orig(r.ox[i], r.oy[i], r.oz[i]), d(r.dx[i], r.dy[i], r.dz[i]);
    const double w = weight(o, (p - orig).dot(d));
    const Eigen::Matrix3d m = Eigen::Matrix3d::Identity() - d * d.transpose();
    *a += w * m;
    *b += w * (m * orig);
  }
}

// Least-squares position of `set`; false when the system is ill-conditioned.
bool refine(const Rays& r, const std::vector<std::size_t>& set, const LocalizerOptions& o,
            Eigen::Vector3d* p) {
  if (set.size() < 2) return false;
  Eigen::Matrix3d a;
  Eigen::Vector3d b;
  normalEquations(r, set, *p, o, &a, &b);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(a);
  if (eig.info() != Eigen::Success) return false;
  const Eigen::Vector3d l = eig.eigenvalues();  // ascending
  if (!(l(2) > 0.0) || l(0) < o.min_condition * l(2)) return false;
  const Eigen::Matrix3d& v = eig.eigenvectors();
  const Eigen::Vector3d q = v * (v.transpose() * b).cwiseQuotient(l);
  if (!q.allFinite()) return false;
  *p = q;
  return true;
}

// Midpoint of the shortest segment between rays i and j; false for near-parallel rays or a point behind
// (or too near, or too far from) either camera.
bool pairPoint(const Rays& r, std::size_t i, std::size_t j, const LocalizerOptions& o, double sin2_min,
               Eigen::Vector3d* p) {
  const Eigen::Vector3d o1(r.ox[i], r.oy[i], r.oz[i]), d1(r.dx[i], r.dy[i], r.dz[i]);
  const Eigen::Vector3d o2(r.ox[j], r.oy[j], r.oz[j]), d2(r.dx[j], r.dy[j], r.dz[j]);
  const Eigen::Vector3d w0 = o1 - o2;
  const double b = d1.dot(d2), d = d1.dot(w0), e = d2.dot(w0);
  const double den = 1.0 - b * b;
  if (!(den >= sin2_min)) return false;
  const double s = (b * e - d) / den, t = (e - b * d) / den;
  if (s < o.min_range || t < o.min_range || s > o.max_range || t > o.max_range) return false;
  *p = 0.5 * ((o1 + s * d1) + (o2 + t * d2));
  return true;
}

LocalizedObject finish(const Rays& r, const std::vector<std::size_t>& set, const Eigen::Vector3d& p,
                       const std::vector<Detection>& dets, const LocalizerOptions& o) {
  LocalizedObject obj;
  const std::size_t n = set.size();
  obj.label = dets[r.input[set.front()]].label;
  obj.position = p;
  Eigen::Matrix3d a;
  Eigen::Vector3d b;
  normalEquations(r, set, p, o, &a, &b);
  double wr2 = 0.0, ang2 = 0.0, conf = 0.0, fx = 0.0, fy = 0.0;
  std::vector<double> heights;
  std::size_t sided = 0;
  std::size_t side_counts[5] = {0, 0, 0, 0, 0};
  for (std::size_t i : set) {
    const Eigen::Vector3d orig(r.ox[i], r.oy[i], r.oz[i]), d(r.dx[i], r.dy[i], r.dz[i]);
    const Eigen::Vector3d v = p - orig;
    const double t = v.dot(d);
    const Eigen::Vector3d res = v - t * d;
    wr2 += weight(o, t) * res.squaredNorm();
    const double ang = std::atan2(res.norm(), t);
    ang2 += ang * ang;
    const Detection& det = dets[r.input[i]];
    conf += det.confidence;
    if (!det.color.empty()) ++obj.color_votes[det.color];
    if (o.ground_plane) heights.push_back(dets[r.input[i]].origin.z() + r.tan_elevation[i] * t);
    const double hx = v.x(), hy = v.y();
    if (det.side != Side::kUnknown && hx * hx + hy * hy > 1e-18) {
      double yaw = std::atan2(hy, hx);
      if (det.side == Side::kFront) yaw += kPi;
      if (det.side == Side::kLeft) yaw += 0.5 * kPi;
      if (det.side == Side::kRight) yaw -= 0.5 * kPi;
      fx += std::cos(yaw);
      fy += std::sin(yaw);
      ++sided;
      ++side_counts[static_cast<int>(det.side)];
    }
  }
  obj.confidence = conf / static_cast<double>(n);
  obj.rms_angle = std::sqrt(ang2 / static_cast<double>(n));
  if (sided > 0 && std::hypot(fx, fy) >= o.min_yaw_agreement * static_cast<double>(sided) &&
      std::hypot(fx, fy) > 1e-12) {
    obj.yaw_known = true;
    obj.yaw = std::atan2(fy, fx);
    obj.seen_side = static_cast<Side>(std::max_element(side_counts, side_counts + 5) - side_counts);
  }
  if (!o.ground_plane) {
    const double sigma2 = wr2 / std::max(1.0, 2.0 * n - 3.0);
    obj.covariance = sigma2 * a.inverse();
  } else {
    const double sigma2 = wr2 / std::max(1.0, n - 2.0);
    obj.covariance.setZero();
    obj.covariance.topLeftCorner<2, 2>() = sigma2 * a.topLeftCorner<2, 2>().inverse();
    double mean = 0.0;
    for (double h : heights) mean += h;
    mean /= static_cast<double>(n);
    double var = 0.0;
    for (double h : heights) var += (h - mean) * (h - mean);
    var /= std::max(1.0, n - 1.0);
    obj.position.z() = mean;
    obj.covariance(2, 2) = var / static_cast<double>(n);
  }
  for (std::size_t i : set) obj.support.push_back(r.input[i]);
  std::sort(obj.support.begin(), obj.support.end());
  return obj;
}

bool finite3(const Eigen::Vector3d& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

}  // namespace

Side parseSide(const std::string& name) {
  std::string s;
  for (char c : name) s.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  if (s.empty() || s == "unknown") return Side::kUnknown;
  if (s == "back" || s == "rear") return Side::kBack;
  if (s == "front") return Side::kFront;
  if (s == "left") return Side::kLeft;
  if (s == "right") return Side::kRight;
  throw std::invalid_argument("unknown side '" + name + "' (back, front, left, right or unknown)");
}

std::string sideName(Side side) {
  switch (side) {
    case Side::kBack: return "back";
    case Side::kFront: return "front";
    case Side::kLeft: return "left";
    case Side::kRight: return "right";
    default: return "unknown";
  }
}

std::string LocalizerOptions::validate() const {
  std::ostringstream why;
  const bool angle = angle_threshold > 0.0, dist = distance_threshold > 0.0;
  if (min_detections < 2) why << "min_detections must be >= 2; ";
  if (!(min_baseline >= 0.0 && std::isfinite(min_baseline))) why << "min_baseline must be >= 0; ";
  if (max_iterations < 1) why << "max_iterations must be >= 1; ";
  if (!std::isfinite(angle_threshold) || angle_threshold >= 0.5 * kPi)
    why << "angle_threshold must be finite and below pi/2; ";
  if (!std::isfinite(distance_threshold)) why << "distance_threshold must be finite; ";
  if (!angle && !dist) why << "enable angle_threshold or distance_threshold (> 0); ";
  if (!std::isfinite(min_range) || min_range < 0.0) why << "min_range must be >= 0; ";
  if (!std::isfinite(max_range) || !(max_range > min_range)) why << "max_range must be finite and > min_range; ";
  if (!(min_pair_angle > 0.0 && min_pair_angle < 0.5 * kPi)) why << "min_pair_angle must be in (0, pi/2); ";
  if (!(min_condition > 0.0 && min_condition < 1.0)) why << "min_condition must be in (0, 1); ";
  if (max_refinements < 1) why << "max_refinements must be >= 1; ";
  if (!(min_yaw_agreement >= 0.0 && min_yaw_agreement <= 1.0)) why << "min_yaw_agreement must be in [0, 1]; ";
  std::string s = why.str();
  if (!s.empty()) s.resize(s.size() - 2);
  return s;
}

BearingLocalizer::BearingLocalizer(const LocalizerOptions& options) : options_(options) {
  const std::string why = options_.validate();
  if (!why.empty()) throw std::invalid_argument("invalid localizer options: " + why);
}

// Largest horizontal distance of the set's camera origins from their mean, doubled: the triangulation
// baseline (m).
double baseline(const Rays& r, const std::vector<std::size_t>& set) {
  double mx = 0.0, my = 0.0;
  for (std::size_t i : set) {
    mx += r.ox[i];
    my += r.oy[i];
  }
  mx /= static_cast<double>(set.size());
  my /= static_cast<double>(set.size());
  double far = 0.0;
  for (std::size_t i : set) far = std::max(far, std::hypot(r.ox[i] - mx, r.oy[i] - my));
  return 2.0 * far;
}

LocalizeResult BearingLocalizer::localize(const std::vector<Detection>& dets) const {
  const LocalizerOptions& o = options_;
  LocalizeResult result;
  std::map<std::string, Rays> by_label;
  std::vector<bool> used(dets.size(), false), valid(dets.size(), false);
  for (std::size_t k = 0; k < dets.size(); ++k) {
    const Detection& det = dets[k];
    const double norm = det.direction.norm();
    if (!finite3(det.origin) || !finite3(det.direction) || !std::isfinite(det.confidence) || !(norm > 1e-9)) {
      ++result.dropped;
      continue;
    }
    valid[k] = true;
    Eigen::Vector3d orig = det.origin, d = det.direction / norm;
    double tan_el = 0.0;
    if (o.ground_plane) {
      const double h = std::hypot(d.x(), d.y());
      if (h < 1e-6) continue;  // vertical ray: no ground bearing; stays unused
      tan_el = d.z() / h;
      d = Eigen::Vector3d(d.x() / h, d.y() / h, 0.0);
      orig.z() = 0.0;
    }
    Rays& r = by_label[det.label];
    r.ox.push_back(orig.x());
    r.oy.push_back(orig.y());
    r.oz.push_back(orig.z());
    r.dx.push_back(d.x());
    r.dy.push_back(d.y());
    r.dz.push_back(d.z());
    r.input.push_back(k);
    r.tan_elevation.push_back(tan_el);
  }

  const double cos_a = std::cos(o.angle_threshold);
  const Test test{o.min_range, o.max_range * o.max_range, cos_a * cos_a,
                  o.distance_threshold * o.distance_threshold, o.angle_threshold > 0.0,
                  o.distance_threshold > 0.0};
  const double sin_p = std::sin(o.min_pair_angle), sin2_min = sin_p * sin_p;
  const std::size_t d_min = static_cast<std::size_t>(o.min_detections);
  std::mt19937 rng(o.seed);
  std::vector<std::size_t> order, set, best, next;

  for (auto& entry : by_label) {
    Rays pool = std::move(entry.second);
    while (pool.size() >= d_min) {
      const std::size_t n = pool.size();
      const bool presample = o.sample_size > 0 && n > static_cast<std::size_t>(o.sample_size);
      Rays sample;
      if (presample) {
        const std::size_t m = static_cast<std::size_t>(o.sample_size);
        order.resize(n);
        for (std::size_t k = 0; k < n; ++k) order[k] = k;
        for (std::size_t k = 0; k < m; ++k) std::swap(order[k], order[k + draw(rng, n - k)]);
        for (std::size_t k = 0; k < m; ++k) sample.push(pool, order[k]);
      }
      std::size_t gate = 1;
      Eigen::Vector3d best_p = Eigen::Vector3d::Zero();
      best.clear();
      for (int it = 0; it < o.max_iterations; ++it) {
        const std::size_t i = draw(rng, n);
        std::size_t j = draw(rng, n - 1);
        if (j >= i) ++j;
        Eigen::Vector3d p;
        if (!pairPoint(pool, i, j, o, sin2_min, &p)) continue;
        if (presample) {
          const std::size_t s = test.count(sample, p);
          if (s < gate) continue;
          gate = s;
        }
        test.collect(pool, p, &set);
        bool refined = false;  // only least-squares positions become objects (well-conditioned)
        for (int k = 0; k < o.max_refinements; ++k) {
          Eigen::Vector3d q = p;
          if (!refine(pool, set, o, &q)) break;
          p = q;
          refined = true;
          test.collect(pool, p, &next);
          if (next.size() <= set.size()) break;
          set.swap(next);
        }
        if (refined && set.size() > best.size()) {
          best = set;
          best_p = p;
        }
      }
      if (best.size() < d_min) break;
      // Rays from (nearly) one spot cannot triangulate: such a set is set aside, not accepted or consumed.
      const bool triangulated = baseline(pool, best) >= o.min_baseline;
      if (triangulated) result.objects.push_back(finish(pool, best, best_p, dets, o));
      std::vector<bool> taken(n, false);
      for (std::size_t k : best) {
        taken[k] = true;
        if (triangulated) used[pool.input[k]] = true;
      }
      Rays rest;
      for (std::size_t k = 0; k < n; ++k)
        if (!taken[k]) rest.push(pool, k);
      pool = std::move(rest);
    }
  }
  for (std::size_t k = 0; k < dets.size(); ++k)
    if (valid[k] && !used[k]) result.unused.push_back(k);
  return result;
}

// --- ObjectMap ---------------------------------------------------------------------------------------

ObjectMap::ObjectMap(double association_distance) : association_distance_(association_distance) {
  if (!std::isfinite(association_distance) || !(association_distance > 0.0))
    throw std::invalid_argument("association_distance must be finite and > 0");
}

void ObjectMap::clear() {
  objects_.clear();
  counters_.clear();
}

void ObjectMap::setFootprint(const std::string& label, double length, double width, double margin) {
  if (!(length > 0.0 && width > 0.0 && margin >= 0.0 && std::isfinite(length + width + margin)))
    throw std::invalid_argument("footprint of '" + label + "' needs a positive length and width");
  footprints_[label] = {0.5 * length + margin, 0.5 * width + margin, margin};
}

std::vector<std::string> ObjectMap::update(const std::vector<LocalizedObject>& estimates) {
  for (const auto& e : estimates) {
    if (!finite3(e.position) || !e.covariance.allFinite())
      throw std::invalid_argument("object estimate of label '" + e.label + "' has non-finite numbers");
    if (e.support.empty()) throw std::invalid_argument("object estimate of label '" + e.label + "' has no support");
  }
  std::vector<std::string> ids;
  for (const auto& e : estimates) {
    MapObject* match = nullptr;
    double nearest = association_distance_;
    const auto footprint = footprints_.find(e.label);
    for (auto& obj : objects_) {
      if (obj.label != e.label) continue;
      const double dist = (obj.position - e.position).norm();
      bool inside = false;
      if (footprint != footprints_.end() && obj.yaw_known) {
        const Eigen::Vector3d d = e.position - obj.position;
        const double along = std::cos(obj.yaw) * d.x() + std::sin(obj.yaw) * d.y();
        const double across = -std::sin(obj.yaw) * d.x() + std::cos(obj.yaw) * d.y();
        inside = std::fabs(along) <= footprint->second[0] && std::fabs(across) <= footprint->second[1];
      }
      if (dist <= nearest || (inside && match == nullptr)) {
        nearest = dist;
        match = &obj;
      }
    }
    const double n2 = static_cast<double>(e.support.size());
    if (!match) {
      int number = 1;
      auto counter = std::find_if(counters_.begin(), counters_.end(),
                                  [&](const std::pair<std::string, int>& c) { return c.first == e.label; });
      if (counter == counters_.end()) {
        counters_.emplace_back(e.label, 1);
      } else {
        number = ++counter->second;
      }
      MapObject obj;
      obj.id = e.label + "_" + std::to_string(number);
      obj.label = e.label;
      obj.position = e.position;
      obj.covariance = e.covariance;
      obj.support = e.support.size();
      obj.confidence = e.confidence;
      obj.yaw_known = e.yaw_known;
      obj.yaw = e.yaw;
      obj.updates = 1;
      obj.color_votes = e.color_votes;
      objects_.push_back(obj);
      ids.push_back(obj.id);
      continue;
    }
    const double n1 = static_cast<double>(match->support), sum = n1 + n2;
    match->position = (n1 * match->position + n2 * e.position) / sum;
    match->covariance = (n1 * n1 * match->covariance + n2 * n2 * e.covariance) / (sum * sum);
    match->confidence = (n1 * match->confidence + n2 * e.confidence) / sum;
    if (e.yaw_known && match->yaw_known) {
      match->yaw = std::atan2(n1 * std::sin(match->yaw) + n2 * std::sin(e.yaw),
                              n1 * std::cos(match->yaw) + n2 * std::cos(e.yaw));
    } else if (e.yaw_known) {
      match->yaw_known = true;
      match->yaw = e.yaw;
    }
    match->support += e.support.size();
    ++match->updates;
    for (const auto& vote : e.color_votes) match->color_votes[vote.first] += vote.second;
    ids.push_back(match->id);
  }
  return ids;
}

std::string votedColor(const std::map<std::string, std::size_t>& votes) {
  std::string best;
  std::size_t most = 0;
  for (const auto& vote : votes) {  // ascending names: the first of a tie stays
    if (vote.second > most) {
      best = vote.first;
      most = vote.second;
    }
  }
  return best;
}

Eigen::Vector3d faceToCentre(const LocalizedObject& object, double length, double width) {
  if (!object.yaw_known) return object.position;
  const Eigen::Vector3d forward(std::cos(object.yaw), std::sin(object.yaw), 0.0);
  const Eigen::Vector3d left(-forward.y(), forward.x(), 0.0);
  switch (object.seen_side) {
    case Side::kBack: return object.position + 0.5 * length * forward;
    case Side::kFront: return object.position - 0.5 * length * forward;
    case Side::kLeft: return object.position - 0.5 * width * left;
    case Side::kRight: return object.position + 0.5 * width * left;
    default: return object.position;
  }
}

int refineWithMap(const OccupancyView& map, const std::vector<Detection>& detections, const MapRefineOptions& o,
                  LocalizedObject* object) {
  if (map.data == nullptr || map.width <= 0 || map.height <= 0 || !(map.resolution > 0.0) || !object->yaw_known)
    return 0;
  auto occupied = [&](double x, double y) {
    const int c = static_cast<int>(std::floor((x - map.origin_x) / map.resolution));
    const int r = static_cast<int>(std::floor((y - map.origin_y) / map.resolution));
    return c >= 0 && r >= 0 && c < map.width && r < map.height &&
           map.data[static_cast<std::size_t>(r) * map.width + c] >= map.occupied_threshold;
  };
  const Eigen::Vector2d p(object->position.x(), object->position.y());
  std::vector<double> hx, hy;
  Eigen::Vector2d view = Eigen::Vector2d::Zero();
  for (std::size_t k : object->support) {
    if (k >= detections.size()) continue;
    const Detection& d = detections[k];
    const Eigen::Vector2d origin(d.origin.x(), d.origin.y());
    Eigen::Vector2d dir(d.direction.x(), d.direction.y());
    if (dir.norm() < 1e-6) continue;
    dir.normalize();
    view += dir;
    const double range = (p - origin).dot(dir);
    const double step = 0.5 * map.resolution;
    for (double t = std::max(0.0, range - o.depth_window); t <= range + o.depth_window; t += step) {
      const Eigen::Vector2d q = origin + t * dir;
      if (occupied(q.x(), q.y())) {
        hx.push_back(q.x());
        hy.push_back(q.y());
        break;
      }
    }
  }
  const int hits = static_cast<int>(hx.size());
  if (hits < o.min_hits) return 0;
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  const Eigen::Vector2d face(median(hx), median(hy));
  object->position.x() = face.x();
  object->position.y() = face.y();

  // The face's direction from the occupied cells around its centre.
  const int reach = static_cast<int>(std::ceil(o.face_radius / map.resolution));
  const int fc = static_cast<int>(std::floor((face.x() - map.origin_x) / map.resolution));
  const int fr = static_cast<int>(std::floor((face.y() - map.origin_y) / map.resolution));
  std::vector<Eigen::Vector2d> cells;
  for (int r = std::max(0, fr - reach); r <= std::min(map.height - 1, fr + reach); ++r) {
    for (int c = std::max(0, fc - reach); c <= std::min(map.width - 1, fc + reach); ++c) {
      const Eigen::Vector2d q(map.origin_x + (c + 0.5) * map.resolution, map.origin_y + (r + 0.5) * map.resolution);
      if ((q - face).norm() <= o.face_radius && map.data[static_cast<std::size_t>(r) * map.width + c] >=
                                                     map.occupied_threshold)
        cells.push_back(q);
    }
  }
  if (static_cast<int>(cells.size()) < o.min_cells || view.norm() < 1e-9) return hits;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& q : cells) mean += q;
  mean /= static_cast<double>(cells.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& q : cells) cov += (q - mean) * (q - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  if (eig.eigenvalues()(1) < o.min_elongation * std::max(eig.eigenvalues()(0), 1e-12)) return hits;
  const Eigen::Vector2d along = eig.eigenvectors().col(1);
  Eigen::Vector2d normal(-along.y(), along.x());
  if (normal.dot(view) < 0.0) normal = -normal;  // pointing away from the cameras, like the rays
  double yaw = std::atan2(normal.y(), normal.x());
  if (object->seen_side == Side::kFront) yaw += kPi;
  if (object->seen_side == Side::kLeft) yaw += 0.5 * kPi;
  if (object->seen_side == Side::kRight) yaw -= 0.5 * kPi;
  object->yaw = std::atan2(std::sin(yaw), std::cos(yaw));
  return hits;
}

MapSupport checkOnMap(const OccupancyView& map, const Eigen::Vector2d& centre, const MapCheckOptions& o) {
  if (map.data == nullptr || map.width <= 0 || map.height <= 0 || !(map.resolution > 0.0)) return MapSupport::kUnseen;
  const int reach = static_cast<int>(std::ceil(std::max(o.centre_radius, o.outline_radius) / map.resolution));
  const int cc = static_cast<int>(std::floor((centre.x() - map.origin_x) / map.resolution));
  const int cr = static_cast<int>(std::floor((centre.y() - map.origin_y) / map.resolution));
  int inner = 0, inner_free = 0;
  bool outline = false;
  for (int r = cr - reach; r <= cr + reach; ++r) {
    for (int c = cc - reach; c <= cc + reach; ++c) {
      const Eigen::Vector2d q(map.origin_x + (c + 0.5) * map.resolution, map.origin_y + (r + 0.5) * map.resolution);
      const double distance = (q - centre).norm();
      const bool inside = r >= 0 && c >= 0 && r < map.height && c < map.width;
      const int value = inside ? map.data[static_cast<std::size_t>(r) * map.width + c] : -1;
      if (distance <= o.centre_radius) {
        ++inner;  // cells off the map count as unknown
        if (value >= 0 && value <= map.free_threshold) ++inner_free;
      }
      if (distance <= o.outline_radius && value >= map.occupied_threshold) outline = true;
    }
  }
  if (inner > 0 && inner_free > o.max_free_fraction * inner) return MapSupport::kRefuted;
  return outline ? MapSupport::kConsistent : MapSupport::kUnseen;
}

}  // namespace nifti_vision
