#!/usr/bin/env python3
"""The operator script node: plays an operator's part of a mission (nifti_dialogue.operator_script) as
OperatorTurns, each when its trigger holds, and says when the script is done.

Topics in: dialogue/history (nifti_msgs/DialogueHistory: the robot's answers and its object reports, whose
interpretation is "found TYPE ID"). Service called: planner/status (idle: no plan running or queued), every
~poll_period. Topics out: dialogue/operator (nifti_msgs/OperatorTurn, SOURCE_TEXT), ~done (std_msgs/Bool,
latched: true once every turn was sent and answered and the robot is idle).

Parameters (defaults): ~script (path of the YAML script, required), ~idle_settle 2.0 s (simulated; how long
the robot must be idle after an answer before a when_idle turn or the end), ~poll_period 0.5 s (wall),
~map_frame map (the frame of a turn's point), ~status_timeout 5.0 s (wall; a planner that does not answer
counts as busy).
"""
import threading
import time

import rospy
from std_msgs.msg import Bool

from nifti_dialogue.operator_script import ScriptError, ScriptPlayer, load_script
from nifti_dialogue.reports import parse_report_interpretation
from nifti_msgs.msg import DialogueHistory, DialogueTurn, OperatorTurn, RobotTurn
from nifti_msgs.srv import GetPlannerStatus


class OperatorScriptNode:
    def __init__(self):
        path = rospy.get_param("~script", "")
        if not path:
            raise ScriptError("~script (the operator script's path) is required")
        self.turns = load_script(path)
        self.player = ScriptPlayer(self.turns, idle_settle=float(rospy.get_param("~idle_settle", 2.0)))
        self.poll_period = float(rospy.get_param("~poll_period", 0.5))
        self.status_timeout = float(rospy.get_param("~status_timeout", 5.0))
        self.map_frame = rospy.get_param("~map_frame", "map")
        self.lock = threading.Lock()
        self.sent_text = None       # the last turn sent, until the dialogue history shows it
        self.sent_seen = False      # the history holds it: the robot turn after it answers it
        self.seen = set()           # (speaker, stamp, text) of turns already taken in
        self.turn_pub = rospy.Publisher("dialogue/operator", OperatorTurn, queue_size=10)
        self.done_pub = rospy.Publisher("~done", Bool, queue_size=1, latch=True)
        self.done_pub.publish(Bool(data=False))
        rospy.Subscriber("dialogue/history", DialogueHistory, self.on_history, queue_size=10)
        self.status = rospy.ServiceProxy("planner/status", GetPlannerStatus)
        rospy.loginfo("operator script: %d turns from %s", len(self.turns), path)

    def on_history(self, msg):
        with self.lock:
            for turn in msg.turns:  # oldest first
                key = (turn.speaker, turn.stamp, turn.text)
                if key in self.seen:
                    continue
                self.seen.add(key)
                if turn.speaker == DialogueTurn.SPEAKER_OPERATOR:
                    if turn.text == self.sent_text:
                        self.sent_text, self.sent_seen = None, True
                    continue
                report = parse_report_interpretation(turn.interpretation)
                if turn.kind == RobotTurn.REPORT and report is not None and not report[0]:
                    self.player.reported(report[1])
                elif turn.kind != RobotTurn.REPORT and self.sent_seen:
                    self.sent_seen = False
                    self.player.answered()

    def idle(self):
        try:
            rospy.wait_for_service("planner/status", timeout=self.status_timeout)
            status = self.status()
        except (rospy.ROSException, rospy.ServiceException) as error:
            rospy.logwarn_throttle(10.0, "operator script: no planner status (%s): the robot counts as busy", error)
            return False
        return not status.has_current and not status.queued

    def send(self, turn):
        msg = OperatorTurn(text=turn.say, source=OperatorTurn.SOURCE_TEXT, selected_object_id=turn.selected)
        msg.header.stamp = rospy.Time.now()
        if turn.point is not None:
            msg.has_point = True
            msg.point.header.frame_id, msg.point.header.stamp = self.map_frame, msg.header.stamp
            msg.point.point.x, msg.point.point.y = turn.point
        with self.lock:
            self.sent_text, self.sent_seen = turn.say, False
        self.turn_pub.publish(msg)
        rospy.loginfo("operator script: turn %d (%s): %r", self.player.sent, turn.trigger, turn.say)

    def run(self):
        while not rospy.is_shutdown():  # the mission starts once the dialogue listens and the planner answers
            if self.turn_pub.get_num_connections() > 0:
                try:
                    rospy.wait_for_service("planner/status", timeout=1.0)
                    break
                except rospy.ROSException:
                    pass
            time.sleep(0.1)
        waiting_for, skipped = None, 0
        while not rospy.is_shutdown():
            idle, now = self.idle(), rospy.get_time()
            with self.lock:
                turn = self.player.next_turn(now, idle)
                done = turn is None and self.player.done(now, idle)
                for index in self.player.skipped[skipped:]:
                    rospy.loginfo("operator script: turn %d (%s) left out: the robot is idle and it did not come",
                                  index + 1, self.turns[index].trigger)
                skipped = len(self.player.skipped)
                if self.player.waiting_for != waiting_for:
                    waiting_for = self.player.waiting_for
                    rospy.loginfo("operator script: waiting for %s", waiting_for)
            if turn is not None:
                self.send(turn)
            elif done:
                rospy.loginfo("operator script: done (%d turns sent and answered, %d left out, the robot idle)",
                              len(self.turns) - skipped, skipped)
                self.done_pub.publish(Bool(data=True))
                return
            time.sleep(self.poll_period)


def main():
    rospy.init_node("operator_script")
    try:
        node = OperatorScriptNode()
    except (ScriptError, OSError) as error:
        rospy.logfatal("operator script: %s", error)
        raise SystemExit(2)
    node.run()
    rospy.spin()  # keep ~done latched for the evaluator


if __name__ == "__main__":
    main()
