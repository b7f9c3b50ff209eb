#include "nifti_slam/rbpf_slam.h"

#include <mrpt/bayes/CParticleFilter.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/maps/CMultiMetricMapPDF.h>
#include <mrpt/maps/CMultiMetricMap.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPose3DPDFParticles.h>
#include <mrpt/random.h>
#include <mrpt/slam/CICP.h>
#include <mrpt/slam/CMetricMapBuilderRBPF.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace nifti_slam {

namespace {
// Largest range step between neighbouring beams, relative to the range, that upsampling treats as one surface.
constexpr float kMaxInterpolatedJump = 0.1f;
// At most this many beams on each side of a return that scanInformation fits its line to.
constexpr int kMaxNormalHalfWindow = 15;
// A grid cell whose free probability is below this is occupied (for the point-to-line refinement).
constexpr float kOccupiedFree = 0.4f;
}  // namespace

Pose2D compose(const Pose2D& a, const Pose2D& b) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, std::atan2(std::sin(a.yaw + b.yaw), std::cos(a.yaw + b.yaw))};
}

Pose2D inverse(const Pose2D& p) {
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  return {-c * p.x - s * p.y, s * p.x - c * p.y, -p.yaw};
}

std::vector<ScanLine> scanLines(const LaserScan& scan, double line_max_rms, double normal_span) {
  const int n = static_cast<int>(scan.ranges.size());
  std::vector<double> px(n), py(n);
  std::vector<bool> valid(n);
  const double c0 = std::cos(scan.sensor_pose.yaw), s0 = std::sin(scan.sensor_pose.yaw);
  for (int i = 0; i < n; ++i) {
    const float r = scan.ranges[i];
    valid[i] = std::isfinite(r) && r > 0.0f && r < scan.range_max;
    if (!valid[i]) continue;
    const double a = scan.angle_min + i * scan.angle_increment;
    const double lx = r * std::cos(a), ly = r * std::sin(a);  // in the laser frame
    px[i] = scan.sensor_pose.x + c0 * lx - s0 * ly;
    py[i] = scan.sensor_pose.y + s0 * lx + c0 * ly;
  }
  // Neighbours on one surface: both returns, no depth jump between them.
  auto joined = [&](int a, int b) {
    return valid[a] && valid[b] &&
           std::fabs(scan.ranges[a] - scan.ranges[b]) <= kMaxInterpolatedJump * std::min(scan.ranges[a], scan.ranges[b]);
  };
  std::vector<ScanLine> out;
  const double max_var = line_max_rms * line_max_rms;
  const double span2 = normal_span * normal_span;
  for (int i = 0; i < n; ++i) {
    if (!valid[i]) continue;
    // Grow the window symmetrically until it spans normal_span (a short window's normal is range noise).
    int k = 0;
    bool spans = false;
    while (k < kMaxNormalHalfWindow && i - k - 1 >= 0 && i + k + 1 < n && joined(i - k - 1, i - k) &&
           joined(i + k, i + k + 1)) {
      ++k;
      const double dx = px[i + k] - px[i - k], dy = py[i + k] - py[i - k];
      if (dx * dx + dy * dy >= span2) {
        spans = true;
        break;
      }
    }
    if (!spans) continue;
    double mx = 0.0, my = 0.0;
    const int m = 2 * k + 1;
    for (int j = i - k; j <= i + k; ++j) {
      mx += px[j];
      my += py[j];
    }
    mx /= m;
    my /= m;
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    for (int j = i - k; j <= i + k; ++j) {
      const Eigen::Vector2d d(px[j] - mx, py[j] - my);
      scatter += d * d.transpose();
    }
    scatter /= m;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
    if (eig.eigenvalues()(0) > max_var) continue;  // not a line (a corner, clutter)
    Eigen::Vector2d normal = eig.eigenvectors().col(0);
    if (normal.x() * (scan.sensor_pose.x - px[i]) + normal.y() * (scan.sensor_pose.y - py[i]) < 0.0) normal = -normal;
    out.push_back({px[i], py[i], normal.x(), normal.y()});
  }
  return out;
}

namespace {
// d(n . (p + t + yaw x p)) / d(t, yaw) for a small motion of base_link (n, p in base_link).
Eigen::Vector3d lineJacobian(const ScanLine& l) { return {l.nx, l.ny, l.ny * l.x - l.nx * l.y}; }

std::array<double, 9> rowMajor(const Eigen::Matrix3d& m) {
  std::array<double, 9> out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[r * 3 + c] = m(r, c);
  }
  return out;
}

// A Gaussian with the covariance made exactly symmetric.
Gaussian3 gaussian(const Eigen::Vector3d& mean, const Eigen::Matrix3d& covariance) {
  Gaussian3 out;
  out.mean = {mean(0), mean(1), mean(2)};
  out.covariance = rowMajor(0.5 * (covariance + covariance.transpose()));
  return out;
}
}  // namespace

std::array<double, 9> scanInformation(const std::vector<ScanLine>& lines, double point_std) {
  Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
  for (const auto& l : lines) {
    const Eigen::Vector3d jac = lineJacobian(l);
    info += jac * jac.transpose();
  }
  return rowMajor(info / (point_std * point_std));
}

std::array<double, 9> scanInformation(const LaserScan& scan, double point_std, double line_max_rms,
                                      double normal_span) {
  return scanInformation(scanLines(scan, line_max_rms, normal_span), point_std);
}

