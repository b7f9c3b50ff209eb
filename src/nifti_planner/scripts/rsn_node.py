#!/usr/bin/env python3
"""ROS Service Node (RSN): the planner's interface for user interfaces, with the planning engine (SWI-Prolog
through MQI) and the execution monitor.

Services (namespace planner/):
  post_task (nifti_msgs/PostTask)         plan a task (TaskRequest) and queue it; refused with a reason;
                                          arguments "constraint:<term>" add temporal constraints, e.g.
                                          constraint:deadline(60), constraint:before(goto_node(3),goto_node(2))
  interrupt (nifti_msgs/InterruptTask)    stop the running plan (plan_id 0) or drop a queued one
  direct (nifti_msgs/PostTask)            direct control: run one action (goto_node, goto_pose, move, explore)
                                          now, without planning, interrupting the running plan
  status (nifti_msgs/GetPlannerStatus)    current plan with its steps, queued plans, processes per component
  query (nifti_msgs/QueryKnowledge)       a Prolog goal against the knowledge base
Topics out: planner/plan (nifti_msgs/Plan, on every change), planner/history (nifti_msgs/PlanHistory, latched).
In: planner/knowledge (nifti_msgs/KnowledgeSnapshot from the RRN), region_labels (nifti_msgs/RegionLabelMap);
plan actions go to the RRN's action planner/execute_action (nifti_msgs/ExecuteAction).

Parameters (defaults): ~model_dir (the workspace's eclipse/), ~tick_rate 5.0 Hz, ~replan_limit 2,
~deadline_slack 30.0 s, ~history_size 50, ~query_timeout 5.0 s (a hung engine is restarted and its
knowledge rebuilt), ~min_capacity 0.9 m (narrower passages are not planned through: the robot's width plus a
margin), ~nominal_speed 0.3 m/s (expected durations of drives), ~max_offgraph 15.0 m (go_here points this far
from every region centroid are refused as outside the map; navigation checks the real reachability),
~remap_distance 5.0 m (a task's region that left the graph is followed to the region whose labels cover its
old centroid, else to the region now nearest it within this distance).
"""
import math
import os
import threading

import actionlib
import rospkg
import rospy
from rospy.numpy_msg import numpy_msg
from actionlib_msgs.msg import GoalStatus
from diagnostic_msgs.msg import KeyValue

from nifti_msgs.msg import (ExecuteActionAction, ExecuteActionGoal, ExecuteActionResult, KnowledgeSnapshot, Plan,
                            PlanHistory, PlanStep, RegionLabelMap, TaskRequest)
from nifti_msgs.srv import (GetPlannerStatus, GetPlannerStatusResponse, InterruptTask, InterruptTaskResponse, PostTask,
                            PostTaskResponse, QueryKnowledge, QueryKnowledgeResponse)
from nifti_planner.engine import PrologEngine
from nifti_planner.knowledge import Edge, Node, ObjectInfo, region_at
from nifti_planner.monitor import FAILED, RUNNING, SUCCEEDED, ExecutionMonitor, TaskRefused

DIRECT_ACTIONS = ("goto_node", "goto_pose", "move", "explore")
CONSTRAINT = "constraint:"


class ActionHandle:
    """One action running on the RRN, as the monitor polls it."""

    def __init__(self, client, action, arguments, timeout):
        self.client = client
        self.sent = False
        self.ended_without_result = None
        if not client.wait_for_server(rospy.Duration(0.5)):
            self.error = "the robot node (planner/execute_action) is not available"
            return
        self.error = None
        client.send_goal(ExecuteActionGoal(action=action, arguments=arguments, timeout=timeout))
        self.sent = True

    def poll(self):
        if self.error:
            return FAILED, self.error, "component_down"
        state = self.client.get_state()
        if state in (GoalStatus.PENDING, GoalStatus.ACTIVE, GoalStatus.PREEMPTING, GoalStatus.RECALLING):
            return RUNNING, "", ""
        result = self.client.get_result()
        if result is None:
            # The status topic may show the end before the result topic delivers the result: wait a moment.
            if self.ended_without_result is None:
                self.ended_without_result = rospy.get_time()
            if rospy.get_time() - self.ended_without_result < 2.0:
                return RUNNING, "", ""
            return FAILED, "the robot node ended the action in state %s" % GoalStatus.to_string(state), "failed"
        if state == GoalStatus.SUCCEEDED and result.outcome == ExecuteActionResult.SUCCEEDED:
            return SUCCEEDED, result.reason, ""
        return FAILED, result.reason, result.failure or "failed"

    def cancel(self):
        if self.sent:
            self.client.cancel_goal()


class Dispatcher:
    def __init__(self):
        self.client = actionlib.SimpleActionClient("planner/execute_action", ExecuteActionAction)

    def dispatch(self, action, arguments, timeout):
        return ActionHandle(self.client, action, arguments, timeout)


