#!/usr/bin/env python3
"""ROS Robot Node (RRN): between the robot's components and the planning engine.

Perception in: builds the robot's domain knowledge from `planner_graph` (nifti_msgs/TopologicalGraph:
regions and approach nodes; `topological_graph` until that exists), `localized_objects`
(nifti_msgs/LocalizedObjectArray), `region_labels` (nifti_msgs/RegionLabelMap: which region the robot is in)
and tf map -> base_link, and publishes it as `planner/knowledge` (nifti_msgs/KnowledgeSnapshot, latched) on
every change, at most ~snapshot_rate Hz.

Actions out: action server `planner/execute_action` (nifti_msgs/ExecuteAction) runs one plan action on the
robot: goto_node [id], goto_pose [x, y], move [forward|back|left|right|turn, amount], explore [time budget s]
through the navigation node's actions (~nav_namespace, default /nav); detect [object id]: the camera sees the
object from where the robot is (a bearing detection of its label passing within ~detect_distance of it within
~detect_timeout s; else failure object_moved); start_toposeg: the segmentation runs (a topological_graph has
been received and its publisher is connected within ~detect_timeout s; toposeg publishes only when the map
changed, so the graph's age says nothing; else component_down). The result names the failure kind
(blocked, unreachable, timeout, unknown_node, refused, component_down, ...); a navigation node that stops
answering mid-action (no action status for ~component_timeout s) is a component_down failure.

Parameters (defaults): ~map_frame map, ~base_frame base_link, ~snapshot_rate 2.0 Hz, ~pose_change 0.25 m,
~nav_namespace /nav, ~server_wait 5.0 s, ~component_timeout 3.0 s, ~detect_timeout 10.0 s,
~detect_distance 2.5 m (rays meet an object's visible face, up to half its length from its centre).
"""
import math
import threading

import actionlib
import numpy as np
import rospy
from rospy.numpy_msg import numpy_msg
import tf2_ros
from actionlib_msgs.msg import GoalStatus, GoalStatusArray
from diagnostic_msgs.msg import KeyValue
from geometry_msgs.msg import PoseStamped

from nifti_msgs.msg import (BearingDetectionArray, ExecuteActionAction, ExecuteActionFeedback, ExecuteActionResult, ExploreAction,
                            ExploreGoal, ExploreResult, GotoNodeAction, GotoNodeGoal, GotoNodeResult, GotoPoseAction,
                            GotoPoseGoal, GotoPoseResult, KnowledgeSnapshot, LocalizedObjectArray, MoveAction,
                            MoveGoal, MoveResult, RegionLabelMap, TopologicalGraph)
from nifti_planner.knowledge import region_at

GOTO_FAILURES = {GotoPoseResult.UNREACHABLE: "unreachable", GotoPoseResult.BLOCKED: "blocked",
                 GotoPoseResult.TIMEOUT: "timeout", GotoPoseResult.PREEMPTED: "preempted",
                 GotoNodeResult.UNKNOWN_NODE: "unknown_node"}
MOVE_FAILURES = {MoveResult.REFUSED: "refused", MoveResult.BLOCKED: "blocked", MoveResult.PREEMPTED: "preempted"}
EXPLORE_FAILURES = {ExploreResult.PREEMPTED: "preempted", ExploreResult.FAILED: "failed"}


class Rejected(ValueError):
    pass


def number(text, what):
    try:
        value = float(text)
    except (TypeError, ValueError):
        raise Rejected("%s must be a number, got %r" % (what, text))
    if not math.isfinite(value):
        raise Rejected("%s must be finite, got %r" % (what, text))
    return value