Gaussian3 refineWithOdometry(const std::vector<ScanLine>& lines, const NearestOccupied& nearest,
                             const Pose2D& predicted, const Pose2D& start,
                             const std::array<double, 9>& odometry_covariance, double point_std, int iterations) {
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> c(odometry_covariance.data());
  const Eigen::Matrix3d prior = c.inverse();
  const double var = point_std * point_std;
  Pose2D pose = start;
  Eigen::Matrix3d total = prior;
  for (int it = 0; it <= iterations; ++it) {
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    const double cy = std::cos(pose.yaw), sy = std::sin(pose.yaw);
    for (const auto& l : lines) {
      const double wx = pose.x + cy * l.x - sy * l.y, wy = pose.y + sy * l.x + cy * l.y;
      const double nwx = cy * l.nx - sy * l.ny, nwy = sy * l.nx + cy * l.ny;  // the normal in the map frame
      double qx, qy;
      if (!nearest(wx, wy, nwx, nwy, &qx, &qy)) continue;
      const double r = nwx * (wx - qx) + nwy * (wy - qy);
      const double w = 1.0 / (1.0 + r * r / var);  // Cauchy: a wrong correspondence pulls little
      const Eigen::Vector3d jac = lineJacobian(l);
      h += (w / var) * jac * jac.transpose();
      g += (w / var) * r * jac;
    }
    // The odometry prior on the offset from the prediction, in the prediction's frame.
    const Pose2D e = compose(inverse(predicted), pose);
    const Eigen::Vector3d ev(e.x, e.y, e.yaw);
    total = h + prior;
    if (it == iterations) break;  // the last pass only gives the information at the final pose
    const Eigen::Vector3d step = -total.ldlt().solve(g + prior * ev);
    pose = compose(pose, {step(0), step(1), step(2)});
    if (step.head<2>().norm() < 1e-5 && std::fabs(step(2)) < 1e-6) break;
  }
  const Pose2D e = compose(inverse(predicted), pose);
  return gaussian({e.x, e.y, e.yaw}, total.inverse());
}

Gaussian3 fuseWithOdometry(const std::array<double, 3>& match, const std::array<double, 9>& information,
                           const std::array<double, 9>& odometry_covariance) {
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> h(information.data());
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> c(odometry_covariance.data());
  const Eigen::Vector3d m(match[0], match[1], match[2]);
  const Eigen::Matrix3d covariance = (h + c.inverse()).inverse();
  return gaussian(covariance * (h * m), covariance);
}

std::string RbpfOptions::validate() const {
  std::ostringstream err;
  if (particles < 1) err << "particles must be >= 1; ";
  if (pf_algorithm < 0 || pf_algorithm > 3) err << "pf_algorithm must be 0..3; ";
  if (resampling_method < 0 || resampling_method > 3) err << "resampling_method must be 0..3; ";
  if (!(resample_ess_threshold >= 0.0 && resample_ess_threshold <= 1.0)) err << "resample_ess_threshold must be in [0, 1]; ";
  if (!(linear_update >= 0.0) || !(angular_update >= 0.0)) err << "linear/angular update thresholds must be >= 0; ";
  if (!(odometry_jump_limit > 0.0)) err << "odometry_jump_limit must be > 0; ";
  if (!(resolution > 0.0)) err << "resolution must be > 0; ";
  if (!(initial_half_size > resolution)) err << "initial_half_size must exceed the resolution; ";
  if (!(max_insertion_range > 0.0)) err << "max_insertion_range must be > 0; ";
  if (!(max_occupancy_update_certainty > 0.5 && max_occupancy_update_certainty < 1.0)) {
    err << "max_occupancy_update_certainty must be in (0.5, 1); ";
  }
  if (!(likelihood_std_hit > 0.0)) err << "likelihood_std_hit must be > 0; ";
  if (likelihood_decimation < 1) err << "likelihood_decimation must be >= 1; ";
  for (double a : motion_alphas) {
    if (!(a >= 0.0)) err << "motion_alphas must be >= 0; ";
  }
  if (!(laser_std > 0.0)) err << "laser_std must be > 0; ";
  if (beam_upsampling < 1 || beam_upsampling > 16) err << "beam_upsampling must be in 1..16; ";
  if (insertion_upsampling < 0 || insertion_upsampling > 16) err << "insertion_upsampling must be in 0..16; ";
  if (!(scan_point_std > 0.0)) err << "scan_point_std must be > 0; ";
  if (!(scan_line_max_rms > 0.0)) err << "scan_line_max_rms must be > 0; ";
  if (!(scan_normal_span > 0.0)) err << "scan_normal_span must be > 0; ";
  if (!(fusion_sample_scale >= 0.0)) err << "fusion_sample_scale must be >= 0; ";
  if (refine_iterations < 0 || refine_iterations > 50) err << "refine_iterations must be in 0..50; ";
  if (!(refine_max_distance > 0.0)) err << "refine_max_distance must be > 0; ";
  return err.str();
}

std::string RbpfOptions::toIni() const {
  std::ostringstream ini;
  ini << "[SLAM]\n"
      // Gating is done by RbpfSlam itself; MRPT localizes and inserts on every call it gets.
      << "insertionLinDistance=0\ninsertionAngDistance_deg=0\n"
      << "localizeLinDistance=0\nlocalizeAngDistance_deg=0\n"
      << "PF_algorithm=" << pf_algorithm << "\nadaptiveSampleSize=0\n"
      << "resamplingMethod=" << resampling_method << "\nsampleSize=" << particles << "\n"
      << "BETA=" << resample_ess_threshold << "\n"
      << "occupancyGrid_count=1\nlikelihoodMapSelection=-1\npfOptimalProposal_mapSelection=0\n"
      << "pfAuxFilterOptimal_MaximumSearchSamples=250\n"
      << "ICP_algorithm=0\nmaxIterations=" << icp_max_iterations << "\nthresholdDist=" << icp_threshold_dist
      << "\nthresholdAng_DEG=" << icp_threshold_ang_deg << "\nALFA=" << icp_alpha
      << "\nsmallestThresholdDist=" << icp_smallest_threshold_dist << "\nonlyClosestCorrespondences=1\n"
      << "ICPGlobalAlign_MinQuality=" << icp_min_quality << "\n"
      << "[SLAM_occupancyGrid_00_creationOpts]\n"
      << "resolution=" << resolution << "\nmin_x=" << -initial_half_size << "\nmax_x=" << initial_half_size
      << "\nmin_y=" << -initial_half_size << "\nmax_y=" << initial_half_size << "\n"
      << "[SLAM_occupancyGrid_00_insertOpts]\n"
      << "maxDistanceInsertion=" << max_insertion_range
      << "\nmaxOccupancyUpdateCertainty=" << max_occupancy_update_certainty
      << "\nconsiderInvalidRangesAsFreeSpace=" << (no_return_as_free ? 1 : 0)
      << "\nwideningBeamsWithDistance=" << (widening_beams ? 1 : 0) << "\nminLaserScanNoiseStd=0.001\n"
      << "[SLAM_occupancyGrid_00_likelihoodOpts]\n"
      << "likelihoodMethod=" << likelihood_method << "\nLF_decimation=" << likelihood_decimation
      << "\nLF_stdHit=" << likelihood_std_hit << "\nLF_maxCorrsDistance=" << likelihood_max_corr_distance
      << "\nLF_zHit=0.999\nLF_zRandom=0.001\nLF_maxRange=" << max_insertion_range
      << "\nLF_alternateAverageMethod=0\nenableLikelihoodCache=1\n";
  return ini.str();
}

