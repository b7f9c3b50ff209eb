#!/usr/bin/env python3
"""The dialogue node: the operator's turns in, the robot's turns out, tasks to the planner (RSN).

Topics in: dialogue/operator (nifti_msgs/OperatorTurn: text, source, optional clicked point in the map frame,
selected object), planner/knowledge (nifti_msgs/KnowledgeSnapshot: regions, objects, robot pose),
planner/plan (nifti_msgs/Plan: plan events are reported), localized_objects (nifti_msgs/LocalizedObjectArray:
new objects are reported once stable, moved or re-typed ones corrected).
Topics out: dialogue/robot (nifti_msgs/RobotTurn: answers, questions back, errors, reports),
dialogue/history (nifti_msgs/DialogueHistory, latched: the last ~history_size turns of both speakers).
Services called: planner/post_task, planner/interrupt (stop), planner/status (the running plan at start-up).
Queries are answered from the knowledge snapshot: the node never sends text to planner/query.

Parameters (defaults): ~map_frame map (clicked points in another frame are refused), ~history_size 50,
~report_rate 1.0 Hz (how often the latest localizer output is checked for objects to report),
~report_stable_updates 3 (a new object is reported once it has been there for this many successive checks),
~report_move_threshold 1.5 m (a reported object that moves further is reported again as a correction),
~small_move 1.0 m ("a bit"), ~max_move 5.0 m (longest move; the planner's max_move), ~click_radius 2.0 m (a
click this close to a candidate answers "which one?"), ~service_timeout 5.0 s, ~start_region -1 (the region
"the start" means; -1: the region holding the robot's first known position).
"""
import threading

import rospy

from nifti_dialogue.kb import Knowledge, objects_from_msgs, plan_state
from nifti_dialogue.manager import DialogueManager
from nifti_dialogue.understanding import DialogueParams
from nifti_msgs.msg import (DialogueHistory, DialogueTurn, KnowledgeSnapshot, LocalizedObjectArray, OperatorTurn,
                            Plan, RobotTurn, TaskRequest)
from nifti_msgs.srv import GetPlannerStatus, InterruptTask, PostTask


class PlannerClient:
    """The RSN's services, as the dialogue manager calls them."""

    def __init__(self, timeout):
        self.timeout = timeout
        self.post_task = rospy.ServiceProxy("planner/post_task", PostTask)
        self.interrupt_task = rospy.ServiceProxy("planner/interrupt", InterruptTask)
        self.status = rospy.ServiceProxy("planner/status", GetPlannerStatus)

    def _ready(self, proxy):
        try:
            proxy.wait_for_service(self.timeout)
            return True
        except rospy.ROSException:
            return False

    def post(self, task, arguments):
        if not self._ready(self.post_task):
            return False, 0, "the planner is not running"
        try:
            reply = self.post_task(TaskRequest(task=task, arguments=[str(a) for a in arguments]))
        except rospy.ServiceException as error:
            return False, 0, "the planner did not answer (%s)" % error
        return reply.accepted, reply.plan_id, reply.reason

    def interrupt(self, reason):
        if not self._ready(self.interrupt_task):
            return False, "the planner is not running"
        try:
            reply = self.interrupt_task(plan_id=0, reason=reason)
        except rospy.ServiceException as error:
            return False, "the planner did not answer (%s)" % error
        return reply.success, reply.message


