#pragma once

#include <nifti_msgs/TopologicalGraph.h>

#include <string>

namespace nifti_integration_tests
{
// Empty when the graph is consistent (unique node ids, every edge names two existing nodes,
// non-negative distances and capacities); otherwise the first problem found.
std::string findGraphProblem(const nifti_msgs::TopologicalGraph& graph);
}  // namespace nifti_integration_tests
