#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "nifti_vision/bearing_localizer.h"

using nifti_vision::checkOnMap;
using nifti_vision::MapCheckOptions;
using nifti_vision::MapSupport;
using nifti_vision::faceToCentre;
using nifti_vision::MapRefineOptions;
using nifti_vision::refineWithMap;
using nifti_vision::OccupancyView;
using nifti_vision::BearingLocalizer;
using nifti_vision::Detection;
using nifti_vision::LocalizedObject;
using nifti_vision::LocalizeResult;
using nifti_vision::LocalizerOptions;
using nifti_vision::ObjectMap;
using nifti_vision::Side;

namespace {

constexpr double kDeg = M_PI / 180.0;

struct Truth {
  std::string label;
  Eigen::Vector3d position;
};

Eigen::Vector3d bearing(double az, double el) {
  return Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
}

// n noiseless rays through p from cameras (0.8 m high) 2 m apart along y = 0, from x = -5; labelled "car".
std::vector<Detection> raysThrough(const Eigen::Vector3d& p, int n) {
  std::vector<Detection> dets(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    Detection& d = dets[static_cast<std::size_t>(k)];
    d.origin = Eigen::Vector3d(2.0 * k - 5.0, 0.0, 0.8);
    d.direction = (p - d.origin).normalized();
    d.label = "car";
  }
  return dets;
}

// Cameras (0.8 m high) every `step` m along y = 10 from x = -5 to 35; every camera within 3..20 m of an
// object sees it, with `noise` rad on azimuth and elevation; then outliers (random azimuth, elevation
// within +-0.2 rad, random camera, random label of the scene) until they are `outliers` of the total.
std::vector<Detection> scene(const std::vector<Truth>& truth, double noise, double outliers, unsigned seed,
                             double step = 0.25, Side side = Side::kUnknown) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<Eigen::Vector3d> cams;
  for (double x = -5.0; x <= 35.0; x += step) cams.emplace_back(x, 10.0, 0.8);
  std::vector<Detection> dets;
  for (const auto& cam : cams) {
    for (const auto& t : truth) {
      const Eigen::Vector3d v = t.position - cam;
      if (v.norm() < 3.0 || v.norm() > 20.0) continue;
      const double az = std::atan2(v.y(), v.x()) + gauss(rng);
      const double el = std::atan2(v.z(), std::hypot(v.x(), v.y())) + gauss(rng);
      Detection d;
      d.origin = cam;
      d.direction = bearing(az, el);
      d.label = t.label;
      d.confidence = 0.8;
      d.side = side;
      dets.push_back(d);
    }
  }
  const std::size_t inliers = dets.size();
  const std::size_t extra = static_cast<std::size_t>(std::round(inliers * outliers / (1.0 - outliers)));
  for (std::size_t k = 0; k < extra; ++k) {
    Detection d;
    d.origin = cams[static_cast<std::size_t>(uni(rng) * cams.size()) % cams.size()];
    d.direction = bearing(2.0 * M_PI * uni(rng), 0.4 * (uni(rng) - 0.5));
    d.label = truth[static_cast<std::size_t>(uni(rng) * truth.size()) % truth.size()].label;
    d.confidence = 0.3;
    dets.push_back(d);
  }
  std::shuffle(dets.begin(), dets.end(), rng);
  return dets;
}

std::vector<Truth> fiveObjects() {
  return {{"car", {5.0, 4.0, 0.75}},
          {"car", {12.0, 16.0, 0.75}},
          {"car", {25.0, 5.0, 0.75}},
          {"container", {18.0, 3.0, 1.3}},
          {"container", {30.0, 15.0, 1.3}}};
}

