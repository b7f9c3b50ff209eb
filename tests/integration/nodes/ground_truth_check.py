#!/usr/bin/env python3
"""rostest node: after the launched system settles (simulated seconds), asserts that ground-truth topics
exist and that no non-evaluation node subscribes to them."""
import unittest

import rosgraph
import rospy
import rostest
from rosgraph_msgs.msg import Clock

from nifti_integration_tests.ground_truth import GROUND_TRUTH_PREFIX, ground_truth_violations


class GroundTruthIsolation(unittest.TestCase):
    def test_no_robot_node_reads_ground_truth(self):
        rospy.wait_for_message("/clock", Clock, timeout=60)
        rospy.sleep(float(rospy.get_param("~settle", 10.0)))
        master = rosgraph.Master(rospy.get_name())
        publishers, subscribers, _ = master.getSystemState()
        truth_topics = [t for t, _ in publishers if t.startswith(GROUND_TRUTH_PREFIX)]
        self.assertIn("/ground_truth/odom", truth_topics)
        self.assertIn("/ground_truth/objects", truth_topics)
        self.assertEqual(ground_truth_violations(subscribers), [])
        # the mission's evaluator reads ground truth, from the namespace allowed to
        self.assertIn("/evaluation/mission_evaluator", dict(subscribers).get("/ground_truth/odom", []))


if __name__ == "__main__":
    rospy.init_node("ground_truth_check")
    rostest.rosrun("nifti_integration_tests", "ground_truth_check", GroundTruthIsolation)
