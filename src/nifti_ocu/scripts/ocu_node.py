#!/usr/bin/env python3
"""OCU node: the Operator Control Unit's web server (nifti_ocu.OcuServer) as a thin ROS layer.

Open the URL it logs ("OCU: open http://127.0.0.1:8080/?token=..."); every request needs that token.
In: `map` (nav_msgs/OccupancyGrid), `region_labels` (nifti_msgs/RegionLabelMap), `planner_graph` and
`topological_graph` (nifti_msgs/TopologicalGraph; the planner graph, with approach nodes, once it exists),
`localized_objects` (nifti_msgs/LocalizedObjectArray), `nav/path` (nav_msgs/Path), `nav/frontiers`
(visualization_msgs/MarkerArray), `omnicam/image_raw` (sensor_msgs/Image), `bearing_detections`
(nifti_msgs/BearingDetectionArray), `planner/plan` (nifti_msgs/Plan), `planner/history` (nifti_msgs/PlanHistory),
`dialogue/history` (nifti_msgs/DialogueHistory), `odom` (nav_msgs/Odometry: speed), tf map_frame -> base_frame.
Out: `dialogue/operator` (nifti_msgs/OperatorTurn: typed and recognized utterances, map clicks, buttons),
`halt` (std_msgs/Empty: the Stop button halts the robot at once, before its "stop" reaches the dialogue).
Services used: `planner/status` (components, queued tasks), `planner/direct` (direct control moves),
`speech/recognize` (nifti_msgs/Recognize: the page's push-to-talk audio).
Parameters: every field of nifti_ocu.OcuParams as ~<name> (documented there and in the README).
"""
import asyncio
import concurrent.futures
import math
import os
import threading

import rospkg
import rospy
import tf2_ros
from geometry_msgs.msg import PointStamped
from nav_msgs.msg import OccupancyGrid, Odometry, Path
from rospy.numpy_msg import numpy_msg
from sensor_msgs.msg import Image
from std_msgs.msg import Empty
from visualization_msgs.msg import MarkerArray

from nifti_msgs.msg import (BearingDetectionArray, DialogueHistory, LocalizedObjectArray, OperatorTurn, Plan,
                            PlanHistory, RegionLabelMap, TaskRequest, TopologicalGraph)
from nifti_msgs.srv import GetPlannerStatus, PostTask, Recognize
from nifti_ocu import (GridGeometry, Hub, OcuParams, OcuServer, RateLimiter, TileLayer, Trail, detection_boxes,
                       encode_jpeg, image_array, new_token, occupancy_image, pack)
from nifti_ocu import convert
from nifti_toposeg.colors import label_image_rgba

BUTTON_UTTERANCES = {"explore": "explore the area", "stop": "stop", "resume": "resume"}


def geometry_of(info):
    q = info.origin.orientation
    return GridGeometry(int(info.width), int(info.height), float(info.resolution),
                        (info.origin.position.x, info.origin.position.y, convert.yaw_of(q)))