// Every true object matched by exactly one estimate of its label within `tol`; no other estimate.
void expectRecovered(const std::vector<Truth>& truth, const std::vector<LocalizedObject>& found, double tol) {
  std::ostringstream list;
  for (const auto& f : found) list << "\n  " << f.label << " " << f.position.transpose() << " support " << f.support.size();
  ASSERT_EQ(found.size(), truth.size()) << "phantom or missed objects:" << list.str();
  std::set<std::size_t> matched;
  for (const auto& t : truth) {
    double nearest = std::numeric_limits<double>::infinity();
    std::size_t which = found.size();
    for (std::size_t k = 0; k < found.size(); ++k) {
      if (found[k].label != t.label) continue;
      const double e = (found[k].position - t.position).norm();
      if (e < nearest) {
        nearest = e;
        which = k;
      }
    }
    EXPECT_LT(nearest, tol) << t.label << " at " << t.position.transpose();
    EXPECT_TRUE(matched.insert(which).second) << "two true objects matched one estimate";
  }
}

}  // namespace

TEST(BearingLocalizer, RecoversObjectsAmongOutliersWithoutPhantoms) {
  const auto truth = fiveObjects();
  for (unsigned seed : {1u, 2u, 3u}) {
    const auto dets = scene(truth, 0.5 * kDeg, 0.3, seed);
    const LocalizeResult r = BearingLocalizer().localize(dets);
    expectRecovered(truth, r.objects, 0.1);
    EXPECT_EQ(r.dropped, 0u);
    std::size_t used = 0;
    for (const auto& o : r.objects) {
      used += o.support.size();
      EXPECT_GE(o.support.size(), 10u);
      EXPECT_LT(o.rms_angle, 2.0 * kDeg);
      // Symmetric positive definite covariance, and the estimate within a few sigma of the truth.
      EXPECT_LT((o.covariance - o.covariance.transpose()).norm(), 1e-12);
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(o.covariance);
      EXPECT_GT(eig.eigenvalues()(0), 0.0);
      EXPECT_LT(std::sqrt(o.covariance.trace()), 0.1);
    }
    EXPECT_EQ(used + r.unused.size(), dets.size());
  }
}

TEST(BearingLocalizer, GroundPlaneModeAlsoRecoversObjects) {
  const auto truth = fiveObjects();
  // The ground projection loses the elevation that rejects outliers in 3D: random rays meet more often,
  // so it needs a tighter cone (3.4 sigma here) and a larger D_min against phantoms.
  LocalizerOptions opt;
  opt.ground_plane = true;
  opt.angle_threshold = 0.03;
  opt.min_detections = 15;
  const auto dets = scene(truth, 0.5 * kDeg, 0.3, 4);
  const LocalizeResult r = BearingLocalizer(opt).localize(dets);
  expectRecovered(truth, r.objects, 0.1);
}

TEST(BearingLocalizer, DistanceTestAloneWorks) {
  const auto truth = fiveObjects();
  LocalizerOptions opt;
  // Every ray from a camera within distance_threshold of a point passes near it: keep points farther.
  opt.angle_threshold = 0.0;
  opt.distance_threshold = 0.5;
  opt.min_range = 3.0;
  opt.min_detections = 15;
  const auto dets = scene(truth, 0.3 * kDeg, 0.3, 5);
  const LocalizeResult r = BearingLocalizer(opt).localize(dets);
  expectRecovered(truth, r.objects, 0.1);
}

TEST(BearingLocalizer, ReproducibleWithASeed) {
  const auto dets = scene(fiveObjects(), 0.5 * kDeg, 0.3, 6);
  const LocalizeResult a = BearingLocalizer().localize(dets), b = BearingLocalizer().localize(dets);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t k = 0; k < a.objects.size(); ++k) {
    EXPECT_EQ(a.objects[k].position, b.objects[k].position);
    EXPECT_EQ(a.objects[k].support, b.objects[k].support);
  }
}

TEST(BearingLocalizer, PresampledScoringMatchesFullScoring) {
  // Same objects whether hypotheses are pre-scored on a sample or all evaluated in full (the paper).
  const auto truth = fiveObjects();
  const auto dets = scene(truth, 0.5 * kDeg, 0.3, 7);
  LocalizerOptions full;
  full.sample_size = 0;
  LocalizerOptions sampled;
  sampled.sample_size = 100;
  expectRecovered(truth, BearingLocalizer(full).localize(dets).objects, 0.1);
  expectRecovered(truth, BearingLocalizer(sampled).localize(dets).objects, 0.1);
}