namespace {

struct OptionField {
  const char* name;
  double* (*real)(RbpfOptions&);
  int* (*integer)(RbpfOptions&);
};

#define NIFTI_REAL(field) {#field, [](RbpfOptions& o) { return &o.field; }, nullptr}
#define NIFTI_INT(field) {#field, nullptr, [](RbpfOptions& o) { return &o.field; }}
const OptionField kOptionFields[] = {
    NIFTI_INT(particles),
    NIFTI_INT(pf_algorithm),
    NIFTI_INT(resampling_method),
    NIFTI_REAL(resample_ess_threshold),
    NIFTI_REAL(linear_update),
    NIFTI_REAL(angular_update),
    NIFTI_REAL(temporal_update),
    NIFTI_REAL(odometry_jump_limit),
    NIFTI_REAL(resolution),
    NIFTI_REAL(initial_half_size),
    NIFTI_REAL(max_insertion_range),
    NIFTI_REAL(max_occupancy_update_certainty),
    NIFTI_INT(likelihood_method),
    NIFTI_REAL(likelihood_std_hit),
    NIFTI_REAL(likelihood_max_corr_distance),
    NIFTI_INT(likelihood_decimation),
    NIFTI_INT(icp_max_iterations),
    NIFTI_REAL(icp_threshold_dist),
    NIFTI_REAL(icp_threshold_ang_deg),
    NIFTI_REAL(icp_alpha),
    NIFTI_REAL(icp_smallest_threshold_dist),
    NIFTI_REAL(icp_min_quality),
    {"motion_alpha1", [](RbpfOptions& o) { return &o.motion_alphas[0]; }, nullptr},
    {"motion_alpha2", [](RbpfOptions& o) { return &o.motion_alphas[1]; }, nullptr},
    {"motion_alpha3", [](RbpfOptions& o) { return &o.motion_alphas[2]; }, nullptr},
    {"motion_alpha4", [](RbpfOptions& o) { return &o.motion_alphas[3]; }, nullptr},
    NIFTI_REAL(motion_min_std_xy),
    NIFTI_REAL(motion_min_std_yaw_deg),
    NIFTI_REAL(laser_std),
    NIFTI_INT(beam_upsampling),
    NIFTI_INT(insertion_upsampling),
    NIFTI_REAL(scan_point_std),
    NIFTI_REAL(scan_line_max_rms),
    NIFTI_REAL(scan_normal_span),
    NIFTI_REAL(fusion_sample_scale),
    NIFTI_INT(refine_iterations),
    NIFTI_REAL(refine_max_distance),
};
#undef NIFTI_REAL
#undef NIFTI_INT

// On/off options: any non-zero value sets them.
const std::pair<const char*, bool RbpfOptions::*> kFlagFields[] = {
    {"no_return_as_free", &RbpfOptions::no_return_as_free},
    {"widening_beams", &RbpfOptions::widening_beams},
    {"exact_insertion_angles", &RbpfOptions::exact_insertion_angles},
    {"odometry_fusion", &RbpfOptions::odometry_fusion},
    {"refine_from_prediction", &RbpfOptions::refine_from_prediction},
    {"hit_mean_targets", &RbpfOptions::hit_mean_targets},
};

}  // namespace

std::vector<std::pair<std::string, double>> optionValues(const RbpfOptions& options) {
  RbpfOptions copy = options;
  std::vector<std::pair<std::string, double>> out;
  for (const auto& f : kOptionFields) {
    out.emplace_back(f.name, f.real ? *f.real(copy) : static_cast<double>(*f.integer(copy)));
  }
  for (const auto& [name, flag] : kFlagFields) out.emplace_back(name, options.*flag ? 1.0 : 0.0);
  out.emplace_back("seed", options.seed);
  return out;
}

std::string setOption(RbpfOptions& options, const std::string& name, double value) {
  if (!std::isfinite(value)) return name + ": value must be finite";
  for (const auto& [flag_name, flag] : kFlagFields) {
    if (name != flag_name) continue;
    options.*flag = value != 0.0;
    return {};
  }
  if (name == "seed") {
    if (value < 0) return "seed must be >= 0";
    options.seed = static_cast<unsigned int>(value);
    return {};
  }
  for (const auto& f : kOptionFields) {
    if (name != f.name) continue;
    RbpfOptions changed = options;
    if (f.real) {
      *f.real(changed) = value;
    } else {
      if (value != std::floor(value)) return name + ": expected an integer";
      *f.integer(changed) = static_cast<int>(value);
    }
    const std::string problem = changed.validate();
    if (!problem.empty()) return name + ": " + problem;
    options = changed;
    return {};
  }
  return "unknown option '" + name + "'";
}

