#!/usr/bin/env python3
"""rostest (evaluation node), the whole stack in tunnel_accident: the robot drives a few metres through the
planner (go_here), vision localizes the crashed car ahead (car_1, whose rear faces the start), approach nodes
appear in the planner's graph, and "approach the car from behind" ends at its back approach node."""
import math
import unittest

import rospy
import rostest

from nifti_msgs.msg import GraphNode, KnowledgeSnapshot, LocalizedObjectArray, Plan, TaskRequest
from nifti_msgs.srv import PostTask

CAR_1 = (11.0, -0.5)  # car_1 in the map frame (the start pose), facing +x: its back is towards the start


class ApproachCheck(unittest.TestCase):
    def test_approach_the_car_from_behind(self):
        plans, latest = {}, {}
        rospy.Subscriber("/planner/plan", Plan, lambda m: plans.__setitem__(m.plan_id, m))
        rospy.Subscriber("/planner/knowledge", KnowledgeSnapshot, lambda m: latest.update(snapshot=m))
        rospy.Subscriber("/localized_objects", LocalizedObjectArray, lambda m: latest.update(objects=m.objects))
        rospy.wait_for_service("/planner/post_task", 60)
        post = rospy.ServiceProxy("/planner/post_task", PostTask)

        def wait(predicate, timeout, what):
            deadline = rospy.Time.now() + rospy.Duration(timeout)
            while rospy.Time.now() < deadline and not rospy.is_shutdown():
                value = predicate()
                if value:
                    return value
                rospy.sleep(0.5)
            self.fail("%s within %.0f s" % (what, timeout))

        def finished(plan_id):
            plan = plans.get(plan_id)
            return plan if plan is not None and plan.status in (Plan.SUCCEEDED, Plan.FAILED, Plan.CANCELLED) else None

        wait(lambda: "snapshot" in latest and latest["snapshot"].robot_pose_known, 60, "no knowledge")
        # Drive 3 m towards the car and 1.5 m to the left: views of its rear from a baseline.
        # The planner gets the same snapshot a moment later than this node: until then it answers that it does
        # not know where the robot is (a refused task leaves nothing behind, so ask again).
        def go_here():
            reply = post(TaskRequest(task="go_here", arguments=["3.0", "1.5"]))
            return reply if reply.accepted or "unknown_robot_position" not in reply.reason else None

        reply = wait(go_here, 30, "the planner does not learn the robot's position")
        self.assertTrue(reply.accepted, reply.reason)
        plan = wait(lambda: finished(reply.plan_id), 120, "go_here not finished")
        self.assertEqual(plan.status, Plan.SUCCEEDED, plan.reason)

        def car_1():
            return next((o for o in latest.get("objects", []) if o.label == "car" and math.hypot(
                o.pose.position.x - CAR_1[0], o.pose.position.y - CAR_1[1]) < 1.0), None)

        car = wait(car_1, 90, "car_1 not localized within 1 m")

        def back_node():
            graph = latest["snapshot"].graph
            return next((n for n in graph.nodes if n.kind == GraphNode.KIND_APPROACH and n.object_id == car.id
                         and n.side == GraphNode.SIDE_BACK), None)

        node = wait(back_node, 60, "no back approach node of %s in the planner's graph" % car.id)
        rospy.loginfo("approach_check: %s at (%.2f, %.2f); back approach node %d at (%.2f, %.2f)", car.id,
                      car.pose.position.x, car.pose.position.y, node.id, node.centroid.x, node.centroid.y)
        self.assertLess(node.centroid.x, CAR_1[0] - 2.1 - 1.0, "the back approach node is not behind the car")

        reply = post(TaskRequest(task="approach_object", arguments=[car.id, "back"]))
        self.assertTrue(reply.accepted, reply.reason)
        plan = wait(lambda: finished(reply.plan_id), 180, "approach not finished")
        rospy.loginfo("approach_check: %s (%s)", [(s.action, list(s.arguments), s.status) for s in plan.steps],
                      plan.reason)
        self.assertEqual(plan.status, Plan.SUCCEEDED, plan.reason)
        self.assertIn(("goto_node", [str(node.id)]), [(s.action, list(s.arguments)) for s in plan.steps])
        rospy.sleep(1.0)
        pose = latest["snapshot"].robot_pose.position
        self.assertLess(math.hypot(pose.x - node.centroid.x, pose.y - node.centroid.y), 1.0,
                        "the robot ended at (%.2f, %.2f), not at the back approach node" % (pose.x, pose.y))
        self.assertLess(pose.x, CAR_1[0] - 2.1, "the robot is not behind the car")


if __name__ == "__main__":
    rospy.init_node("approach_check")
    rostest.rosrun("nifti_planner", "approach_check", ApproachCheck)