TEST(BearingLocalizer, LabelsNeverMix) {
  // 8 car and 8 container rays through one point: 16 would make an object, neither label alone does.
  const Eigen::Vector3d p(10.0, 5.0, 0.75);
  std::vector<Detection> dets = raysThrough(p, 16);
  for (std::size_t k = 0; k < dets.size(); ++k) dets[k].label = k % 2 ? "car" : "container";
  LocalizerOptions opt;
  opt.min_detections = 10;
  EXPECT_TRUE(BearingLocalizer(opt).localize(dets).objects.empty());
  opt.min_detections = 8;
  const auto r = BearingLocalizer(opt).localize(dets);
  ASSERT_EQ(r.objects.size(), 2u);
  for (const auto& o : r.objects) {
    EXPECT_LT((o.position - p).norm(), 1e-6);
    for (std::size_t k : o.support) EXPECT_EQ(dets[k].label, o.label);
  }
}

TEST(BearingLocalizer, ColourVotesOfTheSupportAndOfMergedEstimates) {
  // 12 car rays through one point: 7 saw red, 3 grey (a shaded red), 2 none.
  std::vector<Detection> dets = raysThrough(Eigen::Vector3d(10.0, 5.0, 0.75), 12);
  for (std::size_t k = 0; k < dets.size(); ++k) dets[k].color = k < 7 ? "red" : k < 10 ? "grey" : "";
  LocalizerOptions opt;
  opt.min_detections = 10;
  const auto r = BearingLocalizer(opt).localize(dets);
  ASSERT_EQ(r.objects.size(), 1u);
  EXPECT_EQ(r.objects[0].color_votes.at("red"), 7u);
  EXPECT_EQ(r.objects[0].color_votes.at("grey"), 3u);
  EXPECT_EQ(nifti_vision::votedColor(r.objects[0].color_votes), "red");
  // A later estimate of the same car that saw grey 9 times turns the object's colour grey (9 + 3 > 7).
  ObjectMap map(2.0);
  map.update(r.objects);
  EXPECT_EQ(map.objects()[0].color(), "red");
  auto later = r.objects[0];
  later.color_votes = {{"grey", 9}};
  map.update({later});
  ASSERT_EQ(map.objects().size(), 1u);
  EXPECT_EQ(map.objects()[0].color(), "grey");
  EXPECT_EQ(nifti_vision::votedColor({}), "");
  EXPECT_EQ(nifti_vision::votedColor({{"blue", 2}, {"red", 2}}), "blue");
}

TEST(BearingLocalizer, DegenerateInputGivesNoObject) {
  const BearingLocalizer loc;
  EXPECT_TRUE(loc.localize({}).objects.empty());

  // Parallel rays from many cameras.
  std::vector<Detection> parallel;
  for (int k = 0; k < 50; ++k) {
    Detection d;
    d.origin = Eigen::Vector3d(0.0, 0.2 * k, 0.8);
    d.direction = Eigen::Vector3d(1.0, 0.0, 0.0);
    d.label = "car";
    parallel.push_back(d);
  }
  LocalizeResult r = loc.localize(parallel);
  EXPECT_TRUE(r.objects.empty());
  EXPECT_EQ(r.unused.size(), 50u);

  // Rays through one point, but fewer than D_min.
  std::vector<Detection> few;
  const Eigen::Vector3d p(10.0, 5.0, 0.75);
  for (int k = 0; k < 9; ++k) {
    Detection d;
    d.origin = Eigen::Vector3d(2.0 * k, 0.0, 0.8);
    d.direction = (p - d.origin).normalized();
    d.label = "car";
    few.push_back(d);
  }
  EXPECT_TRUE(loc.localize(few).objects.empty());

  // A point behind every camera is no object.
  std::vector<Detection> behind = few;
  for (auto& d : behind) d.direction = -d.direction;
  behind.push_back(behind.front());
  EXPECT_TRUE(loc.localize(behind).objects.empty());

  // Bad numbers are dropped and counted, the rest still works.
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  std::vector<Detection> bad = few;
  Detection d = few.front();
  d.direction = Eigen::Vector3d(nan, 0.0, 0.0);
  bad.push_back(d);
  d.direction = Eigen::Vector3d(inf, 1.0, 0.0);
  bad.push_back(d);
  d.direction = Eigen::Vector3d::Zero();
  bad.push_back(d);
  d = few.front();
  d.origin.x() = nan;
  bad.push_back(d);
  d = few.front();
  d.confidence = nan;
  bad.push_back(d);
  r = loc.localize(bad);
  EXPECT_EQ(r.dropped, 5u);
  EXPECT_TRUE(r.objects.empty());
  EXPECT_EQ(r.unused.size(), 9u);
  Detection tenth;
  tenth.origin = Eigen::Vector3d(19.0, -1.0, 0.8);
  tenth.direction = 3.0 * (p - tenth.origin).normalized();  // not unit: normalised
  tenth.label = "car";
  bad.push_back(tenth);
  r = loc.localize(bad);
  EXPECT_EQ(r.dropped, 5u);
  ASSERT_EQ(r.objects.size(), 1u);
  EXPECT_LT((r.objects[0].position - p).norm(), 1e-6);
  EXPECT_EQ(r.objects[0].support.size(), 10u);
  EXPECT_TRUE(r.unused.empty());

  // Only NaNs.
  std::vector<Detection> nans(20, d);
  for (auto& x : nans) x.origin = Eigen::Vector3d(nan, nan, nan);
  r = loc.localize(nans);
  EXPECT_EQ(r.dropped, 20u);
  EXPECT_TRUE(r.objects.empty());
}

