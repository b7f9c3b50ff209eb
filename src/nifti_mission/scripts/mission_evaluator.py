#!/usr/bin/env python3
"""The mission evaluator: records a mission, scores it against ground truth and writes the mission report.

It takes no part in the mission: it only listens, and it is the one node besides the simulator that reads
ground truth (the world file and /ground_truth/odom), so it must run under the /evaluation namespace (the
ground-truth isolation test allows that namespace only).

In: map (nav_msgs/OccupancyGrid: coverage over time, the final map), region_labels, topological_graph,
localized_objects (what the robot found), planner/plan (every plan's steps and outcome), dialogue/history,
collision, ground_truth/odom, tf map -> base_link (SLAM's pose), operator_done (std_msgs/Bool: the operator
script is done). The robot's spoken reports come from the voice node's ~audio_dir/utterances.jsonl.
Out: ~report_dir/report.json and report.html (nifti_mission.report), then the node exits (the launch file
marks it required, so the mission ends with it).

Parameters (defaults): ~world (required: the simulator's world, name or path), ~report_dir (required),
~audio_dir (report_dir/audio), ~duration 0 (simulated s; 0 = until the operator script is done), ~settle 2.0 s
(simulated, after the script is done: the last reports and plans arrive), ~pose_period 0.5 s, ~map_frame map,
~base_frame base_link.
"""
import json
import os
import threading
import time
import xmlrpc.client
from pathlib import Path

import numpy as np
import rosgraph
import rosnode
import rospy
import tf2_ros
from nav_msgs.msg import OccupancyGrid, Odometry
from rospy.numpy_msg import numpy_msg
from std_msgs.msg import Bool

from nifti_mission.figures import FoundObject, TrueObject, report_figures
from nifti_mission.report import MissionRecord, write_report
from nifti_mission.summary import summary_line
from nifti_msgs.msg import (Collision, DialogueHistory, DialogueTurn, LocalizedObjectArray, Plan, RegionLabelMap,
                            TopologicalGraph)
from nifti_sim.world import load_world, reachable_free_area

STATUS = {Plan.PENDING: "pending", Plan.RUNNING: "running", Plan.SUCCEEDED: "succeeded", Plan.FAILED: "failed",
          Plan.CANCELLED: "cancelled"}


def cpu_seconds_of_nodes():
    """{node: user + system CPU s} of every node on this machine, from /proc (its pid from the node's API)."""
    out = {}
    tick = os.sysconf("SC_CLK_TCK")
    for name in rosnode.get_node_names():
        try:
            uri = rosnode.get_api_uri(rosgraph.Master("/mission_evaluator"), name, skip_cache=True)
            code, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/mission_evaluator")
            fields = Path("/proc/%d/stat" % pid).read_text().rsplit(")", 1)[1].split()
            out[name] = (int(fields[11]) + int(fields[12]) + int(fields[13]) + int(fields[14])) / tick
        except (OSError, ValueError, IndexError, TypeError, xmlrpc.client.Error, rosnode.ROSNodeIOException):
            continue
    return out


