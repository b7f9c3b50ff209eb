#include "nifti_integration_tests/graph_check.h"

#include <set>
#include <sstream>

namespace nifti_integration_tests
{
std::string findGraphProblem(const nifti_msgs::TopologicalGraph& graph)
{
  std::set<int32_t> ids;
  for (const auto& node : graph.nodes)
  {
    if (!ids.insert(node.id).second)
    {
      std::ostringstream out;
      out << "duplicate node id " << node.id;
      return out.str();
    }
  }
  for (const auto& edge : graph.edges)
  {
    std::ostringstream out;
    if (!ids.count(edge.from_id) || !ids.count(edge.to_id))
      out << "edge " << edge.from_id << "-" << edge.to_id << " names a missing node";
    else if (!(edge.distance >= 0.0) || !(edge.capacity >= 0.0))
      out << "edge " << edge.from_id << "-" << edge.to_id << " has a negative or NaN distance/capacity";
    if (!out.str().empty())
      return out.str();
  }
  return "";
}
}  // namespace nifti_integration_tests