class OcuNode:
    def __init__(self, params, loop):
        self.params, self.loop = params, loop
        self.hub = Hub()
        self.lock = threading.Lock()
        self.map_layer = TileLayer("map", params.tile_size)
        self.region_layer = TileLayer("regions", params.tile_size)
        self.trail = Trail(params.trail_step, params.trail_max)
        self.camera_limiter = RateLimiter(params.camera_rate)
        self.objects = []
        self.detections = (None, [])          # (stamp, detection dicts)
        self.have_planner_graph = False
        self.current_plan, self.queued, self.history = None, [], []
        self.speed = (0.0, 0.0)
        self.executor = concurrent.futures.ThreadPoolExecutor(max_workers=4, thread_name_prefix="ocu")
        self.tf_buffer = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)

        self.operator_pub = rospy.Publisher("dialogue/operator", OperatorTurn, queue_size=10)
        self.halt_pub = rospy.Publisher("halt", Empty, queue_size=1)
        self.status_srv = rospy.ServiceProxy("planner/status", GetPlannerStatus)
        self.direct_srv = rospy.ServiceProxy("planner/direct", PostTask)
        self.recognize_srv = rospy.ServiceProxy("speech/recognize", Recognize)
        rospy.Subscriber("map", numpy_msg(OccupancyGrid), self.on_map, queue_size=1, buff_size=1 << 24)
        rospy.Subscriber("region_labels", numpy_msg(RegionLabelMap), self.on_labels, queue_size=1, buff_size=1 << 24)
        rospy.Subscriber("planner_graph", TopologicalGraph, self.on_graph, callback_args=True, queue_size=1)
        rospy.Subscriber("topological_graph", TopologicalGraph, self.on_graph, callback_args=False, queue_size=1)
        rospy.Subscriber("localized_objects", LocalizedObjectArray, self.on_objects, queue_size=1)
        rospy.Subscriber("nav/path", Path, self.on_path, queue_size=1)
        rospy.Subscriber("nav/frontiers", MarkerArray, self.on_frontiers, queue_size=1)
        rospy.Subscriber("omnicam/image_raw", Image, self.on_image, queue_size=1, buff_size=1 << 22)
        rospy.Subscriber("bearing_detections", BearingDetectionArray, self.on_detections, queue_size=5)
        rospy.Subscriber("planner/plan", Plan, self.on_plan, queue_size=20)
        rospy.Subscriber("planner/history", PlanHistory, self.on_history, queue_size=1)
        rospy.Subscriber("dialogue/history", DialogueHistory, self.on_dialogue, queue_size=1)
        rospy.Subscriber("odom", Odometry, self.on_odom, queue_size=1)
        rospy.Timer(rospy.Duration(1.0 / params.pose_rate), self.publish_pose)
        rospy.Timer(rospy.Duration(params.status_period), self.poll_status)

    def push(self, key, message):
        """Hand a message to the hub on the asyncio loop (ROS callbacks run in rospy's threads)."""
        self.call_on_loop(self.hub.publish, key, message)

    def call_on_loop(self, function, *args):
        try:
            self.loop.call_soon_threadsafe(function, *args)
        except RuntimeError:  # the loop is closed: the node is shutting down
            pass

    # --- map layers ---------------------------------------------------------------------------------
    def _push_layer(self, layer, image, info):
        geometry = geometry_of(info)
        reset, tiles = layer.update(image, geometry)
        if reset or tiles:
            self.call_on_loop(self.hub.publish_layer, layer.name, layer.info(), tiles, reset)

    def on_map(self, msg):
        try:
            image = occupancy_image(msg.data, msg.info.width, msg.info.height)
            self._push_layer(self.map_layer, image, msg.info)
        except ValueError as error:
            rospy.logwarn_throttle(10.0, "OCU: map not shown: %s" % error)

    def on_labels(self, msg):
        try:
            labels = msg.labels.reshape(msg.info.height, msg.info.width)
            self._push_layer(self.region_layer, label_image_rgba(labels, self.params.region_alpha), msg.info)
        except ValueError as error:
            rospy.logwarn_throttle(10.0, "OCU: region labels not shown: %s" % error)

    # --- world state --------------------------------------------------------------------------------
    def on_graph(self, msg, is_planner_graph):
        if is_planner_graph:
            self.have_planner_graph = True
        elif self.have_planner_graph:
            return
        self.push("graph", convert.graph_message(msg))

    def on_objects(self, msg):
        objects = convert.object_dicts(msg.objects, self.params.object_sizes)
        with self.lock:
            self.objects = objects
        self.push("objects", {"type": "objects", "objects": objects})

    def on_path(self, msg):
        self.push("path", {"type": "path", "points": convert.path_points(msg.poses)})

    def on_frontiers(self, msg):
        self.push("frontiers", {"type": "frontiers", "points": convert.frontier_points(msg.markers)})

    def on_odom(self, msg):
        self.speed = (msg.twist.twist.linear.x, msg.twist.twist.angular.z)

    def publish_pose(self, _event):
        try:
            t = self.tf_buffer.lookup_transform(self.params.map_frame, self.params.base_frame, rospy.Time(0))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
            return
        x, y = t.transform.translation.x, t.transform.translation.y
        linear, angular = self.speed
        self.push("pose", {"type": "pose", "x": round(x, 3), "y": round(y, 3),
                           "yaw": round(convert.yaw_of(t.transform.rotation), 4), "linear": round(linear, 3),
                           "angular": round(angular, 3), "stamp": t.header.stamp.to_sec()})
        if self.trail.add(x, y):
            self.push("trail", self.trail.message())

    # --- camera -------------------------------------------------------------------------------------
    def on_detections(self, msg):
        with self.lock:
            self.detections = (msg.header.stamp.to_sec(), convert.detection_dicts(msg.detections))

    def on_image(self, msg):
        if not self.camera_limiter.ready(rospy.get_time()):
            return
        try:
            image = image_array(msg.encoding, msg.height, msg.width, msg.step, msg.data)
        except ValueError as error:
            rospy.logwarn_throttle(10.0, "OCU: camera image not shown: %s" % error)
            return
        jpeg, scale = encode_jpeg(image, self.params.camera_max_width, self.params.jpeg_quality)
        stamp = msg.header.stamp.to_sec()
        with self.lock:
            detected_at, detections = self.detections
            objects = list(self.objects)
        fresh = detected_at is not None and abs(stamp - detected_at) <= self.params.detection_max_age
        boxes = detection_boxes(detections, objects, scale, self.params.match_distance) if fresh else []
        header = {"type": "camera", "stamp": stamp, "width": int(round(msg.width * scale)),
                  "height": int(round(msg.height * scale)), "source_width": msg.width,
                  "source_height": msg.height, "detections": boxes}
        self.push("camera", pack(header, jpeg))

    # --- plans, dialogue, status --------------------------------------------------------------------
    def _push_plans(self):
        with self.lock:
            message = convert.plans_message(self.current_plan, self.queued, self.history)
        self.push("plan", message)

    def on_plan(self, msg):
        plan = convert.plan_dict(msg)
        with self.lock:
            if plan["status"] in ("pending", "running"):
                self.current_plan = plan
            elif self.current_plan is not None and self.current_plan["id"] == plan["id"]:
                self.current_plan = None
            self.queued = [q for q in self.queued if q["id"] != plan["id"] or plan["status"] == "pending"]
        self._push_plans()

    def on_history(self, msg):
        with self.lock:
            self.history = [convert.plan_dict(p) for p in msg.plans]
        self._push_plans()

    def on_dialogue(self, msg):
        self.push("dialogue", convert.dialogue_message(msg))

    def poll_status(self, _event):
        try:
            status = self.status_srv()
        except (rospy.ServiceException, rospy.ROSException):
            self.push("status", convert.status_message({}, False, abs(self.speed[0])))
            return
        components = {kv.key: kv.value for kv in status.components}
        with self.lock:
            self.current_plan = convert.plan_dict(status.current) if status.has_current else None
            self.queued = [convert.plan_dict(p) for p in status.queued]
        self._push_plans()
        self.push("status", convert.status_message(components, True, abs(self.speed[0])))

    # --- commands from the page ---------------------------------------------------------------------
    async def handle(self, command, reply):
        if command.type == "button" and command.name == "stop":
            self.halt_pub.publish(Empty())  # no queue behind other commands: the robot stops now
        return await self.loop.run_in_executor(self.executor, self.execute, command, reply)

    def execute(self, command, reply):
        """Runs in a worker thread: the command as ROS calls. Returns (ok, reason)."""
        if command.type == "say":
            return self.operator_turn(command.text, OperatorTurn.SOURCE_TEXT, command.point, command.object_id)
        if command.type == "click":
            return self.operator_turn("", OperatorTurn.SOURCE_TEXT, command.point, "")
        if command.type == "button":
            return self.operator_turn(BUTTON_UTTERANCES[command.name], OperatorTurn.SOURCE_TEXT, None, "")
        if command.type == "direct":
            return self.direct(command.direction)
        if command.type == "recognize":
            return self.recognize(command, reply)
        return False, "unknown command %s" % command.type

    def operator_turn(self, text, source, point, object_id):
        msg = OperatorTurn(text=text, source=source, selected_object_id=object_id or "")
        msg.header.stamp = rospy.Time.now()
        if point is not None:
            msg.has_point = True
            msg.point = PointStamped()
            msg.point.header.frame_id = self.params.map_frame
            msg.point.header.stamp = msg.header.stamp
            msg.point.point.x, msg.point.point.y = point
        self.operator_pub.publish(msg)
        return True, ""

    def direct(self, direction):
        try:
            self.direct_srv.wait_for_service(self.params.service_timeout)
            answer = self.direct_srv(TaskRequest(task="move", arguments=[direction, "%g" % self.params.direct_step_m]))
        except (rospy.ServiceException, rospy.ROSException) as error:
            return False, "direct control is not available: %s" % error
        return answer.accepted, answer.reason

    def recognize(self, command, reply):
        try:
            self.recognize_srv.wait_for_service(self.params.service_timeout)
            result = self.recognize_srv(wav=command.audio)
        except (rospy.ServiceException, rospy.ROSException) as error:
            return False, "speech recognition is not available: %s" % error
        reply({"type": "recognized", "id": command.id, "text": result.text,
               "confidence": round(float(result.confidence), 3), "accepted": bool(result.accepted),
               "message": result.message})
        if not result.success:
            return False, result.message
        if not result.accepted:
            return True, "not understood well enough to act on"
        return self.operator_turn(result.text, OperatorTurn.SOURCE_SPEECH, command.point, command.object_id)