struct RbpfSlam::Impl {
  RbpfOptions options;
  mrpt::slam::CMetricMapBuilderRBPF::TConstructionOptions construction;
  mrpt::obs::CActionRobotMovement2D::TMotionModelOptions motion;
  std::unique_ptr<mrpt::maps::CMultiMetricMapPDF> set;  // particles: paths, maps, weights
  bool started = false;
  Pose2D last_update_odometry, last_odometry;
  double last_stamp = 0.0;
  std::vector<std::pair<double, Pose2D>> update_log;  // (stamp, odometry) of every filter update
  size_t odometry_jumps = 0;
  size_t fused_proposals = 0, odometry_fallbacks = 0;
  // Draws of the fused proposal (MRPT's global generator keeps a cached Gaussian across reseeding).
  std::mt19937 rng;
  // Per particle (same order as set->m_particles), for hit_mean_targets: the sum and count of the returns
  // inserted into each grid cell, keyed by CellKeys.
  struct HitSum {
    double x = 0.0, y = 0.0;
    double view_x = 0.0, view_y = 0.0;  // unit vectors from the returns towards the sensor
    int count = 0;
  };
  using HitMeans = std::unordered_map<uint64_t, HitSum>;
  std::vector<HitMeans> hit_means;

  bool keepsHitMeans() const {
    return options.hit_mean_targets && options.odometry_fusion && options.pf_algorithm == 2 &&
           options.refine_iterations > 0 && options.exact_insertion_angles;
  }

  // Grid cells are keyed by their integer position on the lattice of the first grid, whose corner is at
  // -initial_half_size (growing adds whole cells), so keys survive the grid growing. CellKeys: a grid's offset.
  struct CellKeys {
    int32_t x0, y0;
    uint64_t operator()(int cx, int cy) const {
      return (static_cast<uint64_t>(static_cast<uint32_t>(x0 + cx)) << 32) | static_cast<uint32_t>(y0 + cy);
    }
  };
  CellKeys cellKeys(const mrpt::maps::COccupancyGridMap2D& grid) const {
    const double res = grid.getResolution();
    return {static_cast<int32_t>(std::lround((grid.getXMin() + options.initial_half_size) / res)),
            static_cast<int32_t>(std::lround((grid.getYMin() + options.initial_half_size) / res))};
  }

  void start() {
    mrpt::random::getRandomGenerator().randomize(options.seed);
    rng.seed(options.seed);
    set = std::make_unique<mrpt::maps::CMultiMetricMapPDF>(construction.PF_options, construction.mapsInitializers,
                                                           construction.predictionOptions);
    set->setVerbosityLevel(mrpt::system::LVL_ERROR);
    hit_means.assign(keepsHitMeans() ? set->m_particles.size() : 0, HitMeans{});
    started = false;
    update_log.clear();
    odometry_jumps = 0;
    fused_proposals = 0;
    odometry_fallbacks = 0;
  }

