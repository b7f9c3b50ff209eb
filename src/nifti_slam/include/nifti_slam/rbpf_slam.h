// ROS-free Rao-Blackwellized particle filter grid SLAM: a thin, validated layer over MRPT's RBPF
// (CMultiMetricMapPDF + CParticleFilter as in CMetricMapBuilderRBPF; Grisetti et al. 2007 optimal proposal on
// an occupancy grid by default), inserting scans into the grids at their true beam angles.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace nifti_slam {

struct Pose2D {
  double x = 0.0, y = 0.0, yaw = 0.0;
};

// Composition a (+) b and inverse, SE(2).
Pose2D compose(const Pose2D& a, const Pose2D& b);
Pose2D inverse(const Pose2D& p);

struct RbpfOptions {
  // Particle filter
  int particles = 15;
  int pf_algorithm = 2;  // MRPT: 0 standard, 1 auxiliary standard, 2 optimal (ICP, Grisetti), 3 auxiliary optimal
  int resampling_method = 0;  // 0 multinomial, 1 residual, 2 stratified, 3 systematic
  double resample_ess_threshold = 0.5;  // resample when ESS/N falls below (MRPT BETA)
  // Update gating (GMapping-like): the filter runs when the robot moved or turned this much
  double linear_update = 0.5;   // m
  double angular_update = 0.25; // rad
  double temporal_update = -1.0; // s; > 0: also update after this long without one
  double odometry_jump_limit = 3.0; // m; a larger odometry step between updates is a glitch: taken as no motion
  // Occupancy grid
  double resolution = 0.07;          // m
  double initial_half_size = 10.0;   // m, the grid grows as needed
  double max_insertion_range = 30.0; // m
  double max_occupancy_update_certainty = 0.60;
  bool no_return_as_free = true;     // no-return beams clear space up to max range
  // Likelihood field model
  int likelihood_method = 4;         // MRPT: 4 likelihood field (truncated)
  double likelihood_std_hit = 0.50;  // m
  double likelihood_max_corr_distance = 0.30;  // m
  int likelihood_decimation = 5;
  // ICP of the optimal proposal
  int icp_max_iterations = 60;
  double icp_threshold_dist = 1.0;   // m
  double icp_threshold_ang_deg = 5.0;
  double icp_alpha = 0.50;
  double icp_smallest_threshold_dist = 0.10;
  double icp_min_quality = 0.5;  // below this matching ratio a particle falls back to odometry
  // Odometry motion model (MRPT Gaussian, its defaults): xy std-dev = a1 [m/m] * trans + a2 [m/deg] * rot,
  // yaw std-dev = a3 [deg/m] * trans + a4 [deg/deg] * rot
  std::array<double, 4> motion_alphas{{0.01, 0.0573, 0.01745, 0.05}};
  double motion_min_std_xy = 0.01;       // m
  double motion_min_std_yaw_deg = 0.2;   // deg
  // Laser
  double laser_std = 0.01;  // m
  // Insert scans into the grids with the beam angles the matcher uses (MRPT 2.5's own grid insertion spaces
  // beams by aperture / N, its points maps by aperture / (N - 1); see addScan). false: MRPT's insertion.
  bool exact_insertion_angles = true;
  // Scan slots per beam handed to MRPT (ranges interpolated along surfaces); > 1 densifies the scan.
  int beam_upsampling = 1;
  unsigned int seed = 0;

  // Empty when valid, else what is wrong.
  std::string validate() const;
  // The options as an MRPT INI text (section [SLAM]); kept for logs and reproducibility.
  std::string toIni() const;
};

// Every option by name (the ROS parameter and command-line names) with its current value.
std::vector<std::pair<std::string, double>> optionValues(const RbpfOptions& options);
// Sets one option by name; returns an empty string, or why the name or value is refused.
std::string setOption(RbpfOptions& options, const std::string& name, double value);

struct LaserScan {
  double angle_min = 0.0;        // rad, first beam, counter-clockwise beams
  double angle_increment = 0.0;  // rad
  double range_max = 30.0;       // m
  std::vector<float> ranges;     // NaN/inf/<=0/>=range_max: no return
  Pose2D sensor_pose;            // laser in base_link
  double sensor_height = 0.0;
};

struct PoseWithCovariance {
  Pose2D pose;
  std::array<double, 9> covariance{};  // x, y, yaw row-major
};

struct OccupancyGrid {
  int width = 0, height = 0;
  double resolution = 0.0, origin_x = 0.0, origin_y = 0.0;
  std::vector<std::int8_t> data;  // row-major from the lower-left cell; -1 unknown, 0 free .. 100 occupied
};

class RbpfSlam {
 public:
  explicit RbpfSlam(const RbpfOptions& options);
  ~RbpfSlam();

  // Forget everything; the next scan starts a new map at the origin.
  void reset();
  // Feeds one scan with the odometry pose of base_link at the scan's time. Returns true when the particle
  // filter ran (the robot moved enough since the last update, or this is the first scan).
  bool addScan(const Pose2D& odometry, const LaserScan& scan, double stamp);

  size_t updates() const;  // number of filter updates since reset
  size_t odometryJumps() const;  // odometry steps beyond odometry_jump_limit since reset
  // Best estimate of base_link in the map frame at the last scan's time, with covariance.
  PoseWithCovariance currentPose() const;
  // map -> odom at the last scan's time.
  Pose2D mapToOdom() const;
  std::vector<Pose2D> particles() const;
  double effectiveSampleSize() const;  // normalized to [0, 1]
  OccupancyGrid map() const;           // of the most likely particle
  // Path of the most likely particle: its pose at every filter update, with stamps and odometry.
  struct PathPoint {
    double stamp;
    Pose2D odometry;
    Pose2D pose;
  };
  std::vector<PathPoint> bestPath() const;
  // Pose at any time within the run: best-path pose at the last update before `stamp`, moved on by odometry.
  static Pose2D poseAt(const std::vector<PathPoint>& path, double stamp, const Pose2D& odometry_at_stamp);
  // Offline (the whole path known): between two updates, blends the pose carried forward by odometry from the
  // update before `stamp` with the one carried back from the update after it, by the fraction of the time
  // between them, so the correction of the later update is spread over the scans in between instead of
  // appearing as a jump; before the first and after the last update it is poseAt.
  static Pose2D smoothedPoseAt(const std::vector<PathPoint>& path, double stamp, const Pose2D& odometry_at_stamp);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes the grid as map_server files: <base>.png (white free, black occupied, grey unknown) and <base>.yaml.
// Returns an empty string on success, else the error.
std::string saveMapServerFiles(const OccupancyGrid& grid, const std::string& base_path);

}  // namespace nifti_slam
