#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <random>

#include "nifti_slam/rbpf_slam.h"

using nifti_slam::Pose2D;

namespace {

// Range from (x, y) along `angle` to the box [x0, x1] x [y0, y1]: to its far side from inside, else to its near
// side (1e9 when the ray misses it).
double boxRange(double x, double y, double angle, double x0, double x1, double y0, double y1, bool inside) {
  const double dx = std::cos(angle), dy = std::sin(angle);
  double t_enter = -1e9, t_exit = 1e9;
  for (int axis = 0; axis < 2; ++axis) {
    const double o = axis ? y : x, d = axis ? dy : dx, lo = axis ? y0 : x0, hi = axis ? y1 : x1;
    if (std::fabs(d) < 1e-12) {
      if (o < lo || o > hi) return 1e9;  // parallel to this slab and outside it: no hit
      continue;
    }
    double a = (lo - o) / d, b = (hi - o) / d;
    if (a > b) std::swap(a, b);
    t_enter = std::max(t_enter, a);
    t_exit = std::min(t_exit, b);
  }
  if (inside) return t_exit;
  return t_enter <= t_exit && t_enter > 0 ? t_enter : 1e9;
}

// Range from (x, y) along `angle` to the walls of the room [0, 12] x [0, 8] plus a pillar [5, 6] x [3, 4].
double roomRange(double x, double y, double angle) {
  return std::min(boxRange(x, y, angle, 0, 12, 0, 8, true), boxRange(x, y, angle, 5, 6, 3, 4, false));
}

// A noisy 180 degree scan of `beams` + 1 beams from p; ranges beyond range_max are no-returns (inf).
template <typename RangeFn>
nifti_slam::LaserScan simulatedScan(RangeFn range, const Pose2D& p, int beams, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.01);
  nifti_slam::LaserScan scan;
  scan.angle_min = -M_PI / 2;
  scan.angle_increment = M_PI / beams;
  scan.range_max = 30.0;
  for (int i = 0; i <= beams; ++i) {
    const double r = range(p.x, p.y, p.yaw + scan.angle_min + i * scan.angle_increment);
    scan.ranges.push_back(r < scan.range_max ? static_cast<float>(r + noise(rng))
                                             : std::numeric_limits<float>::infinity());
  }
  return scan;
}

nifti_slam::LaserScan scanAt(const Pose2D& p, std::mt19937& rng) {
  auto scan = simulatedScan(roomRange, p, 180, rng);
  scan.ranges[10] = std::numeric_limits<float>::quiet_NaN();  // a bad beam is a no-return, nothing more
  return scan;
}

}  // namespace

// Drives a rectangle 2 m from the room's walls with odometry drifting in heading; returns the largest
// position error of the filter's pose along the way.
double driveRectangle(nifti_slam::RbpfSlam& slam) {
  std::mt19937 rng(4);
  std::normal_distribution<double> slip(0.0, 0.004);
  const Pose2D start{2.0, 2.0, 0.0};
  Pose2D truth = start, odom{0, 0, 0};
  double max_error = 0.0, stamp = 0.0;
  for (int leg = 0; leg < 4; ++leg) {
    const int steps = leg % 2 == 0 ? 40 : 20;
    for (int i = 0; i < steps + 8; ++i) {
      const bool turning = i >= steps;
      const Pose2D step{turning ? 0.0 : 0.2, 0.0, turning ? M_PI / 16 : 0.0};
      truth = nifti_slam::compose(truth, step);
      odom = nifti_slam::compose(odom, {step.x, 0.0, step.yaw + 0.01 * step.x + slip(rng)});
      stamp += 0.1;
      slam.addScan(odom, scanAt(truth, rng), stamp);
      // The map frame is the start pose: compare with truth relative to it.
      const Pose2D expected = nifti_slam::compose(nifti_slam::inverse(start), truth);
      const Pose2D got = slam.currentPose().pose;
      max_error = std::max(max_error, std::hypot(got.x - expected.x, got.y - expected.y));
    }
  }
  return max_error;
}

