#!/usr/bin/env python3
"""rostest (evaluation node): during the scripted drive the topological graph is consistent (unique node ids,
edges between existing nodes, label map aligned with /map and naming only graph nodes), it grows (its regions
cover more free area than in its first revision, with at least two regions joined by an edge), and the map_nodes nodelet reports the map's nodes."""
import unittest

import rospy
import rostest
from nav_msgs.msg import OccupancyGrid

from nifti_msgs.msg import MapNodes, RegionLabelMap, TopologicalGraph


class ToposegCheck(unittest.TestCase):
    def test_graph_grows_and_is_consistent(self):
        graphs, labels, nodes = [], {}, []
        rospy.Subscriber("/topological_graph", TopologicalGraph, graphs.append)
        rospy.Subscriber("/region_labels", RegionLabelMap, lambda m: labels.__setitem__(m.revision, m))
        rospy.Subscriber("/map_nodes", MapNodes, nodes.append)
        deadline = rospy.Time.now() + rospy.Duration(100.0)
        while rospy.Time.now() < deadline and not rospy.is_shutdown():
            rospy.sleep(1.0)
            if len(graphs) >= 3 and sum(n.area for n in graphs[-1].nodes) > 2.0 * sum(n.area for n in graphs[0].nodes):
                break
        self.assertGreaterEqual(len(graphs), 2, "the graph was published %d times" % len(graphs))
        first, last = graphs[0], graphs[-1]
        self.assertGreater(last.revision, first.revision)
        self.assertGreater(sum(n.area for n in last.nodes), 1.5 * sum(n.area for n in first.nodes))
        self.assertGreaterEqual(len(last.nodes), 2)
        self.assertGreaterEqual(len(last.edges), 1)
        for graph in graphs:
            ids = [n.id for n in graph.nodes]
            self.assertEqual(len(ids), len(set(ids)))
            self.assertEqual(graph.header.frame_id, "map")
            for e in graph.edges:
                self.assertIn(e.from_id, ids)
                self.assertIn(e.to_id, ids)
                self.assertGreater(e.capacity, 0.0)
                self.assertGreater(e.distance, 0.0)
            for n in graph.nodes:
                self.assertGreater(n.area, 0.0)
                self.assertTrue(0.0 < n.convexity <= 1.0)
        rospy.sleep(1.0)
        self.assertIn(last.revision, labels, "no label map for the last graph revision")
        label_map = labels[last.revision]
        self.assertEqual(len(label_map.labels), label_map.info.width * label_map.info.height)
        self.assertTrue(set(label_map.labels) <= {0} | {n.id for n in last.nodes})
        grid = rospy.wait_for_message("/map", OccupancyGrid, timeout=10)
        self.assertGreater(len(nodes), 0)
        self.assertAlmostEqual(nodes[-1].node_size, 0.5, delta=grid.info.resolution)
        self.assertGreater(len(nodes[-1].free_centres), 0)


if __name__ == "__main__":
    rospy.init_node("toposeg_check")
    rostest.rosrun("nifti_toposeg", "toposeg_check", ToposegCheck)