  // The optimal proposal with odometry fusion (see RbpfOptions::odometry_fusion), then MRPT's normalisation and
  // resampling as CParticleFilter::executeOn does them. `lines`: scanLines of the scan.
  void fusedProposalStep(const mrpt::obs::CActionRobotMovement2D& action, const mrpt::obs::CSensoryFrame& frame,
                         const std::vector<ScanLine>& lines) {
    const auto& pf = construction.PF_options;
    mrpt::slam::CICP icp(construction.predictionOptions.icp_params);
    icp.options.skip_cov_calculation = true;  // the fusion uses the scan's information instead
    // The scan as MRPT's optimal proposal matches it.
    mrpt::maps::CSimplePointsMap local;
    local.insertionOptions.minDistBetweenLaserPoints = 0.02f;
    local.insertionOptions.isPlanarMap = true;
    frame.insertObservationsInto(local);
    const mrpt::poses::CPose2D increment = action.poseChange->getMeanVal();
    // The motion model's covariance is in the frame of the pose before the motion: turn it into the frame of
    // the predicted pose, where the match offset is expressed.
    const auto odo_cov = action.poseChange->getCovariance();
    const double cy = std::cos(increment.phi()), sy = std::sin(increment.phi());
    Eigen::Matrix3d rot;
    rot << cy, sy, 0.0, -sy, cy, 0.0, 0.0, 0.0, 1.0;
    Eigen::Matrix3d cov_prediction;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) cov_prediction(r, c) = odo_cov(r, c);
    }
    cov_prediction = rot * cov_prediction * rot.transpose();
    const std::array<double, 9> odometry_covariance = rowMajor(cov_prediction);
    // The match's information, for the fusion without refinement (which weighs the lines itself).
    const std::array<double, 9> information =
        options.refine_iterations > 0 ? std::array<double, 9>{} : scanInformation(lines, options.scan_point_std);
    const std::array<double, 9> no_information{};
    std::normal_distribution<double> normal(0.0, 1.0);
    for (size_t i = 0; i < set->m_particles.size(); ++i) {
      auto& particle = set->m_particles[i];
      const mrpt::poses::CPose2D last(mrpt::poses::CPose3D(particle.d->robotPath.back()));
      const mrpt::poses::CPose2D predicted = last + increment;
      const auto grid = particle.d->mapTillNow.mapByClass<mrpt::maps::COccupancyGridMap2D>();
      const HitMeans* means = hit_means.empty() ? nullptr : &hit_means[i];
      mrpt::slam::CICP::TReturnInfo icp_info;
      const mrpt::poses::CPose2D matched = icp.Align(grid.get(), &local, predicted, icp_info)->getMeanVal();
      ++fused_proposals;
      const bool good = icp_info.goodness >= construction.predictionOptions.ICPGlobalAlign_MinQuality;
      if (!good) ++odometry_fallbacks;
      const mrpt::poses::CPose2D offset = matched - predicted;  // the match in the predicted pose's frame
      Gaussian3 fused;
      if (options.refine_iterations > 0) {
        // Point-to-line Gauss-Newton with the odometry prior, from the match (or the prediction if it is poor).
        const double res = grid->getResolution();
        const int reach = std::max(1, static_cast<int>(std::ceil(options.refine_max_distance / res)));
        const double max_d2 = options.refine_max_distance * options.refine_max_distance;
        // The nearest occupied cell's target. With hit means: its returns' mean, and only cells that have
        // returns seen from the side the scan sees (the upsampled copy's cells and the far faces of thin walls
        // are no evidence); a mean lies within half a diagonal of its cell's centre, so cells are tried by
        // distance of their centres until none can be nearer.
        struct Candidate {
          int x, y;
          double ox, oy, d2;  // centre, squared distance to it
        };
        std::vector<Candidate> candidates;
        const double half_diagonal = std::sqrt(0.5) * res;
        const CellKeys key = cellKeys(*grid);
        const NearestOccupied nearest = [&](double wx, double wy, double nx, double ny, double* qx, double* qy) {
          const int cx = grid->x2idx(wx), cy = grid->y2idx(wy);
          candidates.clear();
          for (int y = std::max(0, cy - reach); y <= std::min<int>(grid->getSizeY() - 1, cy + reach); ++y) {
            for (int x = std::max(0, cx - reach); x <= std::min<int>(grid->getSizeX() - 1, cx + reach); ++x) {
              if (grid->getCell(x, y) >= kOccupiedFree) continue;
              const double ox = grid->idx2x(x), oy = grid->idx2y(y);
              candidates.push_back({x, y, ox, oy, (ox - wx) * (ox - wx) + (oy - wy) * (oy - wy)});
            }
          }
          std::sort(candidates.begin(), candidates.end(),
                    [](const Candidate& a, const Candidate& b) { return a.d2 < b.d2; });
          double best = max_d2;
          bool found = false;
          for (const Candidate& c : candidates) {
            double tx = c.ox, ty = c.oy, t2 = c.d2;
            if (means) {
              const double bound = std::sqrt(c.d2) - half_diagonal;
              if (bound > 0.0 && bound * bound >= best) break;
              const auto hit = means->find(key(c.x, c.y));
              if (hit == means->end()) continue;
              if (hit->second.view_x * nx + hit->second.view_y * ny <= 0.0) continue;
              tx = hit->second.x / hit->second.count;
              ty = hit->second.y / hit->second.count;
              t2 = (tx - wx) * (tx - wx) + (ty - wy) * (ty - wy);
            }
            if (t2 < best) {
              best = t2;
              *qx = tx;
              *qy = ty;
              found = true;
            }
          }
          return found;
        };
        const mrpt::poses::CPose2D from = good && !options.refine_from_prediction ? matched : predicted;
        fused = refineWithOdometry(lines, nearest, {predicted.x(), predicted.y(), predicted.phi()},
                                   {from.x(), from.y(), from.phi()}, odometry_covariance, options.scan_point_std,
                                   options.refine_iterations);
      } else {
        fused = fuseWithOdometry({offset.x(), offset.y(), offset.phi()}, good ? information : no_information,
                                 odometry_covariance);
      }
      Eigen::Vector3d draw(fused.mean[0], fused.mean[1], fused.mean[2]);
      if (options.fusion_sample_scale > 0.0) {
        const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> cov(fused.covariance.data());
        const Eigen::LLT<Eigen::Matrix3d> llt(cov);
        if (llt.info() == Eigen::Success) {
          const Eigen::Vector3d z(normal(rng), normal(rng), normal(rng));
          const Eigen::Matrix3d lower = llt.matrixL();
          draw += options.fusion_sample_scale * (lower * z);
        }
      }
      const mrpt::poses::CPose2D pose = predicted + mrpt::poses::CPose2D(draw(0), draw(1), draw(2));
      const mrpt::poses::CPose3D pose3(pose);
      particle.d->robotPath.push_back(pose3.asTPose());
      double log_likelihood = 0.0;
      for (const auto& obs : frame) log_likelihood += particle.d->mapTillNow.computeObservationLikelihood(*obs, pose3);
      particle.log_w += pf.powFactor * log_likelihood;
    }
    set->normalizeWeights();
    if (set->ESS() < pf.BETA) resample();
  }

  // CParticleFilterCapable::performResampling, with the hit sums following their particles.
  void resample() {
    std::vector<double> log_w(set->m_particles.size());
    for (size_t i = 0; i < log_w.size(); ++i) log_w[i] = set->m_particles[i].log_w;
    std::vector<size_t> chosen;
    mrpt::bayes::CParticleFilterCapable::computeResampling(construction.PF_options.resamplingMethod, log_w, chosen);
    set->performSubstitution(chosen);  // new particle i is old particle sorted(chosen)[i]
    for (auto& particle : set->m_particles) particle.log_w = 0.0;
    if (hit_means.empty()) return;
    std::sort(chosen.begin(), chosen.end());
    std::vector<HitMeans> next(chosen.size());
    for (size_t i = 0; i < chosen.size(); ++i) {
      const bool last_use = i + 1 == chosen.size() || chosen[i + 1] != chosen[i];
      next[i] = last_use ? std::move(hit_means[chosen[i]]) : hit_means[chosen[i]];
    }
    hit_means = std::move(next);
  }

  // Adds the returns of `scan` (the beams the filter matched) at each particle's new pose to its hit sums.
  void accumulateHits(const mrpt::obs::CObservation2DRangeScan& scan) {
    if (hit_means.size() != set->m_particles.size()) return;
    // The returns in the sensor frame: range and beam direction.
    const size_t n = scan.getScanSize();
    const double increment = scan.aperture / static_cast<double>(n - 1);
    std::vector<std::array<double, 3>> returns;
    for (size_t i = 0; i < n; ++i) {
      if (!scan.getScanRangeValidity(i)) continue;
      const double r = scan.getScanRange(i);
      if (r > options.max_insertion_range) continue;
      const double a = -0.5 * scan.aperture + i * increment;
      returns.push_back({r, std::cos(a), std::sin(a)});
    }
    for (size_t p = 0; p < set->m_particles.size(); ++p) {
      auto& particle = set->m_particles[p];
      const mrpt::poses::CPose3D sensor = mrpt::poses::CPose3D(particle.d->robotPath.back()) + scan.sensorPose;
      const auto grid = particle.d->mapTillNow.mapByClass<mrpt::maps::COccupancyGridMap2D>();
      const CellKeys key = cellKeys(*grid);
      const double c = std::cos(sensor.yaw()), s = std::sin(sensor.yaw());
      for (const auto& [r, ca, sa] : returns) {
        const double bx = c * ca - s * sa, by = s * ca + c * sa;  // the beam in the map frame
        const double hx = sensor.x() + r * bx, hy = sensor.y() + r * by;
        const int cx = grid->x2idx(hx), cy = grid->y2idx(hy);
        if (cx < 0 || cy < 0 || cx >= static_cast<int>(grid->getSizeX()) || cy >= static_cast<int>(grid->getSizeY())) {
          continue;
        }
        HitSum& sum = hit_means[p][key(cx, cy)];
        sum.x += hx;
        sum.y += hy;
        sum.view_x -= bx;
        sum.view_y -= by;
        ++sum.count;
      }
    }
  }

  // Lets MRPT insert observations into the particles' grids itself, or not.
  void setGridInsertion(bool enabled) {
    for (auto& particle : set->m_particles) {
      auto& maps = particle.d->mapTillNow;
      for (size_t g = 0; g < maps.countMapsByClass<mrpt::maps::COccupancyGridMap2D>(); ++g) {
        maps.mapByClass<mrpt::maps::COccupancyGridMap2D>(g)->genericMapParams.enableObservationInsertion = enabled;
      }
    }
  }

  // Inserts `scan` (the one the filter matched, beams spaced aperture / (N - 1) from -aperture / 2) into every
  // particle's grid at the particle's new pose, with the true beam angles: MRPT's grid insertion casts beam i
  // at -aperture' / 2 + i * aperture' / N, so the copy gets aperture' = N * increment and its sensor turned by
  // half an increment, which puts beam i at -aperture / 2 + i * increment, where the matcher put it.
  void insertIntoGrids(const mrpt::obs::CObservation2DRangeScan& scan) {
    mrpt::obs::CObservation2DRangeScan shifted(scan);
    const size_t n = scan.getScanSize();
    const double increment = scan.aperture / static_cast<double>(n - 1);
    shifted.aperture = static_cast<float>(increment * n);
    const auto& mount = scan.sensorPose;
    shifted.sensorPose = mrpt::poses::CPose3D(mount.x(), mount.y(), mount.z(), mount.yaw() + 0.5 * increment,
                                              mount.pitch(), mount.roll());
    for (auto& particle : set->m_particles) {
      const mrpt::poses::CPose3D pose(particle.d->robotPath.back());
      auto& maps = particle.d->mapTillNow;
      for (size_t g = 0; g < maps.countMapsByClass<mrpt::maps::COccupancyGridMap2D>(); ++g) {
        const auto grid = maps.mapByClass<mrpt::maps::COccupancyGridMap2D>(g);
        grid->genericMapParams.enableObservationInsertion = true;
        grid->insertObservation(shifted, pose);
        grid->genericMapParams.enableObservationInsertion = false;
      }
    }
  }

  Pose2D bestUpdatePose() const {
    mrpt::poses::CPose3DPDFParticles pdf;
    set->getEstimatedPosePDF(pdf);
    const auto mean = pdf.getMeanVal();
    return {mean.x(), mean.y(), mean.yaw()};
  }
};