// The defaults (the optimal proposal with odometry fusion); MRPT's own optimal proposal: 0.16 to 0.19 m worst
// error over seeds 0 to 3; with MRPT's own grid insertion angles (exact_insertion_angles off) 0.62 to 0.94 m.
TEST(RbpfSlam, DefaultsTrackALoopWithDriftingOdometry) {
  nifti_slam::RbpfOptions options;
  options.linear_update = 0.3;
  options.angular_update = 0.2;
  nifti_slam::RbpfSlam slam(options);
  EXPECT_LT(driveRectangle(slam), 0.3);
  EXPECT_EQ(slam.bestPath().size(), slam.updates());
}

// The standard proposal with upsampled scans (config/sim.yaml's settings before odometry_fusion): 0.09 to
// 0.12 m over seeds 0 to 3 (MRPT's insertion angles: 0.14 to 0.21 m).
TEST(RbpfSlam, TracksALoopWithDriftingOdometry) {
  nifti_slam::RbpfOptions options;
  options.particles = 30;
  options.pf_algorithm = 0;
  options.likelihood_std_hit = 0.2;
  options.beam_upsampling = 8;
  options.linear_update = 0.3;
  options.angular_update = 0.2;
  nifti_slam::RbpfSlam slam(options);
  const double max_error = driveRectangle(slam);
  EXPECT_EQ(slam.odometryJumps(), 0u);
  EXPECT_GT(slam.updates(), 20u);
  EXPECT_LT(max_error, 0.15);
  EXPECT_EQ(slam.particles().size(), 30u);
  const double ess = slam.effectiveSampleSize();
  EXPECT_GT(ess, 0.0);
  EXPECT_LE(ess, 1.0 + 1e-9);

  // The map shows the east wall (x = 12 in the world = 10 m ahead of the start) as occupied.
  const auto grid = slam.map();
  ASSERT_GT(grid.width, 0);
  const int cx = static_cast<int>((10.0 - grid.origin_x) / grid.resolution);
  int occupied = 0;
  for (int dx = -2; dx <= 2; ++dx) {
    for (double y = 0.0; y <= 4.0; y += 0.5) {
      const int cy = static_cast<int>((y - grid.origin_y) / grid.resolution);
      if (grid.data[cy * grid.width + cx + dx] > 65) ++occupied;
    }
  }
  EXPECT_GE(occupied, 6);
  const auto path = slam.bestPath();
  EXPECT_EQ(path.size(), slam.updates());
}

TEST(RbpfSlam, MapsTheRoomAndSavesMapServerFiles) {
  nifti_slam::RbpfOptions options;
  options.particles = 3;
  nifti_slam::RbpfSlam slam(options);
  std::mt19937 rng(2);
  EXPECT_TRUE(slam.addScan({0, 0, 0}, scanAt({2, 2, 0}, rng), 0.0));
  const auto grid = slam.map();
  ASSERT_GT(grid.width, 0);
  // Free in front of the robot, occupied at the north wall 6 m to its left (the map frame is the first pose).
  auto cell = [&](double x, double y) {
    const int cx = static_cast<int>((x - grid.origin_x) / grid.resolution);
    const int cy = static_cast<int>((y - grid.origin_y) / grid.resolution);
    return grid.data[cy * grid.width + cx];
  };
  // One insertion moves a cell at most to max_occupancy_update_certainty (0.6): free ~40, occupied ~60.
  EXPECT_GE(cell(3.0, 0.0), 0);
  EXPECT_LT(cell(3.0, 0.0), 45);
  int wall = -1;
  for (double x = 0.0; x <= 1.0; x += 0.02) {  // the north wall; beams end in every other cell there
    for (double y = 5.85; y <= 6.15; y += 0.02) wall = std::max<int>(wall, cell(x, y));
  }
  EXPECT_GT(wall, 55);
  EXPECT_EQ(cell(-5.0, 0.0), -1);  // behind the 180 degree laser: unknown
  const auto pose = slam.currentPose();
  EXPECT_NEAR(pose.pose.x, 0.0, 0.05);
  EXPECT_EQ(slam.particles().size(), 3u);

  const std::string base = ::testing::TempDir() + "/nifti_slam_test_map";
  EXPECT_EQ(nifti_slam::saveMapServerFiles(grid, base), "");
  std::ifstream yaml(base + ".yaml");
  std::string first;
  std::getline(yaml, first);
  EXPECT_EQ(first, "image: nifti_slam_test_map.png");
  EXPECT_NE(nifti_slam::saveMapServerFiles(nifti_slam::OccupancyGrid{}, base), "");
}

