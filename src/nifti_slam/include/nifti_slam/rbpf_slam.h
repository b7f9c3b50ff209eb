// ROS-free Rao-Blackwellized particle filter grid SLAM: a thin, validated layer over MRPT's RBPF
// (CMultiMetricMapPDF + CParticleFilter as in CMetricMapBuilderRBPF; Grisetti et al. 2007 optimal proposal on
// an occupancy grid by default), inserting scans into the grids at their true beam angles.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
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
  bool widening_beams = false;       // MRPT's wideningBeamsWithDistance: beams clear the wedge to their neighbour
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
  // Odometry fusion in the optimal proposal (pf_algorithm 2 only). MRPT samples each particle from its ICP match
  // alone, so where the scan does not fix a direction (along a corridor) the match slides and odometry is lost.
  // With odometry_fusion the core runs the proposal itself: the same ICP from the odometry prediction, then the
  // product of the match (as a Gaussian with the scan's point-to-line information, scanInformation) and the
  // odometry motion model's Gaussian; each particle is drawn from that product (fuseWithOdometry) and weighted by
  // the scan likelihood as before. Poorly observed directions keep the odometry motion, well observed ones the match.
  bool odometry_fusion = true;
  double scan_point_std = 0.05;      // m, per-return std-dev in the scan information (correlations, map error)
  double scan_line_max_rms = 0.03;   // m, a return counts when its neighbours fit a line this well
  double scan_normal_span = 0.3;     // m, the neighbours of a return span this much (up to 15 beams each side)
  double fusion_sample_scale = 1.0;  // draws from the product's covariance times this (0: its mean)
  // > 0: instead of the product with the ICP match, this many Gauss-Newton steps of point-to-line matching
  // (the scan's lines against the nearest occupied cell within refine_max_distance) with the odometry prior,
  // from the ICP match (refineWithOdometry); its mean and inverse Hessian make the proposal.
  int refine_iterations = 5;
  double refine_max_distance = 0.2;  // m
  bool refine_from_prediction = false;  // start the refinement at the odometry prediction, not the ICP match
  // The refinement matches against the mean of the returns each occupied cell has received (as GMapping's
  // cells keep), not the cell's centre, and only cells whose returns were seen from the side the scan sees the
  // surface from (not the far face of a thin wall; cells filled only by insertion_upsampling have no returns).
  // false: cell centres, a bias of up to half a cell that new map parts inherit from the pose they were
  // inserted at, and a pull towards a wall's far face.
  bool hit_mean_targets = true;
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
  // Slots per beam of the copy inserted into the grids (with exact_insertion_angles); 0: beam_upsampling.
  // More than beam_upsampling clears free space between far beams without interpolated points in the matcher.
  int insertion_upsampling = 0;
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

// Information matrix (x, y, yaw, row-major; inverse covariance) that `scan` gives about the pose of base_link,
// in base_link: every return whose neighbours on one surface (the fewest beams each side, up to 15, that span
// `normal_span`: a shorter window's normal is mostly range noise) fit a line with an RMS residual up to
// `line_max_rms` adds J^T J / point_std^2, J = d(n . p)/d(x, y, yaw) for its normal n and point p. A corridor's
// walls give (almost) no information along it; a room's walls give it in every direction.
std::array<double, 9> scanInformation(const LaserScan& scan, double point_std, double line_max_rms,
                                      double normal_span);

// A scan return on a line: the point and the line's unit normal (towards the sensor), in base_link.
struct ScanLine {
  double x, y, nx, ny;
};
// The returns of `scan` whose neighbours lie on a line (see scanInformation), with the lines' normals.
std::vector<ScanLine> scanLines(const LaserScan& scan, double line_max_rms, double normal_span);
// scanInformation of lines already found by scanLines.
std::array<double, 9> scanInformation(const std::vector<ScanLine>& lines, double point_std);

struct Gaussian3 {
  std::array<double, 3> mean{};        // x, y, yaw
  std::array<double, 9> covariance{};  // row-major
};
// The product of two Gaussians on a pose offset from the odometry prediction: the scan match (offset `match`,
// information `information`) and the odometry prediction (offset 0, covariance `odometry_covariance`):
// covariance (H + C^-1)^-1, mean (H + C^-1)^-1 H match. Where H is zero the mean stays on odometry.
Gaussian3 fuseWithOdometry(const std::array<double, 3>& match, const std::array<double, 9>& information,
                           const std::array<double, 9>& odometry_covariance);

// The map's nearest occupied point to (x, y) within the search distance: true and its coordinates, or false.
// (nx, ny): the return's line normal in the map frame, towards the sensor (the side the surface is seen from).
using NearestOccupied = std::function<bool(double x, double y, double nx, double ny, double* qx, double* qy)>;
// Point-to-line Gauss-Newton on the scan's lines against `nearest`, with the odometry prior N(predicted,
// odometry_covariance in the predicted pose's frame), starting at `start`, Cauchy-weighted residuals with
// scale point_std. Returns the offset of the optimum from `predicted` (x, y, yaw in its frame) and the inverse
// of the final Hessian (scan + prior) as covariance.
Gaussian3 refineWithOdometry(const std::vector<ScanLine>& lines, const NearestOccupied& nearest,
                             const Pose2D& predicted, const Pose2D& start,
                             const std::array<double, 9>& odometry_covariance, double point_std, int iterations);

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
  // With odometry_fusion: particle proposals since reset, and those whose ICP match was too poor
  // (icp_min_quality), drawn from odometry alone.
  size_t fusedProposals() const;
  size_t odometryFallbacks() const;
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