TEST(BearingLocalizer, InvalidOptionsThrow) {
  LocalizerOptions o;
  o.min_detections = 1;
  EXPECT_THROW(BearingLocalizer{o}, std::invalid_argument);
  o = LocalizerOptions();
  o.angle_threshold = 0.0;
  o.distance_threshold = 0.0;
  EXPECT_THROW(BearingLocalizer{o}, std::invalid_argument);
  o = LocalizerOptions();
  o.max_range = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(BearingLocalizer{o}, std::invalid_argument);
  EXPECT_THROW(ObjectMap(0.0), std::invalid_argument);
  EXPECT_THROW(nifti_vision::parseSide("top"), std::invalid_argument);
  EXPECT_EQ(nifti_vision::parseSide("Back"), Side::kBack);
}

TEST(BearingLocalizer, YawFromTheBackSide) {
  // A car facing yaw 0.3 rad, seen from behind: cameras on an arc behind it, 8..15 m away.
  const double yaw = 0.3;
  const Eigen::Vector3d car(10.0, 5.0, 0.75);
  std::mt19937 rng(3);
  std::normal_distribution<double> gauss(0.0, 0.5 * kDeg);
  std::vector<Detection> dets;
  for (int k = 0; k < 40; ++k) {
    const double a = yaw + M_PI + (k % 20 - 10) * 3.0 * kDeg;  // behind the car +-30 deg
    const double range = 8.0 + (k % 8);
    Detection d;
    d.origin = car + range * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
    d.origin.z() = 0.8;
    const Eigen::Vector3d v = car - d.origin;
    d.direction = bearing(std::atan2(v.y(), v.x()) + gauss(rng), std::atan2(v.z(), v.head<2>().norm()) + gauss(rng));
    d.label = "car";
    d.side = Side::kBack;
    dets.push_back(d);
  }
  LocalizeResult r = BearingLocalizer().localize(dets);
  ASSERT_EQ(r.objects.size(), 1u);
  EXPECT_TRUE(r.objects[0].yaw_known);
  EXPECT_NEAR(std::remainder(r.objects[0].yaw - yaw, 2.0 * M_PI), 0.0, 3.0 * kDeg);

  for (auto& d : dets) d.side = Side::kFront;
  r = BearingLocalizer().localize(dets);
  ASSERT_EQ(r.objects.size(), 1u);
  EXPECT_NEAR(std::remainder(r.objects[0].yaw - yaw - M_PI, 2.0 * M_PI), 0.0, 3.0 * kDeg);

  for (auto& d : dets) d.side = Side::kLeft;  // its left side faces the cameras: it faces 90 deg further
  r = BearingLocalizer().localize(dets);
  EXPECT_NEAR(std::remainder(r.objects[0].yaw - (yaw + M_PI / 2), 2.0 * M_PI), 0.0, 3.0 * kDeg);

  for (auto& d : dets) d.side = Side::kUnknown;
  r = BearingLocalizer().localize(dets);
  ASSERT_EQ(r.objects.size(), 1u);
  EXPECT_FALSE(r.objects[0].yaw_known);

  // Half back, half front: contradictory, flagged unknown.
  for (std::size_t k = 0; k < dets.size(); ++k) dets[k].side = k % 2 ? Side::kBack : Side::kFront;
  r = BearingLocalizer().localize(dets);
  ASSERT_EQ(r.objects.size(), 1u);
  EXPECT_FALSE(r.objects[0].yaw_known);
}

