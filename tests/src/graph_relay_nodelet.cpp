#include "nifti_integration_tests/graph_check.h"

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

namespace nifti_integration_tests
{
class GraphRelayNodelet : public nodelet::Nodelet
{
  ros::Subscriber sub_;
  ros::Publisher pub_;

  void onInit() override
  {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pub_ = pnh.advertise<nifti_msgs::TopologicalGraph>("output", 10, true);
    sub_ = pnh.subscribe("input", 10, &GraphRelayNodelet::onGraph, this);
    NODELET_INFO("relaying %s -> %s", sub_.getTopic().c_str(), pub_.getTopic().c_str());
  }

  void onGraph(const nifti_msgs::TopologicalGraph::ConstPtr& graph)
  {
    const std::string problem = findGraphProblem(*graph);
    if (!problem.empty())
    {
      NODELET_WARN_THROTTLE(5.0, "rejected graph revision %u: %s", graph->revision, problem.c_str());
      return;
    }
    pub_.publish(graph);
  }
};
}  // namespace nifti_integration_tests

PLUGINLIB_EXPORT_CLASS(nifti_integration_tests::GraphRelayNodelet, nodelet::Nodelet)
