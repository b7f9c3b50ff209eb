#!/usr/bin/env python3
"""rostest (evaluation node) for frontier exploration in the simulator with SLAM (tunnel_accident): an Explore
goal with a time budget drives the robot to frontiers, the known free area grows, progress feedback and
frontier markers are published, nothing is hit, and the result comes back with a reason."""
import unittest

import actionlib
import numpy as np
import rospy
import rostest
from nav_msgs.msg import OccupancyGrid
from visualization_msgs.msg import MarkerArray

from nifti_msgs.msg import Collision, ExploreAction, ExploreGoal, ExploreResult

BUDGET = 90.0  # s of simulated time


def free_area(grid):
    data = np.asarray(grid.data)
    return float(np.count_nonzero((data >= 0) & (data < 50))) * grid.info.resolution ** 2


class ExploreCheck(unittest.TestCase):
    def test_explore_with_budget(self):
        initial = free_area(rospy.wait_for_message("/map", OccupancyGrid, timeout=60))
        explore = actionlib.SimpleActionClient("/nav/explore", ExploreAction)
        self.assertTrue(explore.wait_for_server(rospy.Duration(30)))
        collisions, feedback, markers = [], [], []
        rospy.Subscriber("/collision", Collision, collisions.append)
        rospy.Subscriber("/nav/frontiers", MarkerArray, markers.append)

        started = rospy.Time.now()
        explore.send_goal(ExploreGoal(time_budget=BUDGET), feedback_cb=feedback.append)
        self.assertTrue(explore.wait_for_result(rospy.Duration(BUDGET + 120)), "no result within the budget + 120 s")
        elapsed = (rospy.Time.now() - started).to_sec()
        result = explore.get_result()
        self.assertIn(result.outcome, (ExploreResult.BUDGET_REACHED, ExploreResult.COMPLETE), result.reason)
        if result.outcome == ExploreResult.BUDGET_REACHED:
            # The budget is checked between frontiers; one leg may run past it by the frontier timeout.
            self.assertLess(elapsed, BUDGET + 95.0)
        final = free_area(rospy.wait_for_message("/map", OccupancyGrid, timeout=30))
        rospy.loginfo("explore_check: %.0f -> %.0f m^2 known free, %.1f m driven, %s", initial, final,
                      result.path_length, result.reason)
        self.assertGreater(final, initial + 100.0, "exploration added too little known free area")
        self.assertGreater(result.path_length, 5.0)
        self.assertGreater(result.explored_area, initial)
        self.assertTrue(feedback, "no progress feedback")
        self.assertTrue(all(b.path_length >= a.path_length for a, b in zip(feedback, feedback[1:])))
        self.assertTrue(any(len(m.markers) > 1 for m in markers), "no frontier markers published")
        self.assertEqual(collisions, [], "the robot hit something")


if __name__ == "__main__":
    rospy.init_node("explore_check")
    rostest.rosrun("nifti_nav", "explore_check", ExploreCheck)