class DialogueNode:
    def __init__(self):
        p = rospy.get_param
        self.map_frame = p("~map_frame", "map")
        self.start_region = int(p("~start_region", -1))
        self.start_position = None
        params = DialogueParams(small_move=float(p("~small_move", 1.0)), max_move=float(p("~max_move", 5.0)),
                                click_radius=float(p("~click_radius", 2.0)))
        self.robot_pub = rospy.Publisher("dialogue/robot", RobotTurn, queue_size=20)
        self.history_pub = rospy.Publisher("dialogue/history", DialogueHistory, queue_size=1, latch=True)
        self.manager = DialogueManager(PlannerClient(float(p("~service_timeout", 5.0))), self.say,
                                       lambda: rospy.get_time(), params, history_size=int(p("~history_size", 50)),
                                       stable_updates=int(p("~report_stable_updates", 3)),
                                       move_threshold=float(p("~report_move_threshold", 1.5)))
        self.snapshot = None
        self.plan = None
        self.lock = threading.Lock()
        rospy.Subscriber("planner/knowledge", KnowledgeSnapshot, self.on_knowledge, queue_size=1)
        rospy.Subscriber("planner/plan", Plan, self.on_plan, queue_size=20)
        rospy.Subscriber("localized_objects", LocalizedObjectArray, self.on_objects, queue_size=5)
        rospy.Subscriber("dialogue/operator", OperatorTurn, self.on_operator, queue_size=20)
        self.objects = None
        rospy.Timer(rospy.Duration(1.0 / max(0.1, float(p("~report_rate", 1.0)))), self.check_objects)
        self.publish_history()
        threading.Thread(target=self.read_status, daemon=True).start()
        rospy.loginfo("dialogue: ready")

    def read_status(self):
        """The plan running when the node (re)starts, from planner/status: "stop" and "resume" know it."""
        try:
            rospy.wait_for_service("planner/status", timeout=30.0)
            status = rospy.ServiceProxy("planner/status", GetPlannerStatus)()
        except (rospy.ROSException, rospy.ServiceException) as error:
            rospy.logwarn("dialogue: no planner status (%s); the running plan is learnt from planner/plan", error)
            return
        if status.has_current:
            with self.lock:
                known = self.plan is not None
            if not known:
                self.manager.own_plans.add(status.current.plan_id)  # running already: not announced as new
                self.on_plan(status.current)

    # --- inputs ---------------------------------------------------------------------------------------
    def on_knowledge(self, msg):
        with self.lock:
            self.snapshot = msg
            if self.start_position is None and msg.robot_pose_known:
                self.start_position = (msg.robot_pose.position.x, msg.robot_pose.position.y)
        self.refresh()

    def on_plan(self, msg):
        with self.lock:
            self.plan = msg
        self.refresh()
        self.manager.on_plan(msg)
        self.publish_history()

    def on_objects(self, msg):
        with self.lock:
            self.objects = msg.objects

    def check_objects(self, _event):
        """The latest localizer output, at ~report_rate: the localizer publishes only when it localizes."""
        with self.lock:
            objects = self.objects
        if objects is None:
            return
        before = len(self.manager.history)
        self.manager.on_objects(objects_from_msgs(objects, self.manager.kb))
        if len(self.manager.history) != before:
            self.publish_history()

    def refresh(self):
        with self.lock:
            if self.snapshot is None:
                return
            plan = plan_state(self.plan) if self.plan is not None else None
            try:
                kb = Knowledge.from_snapshot(self.snapshot, plan)
            except (ValueError, TypeError, AttributeError) as error:  # keep what we knew
                rospy.logwarn_throttle(10, "dialogue: knowledge snapshot %d not used: %s", self.snapshot.revision,
                                       error)
                return
            if self.start_region >= 0:
                kb.start_region = self.start_region
            elif self.start_position is not None:
                kb.start_region = kb.region_of(*self.start_position)
        self.manager.set_knowledge(kb)

    def on_operator(self, msg):
        try:
            point = None
            if msg.has_point:
                frame = msg.point.header.frame_id.lstrip("/")
                if frame not in ("", self.map_frame):
                    self.say("Sorry, I can only use points in the %s frame, not %s." % (self.map_frame, frame),
                             RobotTurn.ERROR)
                    return
                point = (msg.point.point.x, msg.point.point.y)
            result = self.manager.on_operator(msg.text, msg.source, point, msg.selected_object_id or None)
            rospy.loginfo("dialogue: %r -> %s", msg.text[:80], result.summary())
        except Exception as error:  # never die on an operator's input
            rospy.logerr("dialogue: turn %r failed: %s", msg.text[:80], error)
            self.say("Sorry, something went wrong while I was handling that.", RobotTurn.ERROR)
        finally:
            self.publish_history()

    # --- outputs --------------------------------------------------------------------------------------
    def say(self, text, kind):
        turn = RobotTurn(text=text, kind=kind)
        turn.header.stamp = rospy.Time.now()
        self.robot_pub.publish(turn)

    def publish_history(self):
        msg = DialogueHistory()
        msg.header.stamp = rospy.Time.now()
        for t in self.manager.history.turns():
            msg.turns.append(DialogueTurn(stamp=rospy.Time.from_sec(t.stamp), speaker=t.speaker, text=t.text,
                                          source=t.source, kind=t.kind, interpretation=t.interpretation))
        self.history_pub.publish(msg)


def main():
    rospy.init_node("dialogue")
    DialogueNode()
    rospy.spin()


if __name__ == "__main__":
    main()