RbpfSlam::RbpfSlam(const RbpfOptions& options) : impl_(std::make_unique<Impl>()) {
  const std::string problem = options.validate();
  if (!problem.empty()) throw std::invalid_argument("RBPF options: " + problem);
  impl_->options = options;
  mrpt::config::CConfigFileMemory ini(options.toIni());
  impl_->construction.loadFromConfigFile(ini, "SLAM");
  impl_->construction.verbosity_level = mrpt::system::LVL_ERROR;
  auto& m = impl_->motion;
  m.modelSelection = mrpt::obs::CActionRobotMovement2D::mmGaussian;
  m.gaussianModel.a1 = static_cast<float>(options.motion_alphas[0]);
  m.gaussianModel.a2 = static_cast<float>(options.motion_alphas[1]);
  m.gaussianModel.a3 = static_cast<float>(options.motion_alphas[2]);
  m.gaussianModel.a4 = static_cast<float>(options.motion_alphas[3]);
  m.gaussianModel.minStdXY = static_cast<float>(options.motion_min_std_xy);
  m.gaussianModel.minStdPHI = static_cast<float>(options.motion_min_std_yaw_deg * M_PI / 180.0);
  impl_->start();
}

RbpfSlam::~RbpfSlam() = default;

void RbpfSlam::reset() { impl_->start(); }