TEST(RbpfSlam, SmallMotionsDoNotUpdateAndResetForgets) {
  nifti_slam::RbpfOptions options;
  options.particles = 5;
  nifti_slam::RbpfSlam slam(options);
  std::mt19937 rng(1);
  EXPECT_TRUE(slam.addScan({0, 0, 0}, scanAt({2, 2, 0}, rng), 0.0));  // the first scan always updates
  EXPECT_FALSE(slam.addScan({0.1, 0, 0}, scanAt({2.1, 2, 0}, rng), 0.1));
  EXPECT_TRUE(slam.addScan({0.6, 0, 0}, scanAt({2.6, 2, 0}, rng), 0.2));
  EXPECT_EQ(slam.updates(), 2u);
  slam.reset();
  EXPECT_EQ(slam.updates(), 0u);
}

TEST(RbpfSlam, OdometryJumpIsTakenAsNoMotion) {
  nifti_slam::RbpfOptions options;
  options.particles = 5;
  nifti_slam::RbpfSlam slam(options);
  std::mt19937 rng(3);
  EXPECT_TRUE(slam.addScan({0, 0, 0}, scanAt({2, 2, 0}, rng), 0.0));
  // The robot has not moved, but its odometry leaps 500 m (a driver reset, as in the CSAIL log).
  EXPECT_TRUE(slam.addScan({500, 0, 0}, scanAt({2, 2, 0}, rng), 0.1));
  EXPECT_EQ(slam.odometryJumps(), 1u);
  EXPECT_NEAR(slam.currentPose().pose.x, 0.0, 0.2);
  EXPECT_TRUE(slam.addScan({500.6, 0, 0}, scanAt({2.6, 2, 0}, rng), 0.2));
  EXPECT_NEAR(slam.currentPose().pose.x, 0.6, 0.2);
  EXPECT_EQ(slam.odometryJumps(), 1u);
}

TEST(RbpfSlam, BeamUpsamplingClearsFreeSpaceBetweenDistantBeams) {
  // One scan of 1 degree beams at a 6 m arc: beyond ~4 m neighbouring rays are more than a 0.07 m cell apart,
  // so cells on the bearing half-way between two beams stay unknown unless the scan is upsampled.
  auto unknown_between_beams = [](int upsampling, int insertion_upsampling = 0) {
    nifti_slam::RbpfOptions options;
    options.odometry_fusion = false;  // MRPT's first filter step, as the figures below were taken
    options.particles = 1;
    options.beam_upsampling = upsampling;
    options.insertion_upsampling = insertion_upsampling;
    nifti_slam::RbpfSlam slam(options);
    nifti_slam::LaserScan scan;
    scan.angle_min = -M_PI / 2;
    scan.angle_increment = M_PI / 180.0;
    scan.range_max = 30.0;
    scan.ranges.assign(181, 6.0f);
    slam.addScan({0, 0, 0}, scan, 0.0);
    const auto grid = slam.map();
    const double bearing = 20.5 * M_PI / 180.0;
    int unknown = 0;
    for (double r = 0.5; r < 5.7; r += grid.resolution) {
      const int cx = static_cast<int>((r * std::cos(bearing) - grid.origin_x) / grid.resolution);
      const int cy = static_cast<int>((r * std::sin(bearing) - grid.origin_y) / grid.resolution);
      unknown += grid.data[cy * grid.width + cx] < 0;
    }
    return unknown;
  };
  EXPECT_GT(unknown_between_beams(1), 5);
  EXPECT_EQ(unknown_between_beams(8), 0);
  EXPECT_EQ(unknown_between_beams(1, 8), 0);  // only the grid's copy upsampled
  EXPECT_GT(unknown_between_beams(1, 1), 5);
}