TEST(BearingLocalizer, FaceSeenIsMovedToTheCentre) {
  // Rays from behind a 4.2 x 1.8 m car facing yaw 0.3 meet at its rear face centre.
  const double yaw = 0.3, length = 4.2, width = 1.8;
  const Eigen::Vector3d centre(10.0, 5.0, 0.75);
  const Eigen::Vector3d forward(std::cos(yaw), std::sin(yaw), 0.0), left(-std::sin(yaw), std::cos(yaw), 0.0);
  const Eigen::Vector3d rear = centre - 0.5 * length * forward;
  std::vector<Detection> dets;
  for (int k = 0; k < 30; ++k) {
    const double a = yaw + M_PI + (k % 15 - 7) * 4.0 * kDeg;
    Detection d;
    d.origin = rear + (6.0 + k % 5) * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
    d.origin.z() = 0.8;
    d.direction = (rear - d.origin).normalized();
    d.label = "car";
    d.side = Side::kBack;
    dets.push_back(d);
  }
  LocalizeResult r = BearingLocalizer().localize(dets);
  ASSERT_EQ(r.objects.size(), 1u);
  EXPECT_EQ(r.objects[0].seen_side, Side::kBack);
  EXPECT_LT((r.objects[0].position - rear).norm(), 0.05);
  EXPECT_LT((faceToCentre(r.objects[0], length, width) - centre).norm(), 0.1);

  LocalizedObject seen = r.objects[0];
  seen.yaw = yaw;
  seen.position = centre + 0.5 * width * left;
  seen.seen_side = Side::kLeft;
  EXPECT_LT((faceToCentre(seen, length, width) - centre).norm(), 1e-9);
  seen.position = centre + 0.5 * length * forward;
  seen.seen_side = Side::kFront;
  EXPECT_LT((faceToCentre(seen, length, width) - centre).norm(), 1e-9);
  seen.yaw_known = false;
  EXPECT_EQ(faceToCentre(seen, length, width), seen.position);
}

