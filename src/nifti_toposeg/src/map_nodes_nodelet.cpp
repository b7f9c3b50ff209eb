// Nodelet nifti_toposeg/MapNodesNodelet: `map` (nav_msgs/OccupancyGrid) in, `map_nodes` (nifti_msgs/MapNodes,
// latched) and `~markers` (free nodes as a cube list) out. Parameters: ~node_size (0.5 m),
// ~free_threshold (25), ~occupied_threshold (65), ~min_free_fraction (0.5).
#include <nav_msgs/OccupancyGrid.h>
#include <nifti_msgs/MapNodes.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <visualization_msgs/Marker.h>

#include <memory>

#include "nifti_toposeg/map_nodes.h"

namespace nifti_toposeg {

class MapNodesNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    NodeGridParams params;
    pnh.param("node_size", params.node_size, params.node_size);
    pnh.param("free_threshold", params.free_threshold, params.free_threshold);
    pnh.param("occupied_threshold", params.occupied_threshold, params.occupied_threshold);
    pnh.param("min_free_fraction", params.min_free_fraction, params.min_free_fraction);
    const std::string problem = params.validate();
    if (!problem.empty()) {
      NODELET_ERROR("map_nodes: invalid parameters (%s); using the defaults", problem.c_str());
      params = NodeGridParams();
    }
    gridder_ = std::make_unique<MapNodeGridder>(params);
    nodes_pub_ = nh.advertise<nifti_msgs::MapNodes>("map_nodes", 1, true);
    markers_pub_ = pnh.advertise<visualization_msgs::Marker>("markers", 1, true);
    map_sub_ = nh.subscribe("map", 1, &MapNodesNodelet::onMap, this);
    NODELET_INFO("map_nodes: %.2f m nodes, free below %d, free node from %.0f%% free cells", params.node_size,
                 params.free_threshold, 100.0 * params.min_free_fraction);
  }

  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& map) {
    const size_t expected = static_cast<size_t>(map->info.width) * map->info.height;
    if (map->data.size() != expected) {
      NODELET_WARN_THROTTLE(5.0, "map_nodes: map rejected: %zu cells for %u x %u", map->data.size(),
                            map->info.width, map->info.height);
      return;
    }
    const auto& q = map->info.origin.orientation;
    if (std::fabs(q.x) + std::fabs(q.y) + std::fabs(q.z) > 1e-6) {
      NODELET_WARN_THROTTLE(5.0, "map_nodes: map rejected: rotated map origins are not supported");
      return;
    }
    GridView view;
    view.width = static_cast<int>(map->info.width);
    view.height = static_cast<int>(map->info.height);
    view.resolution = map->info.resolution;
    view.origin_x = map->info.origin.position.x;
    view.origin_y = map->info.origin.position.y;
    view.data = map->data.data();
    NodeGrid grid;
    const std::string problem = gridder_->update(view, &grid);
    if (!problem.empty()) {
      NODELET_WARN_THROTTLE(5.0, "map_nodes: map rejected: %s", problem.c_str());
      return;
    }

    nifti_msgs::MapNodes msg;
    msg.header = map->header;
    msg.revision = ++revision_;
    msg.node_size = grid.cells_per_node * grid.resolution;
    msg.cells_per_node = grid.cells_per_node;
    msg.first_row = static_cast<int32_t>(grid.first_row);
    msg.first_col = static_cast<int32_t>(grid.first_col);
    msg.rows = grid.rows;
    msg.cols = grid.cols;
    msg.free_fraction = grid.free_fraction;
    msg.free = grid.free;
    msg.updated = grid.updated;
    msg.updated_free_area = grid.updated_free_area;
    msg.free_area = grid.free_area;
    for (size_t k = 0; k < grid.free.size(); ++k) {
      if (!grid.free[k]) continue;
      geometry_msgs::Point p;
      p.x = grid.centre_x[k];
      p.y = grid.centre_y[k];
      msg.free_centres.push_back(p);
    }
    nodes_pub_.publish(msg);

    if (markers_pub_.getNumSubscribers() > 0) {
      visualization_msgs::Marker m;
      m.header = map->header;
      m.ns = "map_nodes";
      m.type = visualization_msgs::Marker::CUBE_LIST;
      m.action = visualization_msgs::Marker::ADD;
      m.pose.orientation.w = 1.0;
      m.scale.x = m.scale.y = 0.8 * msg.node_size;
      m.scale.z = 0.02;
      m.color.r = 0.2f;
      m.color.g = 0.6f;
      m.color.b = 1.0f;
      m.color.a = 0.5f;
      m.points = msg.free_centres;
      markers_pub_.publish(m);
    }
  }

  std::unique_ptr<MapNodeGridder> gridder_;
  ros::Publisher nodes_pub_, markers_pub_;
  ros::Subscriber map_sub_;
  uint32_t revision_ = 0;
};

}  // namespace nifti_toposeg

PLUGINLIB_EXPORT_CLASS(nifti_toposeg::MapNodesNodelet, nodelet::Nodelet)
