#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include "nifti_slam/rbpf_slam.h"

using nifti_slam::Pose2D;

namespace {

// Range from (x, y) along `angle` to the walls of the room [0, 12] x [0, 8] plus a pillar [5, 6] x [3, 4].
double roomRange(double x, double y, double angle) {
  const double dx = std::cos(angle), dy = std::sin(angle);
  double best = 1e9;
  auto slab = [&](double x0, double x1, double y0, double y1, bool inside) {
    double t_enter = -1e9, t_exit = 1e9;
    for (int axis = 0; axis < 2; ++axis) {
      const double o = axis ? y : x, d = axis ? dy : dx, lo = axis ? y0 : x0, hi = axis ? y1 : x1;
      if (std::fabs(d) < 1e-12) {
        if (o < lo || o > hi) return;  // parallel to this slab and outside it: no hit
        continue;
      }
      double a = (lo - o) / d, b = (hi - o) / d;
      if (a > b) std::swap(a, b);
      t_enter = std::max(t_enter, a);
      t_exit = std::min(t_exit, b);
    }
    if (inside) best = std::min(best, t_exit);
    else if (t_enter <= t_exit && t_enter > 0) best = std::min(best, t_enter);
  };
  slab(0, 12, 0, 8, true);
  slab(5, 6, 3, 4, false);
  return best;
}

nifti_slam::LaserScan scanAt(const Pose2D& p, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.01);
  nifti_slam::LaserScan scan;
  scan.angle_min = -M_PI / 2;
  scan.angle_increment = M_PI / 180.0;
  scan.range_max = 30.0;
  for (int i = 0; i <= 180; ++i) {
    scan.ranges.push_back(static_cast<float>(roomRange(p.x, p.y, p.yaw + scan.angle_min + i * scan.angle_increment) +
                                             noise(rng)));
  }
  scan.ranges[10] = std::numeric_limits<float>::quiet_NaN();  // a bad beam is a no-return, nothing more
  return scan;
}

}  // namespace

// With an ideal laser, as here and in the simulator, config/sim.yaml's settings are needed: MRPT's grid
// insertion and matching disagree about beam angles (compensated by beam_upsampling), and without that the
// filter drifts by 0.4 m on this loop.
TEST(RbpfSlam, TracksALoopWithDriftingOdometry) {
  nifti_slam::RbpfOptions options;
  options.particles = 30;
  options.pf_algorithm = 0;
  options.likelihood_std_hit = 0.2;
  options.beam_upsampling = 8;
  options.linear_update = 0.3;
  options.angular_update = 0.2;
  nifti_slam::RbpfSlam slam(options);
  std::mt19937 rng(4);
  std::normal_distribution<double> slip(0.0, 0.004);

  // Drive a rectangle 2 m from the walls; odometry drifts in heading.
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
  // One scan of 1 degree beams: beyond ~4 m neighbouring rays are more than a 0.07 m cell apart, and MRPT
  // places them a fraction of a beam off, so the cells straight ahead stay unknown without upsampling.
  auto unknown_ahead = [](int upsampling) {
    nifti_slam::RbpfOptions options;
    options.particles = 1;
    options.beam_upsampling = upsampling;
    nifti_slam::RbpfSlam slam(options);
    nifti_slam::LaserScan scan;
    scan.angle_min = -M_PI / 2;
    scan.angle_increment = M_PI / 180.0;
    scan.range_max = 30.0;
    scan.ranges.assign(181, 6.0f);
    slam.addScan({0, 0, 0}, scan, 0.0);
    const auto grid = slam.map();
    int unknown = 0;
    for (double x = 0.5; x < 5.7; x += grid.resolution) {
      const int cx = static_cast<int>((x - grid.origin_x) / grid.resolution);
      const int cy = static_cast<int>((0.01 - grid.origin_y) / grid.resolution);
      unknown += grid.data[cy * grid.width + cx] < 0;
    }
    return unknown;
  };
  EXPECT_GT(unknown_ahead(1), 5);
  EXPECT_EQ(unknown_ahead(8), 0);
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

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
