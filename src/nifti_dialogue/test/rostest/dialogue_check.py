#!/usr/bin/env python3
"""rostest (evaluation node), the whole stack in tunnel_accident through the operator dialogue: typed
"explore the area and tell me what you find" starts an explore plan and the robot drives (after malformed
turns, each refused with a reason); once the crashed
car ahead (car_1 of the world) is localized and the robot drives, "stop" stops it within 0.5 s; "go behind the
car" (answered with the selected object if the robot asks which car) gives an approach plan that ends at the
car's back approach node; and the robot has spoken a report about a car, kept as a WAV in the voice node's
audio_dir that peaks within 1 dB of full scale."""
import json
import math
import os
import re
import subprocess
import threading
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry

from nifti_msgs.msg import GraphNode, KnowledgeSnapshot, LocalizedObjectArray, OperatorTurn, Plan, RobotTurn

CAR_1 = (11.0, -0.5)  # car_1 in the map frame (the start pose), facing +x: its back is towards the start
STOP_WITHIN = 0.5     # s, from the operator's "stop" to the robot standing still
STILL = 0.01          # m/s and rad/s


def peak_dbfs(path):
    stats = subprocess.run(["sox", path, "-n", "stats"], capture_output=True, text=True, check=True).stderr
    return float(next(line.split()[-1] for line in stats.splitlines() if line.startswith("Pk lev dB")))