bool RbpfSlam::addScan(const Pose2D& odometry, const LaserScan& scan, double stamp) {
  if (scan.ranges.size() < 2) throw std::invalid_argument("a scan needs at least two beams");
  if (!(scan.angle_increment > 0.0)) throw std::invalid_argument("scan angle_increment must be > 0");
  Impl& d = *impl_;
  d.last_odometry = odometry;
  d.last_stamp = stamp;
  const Pose2D increment = compose(inverse(d.last_update_odometry), odometry);
  const bool moved = std::hypot(increment.x, increment.y) >= d.options.linear_update ||
                     std::fabs(increment.yaw) >= d.options.angular_update;
  const bool timed_out = d.options.temporal_update > 0.0 && !d.update_log.empty() &&
                         stamp - d.update_log.back().first >= d.options.temporal_update;
  if (d.started && !moved && !timed_out) return false;

  Pose2D motion = increment;
  if (std::hypot(increment.x, increment.y) > d.options.odometry_jump_limit) {
    ++d.odometry_jumps;
    motion = {0.0, 0.0, 0.0};
  }
  mrpt::obs::CActionRobotMovement2D action;
  action.computeFromOdometry(mrpt::poses::CPose2D(motion.x, motion.y, motion.yaw), d.motion);
  action.timestamp = mrpt::Clock::fromDouble(stamp);
  mrpt::obs::CActionCollection actions;
  actions.insert(action);

  const size_t n = scan.ranges.size();
  // MRPT 2.5 is inconsistent about beam angles: points maps (ICP, likelihood field) space N beams by
  // aperture / (N - 1) from -aperture / 2, the occupancy-grid insertion by aperture / N. Uncorrected, the
  // mismatch (0 at the first beam, one increment at the last) rotates and shrinks every inserted scan against
  // the pose it was matched at, and the next scan matches the distorted map: the map and the path drift.
  // With exact_insertion_angles the grid insertion is done here, from a copy of the scan described so that
  // MRPT's aperture / N spacing gives the true beam angles (see insertIntoGrids). Upsampling by
  // beam_upsampling (ranges interpolated along surfaces, never across a depth jump or a no-return) only
  // densifies the scan (it used to be the way to shrink the mismatch).
  auto valid = [&](size_t i) {
    const float r = scan.ranges[i];
    return std::isfinite(r) && r > 0.0f && r < scan.range_max;
  };
  auto make_observation = [&](size_t upsampling) {
  auto obs = std::make_shared<mrpt::obs::CObservation2DRangeScan>();
  const size_t slots = upsampling * (n - 1) + 1;
  obs->aperture = static_cast<float>(scan.angle_increment * (n - 1));
  obs->rightToLeft = true;
  obs->maxRange = static_cast<float>(scan.range_max);
  obs->stdError = static_cast<float>(d.options.laser_std);
  obs->timestamp = mrpt::Clock::fromDouble(stamp);
  // MRPT scans are symmetric about the sensor's x axis: fold the scan's centre angle into the mount.
  const double centre = scan.angle_min + 0.5 * obs->aperture;
  obs->sensorPose = mrpt::poses::CPose3D(scan.sensor_pose.x, scan.sensor_pose.y, scan.sensor_height,
                                         scan.sensor_pose.yaw + centre, 0.0, 0.0);
  obs->resizeScan(slots);
  for (size_t slot = 0; slot < slots; ++slot) {
    const size_t i = slot / upsampling, step = slot % upsampling;
    float range = scan.ranges[i];
    bool ok = valid(i);
    if (step != 0) {
      const float r0 = scan.ranges[i], r1 = scan.ranges[i + 1];
      const float t = static_cast<float>(step) / upsampling;
      const bool same_surface = ok && valid(i + 1) && std::fabs(r1 - r0) <= kMaxInterpolatedJump * std::min(r0, r1);
      if (same_surface) {
        range = r0 + t * (r1 - r0);
      } else {  // nearest real beam
        range = t < 0.5f ? r0 : r1;
        ok = t < 0.5f ? ok : valid(i + 1);
      }
    }
    obs->setScanRange(slot, ok ? range : static_cast<float>(scan.range_max));
    obs->setScanRangeValidity(slot, ok);
  }
  return obs;
  };
  const auto obs = make_observation(static_cast<size_t>(d.options.beam_upsampling));
  // The grids may get a denser copy (insertion_upsampling: free space between far beams) than the matcher.
  const size_t insertion = d.options.insertion_upsampling > 0 ? static_cast<size_t>(d.options.insertion_upsampling)
                                                              : static_cast<size_t>(d.options.beam_upsampling);
  const auto inserted = insertion == static_cast<size_t>(d.options.beam_upsampling) ? obs : make_observation(insertion);
  mrpt::obs::CSensoryFrame frame;
  frame.insert(obs);

  try {
    // What CMetricMapBuilderRBPF::processActionObservation does when it updates (the gating is ours): one
    // particle filter step, then the scan goes into every particle's map at its new pose.
    const bool fusion = d.options.odometry_fusion && d.options.pf_algorithm == 2;
    if (fusion && !d.started) {
      // The first scan starts the map where odometry puts the robot (the map frame is the odometry frame at
      // the start), every particle alike: MRPT's optimal proposal would match it against the empty map and
      // scatter the particles by its minimum covariance, drawn from its global generator.
      const mrpt::poses::CPose2D step(motion.x, motion.y, motion.yaw);
      for (auto& particle : d.set->m_particles) {
        const mrpt::poses::CPose2D last(mrpt::poses::CPose3D(particle.d->robotPath.back()));
        particle.d->robotPath.push_back(mrpt::poses::CPose3D(last + step).asTPose());
      }
    } else if (fusion) {
      d.fusedProposalStep(action, frame, scanLines(scan, d.options.scan_line_max_rms, d.options.scan_normal_span));
    } else {  // MRPT's filter step (its first one leaves the particles where they are)
      mrpt::bayes::CParticleFilter filter;
      filter.m_options = d.construction.PF_options;
      filter.setVerbosityLevel(mrpt::system::LVL_ERROR);
      filter.executeOn(*d.set, &actions, &frame);
    }
    d.setGridInsertion(!d.options.exact_insertion_angles);
    d.set->insertObservation(frame);
    if (d.options.exact_insertion_angles) d.insertIntoGrids(*inserted);
    d.accumulateHits(*obs);
    for (auto& particle : d.set->m_particles) particle.d->mapTillNow.auxParticleFilterCleanUp();
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("MRPT rejected the update: ") + e.what());
  }
  d.started = true;
  d.last_update_odometry = odometry;
  d.update_log.emplace_back(stamp, odometry);
  return true;
}

size_t RbpfSlam::updates() const { return impl_->update_log.size(); }

size_t RbpfSlam::odometryJumps() const { return impl_->odometry_jumps; }

size_t RbpfSlam::fusedProposals() const { return impl_->fused_proposals; }

size_t RbpfSlam::odometryFallbacks() const { return impl_->odometry_fallbacks; }

