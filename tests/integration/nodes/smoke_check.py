#!/usr/bin/env python3
"""rostest node: the relayed graph arrives intact, through the C++ nodelet."""
import unittest

import rospy
import rostest
from nifti_msgs.msg import GraphNode, TopologicalGraph


class SmokeGraphRelay(unittest.TestCase):
    def test_graph_arrives_through_nodelet(self):
        topic = rospy.get_param('~topic')
        graph = rospy.wait_for_message(topic, TopologicalGraph, timeout=30.0)
        self.assertEqual(graph.header.frame_id, 'map')
        self.assertGreaterEqual(graph.revision, 1)
        self.assertEqual([n.id for n in graph.nodes], [1, 2, 3])
        self.assertEqual(graph.nodes[2].kind, GraphNode.KIND_APPROACH)
        self.assertEqual(graph.nodes[2].side, 'back')
        self.assertAlmostEqual(graph.edges[0].capacity, 1.5)

    def test_revisions_keep_coming(self):
        topic = rospy.get_param('~topic')
        first = rospy.wait_for_message(topic, TopologicalGraph, timeout=30.0).revision
        later = rospy.wait_for_message(topic, TopologicalGraph, timeout=30.0).revision
        deadline = rospy.Time.now() + rospy.Duration(10.0)
        while later <= first and rospy.Time.now() < deadline:
            later = rospy.wait_for_message(topic, TopologicalGraph, timeout=30.0).revision
        self.assertGreater(later, first)


if __name__ == '__main__':
    rospy.init_node('smoke_check')
    rostest.rosrun('nifti_integration_tests', 'smoke_check', SmokeGraphRelay)
