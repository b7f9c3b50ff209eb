// ROS adapter of nifti_slam::RbpfSlam: /scan + tf odom->base_link in; /map, /map_metadata, tf map->odom,
// ~pose, ~particles, ~effective_sample_size out; ~save_map and ~reset services. Parameters: see README.
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <nav_msgs/MapMetaData.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nifti_msgs/SaveMap.h>
#include <nifti_msgs/SyncAck.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Float64.h>
#include <std_srvs/Trigger.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2/utils.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <cmath>
#include <memory>
#include <mutex>

#include "nifti_slam/rbpf_slam.h"

namespace {

using nifti_slam::Pose2D;

geometry_msgs::Quaternion yawQuaternion(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(yaw / 2);
  q.w = std::cos(yaw / 2);
  return q;
}

Pose2D toPose2D(const geometry_msgs::Transform& t) {
  return {t.translation.x, t.translation.y, tf2::getYaw(t.rotation)};
}

class SlamNode {
 public:
  SlamNode() : private_nh_("~"), tf_listener_(tf_buffer_) {
    for (const auto& [name, value] : nifti_slam::optionValues(options_)) {
      double v = value;
      private_nh_.param(name, v, value);
      const std::string error = nifti_slam::setOption(options_, name, v);
      if (!error.empty()) throw std::invalid_argument("parameter ~" + name + ": " + error);
    }
    slam_ = std::make_unique<nifti_slam::RbpfSlam>(options_);
    private_nh_.param<std::string>("map_frame", map_frame_, "map");
    private_nh_.param<std::string>("odom_frame", odom_frame_, "odom");
    private_nh_.param<std::string>("base_frame", base_frame_, "base_link");
    private_nh_.param("map_update_interval", map_update_interval_, 2.0);
    private_nh_.param("transform_publish_period", transform_period_, 0.05);
    private_nh_.param("transform_tolerance", transform_tolerance_, 0.1);
    private_nh_.param("tf_timeout", tf_timeout_, 0.2);
    private_nh_.param("lag_warning", lag_warning_, 0.2);
    private_nh_.param("sync_tf_wait", sync_tf_wait_, 3.0);
    // Synchronous simulation (nifti_sim rate 0): ack every scan once it is processed (or skipped).
    bool sync = false;
    ros::param::param<bool>("/sim_sync/enabled", sync, false);
    private_nh_.param("sync", sync, sync);
    if (sync) {
      tf_timeout_ = 0.0;  // simulated time stands while a scan is processed: wait on the wall clock instead
      sync_pub_ = nh_.advertise<nifti_msgs::SyncAck>("/sim_sync/ack", 200, true);
      ackScan(ros::Time(0));
    }

    map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
    metadata_pub_ = nh_.advertise<nav_msgs::MapMetaData>("map_metadata", 1, true);
    pose_pub_ = private_nh_.advertise<geometry_msgs::PoseWithCovarianceStamped>("pose", 5);
    particles_pub_ = private_nh_.advertise<geometry_msgs::PoseArray>("particles", 2);
    ess_pub_ = private_nh_.advertise<std_msgs::Float64>("effective_sample_size", 5);
    save_srv_ = private_nh_.advertiseService("save_map", &SlamNode::onSaveMap, this);
    reset_srv_ = private_nh_.advertiseService("reset", &SlamNode::onReset, this);
    scan_sub_ = nh_.subscribe("scan", 5, &SlamNode::onScan, this);

    // map -> odom goes out from its own thread so that long filter updates never starve tf. In synchronous
    // mode it goes out with each scan's ack instead, stamped from the scan: the same transforms in every run.
    ros::NodeHandle tf_nh;
    tf_nh.setCallbackQueue(&tf_queue_);
    if (!sync_pub_) {
      tf_timer_ = tf_nh.createTimer(ros::Duration(transform_period_), &SlamNode::publishTransform, this);
    }
    tf_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &tf_queue_);
    tf_spinner_->start();
    ROS_INFO("nifti_slam: %d particles, proposal %d, %.3f m cells, update every %.2f m / %.2f rad",
             options_.particles, options_.pf_algorithm, options_.resolution, options_.linear_update,
             options_.angular_update);
  }

