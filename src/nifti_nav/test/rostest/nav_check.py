#!/usr/bin/env python3
"""rostest (evaluation node) for the nav node in the simulator with SLAM (tunnel_accident; the map frame is
the robot's start pose, 3 m from the tunnel's south wall on its right)."""
import math
import time
import unittest

import actionlib
from actionlib_msgs.msg import GoalStatus
import rospy
import rostest
from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import OccupancyGrid, Odometry

from nifti_msgs.msg import GotoPoseAction, GotoPoseGoal, GotoPoseResult, MoveAction, MoveGoal, MoveResult


def target(x, y):
    goal = GotoPoseGoal(timeout=60.0)
    goal.target = PoseStamped()
    goal.target.header.frame_id = "map"
    goal.target.pose.position.x, goal.target.pose.position.y = x, y
    goal.target.pose.orientation.w = 1.0
    return goal


class NavCheck(unittest.TestCase):
    def test_goto_pose_move_and_preemption(self):
        rospy.wait_for_message("/map", OccupancyGrid, timeout=60)
        goto = actionlib.SimpleActionClient("/nav/goto_pose", GotoPoseAction)
        move = actionlib.SimpleActionClient("/nav/move", MoveAction)
        self.assertTrue(goto.wait_for_server(rospy.Duration(30)))
        self.assertTrue(move.wait_for_server(rospy.Duration(30)))
        commands, speeds = [], []
        rospy.Subscriber("/cmd_vel", Twist, lambda m: commands.append((rospy.Time.now(), m.linear.x, m.angular.z)))
        rospy.Subscriber("/odom", Odometry, lambda m: speeds.append((rospy.Time.now(), abs(m.twist.twist.linear.x))))

        # Sideways 5 m to the right runs into the south wall: refused before moving.
        move.send_goal_and_wait(MoveGoal(motion=MoveGoal.RIGHT, amount=5.0), rospy.Duration(30))
        self.assertEqual(move.get_result().outcome, MoveResult.REFUSED, move.get_result().reason)
        move.send_goal_and_wait(MoveGoal(motion=MoveGoal.FORWARD, amount=0.5), rospy.Duration(30))
        self.assertEqual(move.get_result().outcome, MoveResult.DONE, move.get_result().reason)

        # A point inside the south wall (3 m to the right of the start) is unreachable.
        goto.send_goal_and_wait(target(2.0, -3.0), rospy.Duration(30))
        self.assertEqual(goto.get_result().outcome, GotoPoseResult.UNREACHABLE, goto.get_result().reason)

        # A free point 4 m ahead, 1 m to the left, is reached.
        goto.send_goal_and_wait(target(4.5, 1.0), rospy.Duration(90))
        result = goto.get_result()
        self.assertEqual(result.outcome, GotoPoseResult.REACHED, result.reason)
        final = result.final_pose.pose.position
        self.assertLess(math.hypot(final.x - 4.5, final.y - 1.0), 0.4)

        # Preemption: the robot is commanded to a halt within one control cycle (0.1 s) and stops.
        goto.send_goal(target(10.0, 3.5))
        # Cancel once the robot drives under this goal (events, not a guess of how long planning takes under
        # load): the goal is active, and odometry received since then shows speed (not what is left of the
        # previous goal's motion).
        # The bound is wall time: in synchronous mode the clock races while nav is idle, before it takes the goal.
        deadline = time.monotonic() + 30.0
        while time.monotonic() < deadline and goto.get_state() == GoalStatus.PENDING:
            time.sleep(0.01)
        active_from = len(speeds)
        while time.monotonic() < deadline and not any(s > 0.1 for _, s in speeds[active_from:]):
            time.sleep(0.02)
        self.assertEqual(goto.get_state(), GoalStatus.ACTIVE, "the goal ended before the cancel")
        self.assertTrue(any(s > 0.1 for _, s in speeds[active_from:]), "the robot was not driving before the cancel")
        # Commands are told apart by arrival order: with the halt sent at once, the stop arrives within the
        # same /clock tick as the cancel, so a time stamp alone cannot order the two.
        cancelled, sent_before = rospy.Time.now(), len(commands)
        goto.cancel_goal()
        self.assertTrue(goto.wait_for_result(rospy.Duration(5)))
        self.assertEqual(goto.get_result().outcome, GotoPoseResult.PREEMPTED)
        # Under load this process may see the commands late: wait for them by wall clock.
        first_zero, waited = None, time.monotonic()
        while first_zero is None and time.monotonic() - waited < 10.0:
            time.sleep(0.05)
            first_zero = next((i for i in range(sent_before, len(commands))
                               if commands[i][1] == 0.0 and commands[i][2] == 0.0), None)
        self.assertIsNotNone(first_zero, "no stop command after the cancel")
        self.assertLess((commands[first_zero][0] - cancelled).to_sec(), 0.25)
        rospy.sleep(1.5)
        later = [c for c in commands[first_zero + 1:] if c[1] != 0.0 or c[2] != 0.0]
        self.assertFalse(later, "motion commands after the stop")
        self.assertLess(speeds[-1][1], 0.02, "still moving 1.5 s after the cancel")


if __name__ == "__main__":
    rospy.init_node("nav_check")
    rostest.rosrun("nifti_nav", "nav_check", NavCheck)
