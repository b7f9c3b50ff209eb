// Nodelet nifti_vision/LocalizerNodelet: `bearing_detections` (nifti_msgs/BearingDetectionArray) in;
// `localized_objects` (nifti_msgs/LocalizedObjectArray, latched; attributes yaw_known and, when the detections
// named one, color: the colour most of them saw) and `localized_objects/markers`
// (visualization_msgs/MarkerArray, latched: a box per object sized by label, and its id as text) out.
// Detections are buffered; the greedy RANSAC localizer runs on the buffer at ~rate, or as soon as
// ~run_every new detections arrived. Detections of accepted objects are consumed, the others stay (the
// oldest are dropped, with a warning, beyond ~buffer_size). Objects persist in an ObjectMap (stable ids).
// Parameters (defaults):
//   ~frame_id "map"               frame the detections must be in (others are rejected, with a warning)
//   ~d_min 10                     consistent detections per object
//   ~max_iterations 1000          random pairs per object
//   ~angle_threshold 0.05         rad, consistency cone (<= 0 disables)
//   ~distance_threshold 0.0       m, perpendicular consistency distance (<= 0 disables)
//   ~min_range 0.2, ~max_range 30.0   m, distance in front of the camera an object may have
//   ~min_pair_angle 0.1           rad, pairs of nearly parallel rays are skipped
//   ~min_baseline 1.0             m, camera origins of an object's rays must span this (triangulation)
//   ~sample_size 400              pre-scoring sample (see bearing_localizer.h)
//   ~weight_by_range true, ~ground_plane false, ~seed 1
//   ~association_distance 2.0     m, an estimate this near an object of its label updates it (so does one
//                                 inside the footprint, + 0.3 m, of an object of ~box_sizes with a known yaw)
//   ~buffer_size 5000             detections kept at most
//   ~rate 1.0                     Hz, localizer runs (when new detections came; <= 0: only ~run_every)
//   ~run_every 100                run as soon as this many new detections arrived (0: only the timer)
//   ~detector_sides "car_category:back"   detector:side pairs, comma separated (side seen by a detector)
//   ~box_sizes "car:4.2,1.8,1.5;container:6,2.4,2.6"   label:length,width,height, m: the marker boxes, and
//                                 the shift from the face a sided detector saw to the object's centre
//   ~default_box_size 1.0         m, cube for other labels
//   ~fit_to_map true              sided objects: depth and face direction from the laser `map` (refineWithMap)
//   ~map_depth_window 3.0         m, the face is searched this far before and beyond the triangulated range
//   ~map_check true               objects of ~box_sizes are accepted only where the laser `map` allows them
//                                 (checkOnMap): refuted where more than ~map_check_max_free 0.5 of the cells
//                                 within ~map_check_radius 0.6 m of the centre are known free (rays that met
//                                 where the laser sees through), held back while no occupied cell lies within
//                                 ~map_check_outline 2.5 m (not mapped yet); their detections stay in the buffer
//                                 (without a map yet, every object is accepted)
#include <diagnostic_msgs/KeyValue.h>
#include <nifti_msgs/BearingDetectionArray.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nifti_msgs/LocalizedObjectArray.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <array>
#include <cmath>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "nifti_vision/bearing_localizer.h"

namespace nifti_vision {

namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::stringstream in(s);
  std::string part;
  while (std::getline(in, part, sep))
    if (!trim(part).empty()) parts.push_back(trim(part));
  return parts;
}

// "car_category:back, other:front" -> {car_category: back, ...}; throws on a malformed entry.
std::map<std::string, Side> parseDetectorSides(const std::string& spec) {
  std::map<std::string, Side> sides;
  for (const auto& entry : split(spec, ',')) {
    const auto colon = entry.find(':');
    if (colon == std::string::npos) throw std::invalid_argument("'" + entry + "' is not detector:side");
    sides[trim(entry.substr(0, colon))] = parseSide(trim(entry.substr(colon + 1)));
  }
  return sides;
}