// MRPT 2.5's grid insertion spaces beams by aperture / N, its matcher by aperture / (N - 1); the core inserts
// with the matcher's (the true) angles, so every beam ends in an occupied cell at its true end point.
TEST(RbpfSlam, InsertsBeamsAtTheirTrueAngles) {
  // Isolated returns 8 m away on every 10th 1-degree beam: MRPT's own spacing puts beam i i/181 degrees
  // early, up to 0.14 m (2 cells) at this range.
  nifti_slam::LaserScan scan;
  scan.angle_min = -M_PI / 2;
  scan.angle_increment = M_PI / 180.0;
  scan.range_max = 30.0;
  scan.ranges.assign(181, std::numeric_limits<float>::infinity());
  for (size_t i = 0; i < scan.ranges.size(); i += 10) scan.ranges[i] = 8.0f;
  auto fraction_on_target = [&scan](bool exact) {
    nifti_slam::RbpfOptions options;
    options.odometry_fusion = false;  // MRPT's first filter step, as the figures below were taken
    options.particles = 1;
    options.exact_insertion_angles = exact;
    nifti_slam::RbpfSlam slam(options);
    slam.addScan({0, 0, 0}, scan, 0.0);
    const auto grid = slam.map();
    int returns = 0, hit = 0;
    for (size_t i = 0; i < scan.ranges.size(); ++i) {
      if (!std::isfinite(scan.ranges[i])) continue;
      ++returns;
      const double a = scan.angle_min + i * scan.angle_increment;
      const int cx = static_cast<int>(std::floor((scan.ranges[i] * std::cos(a) - grid.origin_x) / grid.resolution));
      const int cy = static_cast<int>(std::floor((scan.ranges[i] * std::sin(a) - grid.origin_y) / grid.resolution));
      bool occupied = false;  // within one cell, for the rounding of MRPT's float ray ends
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) occupied |= grid.data[(cy + dy) * grid.width + cx + dx] > 55;
      }
      hit += occupied;
    }
    return static_cast<double>(hit) / returns;
  };
  const double exact = fraction_on_target(true), mrpt = fraction_on_target(false);
  EXPECT_EQ(exact, 1.0);
  EXPECT_LT(mrpt, 0.8);  // 0.74
}

TEST(RbpfOptions, ValidatesAndSetsByName) {
  nifti_slam::RbpfOptions options;
  EXPECT_EQ(options.validate(), "");
  EXPECT_EQ(nifti_slam::setOption(options, "particles", 12), "");
  EXPECT_EQ(options.particles, 12);
  EXPECT_NE(nifti_slam::setOption(options, "particles", 1.5), "");
  EXPECT_NE(nifti_slam::setOption(options, "no_such_option", 1), "");
  EXPECT_NE(nifti_slam::setOption(options, "resolution", NAN), "");
  EXPECT_NE(nifti_slam::setOption(options, "beam_upsampling", 0), "");
  EXPECT_EQ(nifti_slam::setOption(options, "exact_insertion_angles", 0), "");
  EXPECT_FALSE(options.exact_insertion_angles);
  EXPECT_NE(nifti_slam::setOption(options, "odometry_jump_limit", -1), "");
  options.resolution = -1;
  EXPECT_NE(options.validate().find("resolution"), std::string::npos);
  EXPECT_THROW(nifti_slam::RbpfSlam{options}, std::invalid_argument);
}

TEST(PoseAlgebra, PoseAtMovesTheAnchorByOdometry) {
  std::vector<nifti_slam::RbpfSlam::PathPoint> path = {{1.0, {0, 0, 0}, {5, 5, M_PI / 2}},
                                                       {2.0, {1, 0, 0}, {5, 6, M_PI / 2}}};
  const Pose2D p = nifti_slam::RbpfSlam::poseAt(path, 1.5, {0.5, 0, 0});
  EXPECT_NEAR(p.x, 5.0, 1e-9);
  EXPECT_NEAR(p.y, 5.5, 1e-9);
  const Pose2D q = nifti_slam::compose(nifti_slam::inverse({1, 2, 0.3}), {1, 2, 0.3});
  EXPECT_NEAR(q.x, 0.0, 1e-12);
  EXPECT_NEAR(q.yaw, 0.0, 1e-12);
}