def main():
    rospy.init_node("ocu", disable_signals=True)
    params = OcuParams.from_getter(lambda name, default: rospy.get_param("~" + name, default))
    token = params.token or new_token()
    web_dir = params.web_dir or os.path.join(rospkg.RosPack().get_path("nifti_ocu"), "web")
    loop = asyncio.new_event_loop()
    asyncio.set_event_loop(loop)
    node = OcuNode(params, loop)
    hello = {"map_frame": params.map_frame, "click_grace_s": params.click_grace_s,
             "direct_step_m": params.direct_step_m, "max_text": params.max_text}
    server = OcuServer(node.hub, node, token, web_dir, hello, rate=params.rate_limit, burst=params.rate_burst,
                       send_timeout=params.send_timeout, max_text=params.max_text, log=rospy.logwarn)
    try:
        loop.run_until_complete(server.start(params.host, params.port))
    except OSError as error:
        rospy.logfatal("OCU: cannot serve on %s:%d: %s (set ~port or ~host)", params.host, params.port, error)
        raise SystemExit(1)
    shown_host = "127.0.0.1" if params.host in ("0.0.0.0", "") else params.host
    rospy.loginfo("OCU: open http://%s:%d/?token=%s", shown_host, params.port, token)
    rospy.on_shutdown(lambda: loop.call_soon_threadsafe(loop.stop))
    try:
        loop.run_forever()
    except KeyboardInterrupt:
        pass
    finally:
        rospy.signal_shutdown("OCU stopped")
        loop.run_until_complete(server.stop())
        node.executor.shutdown(wait=False)


if __name__ == "__main__":
    main()