// "car:4.2,1.8,1.5;container:6,2.4,2.6" -> sizes; throws on a malformed entry.
std::map<std::string, std::array<double, 3>> parseBoxSizes(const std::string& spec) {
  std::map<std::string, std::array<double, 3>> sizes;
  for (const auto& entry : split(spec, ';')) {
    const auto colon = entry.find(':');
    const auto dims = colon == std::string::npos ? std::vector<std::string>() : split(entry.substr(colon + 1), ',');
    if (dims.size() != 3) throw std::invalid_argument("'" + entry + "' is not label:length,width,height");
    std::array<double, 3> size{};
    for (int k = 0; k < 3; ++k) {
      size[k] = std::stod(dims[k]);
      if (!(size[k] > 0.0) || !std::isfinite(size[k])) throw std::invalid_argument("box sizes must be > 0");
    }
    sizes[trim(entry.substr(0, colon))] = size;
  }
  return sizes;
}

std::string stripSlash(const std::string& frame) { return !frame.empty() && frame[0] == '/' ? frame.substr(1) : frame; }

bool finite(const geometry_msgs::Point& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

}  // namespace

class LocalizerNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    LocalizerOptions opt;
    int seed = static_cast<int>(opt.seed);
    pnh.param("frame_id", frame_id_, std::string("map"));
    frame_id_ = stripSlash(frame_id_);
    pnh.param("d_min", opt.min_detections, opt.min_detections);
    pnh.param("max_iterations", opt.max_iterations, opt.max_iterations);
    pnh.param("angle_threshold", opt.angle_threshold, opt.angle_threshold);
    pnh.param("distance_threshold", opt.distance_threshold, opt.distance_threshold);
    pnh.param("min_range", opt.min_range, opt.min_range);
    pnh.param("max_range", opt.max_range, opt.max_range);
    pnh.param("min_pair_angle", opt.min_pair_angle, opt.min_pair_angle);
    pnh.param("min_baseline", opt.min_baseline, opt.min_baseline);
    pnh.param("sample_size", opt.sample_size, opt.sample_size);
    pnh.param("weight_by_range", opt.weight_by_range, opt.weight_by_range);
    pnh.param("ground_plane", opt.ground_plane, opt.ground_plane);
    pnh.param("seed", seed, seed);
    opt.seed = static_cast<std::uint32_t>(seed);
    double association = 2.0, rate = 1.0, default_box = 1.0;
    std::string sides_spec, boxes_spec;
    pnh.param("association_distance", association, association);
    pnh.param("buffer_size", buffer_size_, 5000);
    pnh.param("rate", rate, rate);
    pnh.param("run_every", run_every_, 100);
    pnh.param("detector_sides", sides_spec, std::string("car_category:back"));
    pnh.param("box_sizes", boxes_spec, std::string("car:4.2,1.8,1.5;container:6,2.4,2.6"));
    pnh.param("default_box_size", default_box, default_box);

    // Bad parameters are fatal for the nodelet: a localizer tuned other than asked would mislead.
    try {
      localizer_ = std::make_unique<BearingLocalizer>(opt);
      map_ = std::make_unique<ObjectMap>(association);
      detector_sides_ = parseDetectorSides(sides_spec);
      box_sizes_ = parseBoxSizes(boxes_spec);
      for (const auto& size : box_sizes_) map_->setFootprint(size.first, size.second[0], size.second[1]);
    } catch (const std::exception& e) {
      NODELET_FATAL("localizer: invalid parameters: %s", e.what());
      throw;
    }
    if (buffer_size_ < opt.min_detections || !(default_box > 0.0)) {
      NODELET_FATAL("localizer: ~buffer_size must be >= ~d_min and ~default_box_size > 0");
      throw std::invalid_argument("invalid localizer parameters");
    }
    default_box_ = default_box;

    objects_pub_ = nh.advertise<nifti_msgs::LocalizedObjectArray>("localized_objects", 1, true);
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("localized_objects/markers", 1, true);
    sub_ = nh.subscribe("bearing_detections", 10, &LocalizerNodelet::onDetections, this);
    pnh.param("fit_to_map", fit_to_map_, true);
    pnh.param("map_depth_window", map_refine_.depth_window, map_refine_.depth_window);
    pnh.param("map_check", map_check_, true);
    pnh.param("map_check_radius", map_check_options_.centre_radius, map_check_options_.centre_radius);
    pnh.param("map_check_max_free", map_check_options_.max_free_fraction, map_check_options_.max_free_fraction);
    pnh.param("map_check_outline", map_check_options_.outline_radius, map_check_options_.outline_radius);
    if (fit_to_map_ || map_check_) map_sub_ = nh.subscribe("map", 1, &LocalizerNodelet::onMap, this);
    publish();  // latched empty list until the first objects
    if (rate > 0.0) timer_ = nh.createTimer(ros::Duration(1.0 / rate), &LocalizerNodelet::onTimer, this);
    NODELET_INFO("localizer: d_min %d, %d iterations, %.3f rad, frame %s, buffer %d, %.2f Hz / every %d",
                 opt.min_detections, opt.max_iterations, opt.angle_threshold, frame_id_.c_str(), buffer_size_,
                 rate, run_every_);
  }

  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
    if (msg->data.size() != static_cast<std::size_t>(msg->info.width) * msg->info.height ||
        !(msg->info.resolution > 0.0)) {
        NODELET_WARN_THROTTLE(10.0, "localizer: malformed map ignored");
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    grid_ = msg;
  }

  void onDetections(const nifti_msgs::BearingDetectionArray::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& det : msg->detections) {
      const std::string frame = stripSlash(det.header.frame_id.empty() ? msg->header.frame_id : det.header.frame_id);
      if (frame != frame_id_) {
        NODELET_WARN_THROTTLE(5.0, "localizer: detection in frame '%s' rejected (expected '%s')", frame.c_str(),
                              frame_id_.c_str());
        continue;
      }
      const auto& d = det.direction;
      const double norm = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
      if (!finite(det.origin) || !std::isfinite(norm) || norm < 1e-9 || !std::isfinite(det.confidence)) {
        NODELET_WARN_THROTTLE(5.0, "localizer: detection with non-finite numbers or a zero direction rejected");
        continue;
      }
      Detection out;
      out.origin = Eigen::Vector3d(det.origin.x, det.origin.y, det.origin.z);
      out.direction = Eigen::Vector3d(d.x, d.y, d.z) / norm;
      out.label = det.label;
      out.confidence = det.confidence;
      out.color = det.color;
      const auto side = detector_sides_.find(det.detector);
      if (side != detector_sides_.end()) out.side = side->second;
      buffer_.push_back(out);
      ++fresh_;
    }
    if (static_cast<int>(buffer_.size()) > buffer_size_) {
      const std::size_t excess = buffer_.size() - static_cast<std::size_t>(buffer_size_);
      NODELET_WARN_THROTTLE(5.0, "localizer: buffer full (%d), dropping the %zu oldest detections", buffer_size_,
                            excess);
      buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(excess));
    }
    if (run_every_ > 0 && fresh_ >= run_every_) run();
  }

  void onTimer(const ros::TimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (fresh_ > 0) run();
  }

  // Localizes on the buffer, merges into the map, publishes; caller holds mutex_.
  void run() {
    fresh_ = 0;
    if (static_cast<int>(buffer_.size()) < localizer_->options().min_detections) return;
    const std::vector<Detection> dets(buffer_.begin(), buffer_.end());
    LocalizeResult result = localizer_->localize(dets);
    if (result.objects.empty()) return;
    OccupancyView view;
    if (grid_) {
      view.data = grid_->data.data();
      view.width = static_cast<int>(grid_->info.width);
      view.height = static_cast<int>(grid_->info.height);
      view.resolution = grid_->info.resolution;
      view.origin_x = grid_->info.origin.position.x;
      view.origin_y = grid_->info.origin.position.y;
    }
    std::vector<LocalizedObject> accepted;
    std::vector<bool> kept(dets.size(), false);  // detections that stay in the buffer
    for (std::size_t k : result.unused) kept[k] = true;
    for (LocalizedObject& obj : result.objects) {  // sided rays meet on the face seen: move to the centre
      const auto size = box_sizes_.find(obj.label);
      if (size != box_sizes_.end()) {
        if (grid_ && fit_to_map_) refineWithMap(view, dets, map_refine_, &obj);  // depth, face direction
        obj.position = faceToCentre(obj, size->second[0], size->second[1]);
        const MapSupport support = map_check_ && grid_ ? checkOnMap(view, obj.position.head<2>(), map_check_options_)
                                                       : MapSupport::kConsistent;
        if (support != MapSupport::kConsistent) {
          NODELET_INFO_THROTTLE(5.0, "localizer: a %s at (%.1f, %.1f) from %zu detections %s", obj.label.c_str(),
                                obj.position.x(), obj.position.y(), obj.support.size(),
                                support == MapSupport::kRefuted ? "refuted: the laser map shows free space there"
                                                                : "held back: the laser has not mapped the place yet");
          for (std::size_t k : obj.support) kept[k] = true;
          continue;
        }
      }
      accepted.push_back(obj);
    }
    if (accepted.empty()) return;
    map_->update(accepted);
    std::deque<Detection> rest;
    for (std::size_t k = 0; k < dets.size(); ++k)
      if (kept[k]) rest.push_back(dets[k]);
    buffer_.swap(rest);
    NODELET_DEBUG("localizer: %zu objects from %zu detections, %zu left", result.objects.size(), dets.size(),
                  buffer_.size());
    publish();
  }

  void publish() {
    const ros::Time now = ros::Time::now();
    nifti_msgs::LocalizedObjectArray array;
    array.header.stamp = now;
    array.header.frame_id = frame_id_;
    visualization_msgs::MarkerArray markers;
    int marker_id = 0;
    for (const auto& obj : map_->objects()) {
      nifti_msgs::LocalizedObject msg;
      msg.header = array.header;
      msg.id = obj.id;
      msg.label = obj.label;
      msg.pose.position.x = obj.position.x();
      msg.pose.position.y = obj.position.y();
      msg.pose.position.z = obj.position.z();
      const double yaw = obj.yaw_known ? obj.yaw : 0.0;
      msg.pose.orientation.z = std::sin(0.5 * yaw);
      msg.pose.orientation.w = std::cos(0.5 * yaw);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) msg.position_covariance[3 * r + c] = obj.covariance(r, c);
      msg.support = static_cast<uint32_t>(obj.support);
      msg.confidence = static_cast<float>(obj.confidence);
      diagnostic_msgs::KeyValue kv;
      kv.key = "yaw_known";
      kv.value = obj.yaw_known ? "true" : "false";
      msg.attributes.push_back(kv);
      const std::string color = obj.color();
      if (!color.empty()) {
        kv.key = "color";
        kv.value = color;
        msg.attributes.push_back(kv);
      }
      array.objects.push_back(msg);

      visualization_msgs::Marker box;
      box.header = array.header;
      box.ns = "localized_objects";
      box.id = marker_id++;
      box.type = visualization_msgs::Marker::CUBE;
      box.action = visualization_msgs::Marker::ADD;
      box.pose = msg.pose;
      const auto size = box_sizes_.find(obj.label);
      box.scale.x = size != box_sizes_.end() ? size->second[0] : default_box_;
      box.scale.y = size != box_sizes_.end() ? size->second[1] : default_box_;
      box.scale.z = size != box_sizes_.end() ? size->second[2] : default_box_;
      box.color.r = obj.label == "car" ? 0.9f : 0.2f;
      box.color.g = obj.label == "container" ? 0.7f : 0.3f;
      box.color.b = obj.yaw_known ? 0.2f : 0.8f;
      box.color.a = 0.6f;
      markers.markers.push_back(box);

      visualization_msgs::Marker text = box;
      text.ns = "localized_objects/ids";
      text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
      text.pose.orientation.z = 0.0;
      text.pose.orientation.w = 1.0;
      text.pose.position.z += 0.5 * box.scale.z + 0.5;
      text.scale.x = text.scale.y = 0.0;
      text.scale.z = 0.6;
      text.color.r = text.color.g = text.color.b = text.color.a = 1.0f;
      text.text = obj.id;
      markers.markers.push_back(text);
    }
    objects_pub_.publish(array);
    markers_pub_.publish(markers);
  }

  std::unique_ptr<BearingLocalizer> localizer_;
  std::unique_ptr<ObjectMap> map_;
  std::map<std::string, Side> detector_sides_;
  std::map<std::string, std::array<double, 3>> box_sizes_;
  double default_box_ = 1.0;
  std::string frame_id_;
  int buffer_size_ = 5000, run_every_ = 100, fresh_ = 0;
  std::deque<Detection> buffer_;
  std::mutex mutex_;
  ros::Publisher objects_pub_, markers_pub_;
  ros::Subscriber sub_, map_sub_;
  nav_msgs::OccupancyGrid::ConstPtr grid_;
  bool fit_to_map_ = true, map_check_ = true;
  MapRefineOptions map_refine_;
  MapCheckOptions map_check_options_;
  ros::Timer timer_;
};

}  // namespace nifti_vision

PLUGINLIB_EXPORT_CLASS(nifti_vision::LocalizerNodelet, nodelet::Nodelet)