class DialogueCheck(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.plans, self.turns, self.odom, self.latest = {}, [], [], {}
        rospy.Subscriber("/planner/plan", Plan, lambda m: self.plans.__setitem__(m.plan_id, m))
        rospy.Subscriber("/dialogue/robot", RobotTurn, self.on_turn)
        rospy.Subscriber("/planner/knowledge", KnowledgeSnapshot, lambda m: self.latest.update(snapshot=m))
        rospy.Subscriber("/localized_objects", LocalizedObjectArray, lambda m: self.latest.update(objects=m.objects))
        rospy.Subscriber("/odom", Odometry, self.on_odom)
        self.commands = []
        rospy.Subscriber("/cmd_vel", Twist, lambda m: self.commands.append(
            (rospy.Time.now().to_sec(), m.linear.x, m.angular.z)))
        self.operator = rospy.Publisher("/dialogue/operator", OperatorTurn, queue_size=5)
        self.audio_dir = rospy.get_param("~audio_dir")

    def on_turn(self, msg):
        with self.lock:
            self.turns.append(msg)

    def on_odom(self, msg):
        with self.lock:
            self.odom.append((msg.header.stamp.to_sec(), abs(msg.twist.twist.linear.x), abs(msg.twist.twist.angular.z)))
            del self.odom[:-400]

    def wait(self, predicate, timeout, what):
        deadline = rospy.Time.now() + rospy.Duration(timeout)
        while rospy.Time.now() < deadline and not rospy.is_shutdown():
            value = predicate()
            if value:
                return value
            rospy.sleep(0.1)
        self.fail("%s within %.0f s" % (what, timeout))

    def say(self, text, selected=""):
        """Publish an operator turn; the robot's first non-report answer to it."""
        with self.lock:
            seen = len(self.turns)
        turn = OperatorTurn(text=text, source=OperatorTurn.SOURCE_TEXT, selected_object_id=selected)
        turn.header.stamp = rospy.Time.now()
        self.operator.publish(turn)
        rospy.loginfo("dialogue_check: operator: %s", text)

        def answer():
            with self.lock:
                return next((t for t in self.turns[seen:] if t.kind != RobotTurn.REPORT), None)
        reply = self.wait(answer, 20, "no answer to %r" % text)
        rospy.loginfo("dialogue_check: robot (%d): %s", reply.kind, reply.text)
        return reply

    def running(self, task):
        return next((p for p in self.plans.values() if p.task.task == task and p.status == Plan.RUNNING), None)

    def speed(self):
        with self.lock:
            return self.odom[-1] if self.odom else None

    def test_dialogue_mission(self):
        self.wait(lambda: self.operator.get_num_connections() > 0, 60, "no dialogue node")
        self.wait(lambda: "snapshot" in self.latest and self.latest["snapshot"].robot_pose_known, 90, "no knowledge")

        for bad in ("\x00shell('touch /tmp/nifti_dialogue_owned').", "x" * 5000, "go to the car \u00e9\u00e9", ""):
            reply = self.say(bad)  # refused with a reason; the node answers the next turn
            self.assertEqual(reply.kind, RobotTurn.ERROR, reply.text)
            self.assertTrue(reply.text.startswith("Sorry"), reply.text)
        self.assertFalse(os.path.exists("/tmp/nifti_dialogue_owned"))

        reply = self.say("explore the area and tell me what you find")
        self.assertEqual(reply.kind, RobotTurn.ANSWER, reply.text)
        self.wait(lambda: self.running("explore"), 30, "no explore plan running")
        self.wait(lambda: (self.speed() or (0, 0, 0))[1] > 0.05, 60, "the robot does not drive while exploring")

        def car_1():
            return next((o for o in self.latest.get("objects", []) if o.label == "car" and math.hypot(
                o.pose.position.x - CAR_1[0], o.pose.position.y - CAR_1[1]) < 1.0), None)
        car = self.wait(car_1, 300, "car_1 not localized within 1 m while exploring")
        rospy.loginfo("dialogue_check: %s localized at (%.2f, %.2f)", car.id, car.pose.position.x, car.pose.position.y)

        # Stop while the robot drives: measured from the operator's turn to the first odometry at rest.
        self.wait(lambda: self.running("explore") and (self.speed() or (0, 0, 0))[1] > 0.1, 120,
                  "the robot is not driving under the explore plan")
        stop_sent = rospy.Time.now().to_sec()
        reply = self.say("stop")
        self.assertEqual(reply.kind, RobotTurn.ANSWER, reply.text)

        def at_rest():
            with self.lock:
                return next((t for t, v, w in self.odom if t >= stop_sent and v < STILL and w < STILL), None)
        rest = self.wait(at_rest, 5, "the robot did not stop")
        with self.lock:
            after = [(t, v == 0.0 and w == 0.0) for t, v, w in self.commands if t >= stop_sent]
            last_drive = max((i for i, (_, still) in enumerate(after) if not still), default=-1)
            zero = next((t for t, still in after[last_drive + 1:] if still), None)  # zero from then on
            moving = [v for t, v, w in self.odom if t <= stop_sent][-1:]
        rospy.loginfo("dialogue_check: zero command %.3f s, at rest %.3f s after 'stop' (driving %.2f m/s)",
                      (zero or math.nan) - stop_sent, rest - stop_sent, moving[0] if moving else math.nan)
        self.assertIsNotNone(zero, "no zero velocity command after 'stop'")
        self.assertLessEqual(zero - stop_sent, STOP_WITHIN, "the stop took %.2f s to reach /cmd_vel" % (zero - stop_sent))
        # At rest within 0.5 s, plus the braking the simulated base needs from the speed it had (its
        # max_linear_accel limits deceleration too: 0.5 s from the 0.5 m/s top speed).
        braking = (moving[0] if moving else 0.5) / rospy.get_param("/nifti_sim/max_linear_accel", 1.0)
        self.assertLessEqual(rest - stop_sent, STOP_WITHIN + braking + 0.1,
                             "the robot took %.2f s to stop (braking %.2f s)" % (rest - stop_sent, braking))
        self.wait(lambda: not self.running("explore"), 10, "the explore plan still runs after stop")

        def back_node():
            graph = self.latest["snapshot"].graph
            return next((n for n in graph.nodes if n.kind == GraphNode.KIND_APPROACH and n.object_id == car.id
                         and n.side == GraphNode.SIDE_BACK), None)
        node = self.wait(back_node, 60, "no back approach node of %s in the planner's graph" % car.id)

        with self.lock:
            known = set(self.plans)
        reply = self.say("go behind the car")
        if reply.kind == RobotTurn.CLARIFICATION:  # several cars known: select the one we mean, as the OCU does
            reply = self.say("that one", selected=car.id)
        self.assertEqual(reply.kind, RobotTurn.ANSWER, reply.text)
        plan_id = self.wait(lambda: next((i for i, p in self.plans.items() if i not in known and
                                          p.task.task == "approach_object"), None), 20, "no approach plan")
        self.assertEqual(list(self.plans[plan_id].task.arguments), [car.id, "back"])
        plan = self.wait(lambda: self.plans[plan_id] if self.plans[plan_id].status in (
            Plan.SUCCEEDED, Plan.FAILED, Plan.CANCELLED) else None, 240, "the approach did not finish")
        self.assertEqual(plan.status, Plan.SUCCEEDED, plan.reason)
        self.assertIn(("goto_node", [str(node.id)]), [(s.action, list(s.arguments)) for s in plan.steps])
        rospy.sleep(1.0)
        pose = self.latest["snapshot"].robot_pose.position
        self.assertLess(math.hypot(pose.x - node.centroid.x, pose.y - node.centroid.y), 1.0,
                        "the robot ended at (%.2f, %.2f), not at the back approach node" % (pose.x, pose.y))

        # The report about the car was spoken: a WAV in audio_dir, listed in utterances.jsonl, loud.
        def car_report():
            path = os.path.join(self.audio_dir, "utterances.jsonl")
            if not os.path.exists(path):
                return None
            with open(path) as f:
                entries = [json.loads(line) for line in f if line.strip()]
            # "I found a car ..." or, with the colour the detector named, "I found a red car ..."
            return next((e for e in entries if e["kind"] == "report" and re.match(r"I found an? (\w+ )?car\b",
                                                                                e["text"])), None)
        report = self.wait(car_report, 30, "no spoken report about a car in %s" % self.audio_dir)
        wav = os.path.join(self.audio_dir, report["wav"])
        rospy.loginfo("dialogue_check: report %r in %s", report["text"], wav)
        self.assertTrue(os.path.exists(wav), wav)
        self.assertGreater(peak_dbfs(wav), -1.0, "the report is not loud")


if __name__ == "__main__":
    rospy.init_node("dialogue_check")
    rostest.rosrun("nifti_dialogue", "dialogue_check", DialogueCheck)