class MissionEvaluator:
    def __init__(self):
        world_name = rospy.get_param("~world")
        self.report_dir = Path(os.path.expanduser(rospy.get_param("~report_dir")))
        self.audio_dir = Path(rospy.get_param("~audio_dir", str(self.report_dir / "audio")))
        self.duration = float(rospy.get_param("~duration", 0.0))
        self.settle = float(rospy.get_param("~settle", 2.0))
        self.pose_period = float(rospy.get_param("~pose_period", 0.5))
        self.map_frame = rospy.get_param("~map_frame", "map")
        self.base_frame = rospy.get_param("~base_frame", "base_link")
        for stale in ("report.json", "report.html"):  # a report left from an earlier mission in this folder
            if (self.report_dir / stale).exists():
                rospy.logwarn("mission evaluator: replacing the %s of an earlier mission in %s", stale, self.report_dir)
                (self.report_dir / stale).unlink()
        world = load_world(world_name)
        self.record = MissionRecord(
            world=world.name, start_pose=tuple(world.robot_start), reachable_m2=reachable_free_area(world),
            objects_true=[TrueObject(o.id, o.object_class, o.color, o.x, o.y) for o in world.objects])
        self.lock = threading.Lock()
        self.start = None
        self.script_done = False
        self.latest_map = self.latest_labels = self.latest_graph = None
        self.found = {}
        self.dialogue = {}
        self.tf_buffer = tf2_ros.Buffer()
        tf2_ros.TransformListener(self.tf_buffer)
        rospy.Subscriber("map", numpy_msg(OccupancyGrid), self.on_map, queue_size=1, buff_size=1 << 24)
        rospy.Subscriber("region_labels", numpy_msg(RegionLabelMap), self.keep, "latest_labels", queue_size=1, buff_size=1 << 24)
        rospy.Subscriber("topological_graph", TopologicalGraph, self.keep, "latest_graph", queue_size=1)
        rospy.Subscriber("localized_objects", LocalizedObjectArray, self.on_objects, queue_size=5)
        rospy.Subscriber("planner/plan", Plan, self.on_plan, queue_size=50)
        rospy.Subscriber("dialogue/history", DialogueHistory, self.on_history, queue_size=10)
        rospy.Subscriber("collision", Collision, self.on_collision, queue_size=10)
        rospy.Subscriber("ground_truth/odom", Odometry, self.on_truth, queue_size=50)
        rospy.Subscriber("operator_done", Bool, self.on_done, queue_size=1)

    def now(self):
        t = rospy.get_time()
        if self.start is None:
            self.start = t
        return t - self.start

    # --- inputs ---------------------------------------------------------------------------------------
    def keep(self, msg, attribute):
        with self.lock:
            setattr(self, attribute, msg)

    def on_map(self, msg):
        if len(msg.data) != msg.info.width * msg.info.height:
            return
        data = np.asarray(msg.data, dtype=np.int8)
        area = float(np.count_nonzero((data >= 0) & (data < 50))) * msg.info.resolution ** 2
        with self.lock:
            self.record.coverage_samples.append((self.now(), area))
            self.latest_map = msg

    def on_objects(self, msg):
        with self.lock:
            t = self.now()
            for o in msg.objects:
                color = next((kv.value for kv in o.attributes if kv.key == "color"), "")
                first = self.found[o.id].found_s if o.id in self.found else t
                self.found[o.id] = FoundObject(o.id, o.label, color, o.pose.position.x, o.pose.position.y, first)

    def on_plan(self, msg):
        with self.lock:
            known = self.record.plans.get(msg.plan_id)
            self.record.plans[msg.plan_id] = {
                "task": msg.task.task, "arguments": list(msg.task.arguments), "status": STATUS.get(msg.status, "?"),
                "reason": msg.reason, "t": known["t"] if known else self.now(),
                "steps": [{"action": s.action, "arguments": list(s.arguments), "status": STATUS.get(s.status, "?"),
                           "reason": s.reason} for s in msg.steps]}

    def on_history(self, msg):
        with self.lock:
            for turn in msg.turns:
                speaker = "operator" if turn.speaker == DialogueTurn.SPEAKER_OPERATOR else "robot"
                self.dialogue[(turn.stamp.to_sec(), speaker, turn.text)] = turn.interpretation

    def on_collision(self, _msg):
        with self.lock:
            self.record.collisions += 1

    def on_truth(self, msg):
        with self.lock:
            path = self.record.truth_path
            t = self.now()
            if not path or t - path[-1][0] >= 0.1:
                path.append((t, msg.pose.pose.position.x, msg.pose.pose.position.y))

    def on_done(self, msg):
        if msg.data:
            with self.lock:
                self.script_done = True

    # --- the run --------------------------------------------------------------------------------------
    def sample_pose(self):
        try:
            t = self.tf_buffer.lookup_transform(self.map_frame, self.base_frame, rospy.Time(0))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
            return
        with self.lock:
            stamp = t.header.stamp.to_sec() - (self.start or 0.0)
            path = self.record.slam_path
            if not path or stamp > path[-1][0]:
                path.append((stamp, t.transform.translation.x, t.transform.translation.y))

    def run(self):
        while rospy.get_time() == 0.0 and not rospy.is_shutdown():
            time.sleep(0.05)
        self.now()
        wall_start = time.monotonic()
        done_at = None
        reason = "shut down before the end"
        while not rospy.is_shutdown():
            self.sample_pose()
            t = self.now()
            with self.lock:
                script_done = self.script_done
            if script_done and done_at is None:
                done_at = t
            if done_at is not None and t - done_at >= self.settle:
                reason = "the operator script is done and the robot idle at %.0f s" % done_at
                break
            if self.duration > 0 and t >= self.duration:
                reason = "the duration (%.0f s) ran out before the operator script was done" % self.duration
                break
            rospy.sleep(self.pose_period)
        self.finish(done_at is not None and reason.startswith("the operator"), reason,
                    time.monotonic() - wall_start)

    def finish(self, script_done, reason, wall_s):
        cpu = cpu_seconds_of_nodes()
        with self.lock:
            r = self.record
            r.sim_time_s, r.wall_time_s, r.cpu_s = self.now(), wall_s, cpu
            last = r.plans[max(r.plans)] if r.plans else None
            r.completed = bool(script_done and last is not None and last["status"] == "succeeded")
            if script_done and not r.completed:
                reason += "; the last plan (%s) %s" % (last["task"], last["status"]) if last else "; no plan ran"
            r.end_reason = reason
            r.dialogue = [(stamp - self.start, speaker, text, interp)
                          for (stamp, speaker, text), interp in sorted(self.dialogue.items())]
            _, _, first_reports = report_figures([(t, i) for t, speaker, _, i in r.dialogue if speaker == "robot"])
            # found = reported to the operator
            r.objects_found = [o for o in self.found.values() if o.id in first_reports]
            if self.latest_map is not None:
                info = self.latest_map.info
                r.map_grid = np.asarray(self.latest_map.data, dtype=np.int8).reshape(info.height, info.width)
                r.map_resolution, r.map_origin = info.resolution, (info.origin.position.x, info.origin.position.y)
                labels = self.latest_labels
                if labels is not None and labels.info.width == info.width and labels.info.height == info.height \
                        and len(labels.labels) == info.width * info.height:
                    r.region_labels = np.asarray(labels.labels, dtype=np.int32).reshape(info.height, info.width)
            if self.latest_graph is not None:
                r.graph_nodes = [(n.id, n.centroid.x, n.centroid.y) for n in self.latest_graph.nodes]
                r.graph_edges = [(e.from_id, e.to_id) for e in self.latest_graph.edges]
        r.audio = self.spoken_reports()
        figures = write_report(r, self.report_dir)
        rospy.loginfo("%s", summary_line(figures))
        return figures

    def spoken_reports(self):
        """[(mission s, text, WAV path)] of the voice node's report utterances in this mission's dialogue (the
        folder may hold an earlier mission's too)."""
        said = [(stamp, text) for (stamp, speaker, text) in self.dialogue if speaker == "robot"]
        out = []
        try:
            lines = (self.audio_dir / "utterances.jsonl").read_text().splitlines()
        except OSError:
            return out
        for line in lines:
            try:
                entry = json.loads(line)
            except ValueError:
                continue
            stamp, text = float(entry.get("stamp", 0.0)), entry.get("text", "")
            if entry.get("kind") == "report" and any(t == text and abs(s - stamp) < 1.0 for s, t in said):
                out.append((stamp - self.start, text, str(self.audio_dir / entry.get("wav", ""))))
        return out


def main():
    rospy.init_node("mission_evaluator")
    MissionEvaluator().run()


if __name__ == "__main__":
    main()