class RobotNode:
    def __init__(self):
        p = rospy.get_param
        self.map_frame = p("~map_frame", "map")
        self.base_frame = p("~base_frame", "base_link")
        self.snapshot_period = 1.0 / max(0.1, float(p("~snapshot_rate", 2.0)))
        self.pose_change = float(p("~pose_change", 0.25))
        self.server_wait = float(p("~server_wait", 5.0))
        self.component_timeout = float(p("~component_timeout", 3.0))
        self.detect_timeout = float(p("~detect_timeout", 10.0))
        self.detect_distance = float(p("~detect_distance", 2.5))
        nav = p("~nav_namespace", "/nav").rstrip("/")

        self.lock = threading.Lock()
        self.graphs = {}
        self.objects = []
        self.labels = None
        self.revision = 0
        self.running = ""  # the navigation process now running, for the components list
        self.last_published = None  # (revision, pose, node)
        self.detections = []  # (receipt time, BearingDetection), the last few seconds
        self.tf_buffer = tf2_ros.Buffer()
        tf2_ros.TransformListener(self.tf_buffer)

        self.clients = {name: actionlib.SimpleActionClient("%s/%s" % (nav, name), action)
                        for name, action in (("goto_node", GotoNodeAction), ("goto_pose", GotoPoseAction),
                                             ("move", MoveAction), ("explore", ExploreAction))}
        self.status_seen = {}
        for name in self.clients:
            rospy.Subscriber("%s/%s/status" % (nav, name), GoalStatusArray, self.on_status, callback_args=name)
        self.snapshot_pub = rospy.Publisher("planner/knowledge", KnowledgeSnapshot, queue_size=1, latch=True)
        rospy.Subscriber("planner_graph", TopologicalGraph, self.on_graph, callback_args="planner", queue_size=1)
        self.regions_sub = rospy.Subscriber("topological_graph", TopologicalGraph, self.on_graph,
                                            callback_args="regions", queue_size=1)
        rospy.Subscriber("localized_objects", LocalizedObjectArray, self.on_objects, queue_size=1)
        rospy.Subscriber("region_labels", numpy_msg(RegionLabelMap), self.on_labels, queue_size=1, buff_size=1 << 24)
        rospy.Subscriber("bearing_detections", BearingDetectionArray, self.on_detections, queue_size=5)
        self.active_client = None  # the navigation action client of the action running now
        self.server = actionlib.SimpleActionServer("planner/execute_action", ExecuteActionAction, self.execute, False)
        self.server.register_preempt_callback(self.cancel_active)
        self.server.start()
        rospy.Timer(rospy.Duration(self.snapshot_period), lambda _: self.publish_snapshot())

    # --- knowledge ------------------------------------------------------------------------------------
    def on_graph(self, msg, source):
        ids = [n.id for n in msg.nodes]
        known = set(ids)
        if len(known) != len(ids) or any(e.from_id not in known or e.to_id not in known for e in msg.edges):
            rospy.logwarn_throttle(10, "rrn: %s graph with duplicate node ids or dangling edges; kept the last one",
                                   source)
            return
        with self.lock:
            self.graphs[source] = msg
            self.revision += 1
        self.publish_snapshot()

    def on_detections(self, msg):
        now = rospy.get_time()
        with self.lock:
            self.detections = [(t, d) for t, d in self.detections if now - t < self.detect_timeout]
            self.detections.extend((now, d) for d in msg.detections)

    def on_objects(self, msg):
        with self.lock:
            self.objects = list(msg.objects)
            self.revision += 1
        self.publish_snapshot()

    def on_labels(self, msg):
        if len(msg.labels) != msg.info.width * msg.info.height:
            rospy.logwarn_throttle(10, "rrn: malformed region_labels ignored")
            return
        with self.lock:
            self.labels = msg

    def robot_pose(self):
        try:
            t = self.tf_buffer.lookup_transform(self.map_frame, self.base_frame, rospy.Time(0), rospy.Duration(0.1))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
            return None
        pose = PoseStamped().pose
        pose.position.x, pose.position.y = t.transform.translation.x, t.transform.translation.y
        pose.orientation = t.transform.rotation
        return pose

    def region_of(self, pose):
        labels = self.labels
        if labels is None or pose is None:
            return -1
        info = labels.info
        region = region_at(labels.labels, info.width, info.height, info.resolution,
                           (info.origin.position.x, info.origin.position.y), pose.position.x, pose.position.y,
                           search_cells=10)
        return region if region > 0 else -1

    def publish_snapshot(self, force=False):
        with self.lock:
            graph = self.graphs.get("planner") or self.graphs.get("regions")
            objects, revision, running = list(self.objects), self.revision, self.running
        if graph is None:
            return
        pose = self.robot_pose()
        node = self.region_of(pose)
        last = self.last_published
        if not force and last is not None and last[0] == revision and last[2] == node and (
                (pose is None) == (last[1] is None) and (pose is None or math.hypot(
                    pose.position.x - last[1].position.x, pose.position.y - last[1].position.y) < self.pose_change)):
            return
        self.last_published = (revision, pose, node)
        snapshot = KnowledgeSnapshot(graph=graph, objects=objects, robot_node=node, revision=revision)
        snapshot.header.frame_id, snapshot.header.stamp = self.map_frame, rospy.Time.now()
        snapshot.robot_pose_known = pose is not None
        if pose is not None:
            snapshot.robot_pose = pose
        snapshot.components = [KeyValue("slam", "toposeg" if "regions" in self.graphs else ""),
                               KeyValue("navigation", running), KeyValue("vision", "detect" if objects else "")]
        self.snapshot_pub.publish(snapshot)

    # --- actions --------------------------------------------------------------------------------------
    def on_status(self, msg, name):
        self.status_seen[name] = rospy.get_time()

    def goal_for(self, action, args):
        if action == "goto_node":
            if len(args) != 1:
                raise Rejected("goto_node takes one node id, got %r" % (args,))
            try:
                return "goto_node", GotoNodeGoal(node_id=int(args[0]))
            except ValueError:
                raise Rejected("node id must be an integer, got %r" % args[0])
        if action == "goto_pose":
            if len(args) != 2:
                raise Rejected("goto_pose takes x and y, got %r" % (args,))
            goal = GotoPoseGoal()
            goal.target.header.frame_id = self.map_frame
            goal.target.pose.position.x, goal.target.pose.position.y = number(args[0], "x"), number(args[1], "y")
            goal.target.pose.orientation.w = 1.0
            return "goto_pose", goal
        if action == "move":
            if len(args) != 2 or args[0] not in ("forward", "back", "left", "right", "turn"):
                raise Rejected("move takes forward|back|left|right|turn and an amount, got %r" % (args,))
            return "move", MoveGoal(motion=args[0], amount=number(args[1], "amount"))
        if action == "explore":
            if len(args) > 1:
                raise Rejected("explore takes at most a time budget, got %r" % (args,))
            return "explore", ExploreGoal(time_budget=number(args[0], "time budget") if args else 0.0)
        raise Rejected("unknown action %r (known: goto_node, goto_pose, move, explore)" % action)

    def execute(self, goal):
        result = ExecuteActionResult()
        if goal.action in ("detect", "start_toposeg"):
            return self.execute_perception(goal, result)
        try:
            name, nav_goal = self.goal_for(goal.action, list(goal.arguments))
        except Rejected as error:
            result.outcome, result.reason, result.failure = ExecuteActionResult.REJECTED, str(error), "rejected"
            self.server.set_aborted(result, result.reason)
            return
        if hasattr(nav_goal, "timeout") and goal.timeout > 0:
            nav_goal.timeout = goal.timeout
        client = self.clients[name]
        if not client.wait_for_server(rospy.Duration(self.server_wait)):
            result.outcome, result.failure = ExecuteActionResult.FAILED, "component_down"
            result.reason = "the navigation action %s is not available" % name
            self.server.set_aborted(result, result.reason)
            return
        rospy.loginfo("rrn: %s%s", goal.action, list(goal.arguments))
        with self.lock:
            self.running = "%s(%s)" % (goal.action, ",".join(goal.arguments))
        feedback = ExecuteActionFeedback(progress=-1.0)

        def on_feedback(msg):
            if hasattr(msg, "distance_remaining"):
                feedback.state = "%.1f m to go" % msg.distance_remaining
            elif hasattr(msg, "explored_area"):
                feedback.state = "%.0f m^2 explored, %.1f m driven" % (msg.explored_area, msg.path_length)
            else:
                feedback.progress = msg.progress
                feedback.state = "%.0f %% done" % (100 * msg.progress)
            self.server.publish_feedback(feedback)

        try:
            with self.lock:
                self.active_client = client
            if self.server.is_preempt_requested():  # cancelled before the goal went out
                result.outcome, result.reason, result.failure = ExecuteActionResult.PREEMPTED, "preempted", "preempted"
                self.server.set_preempted(result, result.reason)
                return
            client.send_goal(nav_goal, feedback_cb=on_feedback)
            self.status_seen[name] = rospy.get_time()
            rate = rospy.Rate(10)
            while not rospy.is_shutdown():
                if self.server.is_preempt_requested():
                    client.cancel_goal()
                    client.wait_for_result(rospy.Duration(2.0))
                    result.outcome, result.reason, result.failure = ExecuteActionResult.PREEMPTED, "preempted", "preempted"
                    self.server.set_preempted(result, result.reason)
                    return
                if client.wait_for_result(rospy.Duration(0.01)):
                    break
                if rospy.get_time() - self.status_seen.get(name, 0.0) > self.component_timeout:
                    client.stop_tracking_goal()
                    result.outcome, result.failure = ExecuteActionResult.FAILED, "component_down"
                    result.reason = "the navigation node stopped answering during %s" % goal.action
                    self.server.set_aborted(result, result.reason)
                    return
                rate.sleep()
            with self.lock:
                self.running = ""
            self.publish_snapshot(force=True)  # the planner sees where the robot ended before the result
            self.finish(name, client, result)
        finally:
            with self.lock:
                self.running = ""
                self.active_client = None

    def cancel_active(self):
        """Preempt callback: cancel the navigation goal at once (a stop must reach the robot within 0.5 s),
        not at the execute loop's next 10 Hz check."""
        with self.lock:
            client = self.active_client
        if client is not None:
            client.cancel_goal()

    def toposeg_runs(self):
        """A regions graph was received and its publisher (the latched topological_graph) is still connected."""
        with self.lock:
            have_graph = "regions" in self.graphs
        return have_graph and self.regions_sub.get_num_connections() > 0

    def execute_perception(self, goal, result):
        if goal.action == "detect" and len(goal.arguments) != 1:
            result.outcome, result.reason, result.failure = ExecuteActionResult.REJECTED, "detect takes one object id", \
                "rejected"
            return self.server.set_aborted(result, result.reason)
        started = rospy.get_time()
        with self.lock:
            self.running = "%s(%s)" % (goal.action, ",".join(goal.arguments))
        try:
            rate = rospy.Rate(5)
            while not rospy.is_shutdown() and rospy.get_time() - started < self.detect_timeout:
                if self.server.is_preempt_requested():
                    result.outcome, result.reason, result.failure = ExecuteActionResult.PREEMPTED, "preempted", \
                        "preempted"
                    return self.server.set_preempted(result, result.reason)
                seen = self.object_seen(goal.arguments[0], started) if goal.action == "detect" else self.toposeg_runs()
                if seen:
                    result.outcome = ExecuteActionResult.SUCCEEDED
                    result.reason = "%s seen" % goal.arguments[0] if goal.action == "detect" else "toposeg running"
                    self.publish_snapshot(force=True)
                    return self.server.set_succeeded(result, result.reason)
                rate.sleep()
            result.outcome = ExecuteActionResult.FAILED
            if goal.action == "detect":
                result.failure = "object_moved"
                result.reason = "%s not seen from here within %.0f s" % (goal.arguments[0], self.detect_timeout)
            else:
                result.failure = "component_down"
                result.reason = "no topological_graph within %.0f s: toposeg is not running" % self.detect_timeout
            self.server.set_aborted(result, result.reason)
        finally:
            with self.lock:
                self.running = ""

    def object_seen(self, object_id, since):
        with self.lock:
            obj = next((o for o in self.objects if o.id == object_id), None)
            recent = [d for t, d in self.detections if t >= since]
        if obj is None:
            return False
        p = np.array([obj.pose.position.x, obj.pose.position.y, obj.pose.position.z])
        for det in recent:
            if det.label != obj.label:
                continue
            origin = np.array([det.origin.x, det.origin.y, det.origin.z])
            direction = np.array([det.direction.x, det.direction.y, det.direction.z])
            v = p - origin
            along = float(v @ direction)
            if along > 0 and np.linalg.norm(v - along * direction) <= self.detect_distance:
                return True
        return False

    def finish(self, name, client, result):
        nav_result = client.get_result()
        if nav_result is None:  # a navigation node shutting down aborts its goals without a result
            result.outcome, result.failure = ExecuteActionResult.FAILED, "component_down"
            result.reason = "%s ended in state %s without a result: the navigation node stopped" % (
                name, GoalStatus.to_string(client.get_state()))
            self.server.set_aborted(result, result.reason)
            return
        failures = {"move": MOVE_FAILURES, "explore": EXPLORE_FAILURES}.get(name, GOTO_FAILURES)
        failure = failures.get(nav_result.outcome)
        result.reason = nav_result.reason
        if failure is None:
            result.outcome = ExecuteActionResult.SUCCEEDED
            self.server.set_succeeded(result, result.reason)
        else:
            result.outcome, result.failure = ExecuteActionResult.FAILED, failure
            self.server.set_aborted(result, "%s: %s" % (failure, result.reason))


def main():
    rospy.init_node("rrn")
    RobotNode()
    rospy.spin()


if __name__ == "__main__":
    main()