TEST(RefineWithMap, DepthAndFaceDirectionFromTheLaserMap) {
  // A 20 x 20 m map, 0.05 m cells, free except the rear face of a car facing yaw 0.3 (a 1.8 m line).
  const double res = 0.05, yaw = 0.3;
  const int n = 400;
  std::vector<std::int8_t> grid(static_cast<std::size_t>(n) * n, 0);
  const Eigen::Vector2d rear(10.0, 5.0), across(-std::sin(yaw), std::cos(yaw));
  for (double u = -0.9; u <= 0.9; u += 0.01) {
    const Eigen::Vector2d q = rear + u * across;
    grid[static_cast<std::size_t>(q.y() / res) * n + static_cast<std::size_t>(q.x() / res)] = 100;
  }
  OccupancyView view;
  view.data = grid.data();
  view.width = view.height = n;
  view.resolution = res;
  // Rays from cameras approaching from one side, all through the face centre.
  std::vector<Detection> dets;
  LocalizedObject obj;
  for (int k = 0; k < 12; ++k) {
    Detection d;
    d.origin = Eigen::Vector3d(3.0 + 0.3 * k, 3.0 + 0.05 * k, 0.8);
    d.direction = (Eigen::Vector3d(rear.x(), rear.y(), 0.75) - d.origin).normalized();
    d.side = Side::kBack;
    dets.push_back(d);
    obj.support.push_back(dets.size() - 1);
  }
  obj.yaw_known = true;
  obj.seen_side = Side::kBack;
  obj.yaw = 0.05;                                   // biased by the one-sided views
  obj.position = Eigen::Vector3d(9.3, 4.8, 0.75);  // triangulated 0.7 m short
  LocalizedObject far_short = obj;
  EXPECT_EQ(refineWithMap(view, dets, MapRefineOptions(), &obj), 12);
  EXPECT_LT(std::hypot(obj.position.x() - rear.x(), obj.position.y() - rear.y()), 0.1);
  EXPECT_NEAR(obj.yaw, yaw, 0.03);
  // Triangulated 1.9 m short (a short baseline): still within the search window.
  far_short.position = Eigen::Vector3d(8.2, 4.4, 0.75);
  EXPECT_EQ(refineWithMap(view, dets, MapRefineOptions(), &far_short), 12);
  EXPECT_LT(std::hypot(far_short.position.x() - rear.x(), far_short.position.y() - rear.y()), 0.1);

  // No map evidence (all unknown): unchanged; unknown yaw: never refined.
  std::vector<std::int8_t> unknown(grid.size(), -1);
  view.data = unknown.data();
  LocalizedObject same = obj;
  same.position = Eigen::Vector3d(9.3, 4.8, 0.75);
  EXPECT_EQ(refineWithMap(view, dets, MapRefineOptions(), &same), 0);
  EXPECT_EQ(same.position, Eigen::Vector3d(9.3, 4.8, 0.75));
  view.data = grid.data();
  same.yaw_known = false;
  EXPECT_EQ(refineWithMap(view, dets, MapRefineOptions(), &same), 0);
}

TEST(CheckOnMap, PhantomsInSpaceTheLaserSawThroughAreRefuted) {
  // A 20 x 10 m map, 0.05 m cells, unknown; a corridor (y 4..6) mapped free, walled at y 4 and 6 except a 1 m
  // doorway at x 10 in the upper wall; a room beyond it (x from 8) with a car's outline (4.2 x 1.8 m, centre
  // (16, 8)), seen from the doorway: its faces occupied, its inside unknown, the room around it free.
  const double res = 0.05;
  const int w = 400, h = 200;
  std::vector<std::int8_t> grid(static_cast<std::size_t>(w) * h, -1);
  auto cell = [&](double x, double y) -> std::int8_t& {
    return grid[static_cast<std::size_t>(y / res) * w + static_cast<std::size_t>(x / res)];
  };
  for (double x = 0.0; x < 20.0; x += res) {
    for (double y = 4.0; y <= 6.0; y += res) cell(x, y) = 0;
    cell(x, 4.0) = 100;
    if (std::abs(x - 10.0) > 0.5) cell(x, 6.0) = 100;
  }
  for (double x = 8.0; x < 20.0; x += res)
    for (double y = 6.05; y < 9.95; y += res) cell(x, y) = 0;
  for (double x = 13.9; x <= 18.1; x += res)
    for (double y = 7.1; y <= 8.9; y += res)
      cell(x, y) = (x < 13.95 || x > 18.05 || y < 7.15 || y > 8.85) ? 100 : -1;
  OccupancyView view;
  view.data = grid.data();
  view.width = w;
  view.height = h;
  view.resolution = res;
  const MapCheckOptions options;
  EXPECT_EQ(checkOnMap(view, {16.0, 8.0}, options), MapSupport::kConsistent);   // the car
  EXPECT_EQ(checkOnMap(view, {16.3, 7.8}, options), MapSupport::kConsistent);   // 0.36 m off
  EXPECT_EQ(checkOnMap(view, {10.0, 6.0}, options), MapSupport::kRefuted);      // in the doorway
  EXPECT_EQ(checkOnMap(view, {6.0, 5.0}, options), MapSupport::kRefuted);       // in the corridor
  EXPECT_EQ(checkOnMap(view, {12.5, 6.0}, options), MapSupport::kRefuted);      // on the wall to the room
  EXPECT_EQ(checkOnMap(view, {4.0, 9.0}, options), MapSupport::kUnseen);        // not mapped yet
  OccupancyView empty;
  EXPECT_EQ(checkOnMap(empty, {16.0, 8.0}, options), MapSupport::kUnseen);
}