PoseWithCovariance RbpfSlam::currentPose() const {
  const Impl& d = *impl_;
  mrpt::poses::CPose3DPDFParticles pdf;
  d.set->getEstimatedPosePDF(pdf);
  const auto [cov, mean] = pdf.getCovarianceAndMean();
  PoseWithCovariance out;
  const Pose2D since = compose(inverse(d.last_update_odometry), d.last_odometry);
  out.pose = compose({mean.x(), mean.y(), mean.yaw()}, since);
  const int idx[3] = {0, 1, 3};  // x, y, yaw in MRPT's 6-D (x y z yaw pitch roll)
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.covariance[r * 3 + c] = cov(idx[r], idx[c]);
  }
  return out;
}

Pose2D RbpfSlam::mapToOdom() const {
  return compose(currentPose().pose, inverse(impl_->last_odometry));
}

std::vector<Pose2D> RbpfSlam::particles() const {
  mrpt::poses::CPose3DPDFParticles pdf;
  impl_->set->getEstimatedPosePDF(pdf);
  std::vector<Pose2D> out;
  out.reserve(pdf.m_particles.size());
  for (const auto& p : pdf.m_particles) out.push_back({p.d.x, p.d.y, p.d.yaw});
  return out;
}

double RbpfSlam::effectiveSampleSize() const { return impl_->set->ESS(); }

OccupancyGrid RbpfSlam::map() const {
  OccupancyGrid out;
  const auto* metric = impl_->set->getCurrentMostLikelyMetricMap();
  const auto grid = metric->mapByClass<mrpt::maps::COccupancyGridMap2D>();
  if (!grid) return out;
  out.width = static_cast<int>(grid->getSizeX());
  out.height = static_cast<int>(grid->getSizeY());
  out.resolution = grid->getResolution();
  out.origin_x = grid->getXMin();
  out.origin_y = grid->getYMin();
  out.data.resize(static_cast<size_t>(out.width) * out.height);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      const float free_probability = grid->getCell(x, y);
      std::int8_t v = -1;
      if (std::fabs(free_probability - 0.5f) > 0.01f) {
        v = static_cast<std::int8_t>(std::lround((1.0f - free_probability) * 100.0f));
      }
      out.data[static_cast<size_t>(y) * out.width + x] = v;
    }
  }
  return out;
}

std::vector<RbpfSlam::PathPoint> RbpfSlam::bestPath() const {
  const Impl& d = *impl_;
  size_t best = 0;
  for (size_t i = 1; i < d.set->particlesCount(); ++i) {
    if (d.set->getW(i) > d.set->getW(best)) best = i;
  }
  std::deque<mrpt::math::TPose3D> path;
  d.set->getPath(best, path);
  // The particle path holds the initial pose plus one pose per filter update after the first.
  std::vector<PathPoint> out;
  const size_t offset = path.size() >= d.update_log.size() ? path.size() - d.update_log.size() : 0;
  for (size_t i = 0; i < d.update_log.size() && i + offset < path.size(); ++i) {
    const auto& p = path[i + offset];
    out.push_back({d.update_log[i].first, d.update_log[i].second, {p.x, p.y, p.yaw}});
  }
  return out;
}

Pose2D RbpfSlam::poseAt(const std::vector<PathPoint>& path, double stamp, const Pose2D& odometry_at_stamp) {
  if (path.empty()) throw std::invalid_argument("empty path");
  auto it = std::upper_bound(path.begin(), path.end(), stamp,
                             [](double t, const PathPoint& p) { return t < p.stamp; });
  const PathPoint& anchor = it == path.begin() ? path.front() : *(it - 1);
  return compose(anchor.pose, compose(inverse(anchor.odometry), odometry_at_stamp));
}

Pose2D RbpfSlam::smoothedPoseAt(const std::vector<PathPoint>& path, double stamp, const Pose2D& odometry_at_stamp) {
  if (path.empty()) throw std::invalid_argument("empty path");
  auto after = std::upper_bound(path.begin(), path.end(), stamp,
                                [](double t, const PathPoint& p) { return t < p.stamp; });
  if (after == path.begin() || after == path.end()) return poseAt(path, stamp, odometry_at_stamp);
  const PathPoint& a = *(after - 1);
  const PathPoint& b = *after;
  const Pose2D from_a = compose(a.pose, compose(inverse(a.odometry), odometry_at_stamp));
  const Pose2D from_b = compose(b.pose, compose(inverse(b.odometry), odometry_at_stamp));
  const double s = b.stamp > a.stamp ? (stamp - a.stamp) / (b.stamp - a.stamp) : 0.0;
  const double dyaw = std::atan2(std::sin(from_b.yaw - from_a.yaw), std::cos(from_b.yaw - from_a.yaw));
  return {from_a.x + s * (from_b.x - from_a.x), from_a.y + s * (from_b.y - from_a.y),
          std::atan2(std::sin(from_a.yaw + s * dyaw), std::cos(from_a.yaw + s * dyaw))};
}

std::string saveMapServerFiles(const OccupancyGrid& grid, const std::string& base_path) {
  if (grid.width <= 0 || grid.height <= 0) return "the map is empty";
  cv::Mat image(grid.height, grid.width, CV_8UC1);
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      const std::int8_t v = grid.data[static_cast<size_t>(y) * grid.width + x];
      // Image rows run top-down; grid rows bottom-up.
      image.at<std::uint8_t>(grid.height - 1 - y, x) =
          v < 0 ? 205 : static_cast<std::uint8_t>(std::lround(255.0 * (100 - v) / 100.0));
    }
  }
  const std::string png = base_path + ".png";
  if (!cv::imwrite(png, image)) return "cannot write " + png;
  std::ofstream yaml(base_path + ".yaml");
  if (!yaml) return "cannot write " + base_path + ".yaml";
  const auto slash = png.find_last_of('/');
  yaml << "image: " << (slash == std::string::npos ? png : png.substr(slash + 1)) << "\n"
       << "resolution: " << grid.resolution << "\n"
       << "origin: [" << grid.origin_x << ", " << grid.origin_y << ", 0.0]\n"
       << "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  return yaml.good() ? std::string() : "write error on " + base_path + ".yaml";
}

}  // namespace nifti_slam
