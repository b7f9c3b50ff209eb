#include "nifti_integration_tests/graph_check.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
nifti_msgs::TopologicalGraph twoNodes()
{
  nifti_msgs::TopologicalGraph graph;
  graph.nodes.resize(2);
  graph.nodes[0].id = 1;
  graph.nodes[1].id = 2;
  graph.edges.resize(1);
  graph.edges[0].from_id = 1;
  graph.edges[0].to_id = 2;
  graph.edges[0].distance = 3.0;
  graph.edges[0].capacity = 1.2;
  return graph;
}
}  // namespace

TEST(GraphCheck, ConsistentGraphHasNoProblem)
{
  EXPECT_EQ("", nifti_integration_tests::findGraphProblem(twoNodes()));
}

TEST(GraphCheck, MissingNodeIsNamed)
{
  auto graph = twoNodes();
  graph.edges[0].to_id = 7;
  EXPECT_EQ("edge 1-7 names a missing node", nifti_integration_tests::findGraphProblem(graph));
}

TEST(GraphCheck, DuplicateIdIsNamed)
{
  auto graph = twoNodes();
  graph.nodes[1].id = 1;
  EXPECT_EQ("duplicate node id 1", nifti_integration_tests::findGraphProblem(graph));
}

TEST(GraphCheck, NanCapacityIsRejected)
{
  auto graph = twoNodes();
  graph.edges[0].capacity = std::nan("");
  EXPECT_NE("", nifti_integration_tests::findGraphProblem(graph));
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