TEST(PoseAlgebra, SmoothedPoseAtSpreadsTheNextCorrection) {
  // Odometry says 1 m between the updates, the filter 1.2 m: half-way the correction is half applied.
  std::vector<nifti_slam::RbpfSlam::PathPoint> path = {{1.0, {0, 0, 0}, {0, 0, 0}}, {2.0, {1, 0, 0}, {1.2, 0, 0.1}}};
  const Pose2D mid = nifti_slam::RbpfSlam::smoothedPoseAt(path, 1.5, {0.5, 0, 0});
  const Pose2D from_b = nifti_slam::compose({1.2, 0, 0.1}, {-0.5, 0, 0});
  EXPECT_NEAR(mid.x, 0.5 * (0.5 + from_b.x), 1e-9);
  EXPECT_NEAR(mid.y, 0.5 * from_b.y, 1e-9);
  EXPECT_NEAR(mid.yaw, 0.05, 1e-9);
  // At an update it is that update's pose; outside the path it is poseAt.
  const Pose2D at_b = nifti_slam::RbpfSlam::smoothedPoseAt(path, 2.0, {1, 0, 0});
  EXPECT_NEAR(at_b.x, 1.2, 1e-9);
  const Pose2D later = nifti_slam::RbpfSlam::smoothedPoseAt(path, 3.0, {2, 0, 0});
  const Pose2D expected = nifti_slam::RbpfSlam::poseAt(path, 3.0, {2, 0, 0});
  EXPECT_NEAR(later.x, expected.x, 1e-12);
  EXPECT_NEAR(later.yaw, expected.yaw, 1e-12);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

namespace {

// Range from (x, y) along `angle` inside a corridor: walls at y = -1.5 and y = 1.5, open along x (beyond range).
double corridorRange(double x, double y, double angle) {
  const double dy = std::sin(angle);
  if (std::fabs(dy) < 1e-9) return std::numeric_limits<double>::infinity();
  const double t = dy > 0 ? (1.5 - y) / dy : (-1.5 - y) / dy;
  return t;
}

nifti_slam::LaserScan corridorScan(const Pose2D& p, std::mt19937& rng) {
  return simulatedScan(corridorRange, p, 360, rng);
}

double at(const std::array<double, 9>& m, int r, int c) { return m[r * 3 + c]; }

}  // namespace

TEST(ScanInformation, ACorridorTellsNothingAlongItARoomEverything) {
  std::mt19937 rng(1);
  const auto corridor = nifti_slam::scanInformation(corridorScan({0.0, 0.3, 0.0}, rng), 0.05, 0.03, 0.3);
  EXPECT_GT(at(corridor, 1, 1), 1e5);  // across: hundreds of returns on the walls
  EXPECT_GT(at(corridor, 2, 2), 1e5);  // yaw: long walls
  EXPECT_LT(at(corridor, 0, 0), 1e-3 * at(corridor, 1, 1));  // along: nothing
  // Facing a wall, the corridor runs along the robot's y axis.
  const auto facing = nifti_slam::scanInformation(corridorScan({0.0, 0.3, M_PI / 2}, rng), 0.05, 0.03, 0.3);
  EXPECT_GT(at(facing, 0, 0), 1e5);
  EXPECT_LT(at(facing, 1, 1), 1e-3 * at(facing, 0, 0));
  const auto room_scan = scanAt({2.0, 2.0, 0.4}, rng);
  const auto room = nifti_slam::scanInformation(room_scan, 0.05, 0.03, 0.3);
  EXPECT_GT(at(room, 0, 0), 0.1 * at(room, 1, 1));
  EXPECT_GT(at(room, 1, 1), 0.1 * at(room, 0, 0));
  // Twice the point std-dev: a quarter of the information.
  const auto half = nifti_slam::scanInformation(room_scan, 0.1, 0.03, 0.3);
  EXPECT_NEAR(at(half, 0, 0) / at(room, 0, 0), 0.25, 1e-9);
}

TEST(FuseWithOdometry, KeepsOdometryWhereTheScanIsBlind) {
  const std::array<double, 9> odometry{1e-4, 0, 0, 0, 1e-4, 0, 0, 0, 1e-4};
  // Blind along x, sure across and in yaw: x stays on odometry, y and yaw follow the match.
  const std::array<double, 9> corridor{0, 0, 0, 0, 1e8, 0, 0, 0, 1e8};
  auto fused = nifti_slam::fuseWithOdometry({0.3, 0.1, 0.02}, corridor, odometry);
  EXPECT_NEAR(fused.mean[0], 0.0, 1e-9);
  EXPECT_NEAR(fused.mean[1], 0.1, 1e-4);
  EXPECT_NEAR(fused.mean[2], 0.02, 1e-4);
  EXPECT_NEAR(fused.covariance[0], 1e-4, 1e-9);  // odometry's uncertainty along x
  EXPECT_LT(fused.covariance[4], 1e-7);
  // Equal information: halfway, half the variance.
  const std::array<double, 9> equal{1e4, 0, 0, 0, 1e4, 0, 0, 0, 1e4};
  fused = nifti_slam::fuseWithOdometry({0.2, -0.2, 0.02}, equal, odometry);
  EXPECT_NEAR(fused.mean[0], 0.1, 1e-9);
  EXPECT_NEAR(fused.mean[1], -0.1, 1e-9);
  EXPECT_NEAR(fused.mean[2], 0.01, 1e-9);
  EXPECT_NEAR(fused.covariance[8], 0.5e-4, 1e-12);
  // No scan information at all: the odometry prediction itself.
  fused = nifti_slam::fuseWithOdometry({0.2, -0.2, 0.02}, {}, odometry);
  EXPECT_NEAR(fused.mean[0], 0.0, 1e-12);
  EXPECT_NEAR(fused.covariance[0], 1e-4, 1e-12);
}

// Down a featureless corridor with exact odometry the filter must not slide along it.
double corridorDrive(const nifti_slam::RbpfOptions& options) {
  nifti_slam::RbpfSlam slam(options);
  std::mt19937 rng(2);
  Pose2D truth{0.0, 0.3, 0.0};
  double max_along = 0.0, stamp = 0.0;
  for (int i = 0; i < 150; ++i) {
    truth = nifti_slam::compose(truth, {0.1, 0.0, 0.0});
    stamp += 0.1;
    slam.addScan({truth.x, 0.0, 0.0}, corridorScan(truth, rng), stamp);
    max_along = std::max(max_along, std::fabs(slam.currentPose().pose.x - truth.x));
  }
  return max_along;
}

TEST(RbpfSlam, OdometryFusionHoldsOdometryAlongACorridor) {
  nifti_slam::RbpfOptions options;  // the defaults: odometry fusion with the point-to-line refinement
  ASSERT_TRUE(options.odometry_fusion);
  const double refined = corridorDrive(options);
  options.refine_iterations = 0;  // the ICP match fused with the scan's information
  const double fused = corridorDrive(options);
  options.odometry_fusion = false;
  const double mrpt = corridorDrive(options);
  std::printf("along-corridor error: refined %.3f m, fused ICP match %.3f m, MRPT's proposal %.3f m\n", refined,
              fused, mrpt);
  // Noise and filter seeds 0 to 5: refined 0.011 to 0.055 m (0.015 to 0.047 m matching cell centres, not hit
  // means); these seeds 0.073 m. Fused ICP match: 0.024 to 0.077 m.
  EXPECT_LT(refined, 0.1);
  EXPECT_LT(fused, 0.1);
  EXPECT_GT(mrpt, 1.0);
}

// The optimal proposal with odometry fusion and point-to-line refinement, with config/sim.yaml's particles,
// round the room with drifting odometry.
TEST(RbpfSlam, FusedProposalTracksALoopWithDriftingOdometry) {
  nifti_slam::RbpfOptions options;
  options.particles = 30;
  ASSERT_TRUE(options.odometry_fusion);
  ASSERT_EQ(options.refine_iterations, 5);
  options.linear_update = 0.3;
  options.angular_update = 0.2;
  nifti_slam::RbpfSlam slam(options);
  const double max_error = driveRectangle(slam);
  std::printf("fused proposal, loop: worst error %.3f m, %zu proposals, %zu from odometry alone\n", max_error,
              slam.fusedProposals(), slam.odometryFallbacks());
  EXPECT_GT(slam.fusedProposals(), 20u * 30u);
  EXPECT_LT(max_error, 0.15);
}

// Back and forth through the room (walls mid-cell) with exact odometry and one particle at its proposal's mean:
// what the matcher alone does to the pose. Returns the RMS position error at the filter updates.
double matcherDrift(bool hit_mean_targets) {
  nifti_slam::RbpfOptions options;
  options.particles = 1;
  options.fusion_sample_scale = 0.0;
  options.resolution = 0.1;
  options.hit_mean_targets = hit_mean_targets;
  nifti_slam::RbpfSlam slam(options);
  std::mt19937 rng(3);
  const Pose2D start{2.03, 4.04, 0.0};
  Pose2D truth = start;
  double sum2 = 0.0, stamp = 0.0;
  int updates = 0;
  for (int leg = 0; leg < 4; ++leg) {
    for (int i = 0; i < 80 + 16; ++i) {
      const bool turning = i >= 80;
      truth = nifti_slam::compose(truth, {turning ? 0.0 : 0.1, 0.0, turning ? M_PI / 16 : 0.0});
      stamp += 0.1;
      if (slam.addScan(nifti_slam::compose(nifti_slam::inverse(start), truth), scanAt(truth, rng), stamp)) {
        const Pose2D expected = nifti_slam::compose(nifti_slam::inverse(start), truth);
        const Pose2D got = slam.currentPose().pose;
        sum2 += std::pow(got.x - expected.x, 2) + std::pow(got.y - expected.y, 2);
        ++updates;
      }
    }
  }
  return std::sqrt(sum2 / updates);
}

TEST(RbpfSlam, HitMeanTargetsRemoveTheCellCentreBias) {
  const double means = matcherDrift(true), centres = matcherDrift(false);
  std::printf("exact odometry, 0.1 m cells: RMS error %.4f m matching hit means, %.4f m cell centres\n", means,
              centres);
  // Noise seeds 0 to 7: 0.0019 to 0.0036 m against 0.0222 to 0.0224 m.
  EXPECT_LT(means, 0.008);
  EXPECT_GT(centres, 0.015);
}

namespace {

// The room [0, 12] x [0, 8] split by a partition 0.06 m thick at x = 6 with a door at y in [3.4, 4.6].
double twoRoomsRange(double x, double y, double angle) {
  return std::min({boxRange(x, y, angle, 0, 12, 0, 8, true), boxRange(x, y, angle, 6.0, 6.06, 0, 3.4, false),
                   boxRange(x, y, angle, 6.0, 6.06, 4.6, 8, false)});
}

}  // namespace

// Through the door and back with exact odometry, one particle at its proposal's mean: on the way back the
// partition's far face comes into view a cell from the near face mapped on the way out, and must not be matched
// to it (returns are matched only to cells seen from the same side).
TEST(RbpfSlam, HitMeanTargetsKeepAThinWallsFacesApart) {
  nifti_slam::RbpfOptions options;
  options.particles = 1;
  options.fusion_sample_scale = 0.0;
  nifti_slam::RbpfSlam slam(options);
  std::mt19937 rng(5);
  const Pose2D start{2.0, 4.0, 0.0};
  Pose2D truth = start;
  double worst = 0.0, stamp = 0.0;
  auto step = [&](const Pose2D& motion) {
    truth = nifti_slam::compose(truth, motion);
    stamp += 0.1;
    const Pose2D odometry = nifti_slam::compose(nifti_slam::inverse(start), truth);
    if (slam.addScan(odometry, simulatedScan(twoRoomsRange, truth, 360, rng), stamp)) {
      const Pose2D got = slam.currentPose().pose;
      worst = std::max(worst, std::hypot(got.x - odometry.x, got.y - odometry.y));
    }
  };
  for (int i = 0; i < 80; ++i) step({0.1, 0.0, 0.0});       // to x = 10
  for (int i = 0; i < 16; ++i) step({0.0, 0.0, M_PI / 16});  // turn round
  for (int i = 0; i < 80; ++i) step({0.1, 0.0, 0.0});       // back to x = 2
  std::printf("thin wall seen from both sides: worst error %.4f m\n", worst);
  // Noise seeds 5 to 7: 0.013 to 0.014 m; matching either face, 0.050 to 0.052 m.
  EXPECT_LT(worst, 0.025);
}