 private:
  // Free-running simulation: a scan done later than ~lag_warning after its stamp means the filter lags
  // behind the clock (it then skips scans). Synchronous mode acks it instead.
  void ackScan(const ros::Time& stamp) {
    if (!sync_pub_) {
      const double lag = (ros::Time::now() - stamp).toSec();
      if (lag_warning_ > 0.0 && lag > lag_warning_) {
        ROS_WARN_THROTTLE(10.0, "nifti_slam: a scan done %.2f s after its stamp (more than ~lag_warning %.2f s): "
                          "SLAM lags behind the clock (a loaded CPU? rate:=0 steps the simulator only as the "
                          "stack keeps up)", lag, lag_warning_);
      }
      return;
    }
    // Every scan's tf before its ack, announced: its consumers (nav) take it in before the simulator steps on.
    const ros::Time tf_stamp = stamp + ros::Duration(transform_tolerance_);
    if (sendMapToOdom(tf_stamp)) announce("map_to_odom", tf_stamp);
    nifti_msgs::SyncAck ack;
    ack.participant = ros::this_node::getName();
    ack.stamp = stamp;
    ack.period = 0.0;
    sync_pub_.publish(ack);
  }

  // Synchronous mode: the odometry of a scan was published before it, but on another connection, and may
  // arrive a moment later. The simulated clock stands until this scan is acked, so wait in wall time (up to
  // ~sync_tf_wait); skipping the scan would make a run depend on which message came first.
  void awaitOdometry(const ros::Time& stamp, const std::string& laser_frame) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(sync_tf_wait_);
    while (!(tf_buffer_.canTransform(odom_frame_, base_frame_, stamp) &&
             tf_buffer_.canTransform(base_frame_, laser_frame, stamp)) &&
           ros::WallTime::now() < deadline && ros::ok()) {
      ros::WallDuration(0.0005).sleep();
    }
  }

  // Acks the scan on every way out of onScan, processed or skipped.
  struct ScanAck {
    SlamNode* node;
    ros::Time stamp;
    ~ScanAck() { node->ackScan(stamp); }
  };

  void onScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
    const ScanAck ack{this, msg->header.stamp};
    const std::string problem = checkScan(*msg);
    if (!problem.empty()) {
      ROS_WARN_THROTTLE(5.0, "nifti_slam: rejecting scan: %s", problem.c_str());
      return;
    }
    geometry_msgs::TransformStamped odom, mount;
    if (sync_pub_) awaitOdometry(msg->header.stamp, msg->header.frame_id);
    try {
      odom = tf_buffer_.lookupTransform(odom_frame_, base_frame_, msg->header.stamp, ros::Duration(tf_timeout_));
      mount = tf_buffer_.lookupTransform(base_frame_, msg->header.frame_id, msg->header.stamp, ros::Duration(tf_timeout_));
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(5.0, "nifti_slam: no odometry for a scan, skipped: %s", e.what());
      return;
    }
    nifti_slam::LaserScan scan;
    scan.angle_min = msg->angle_min;
    scan.angle_increment = msg->angle_increment;
    scan.range_max = msg->range_max;
    scan.ranges = msg->ranges;
    scan.sensor_pose = toPose2D(mount.transform);
    scan.sensor_height = mount.transform.translation.z;
    const double stamp = msg->header.stamp.toSec();

    bool updated = false;
    Pose2D map_to_odom;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      try {
        updated = slam_->addScan(toPose2D(odom.transform), scan, stamp);
      } catch (const std::exception& e) {
        ROS_ERROR_THROTTLE(5.0, "nifti_slam: filter update failed, scan skipped: %s", e.what());
        return;
      }
      if (slam_->odometryJumps() > odometry_jumps_) {
        odometry_jumps_ = slam_->odometryJumps();
        ROS_WARN("nifti_slam: odometry jumped more than %.1f m between updates (%zu so far); taken as no motion",
                 options_.odometry_jump_limit, odometry_jumps_);
      }
      map_to_odom = slam_->mapToOdom();
    }
    {
      std::lock_guard<std::mutex> lock(transform_mutex_);
      map_to_odom_ = map_to_odom;
      have_transform_ = true;
    }
    if (!updated) return;
    publishPose(msg->header.stamp);
    if (last_map_publish_.isZero() || (msg->header.stamp - last_map_publish_).toSec() >= map_update_interval_) {
      publishMap(msg->header.stamp);
    }
  }

  // Empty when the scan can be used; a changed frame or beam count is refused, time going backwards resets.
  std::string checkScan(const sensor_msgs::LaserScan& msg) {
    if (msg.ranges.size() < 2 || !(msg.angle_increment > 0.0) || !std::isfinite(msg.angle_min) ||
        !(msg.range_max > 0.0)) {
      return "malformed (needs >= 2 beams, angle_increment > 0, finite angle_min, range_max > 0)";
    }
    if (laser_frame_.empty()) {
      laser_frame_ = msg.header.frame_id;
      beam_count_ = msg.ranges.size();
    }
    if (msg.header.frame_id != laser_frame_) {
      return "frame '" + msg.header.frame_id + "' differs from the first scan's '" + laser_frame_ + "'";
    }
    if (msg.ranges.size() != beam_count_) {
      return "beam count changed from " + std::to_string(beam_count_) + " to " + std::to_string(msg.ranges.size());
    }
    if (!last_scan_stamp_.isZero() && msg.header.stamp == last_scan_stamp_) {
      // The simulator sends a scan again when its ack is late (a loaded machine): the filter took it already.
      return "the scan stamped " + std::to_string(msg.header.stamp.toSec()) + " again";
    }
    if (!last_scan_stamp_.isZero() && msg.header.stamp < last_scan_stamp_) {
      ROS_WARN("nifti_slam: time went backwards (%.3f -> %.3f s), resetting the filter",
               last_scan_stamp_.toSec(), msg.header.stamp.toSec());
      resetFilter();
      tf_buffer_.clear();
    }
    last_scan_stamp_ = msg.header.stamp;
    return {};
  }

  void resetFilter() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      slam_->reset();
      odometry_jumps_ = 0;
    }
    std::lock_guard<std::mutex> lock(transform_mutex_);
    have_transform_ = false;
    last_tf_stamp_ = ros::Time();
    last_map_publish_ = ros::Time();
  }

  void publishTransform(const ros::TimerEvent&) {
    sendMapToOdom(ros::Time::now() + ros::Duration(transform_tolerance_));
  }

  // Whether a transform went out: none before the filter's first estimate, and none stamped at or before the
  // last one (a timer on simulated time may fire twice at one clock value: tf2 warns TF_REPEATED_DATA).
  bool sendMapToOdom(const ros::Time& stamp) {
    geometry_msgs::TransformStamped t;
    {
      std::lock_guard<std::mutex> lock(transform_mutex_);
      if (!have_transform_ || stamp <= last_tf_stamp_) return false;
      last_tf_stamp_ = stamp;
      t.transform.translation.x = map_to_odom_.x;
      t.transform.translation.y = map_to_odom_.y;
      t.transform.rotation = yawQuaternion(map_to_odom_.yaw);
    }
    t.header.stamp = stamp;
    t.header.frame_id = map_frame_;
    t.child_frame_id = odom_frame_;
    tf_broadcaster_.sendTransform(t);
    return true;
  }

  // Synchronous mode: an item of `product` stamped `stamp` was published; the simulator waits for its consumers.
  void announce(const std::string& product, const ros::Time& stamp) {
    nifti_msgs::SyncAck announcement;
    announcement.participant = ros::this_node::getName();
    announcement.stamp = stamp;
    announcement.product = product;
    announcement.published = true;
    sync_pub_.publish(announcement);
  }

  void publishPose(const ros::Time& stamp) {
    geometry_msgs::PoseWithCovarianceStamped pose;
    geometry_msgs::PoseArray cloud;
    std_msgs::Float64 ess;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const auto estimate = slam_->currentPose();
      pose.pose.pose.position.x = estimate.pose.x;
      pose.pose.pose.position.y = estimate.pose.y;
      pose.pose.pose.orientation = yawQuaternion(estimate.pose.yaw);
      const int index[3] = {0, 1, 5};  // x, y, yaw in the 6x6 ROS covariance
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) pose.pose.covariance[index[r] * 6 + index[c]] = estimate.covariance[r * 3 + c];
      }
      for (const auto& p : slam_->particles()) {
        geometry_msgs::Pose g;
        g.position.x = p.x;
        g.position.y = p.y;
        g.orientation = yawQuaternion(p.yaw);
        cloud.poses.push_back(g);
      }
      ess.data = slam_->effectiveSampleSize();
    }
    pose.header.stamp = cloud.header.stamp = stamp;
    pose.header.frame_id = cloud.header.frame_id = map_frame_;
    pose_pub_.publish(pose);
    particles_pub_.publish(cloud);
    ess_pub_.publish(ess);
  }

  void publishMap(const ros::Time& stamp) {
    nifti_slam::OccupancyGrid grid;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      grid = slam_->map();
    }
    nav_msgs::OccupancyGrid msg;
    msg.header.stamp = stamp;
    msg.header.frame_id = map_frame_;
    msg.info.map_load_time = stamp;
    msg.info.resolution = grid.resolution;
    msg.info.width = grid.width;
    msg.info.height = grid.height;
    msg.info.origin.position.x = grid.origin_x;
    msg.info.origin.position.y = grid.origin_y;
    msg.info.origin.orientation.w = 1.0;
    msg.data = std::move(grid.data);
    map_pub_.publish(msg);
    metadata_pub_.publish(msg.info);
    last_map_publish_ = stamp;
    if (sync_pub_) announce("map", stamp);  // before this scan's ack: the simulator waits for the map's consumers
  }

  bool onSaveMap(nifti_msgs::SaveMap::Request& req, nifti_msgs::SaveMap::Response& res) {
    nifti_slam::OccupancyGrid grid;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      grid = slam_->map();
    }
    const std::string base = req.base_path.empty() ? std::string("map") : req.base_path;
    const std::string error = nifti_slam::saveMapServerFiles(grid, base);
    res.success = error.empty();
    res.message = error.empty() ? "wrote " + base + ".png and " + base + ".yaml" : error;
    ROS_INFO("nifti_slam: save_map: %s", res.message.c_str());
    return true;
  }

  bool onReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    resetFilter();
    res.success = true;
    res.message = "filter reset; the next scan starts a new map";
    ROS_INFO("nifti_slam: %s", res.message.c_str());
    return true;
  }

  ros::NodeHandle nh_, private_nh_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  ros::Publisher sync_pub_;
  ros::CallbackQueue tf_queue_;
  std::unique_ptr<ros::AsyncSpinner> tf_spinner_;
  ros::Timer tf_timer_;
  ros::Publisher map_pub_, metadata_pub_, pose_pub_, particles_pub_, ess_pub_;
  ros::ServiceServer save_srv_, reset_srv_;
  ros::Subscriber scan_sub_;

  nifti_slam::RbpfOptions options_;
  std::unique_ptr<nifti_slam::RbpfSlam> slam_;
  std::mutex mutex_;
  std::string map_frame_, odom_frame_, base_frame_, laser_frame_;
  size_t beam_count_ = 0;
  size_t odometry_jumps_ = 0;
  double map_update_interval_, transform_period_, transform_tolerance_, tf_timeout_, lag_warning_, sync_tf_wait_;
  ros::Time last_scan_stamp_, last_map_publish_;
  ros::Time last_tf_stamp_;  // guarded by transform_mutex_
  std::mutex transform_mutex_;  // guards map_to_odom_ and have_transform_ for the tf thread
  Pose2D map_to_odom_;
  bool have_transform_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "nifti_slam");
  try {
    SlamNode node;
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("nifti_slam: %s", e.what());
    return 1;
  }
  return 0;
}
