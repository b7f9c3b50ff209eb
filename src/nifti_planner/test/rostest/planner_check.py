#!/usr/bin/env python3
"""rostest (evaluation node) for the planner in the simulator (sim + SLAM + toposeg + nav + RRN + RSN,
tunnel_accident): a task for an unknown node, or with temporal constraints that cannot hold, is refused with a
clear reason; an explore task interrupted after a minute stops the robot; "visit node N" drives the robot to N
along the shortest path of the graph it knew; killing the navigation node mid-plan aborts the plan with a
reason."""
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
        self.first_plans = {}
        rospy.Subscriber("/planner/plan", Plan, self.on_plan)
        rospy.Subscriber("/planner/knowledge", KnowledgeSnapshot, lambda m: setattr(self, "snapshot", m))
        rospy.Subscriber("/cmd_vel", Twist, lambda m: self.commands.append((rospy.Time.now(), m)))
        rospy.Subscriber("/odom", Odometry, lambda m: self.speeds.append(
            (rospy.Time.now(), abs(m.twist.twist.linear.x), abs(m.twist.twist.angular.z))))
        rospy.wait_for_service("/planner/post_task", 60)
        self.post = rospy.ServiceProxy("/planner/post_task", PostTask)
        self.interrupt = rospy.ServiceProxy("/planner/interrupt", InterruptTask)

    def on_plan(self, msg):
        self.plans[msg.plan_id] = msg
        self.first_plans.setdefault(msg.plan_id, msg)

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

    def visit_a_region(self):
        """Posts visit_node to a region (by preference two passages away) of the current graph; returns the plan
        as first published, as finished, the target and networkx's shortest path to it."""
        snapshot = self.graph_with_regions(3)
        rospy.loginfo("planner_check: graph %s; edges %s; robot in %d", [
            (n.id, round(n.centroid.x, 1), round(n.centroid.y, 1), round(n.area, 1)) for n in snapshot.graph.nodes],
            [(e.from_id, e.to_id, round(e.distance, 1), round(e.capacity, 2)) for e in snapshot.graph.edges],
            snapshot.robot_node)
        # Passages the robot fits through (the planner's min_capacity), regions it fits in.
        graph = nx.Graph()
        graph.add_weighted_edges_from((e.from_id, e.to_id, e.distance) for e in snapshot.graph.edges
                                      if e.capacity >= MIN_CAPACITY)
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
        return self.first_plans[reply.plan_id], plan, target, expected

    def test_planner_in_the_simulator(self):
        # Unknown node: refused with the planner's reason, nothing runs.
        reply = self.post(TaskRequest(task="visit_node", arguments=["987654", "distance"]))
        self.assertFalse(reply.accepted)
        self.assertIn("unknown_node(987654)", reply.reason)
        # Temporal constraints that cannot hold: refused, naming the constraint.
        reply = self.post(TaskRequest(task="move", arguments=["forward", "1.0", "constraint:deadline(0.5)"]))
        self.assertFalse(reply.accepted)
        self.assertIn("inconsistent(deadline(0.5))", reply.reason)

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

        # Visit a region two passages away. Region ids change while the map grows (live segmentation), and
        # navigation may stay blocked: a plan that failed for either reason gets one more try, fresh target.
        for attempt in (1, 2):
            first, plan, target, expected = self.visit_a_region()
            self.assertEqual([int(s.arguments[0]) for s in first.steps if s.action == "goto_node"], expected,
                             "the plan is not the shortest graph path")
            if plan.status == Plan.SUCCEEDED:
                break
            # The planner did its part when the graph changed under the plan or navigation stayed blocked
            # after the re-plans: it aborted with that reason. Anything else is a failure of the planner.
            self.assertRegex(plan.reason, "unknown_node|not_at_node|no_path|obstacle on the way|path lost",
                             "failed for another reason")
            self.assertEqual(attempt, 1, "failed twice: %s" % plan.reason)
        # Where the plan's last drive went (the target, or the region that took over its place), in the graph
        # as it is now: regions grow while the robot drives.
        final = int([s for s in plan.steps if s.action == "goto_node"][-1].arguments[0])
        rospy.sleep(1.0)
        now = self.snapshot
        pose = now.robot_pose.position
        node = next((n for n in now.graph.nodes if n.id == final), None)
        off = math.hypot(pose.x - node.centroid.x, pose.y - node.centroid.y) if node else math.inf
        reach = max(2.0, math.sqrt(node.area / math.pi)) if node else 0.0
        self.assertTrue(now.robot_node == final or off < reach, "the robot ended in region %d, %.1f m from the "
                        "centroid of %d (%.1f m allowed)" % (now.robot_node, off, final, reach))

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
