#!/usr/bin/env python3
"""rostest (evaluation node) for the planner in the simulator (sim + SLAM + toposeg + nav + RRN + RSN,
tunnel_accident): a task for an unknown node is refused with a clear reason; an explore task interrupted after
a minute stops the robot; "visit node N" drives the robot to N along the shortest path of the graph it knew;
killing the navigation node mid-plan aborts the plan with a reason."""
import math
import unittest

import networkx as nx
import rosnode
import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry

from nifti_msgs.msg import GraphNode, KnowledgeSnapshot, Plan, TaskRequest
from nifti_msgs.srv import InterruptTask, PostTask


MIN_CAPACITY = 0.9  # m, the RSN's ~min_capacity default


class PlannerCheck(unittest.TestCase):
    def setUp(self):
        self.plans, self.snapshot, self.commands, self.speeds = {}, None, [], []
        rospy.Subscriber("/planner/plan", Plan, lambda m: self.plans.__setitem__(m.plan_id, m))
        rospy.Subscriber("/planner/knowledge", KnowledgeSnapshot, lambda m: setattr(self, "snapshot", m))
        rospy.Subscriber("/cmd_vel", Twist, lambda m: self.commands.append((rospy.Time.now(), m)))
        rospy.Subscriber("/odom", Odometry, lambda m: self.speeds.append(
            (rospy.Time.now(), abs(m.twist.twist.linear.x), abs(m.twist.twist.angular.z))))
        rospy.wait_for_service("/planner/post_task", 60)
        self.post = rospy.ServiceProxy("/planner/post_task", PostTask)
        self.interrupt = rospy.ServiceProxy("/planner/interrupt", InterruptTask)

    def wait_plan(self, plan_id, timeout):
        deadline = rospy.Time.now() + rospy.Duration(timeout)
        while rospy.Time.now() < deadline and not rospy.is_shutdown():
            plan = self.plans.get(plan_id)
            if plan is not None and plan.status in (Plan.SUCCEEDED, Plan.FAILED, Plan.CANCELLED):
                return plan
            rospy.sleep(0.2)
        self.fail("plan %d not finished within %.0f s: %s" % (plan_id, timeout, self.plans.get(plan_id)))

    def graph_with_regions(self, count, timeout=90.0):
        deadline = rospy.Time.now() + rospy.Duration(timeout)
        while rospy.Time.now() < deadline:
            s = self.snapshot
            if s is not None and s.robot_node >= 0 and len(
                    [n for n in s.graph.nodes if n.kind == GraphNode.KIND_REGION]) >= count:
                return s
            rospy.sleep(0.5)
        self.fail("no graph of %d regions with the robot in one within %.0f s" % (count, timeout))

    def test_planner_in_the_simulator(self):
        # Unknown node: refused with the planner's reason, nothing runs.
        reply = self.post(TaskRequest(task="visit_node", arguments=["987654", "distance"]))
        self.assertFalse(reply.accepted)
        self.assertIn("unknown_node(987654)", reply.reason)

        # Explore through the planner for a while, then interrupt: the robot stops.
        rospy.wait_for_message("/planner/knowledge", KnowledgeSnapshot, timeout=60)
        reply = self.post(TaskRequest(task="explore", arguments=[]))
        self.assertTrue(reply.accepted, reply.reason)
        rospy.sleep(60.0)
        self.assertTrue(self.interrupt(plan_id=0, reason="test").success)
        interrupted = rospy.Time.now()
        plan = self.wait_plan(reply.plan_id, 10.0)
        self.assertEqual(plan.status, Plan.CANCELLED)
        rospy.sleep(2.5)
        after = [(v, w) for t, v, w in self.speeds if t > interrupted + rospy.Duration(1.5)]
        self.assertTrue(after and max(v for v, _ in after) < 0.02 and max(w for _, w in after) < 0.05,
                        "the robot still moves after the interrupt")

        # Visit a region two passages away (regions still change while the map grows: a short plan).
        snapshot = self.graph_with_regions(3)
        rospy.loginfo("planner_check: graph %s; edges %s; robot in %d", [
            (n.id, round(n.centroid.x, 1), round(n.centroid.y, 1), round(n.area, 1)) for n in snapshot.graph.nodes],
            [(e.from_id, e.to_id, round(e.distance, 1), round(e.capacity, 2)) for e in snapshot.graph.edges],
            snapshot.robot_node)
        # Passages the robot fits through (the planner's min_capacity), regions it fits in.
        graph = nx.Graph()
        graph.add_weighted_edges_from((e.from_id, e.to_id, e.distance) for e in snapshot.graph.edges
                                      if e.capacity >= MIN_CAPACITY)
        centres = {n.id: (n.centroid.x, n.centroid.y) for n in snapshot.graph.nodes}
        regions = {n.id for n in snapshot.graph.nodes if n.kind == GraphNode.KIND_REGION and n.area >= 4.0}
        start = snapshot.robot_node
        self.assertIn(start, graph, "the robot's region has no passage it fits through")
        lengths = nx.single_source_dijkstra_path_length(graph, start)
        hops = nx.single_source_shortest_path_length(graph, start)
        candidates = [n for n in lengths if n != start and n in regions]
        self.assertTrue(candidates, "no region to visit")
        target = max(candidates, key=lambda n: (min(hops[n], 2), -lengths[n]))
        expected = nx.shortest_path(graph, start, target, weight="weight")[1:]
        reply = self.post(TaskRequest(task="visit_node", arguments=[str(target), "distance"]))
        self.assertTrue(reply.accepted, reply.reason)
        plan = self.wait_plan(reply.plan_id, 240.0)
        rospy.loginfo("planner_check: visit_node %d from %d: %s (%s)", target, start,
                      [(s.action, list(s.arguments), s.status) for s in plan.steps], plan.reason)
        self.assertEqual([int(s.arguments[0]) for s in plan.steps if s.action == "goto_node"][:len(expected)],
                         expected, "not the shortest graph path")
        self.assertEqual(plan.status, Plan.SUCCEEDED, plan.reason)
        pose = self.snapshot.robot_pose.position
        off = math.hypot(pose.x - centres[target][0], pose.y - centres[target][1])
        self.assertTrue(self.snapshot.robot_node == target or off < 2.0,
                        "the robot ended in region %d, %.1f m from %d" % (self.snapshot.robot_node, off, target))

        # The navigation node dies mid-plan: the plan is aborted with a reason.
        now = self.snapshot
        others = sorted((n for n in now.graph.nodes if n.kind == GraphNode.KIND_REGION and n.id != now.robot_node),
                        key=lambda n: -math.hypot(n.centroid.x - pose.x, n.centroid.y - pose.y))
        for node in others:  # the farthest region the planner finds a path to
            reply = self.post(TaskRequest(task="goto_node", arguments=[str(node.id)]))
            if reply.accepted:
                break
        self.assertTrue(reply.accepted, reply.reason)
        rospy.sleep(3.0)
        rosnode.kill_nodes(["/nav"])
        plan = self.wait_plan(reply.plan_id, 60.0)
        rospy.loginfo("planner_check: after killing nav: %s", plan.reason)
        self.assertEqual(plan.status, Plan.FAILED)
        self.assertRegex(plan.reason, "stopped answering|not available")


if __name__ == "__main__":
    rospy.init_node("planner_check")
    rostest.rosrun("nifti_planner", "planner_check", PlannerCheck)