def plan_message(record):
    msg = Plan(plan_id=record.plan_id, task=TaskRequest(task=record.task, arguments=record.arguments),
               status=record.status, reason="; ".join(record.notes + ([record.reason] if record.reason else [])))
    msg.header.stamp = rospy.Time.now()
    msg.steps = [PlanStep(index=s.index, action=s.action, arguments=s.arguments, earliest_start=s.earliest_start,
                          latest_end=s.latest_end if math.isfinite(s.latest_end) else float("inf"), status=s.status,
                          reason=s.reason) for s in record.steps or []]
    return msg


def default_model_dir():
    return os.path.normpath(os.path.join(rospkg.RosPack().get_path("nifti_planner"), "..", "..", "eclipse"))


class ServiceNode:
    def __init__(self):
        p = rospy.get_param
        self.lock = threading.RLock()
        self.engine = PrologEngine(model=p("~model_dir", default_model_dir()),
                                   timeout_s=float(p("~query_timeout", 5.0)))
        self.monitor = ExecutionMonitor(self.engine, Dispatcher(), rospy.get_time,
                                        replan_limit=int(p("~replan_limit", 2)),
                                        deadline_slack=float(p("~deadline_slack", 30.0)),
                                        history_size=int(p("~history_size", 50)), on_change=self.on_change,
                                        log=lambda text: rospy.loginfo("rsn: %s", text), remap=self.remap)
        self.engine.set_param("min_capacity", float(p("~min_capacity", 0.9)))
        self.engine.set_param("speed", float(p("~nominal_speed", 0.3)))
        self.engine.set_param("max_offgraph", float(p("~max_offgraph", 15.0)))
        self.knowledge_revision = None
        self.regions = {}  # region id -> centroid, in the latest graph
        self.places = {}   # every region id seen -> its last centroid (to follow a region that changed id)
        self.remap_distance = float(p("~remap_distance", 5.0))
        self.plan_pub = rospy.Publisher("planner/plan", Plan, queue_size=10)
        self.history_pub = rospy.Publisher("planner/history", PlanHistory, queue_size=1, latch=True)
        rospy.Subscriber("planner/knowledge", KnowledgeSnapshot, self.on_knowledge, queue_size=1)
        self.labels = None
        rospy.Subscriber("region_labels", numpy_msg(RegionLabelMap), self.on_labels, queue_size=1, buff_size=1 << 24)
        rospy.Service("planner/post_task", PostTask, self.post_task)
        rospy.Service("planner/direct", PostTask, self.direct)
        rospy.Service("planner/interrupt", InterruptTask, self.interrupt)
        rospy.Service("planner/status", GetPlannerStatus, self.status)
        rospy.Service("planner/query", QueryKnowledge, self.query)
        rate = max(0.5, float(p("~tick_rate", 5.0)))
        rospy.Timer(rospy.Duration(1.0 / rate), self.tick)
        rospy.on_shutdown(self.engine.close)
        rospy.loginfo("rsn: planner ready (model %s)", self.engine.model)

    # --- knowledge ------------------------------------------------------------------------------------
    def on_knowledge(self, msg):
        pose = msg.robot_pose
        yaw = math.atan2(2.0 * (pose.orientation.w * pose.orientation.z + pose.orientation.x * pose.orientation.y),
                         1.0 - 2.0 * (pose.orientation.y ** 2 + pose.orientation.z ** 2))
        regions = {n.id: (n.centroid.x, n.centroid.y) for n in msg.graph.nodes if n.kind == 0}
        robot_node = msg.robot_node if msg.robot_node in regions else None  # labels may lag the graph
        try:
            with self.lock:
                if msg.revision != self.knowledge_revision:
                    self.places.update(regions)
                    self.regions = regions
                    self.engine.replace_graph([Node.from_msg(n) for n in msg.graph.nodes],
                                              [Edge.from_msg(e) for e in msg.graph.edges])
                    self.engine.upsert_objects([ObjectInfo.from_msg(o) for o in msg.objects])
                    self.knowledge_revision = msg.revision
                if msg.robot_pose_known:
                    self.engine.set_robot_state(pose.position.x, pose.position.y, yaw, robot_node)
        except ValueError as error:  # KnowledgeError too: the engine kept what it knew
            rospy.logwarn_throttle(10, "rsn: knowledge snapshot %d rejected: %s", msg.revision, error)

    def remap(self, task, arguments):
        """A task's node that left the graph -> the region now nearest its last centroid (within
        ~remap_distance); (arguments, note), note empty when nothing changed."""
        if task not in ("goto_node", "visit_node") or not arguments:
            return arguments, ""
        try:
            node = int(arguments[0])
        except ValueError:
            return arguments, ""
        if node in self.regions or node not in self.places or not self.regions:
            rospy.loginfo("rsn: node %d: %s", node, "in the graph" if node in self.regions else "never seen")
            return arguments, ""
        x, y = self.places[node]
        covering = self.label_at(x, y)
        if covering in self.regions:
            return [str(covering)] + list(arguments[1:]), "node %d left the graph (segmentation changed): its " \
                "place now belongs to node %d" % (node, covering)
        nearest = min(self.regions, key=lambda n: math.hypot(self.regions[n][0] - x, self.regions[n][1] - y))
        off = math.hypot(self.regions[nearest][0] - x, self.regions[nearest][1] - y)
        if off > self.remap_distance:
            rospy.loginfo("rsn: node %d left the graph; the nearest region %d is %.1f m from its place (more than "
                          "~remap_distance)", node, nearest, off)
            return arguments, ""
        return [str(nearest)] + list(arguments[1:]), "node %d left the graph (segmentation changed): its place is " \
            "now node %d" % (node, nearest)

    def on_labels(self, msg):
        if len(msg.labels) == msg.info.width * msg.info.height:
            self.labels = msg

    def label_at(self, x, y):
        """Region id of the label map at (x, y), 0 when outside or not free."""
        labels = self.labels
        if labels is None:
            return 0
        info = labels.info
        return region_at(labels.labels, info.width, info.height, info.resolution,
                         (info.origin.position.x, info.origin.position.y), x, y)

    # --- services -------------------------------------------------------------------------------------
    def post_task(self, req):
        task, args = req.task.task.strip(), [a.strip() for a in req.task.arguments]
        # Arguments "constraint:<term>" are temporal constraints, e.g. constraint:deadline(120).
        constraints = [a[len(CONSTRAINT):] for a in args if a.startswith(CONSTRAINT)]
        args = [a for a in args if not a.startswith(CONSTRAINT)]
        with self.lock:
            try:
                record = self.monitor.submit(task, args, constraints)
            except TaskRefused as refusal:
                rospy.loginfo("rsn: task %s%s refused: %s", task, args, refusal)
                return PostTaskResponse(accepted=False, reason=str(refusal))
        return PostTaskResponse(accepted=True, plan_id=record.plan_id, reason="; ".join(record.notes))

    def direct(self, req):
        action, args = req.task.task.strip(), [a.strip() for a in req.task.arguments]
        if action not in DIRECT_ACTIONS:
            return PostTaskResponse(accepted=False, reason="direct control runs one of %s, not %r"
                                    % (", ".join(DIRECT_ACTIONS), action))
        with self.lock:
            ok, reason = self.engine.check(action, args)
            if not ok:
                return PostTaskResponse(accepted=False, reason=reason)
            self.monitor.interrupt(0, "interrupted by direct control")
            record = self.monitor.submit_steps("direct", [action] + args, [(action, args, 0.0, math.inf)],
                                               first=True)
        return PostTaskResponse(accepted=True, plan_id=record.plan_id)

    def interrupt(self, req):
        with self.lock:
            ok = self.monitor.interrupt(req.plan_id, req.reason or "interrupted by the operator")
        return InterruptTaskResponse(success=ok, message="" if ok else "no plan %d to interrupt" % req.plan_id)

    def status(self, req):
        with self.lock:
            response = GetPlannerStatusResponse(has_current=self.monitor.current is not None)
            if self.monitor.current is not None:
                response.current = plan_message(self.monitor.current)
            response.queued = [plan_message(r) for r in self.monitor.queue]
            response.components = [KeyValue(c, ", ".join(p)) for c, p in sorted(self.engine.processes().items())]
        return response

    def query(self, req):
        with self.lock:
            try:
                solutions = self.engine.query(req.query, req.max_solutions)
            except Exception as error:  # the engine reports syntax errors, timeouts, ... as exceptions
                return QueryKnowledgeResponse(success=False, error=str(error))
        return QueryKnowledgeResponse(success=True, solutions=solutions)

    # --- monitoring -----------------------------------------------------------------------------------
    def tick(self, _event):
        with self.lock:
            try:
                self.monitor.tick()
            except Exception as error:  # never let one bad cycle kill the monitor; the plan is aborted
                rospy.logerr("rsn: monitor cycle failed: %s", error)
                if self.monitor.current is not None:
                    self.monitor.interrupt(0, "execution monitor error: %s" % error)

    def on_change(self, record):
        self.plan_pub.publish(plan_message(record))
        if record.finished:
            history = PlanHistory(plans=[plan_message(r) for r in self.monitor.history])
            history.header.stamp = rospy.Time.now()
            self.history_pub.publish(history)


def main():
    rospy.init_node("rsn")
    ServiceNode()
    rospy.spin()


if __name__ == "__main__":
    main()