TEST(ObjectMap, EstimatesInsideAFootprintJoinIt) {
  ObjectMap map(2.0);
  map.setFootprint("car", 4.2, 1.8);
  LocalizedObject car;
  car.label = "car";
  car.support = {0, 1, 2};
  car.yaw_known = true;
  car.yaw = 0.0;
  car.position = Eigen::Vector3d(10.0, 5.0, 0.75);
  EXPECT_EQ(map.update({car}), std::vector<std::string>{"car_1"});
  LocalizedObject along = car;  // 2.3 m further along the car (a depth error): the same car
  along.position.x() += 2.3;
  EXPECT_EQ(map.update({along}), std::vector<std::string>{"car_1"});
  LocalizedObject beside = car;  // 2.3 m beside it: another car parked next to it
  beside.position = Eigen::Vector3d(10.0, 7.3, 0.75);
  EXPECT_EQ(map.update({beside}), std::vector<std::string>{"car_2"});
  EXPECT_THROW(map.setFootprint("car", 0.0, 1.0), std::invalid_argument);
}

TEST(ObjectMap, AssociationKeepsIds) {
  const auto truth = fiveObjects();
  const BearingLocalizer loc;
  ObjectMap map(2.0);
  const auto first = loc.localize(scene(truth, 0.5 * kDeg, 0.3, 11, 0.5)).objects;
  ASSERT_EQ(first.size(), 5u);
  const auto ids1 = map.update(first);
  std::set<std::string> unique(ids1.begin(), ids1.end());
  EXPECT_EQ(unique.size(), 5u);
  EXPECT_TRUE(unique.count("car_1") && unique.count("car_2") && unique.count("car_3"));
  EXPECT_TRUE(unique.count("container_1") && unique.count("container_2"));

  // A second, independent run of the same scene: same ids, support summed, still accurate.
  const auto second = loc.localize(scene(truth, 0.5 * kDeg, 0.3, 12, 0.5)).objects;
  ASSERT_EQ(second.size(), 5u);
  const auto ids2 = map.update(second);
  ASSERT_EQ(map.objects().size(), 5u);
  for (std::size_t k = 0; k < second.size(); ++k) {
    for (std::size_t j = 0; j < first.size(); ++j) {
      if ((first[j].position - second[k].position).norm() < 0.5) {
        EXPECT_EQ(ids2[k], ids1[j]);
      }
    }
  }
  for (const auto& obj : map.objects()) {
    EXPECT_EQ(obj.updates, 2);
    bool near = false;
    for (const auto& t : truth) near |= t.label == obj.label && (t.position - obj.position).norm() < 0.1;
    EXPECT_TRUE(near) << obj.id;
  }

  // Support-weighted mean and summed support; a far one is new; another label never associates.
  ObjectMap m(2.0);
  LocalizedObject a;
  a.label = "car";
  a.position = Eigen::Vector3d(0.0, 0.0, 0.0);
  a.covariance = Eigen::Matrix3d::Identity() * 0.04;
  a.support = {0, 1, 2};
  LocalizedObject b = a;
  b.position = Eigen::Vector3d(1.0, 0.0, 0.0);
  b.support = {3};
  LocalizedObject c = a;
  c.position = Eigen::Vector3d(10.0, 0.0, 0.0);
  LocalizedObject e = a;
  e.label = "container";
  const auto ids = m.update({a, b, c, e});
  EXPECT_EQ(ids, (std::vector<std::string>{"car_1", "car_1", "car_2", "container_1"}));
  EXPECT_NEAR(m.objects()[0].position.x(), 0.25, 1e-12);
  EXPECT_EQ(m.objects()[0].support, 4u);
  EXPECT_NEAR(m.objects()[0].covariance(0, 0), (9.0 * 0.04 + 0.04) / 16.0, 1e-12);
  LocalizedObject bad = a;
  bad.position.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(m.update({a, bad}), std::invalid_argument);
  EXPECT_EQ(m.objects()[0].support, 4u);  // nothing merged from a rejected batch
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
