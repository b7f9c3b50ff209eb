// Runs a CARMEN log (FLASER lines: laser + odometry) through the SLAM core at full speed and writes the
// final estimate of the robot pose at every laser line:
//   carmen_slam LOG OUT_TRAJECTORY [--map BASE] [--range-max M] [--no-smoothing] [option=value ...]
// Output lines: "<ipc_timestamp %.5f> x y yaw". The robot odometry (odom_x odom_y odom_theta) drives the
// filter; the laser's mount is taken from the laser pose relative to it. Ranges at or beyond --range-max
// (default 81 m: CARMEN writes 81.91 for a no-return) are no-returns.
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "nifti_slam/rbpf_slam.h"

using nifti_slam::Pose2D;

namespace {

struct LaserLine {
  double stamp;
  Pose2D laser, odometry;
  std::vector<float> ranges;
};

bool parseFlaser(const std::string& line, LaserLine* out) {
  std::istringstream in(line);
  std::string tag;
  int n = 0;
  if (!(in >> tag) || tag != "FLASER" || !(in >> n) || n < 2) return false;
  out->ranges.resize(n);
  for (auto& r : out->ranges) {
    if (!(in >> r)) return false;
  }
  std::string host;
  double logger_stamp;
  return static_cast<bool>(in >> out->laser.x >> out->laser.y >> out->laser.yaw >> out->odometry.x >>
                           out->odometry.y >> out->odometry.yaw >> out->stamp >> host >> logger_stamp);
}

int usage() {
  std::cerr << "usage: carmen_slam LOG OUT_TRAJECTORY [--map BASE] [--range-max M] [--no-smoothing] [option=value ...]\n"
               "options:";
  for (const auto& [name, value] : nifti_slam::optionValues({})) std::cerr << " " << name << "=" << value;
  std::cerr << "\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return usage();
  nifti_slam::RbpfOptions options;
  options.max_insertion_range = 30.0;
  std::string map_base;
  double range_max = 81.0;
  bool smooth = true;
  for (int i = 3; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--map" && i + 1 < argc) {
      map_base = argv[++i];
      continue;
    }
    if (arg == "--no-smoothing") {
      smooth = false;
      continue;
    }
    if (arg == "--range-max" && i + 1 < argc) {
      range_max = std::atof(argv[++i]);
      if (!(range_max > 0.0)) return usage();
      continue;
    }
    const auto eq = arg.find('=');
    if (eq == std::string::npos) return usage();
    const std::string error = nifti_slam::setOption(options, arg.substr(0, eq), std::atof(arg.c_str() + eq + 1));
    if (!error.empty()) {
      std::cerr << "carmen_slam: " << error << "\n";
      return 2;
    }
  }

  std::ifstream log(argv[1]);
  if (!log) {
    std::cerr << "carmen_slam: cannot read " << argv[1] << "\n";
    return 1;
  }
  std::vector<LaserLine> lines;
  std::string text;
  while (std::getline(log, text)) {
    LaserLine l;
    if (parseFlaser(text, &l)) lines.push_back(std::move(l));
  }
  if (lines.empty()) {
    std::cerr << "carmen_slam: no FLASER lines in " << argv[1] << "\n";
    return 1;
  }

  nifti_slam::RbpfSlam slam(options);
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  for (const auto& l : lines) {
    nifti_slam::LaserScan scan;
    const size_t n = l.ranges.size();
    scan.angle_increment = M_PI / (n - 1);  // FLASER: 180 degrees, right to left
    scan.angle_min = -M_PI / 2;
    scan.range_max = range_max;
    scan.ranges = l.ranges;
    scan.sensor_pose = nifti_slam::compose(nifti_slam::inverse(l.odometry), l.laser);
    slam.addScan(l.odometry, scan, l.stamp);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;

  const auto path = slam.bestPath();
  std::ofstream out(argv[2]);
  for (const auto& l : lines) {
    const Pose2D p = smooth ? nifti_slam::RbpfSlam::smoothedPoseAt(path, l.stamp, l.odometry)
                            : nifti_slam::RbpfSlam::poseAt(path, l.stamp, l.odometry);
    char row[128];
    std::snprintf(row, sizeof(row), "%.5f %.6f %.6f %.6f\n", l.stamp, p.x, p.y, p.yaw);
    out << row;
  }
  if (!map_base.empty()) {
    const std::string error = nifti_slam::saveMapServerFiles(slam.map(), map_base);
    if (!error.empty()) std::cerr << "carmen_slam: " << error << "\n";
  }
  const double duration = lines.back().stamp - lines.front().stamp;
  std::printf("scans %zu updates %zu log_s %.1f processing_s %.2f realtime_factor %.1f cpu_s %.2f "
              "cpu_realtime_factor %.1f fused_proposals %zu odometry_fallbacks %zu\n",
              lines.size(), slam.updates(), duration, seconds, duration / seconds, cpu_seconds,
              duration / cpu_seconds, slam.fusedProposals(), slam.odometryFallbacks());
  return 0;
}
