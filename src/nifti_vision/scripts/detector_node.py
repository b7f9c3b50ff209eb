#!/usr/bin/env python3
"""Vision detector node: the car category detector and the online fern detectors on the omnidirectional
camera; every detection becomes a bearing ray in the map frame.

In: omnicam/image_raw (sensor_msgs/Image, rgb8 or bgr8), omnicam/camera_info (equirectangular model, see
nifti_sim.camera_model), tf map -> camera frame at the image stamp.
Out: bearing_detections (nifti_msgs/BearingDetectionArray; detector "car_category" for the car detector, which
sees cars' rear, "online_ferns" with instance_id for learnt instances; each with the colour name of its box,
nifti_vision.colors), ~debug_image (sensor_msgs/Image, boxes).
Service ~learn_instance (nifti_msgs/LearnInstance): learn an instance from a box in the latest image.

Parameters (defaults): ~car_model (the package's models/car_rear_hog_svm.npz), ~car_threshold (the model's),
~rate 2.0 Hz (frames processed at most; the latest frame wins), ~map_frame map, ~tf_timeout 0.3 s,
~sync (default /sim_sync/enabled: the simulator's synchronous mode; every frame is taken, by its stamp at most
~rate, and acked on /sim_sync/ack as consumer `<name>/image`, so that the simulator waits for vision; the
transforms of a frame's stamp are waited for up to ~sync_tf_wait 3.0 wall seconds),
~seed_threshold 1.0 (disabled; below 1: a car detection this confident, not overlapping a known instance,
seeds a new fern instance that confirms it later), ~max_instances 4, ~instances_file
(nifti_vision_instances.npz, relative to ROS_HOME: learnt instances are saved on change and loaded at start;
empty: not kept), ~debug_image true.
"""
import os
import threading
import time

import cv2
import numpy as np
import rospkg
import rospy
import tf2_ros
from sensor_msgs.msg import CameraInfo, Image, RegionOfInterest

from nifti_msgs.msg import BearingDetection, BearingDetectionArray, SyncAck
from nifti_msgs.srv import LearnInstance, LearnInstanceResponse
from nifti_sim.camera_model import EquirectangularCamera
from nifti_vision.bearings import box_ray
from nifti_vision.car_detector import CarDetector
from nifti_vision.colors import box_color
from nifti_vision.online_ferns import InstanceDetectorBank, box_iou

CAR_DETECTOR = "car_category"
FERN_DETECTOR = "online_ferns"


def image_to_rgb(msg):
    if msg.encoding not in ("rgb8", "bgr8"):
        raise ValueError("image encoding %r is not rgb8 or bgr8" % msg.encoding)
    if msg.step < 3 * msg.width or len(msg.data) < msg.step * msg.height:
        raise ValueError("image data (%d bytes, step %d) too short for %d x %d" % (len(msg.data), msg.step,
                                                                                 msg.width, msg.height))
    rows = np.frombuffer(msg.data, np.uint8, count=msg.step * msg.height).reshape(msg.height, msg.step)
    rgb = np.ascontiguousarray(rows[:, :3 * msg.width].reshape(msg.height, msg.width, 3))
    return rgb[:, :, ::-1].copy() if msg.encoding == "bgr8" else rgb


class DetectorNode:
    def __init__(self):
        p = rospy.get_param
        model = p("~car_model", os.path.join(rospkg.RosPack().get_path("nifti_vision"), "models",
                                             "car_rear_hog_svm.npz"))
        self.car = CarDetector.load(model)
        self.car_threshold = float(p("~car_threshold", self.car.threshold))
        self.period = rospy.Duration(1.0 / max(0.1, float(p("~rate", 2.0))))
        self.map_frame = p("~map_frame", "map")
        self.tf_timeout = rospy.Duration(float(p("~tf_timeout", 0.3)))
        self.sync_pub = None
        if bool(p("~sync", p("/sim_sync/enabled", False))):
            self.sync_pub = rospy.Publisher("/sim_sync/ack", SyncAck, queue_size=200, latch=True)
            self.tf_timeout = rospy.Duration(0)  # simulated time stands while a frame is owed: wait in wall time
        self.sync_tf_wait = float(p("~sync_tf_wait", 3.0))
        self.seed_threshold = float(p("~seed_threshold", 1.0))
        self.max_instances = int(p("~max_instances", 4))
        self.instances_file = p("~instances_file", "nifti_vision_instances.npz")
        if self.instances_file and not os.path.isabs(self.instances_file):
            self.instances_file = os.path.join(rospkg.get_ros_home(), self.instances_file)
        self.debug = bool(p("~debug_image", True))
        self.bank = InstanceDetectorBank()
        if self.instances_file and os.path.exists(self.instances_file):
            try:
                self.bank = InstanceDetectorBank.load(self.instances_file)
                rospy.loginfo("vision: %d learnt instances loaded from %s", len(self.instance_labels()),
                              self.instances_file)
            except ValueError as error:
                rospy.logwarn("vision: %s not loaded (%s); starting without learnt instances", self.instances_file,
                              error)

        self.lock = threading.Lock()
        self.latest = None  # the newest image message not yet processed
        self.last_image = None  # (rgb, header) of the last processed frame, for learn_instance
        self.camera = None
        self.last_processed = rospy.Time(0)
        self.tf_buffer = tf2_ros.Buffer()
        tf2_ros.TransformListener(self.tf_buffer)
        self.pub = rospy.Publisher("bearing_detections", BearingDetectionArray, queue_size=5)
        self.debug_pub = rospy.Publisher("~debug_image", Image, queue_size=1)
        rospy.Subscriber("omnicam/camera_info", CameraInfo, self.on_info, queue_size=1)
        rospy.Subscriber("omnicam/image_raw", Image, self.on_image, queue_size=1, buff_size=2 ** 22)
        rospy.Service("~learn_instance", LearnInstance, self.learn_instance)
        if self.sync_pub is not None:
            self.ack_image(rospy.Time(0))  # a consumer of the simulator's images from the start
        threading.Thread(target=self.worker, daemon=True).start()
        rospy.loginfo("vision: car model %s (threshold %.2f), %d learnt instances", model, self.car_threshold,
                      len(self.instance_labels()))

    def instance_labels(self):
        return {instance_id: detector.label for instance_id, detector in self.bank.detectors.items()}

    def on_info(self, msg):
        try:
            camera = EquirectangularCamera.from_intrinsics(msg.width, msg.height, msg.distortion_model, msg.K)
        except ValueError as error:
            rospy.logwarn_throttle(10, "vision: camera_info rejected: %s", error)
            return
        self.camera = camera

    def on_image(self, msg):
        with self.lock:
            self.latest = msg

    def worker(self):
        while not rospy.is_shutdown():
            with self.lock:
                msg, self.latest = self.latest, None
            if msg is None:
                if self.sync_pub is not None:
                    time.sleep(0.005)  # the clock stands until a frame comes: wait on the wall clock
                else:
                    rospy.sleep(0.02)
                continue
            try:
                if msg.header.stamp - self.last_processed >= self.period:
                    self.last_processed = msg.header.stamp
                    self.process(msg)
            except ValueError as error:
                rospy.logwarn_throttle(10, "vision: frame skipped: %s", error)
            finally:
                self.ack_image(msg.header.stamp)

    def ack_image(self, stamp):
        """Synchronous mode: the frame stamped `stamp` is done (processed, or left out by ~rate)."""
        if self.sync_pub is not None:
            self.sync_pub.publish(SyncAck(participant=rospy.get_name() + "/image", stamp=stamp, period=0.0,
                                          product="image"))

    def camera_pose(self, header):
        if self.sync_pub is not None:  # the frame is in hand; the transforms of its stamp may still be on their way
            deadline = time.monotonic() + self.sync_tf_wait
            while (not self.tf_buffer.can_transform(self.map_frame, header.frame_id, header.stamp) and
                   time.monotonic() < deadline and not rospy.is_shutdown()):
                time.sleep(0.0005)
        t = self.tf_buffer.lookup_transform(self.map_frame, header.frame_id, header.stamp, self.tf_timeout)
        tr, q = t.transform.translation, t.transform.rotation
        return (tr.x, tr.y, tr.z), (q.x, q.y, q.z, q.w)

    def process(self, msg):
        camera = self.camera
        if camera is None:
            rospy.logwarn_throttle(10, "vision: no camera_info yet")
            return
        rgb = image_to_rgb(msg)
        if rgb.shape[:2] != (camera.height, camera.width):
            raise ValueError("image %d x %d does not match camera_info %d x %d" % (
                msg.width, msg.height, camera.width, camera.height))
        try:
            position, rotation = self.camera_pose(msg.header)
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException) as error:
            rospy.logwarn_throttle(10, "vision: no %s -> %s pose at the image stamp: %s", self.map_frame,
                                   msg.header.frame_id, error)
            return
        cars = self.car.detect(rgb, threshold=self.car_threshold)
        with self.lock:
            self.last_image = (rgb, msg.header)
            instances = self.bank.process(rgb) if self.instance_labels() else {}
            labels = self.instance_labels()
        out = BearingDetectionArray()
        out.header.stamp, out.header.frame_id = msg.header.stamp, self.map_frame
        for det in cars:
            out.detections.append(self.bearing(camera, rgb, (det.x, det.y, det.w, det.h), det.score, "car",
                                               CAR_DETECTOR, "", position, rotation, msg.header))
        for instance_id, found in instances.items():
            for box, confidence in found:
                out.detections.append(self.bearing(camera, rgb, box, confidence, labels[instance_id],
                                                   FERN_DETECTOR, instance_id, position, rotation, msg.header))
        self.seed_instances(rgb, cars, instances)
        self.pub.publish(out)
        if self.debug and self.debug_pub.get_num_connections():
            self.debug_pub.publish(self.debug_image(rgb, out, msg.header))

    def bearing(self, camera, rgb, box, confidence, label, detector, instance_id, position, rotation, header):
        origin, direction = box_ray(camera, box, position, rotation)
        det = BearingDetection(label=label, detector=detector, instance_id=instance_id,
                               confidence=float(np.clip(confidence, 0.0, 1.0)), color=box_color(rgb, box))
        det.header.stamp, det.header.frame_id = header.stamp, self.map_frame
        det.origin.x, det.origin.y, det.origin.z = origin
        det.direction.x, det.direction.y, det.direction.z = direction
        x, y, w, h = (int(round(v)) for v in box)
        det.box = RegionOfInterest(x_offset=max(0, x), y_offset=max(0, y), width=max(1, w), height=max(1, h))
        return det

    def seed_instances(self, rgb, cars, instances):
        if self.seed_threshold >= 1.0:
            return
        known = [box for found in instances.values() for box, _ in found]
        for det in cars:
            if det.score < self.seed_threshold or len(self.instance_labels()) >= self.max_instances:
                continue
            box = (det.x, det.y, det.w, det.h)
            if known and box_iou(np.asarray(known, float), box, width=rgb.shape[1]).max() > 0.2:
                continue
            instance_id = self.next_instance_id("car")
            try:
                with self.lock:
                    self.bank.learn(instance_id, "car", rgb, tuple(int(round(v)) for v in box))
            except ValueError as error:
                rospy.logdebug("vision: no instance seeded from %s: %s", box, error)
                continue
            rospy.loginfo("vision: learnt %s from a car detection (score %.2f)", instance_id, det.score)
            known.append(box)
            self.save_instances()

    def next_instance_id(self, label):
        labels = self.instance_labels()
        n = 1
        while "%s_instance_%d" % (label, n) in labels:
            n += 1
        return "%s_instance_%d" % (label, n)

    def save_instances(self):
        if not self.instances_file:
            return
        try:
            with self.lock:
                self.bank.save(self.instances_file)
        except OSError as error:
            rospy.logwarn_throttle(30, "vision: learnt instances not saved to %s: %s", self.instances_file, error)

    def learn_instance(self, req):
        label = req.label.strip()
        if not label:
            return LearnInstanceResponse(success=False, message="a label is needed (e.g. container)")
        with self.lock:
            if self.last_image is None:
                return LearnInstanceResponse(success=False, message="no camera image processed yet")
            rgb, _ = self.last_image
            if len(self.instance_labels()) >= self.max_instances and req.instance_id not in self.instance_labels():
                return LearnInstanceResponse(success=False, message="already %d instances (~max_instances)"
                                             % self.max_instances)
        instance_id = req.instance_id.strip() or self.next_instance_id(label)
        box = (req.box.x_offset, req.box.y_offset, req.box.width, req.box.height)
        try:
            with self.lock:
                self.bank.learn(instance_id, label, rgb, box)
        except ValueError as error:
            return LearnInstanceResponse(success=False, message=str(error))
        self.save_instances()
        rospy.loginfo("vision: learnt %s (%s) from box %s", instance_id, label, box)
        return LearnInstanceResponse(success=True, instance_id=instance_id, message="learnt")

    def debug_image(self, rgb, detections, header):
        canvas = np.ascontiguousarray(rgb.copy())
        for det in detections.detections:
            colour = (255, 64, 0) if det.detector == CAR_DETECTOR else (0, 200, 255)
            x, y, w, h = det.box.x_offset, det.box.y_offset, det.box.width, det.box.height
            for shift in (0, -canvas.shape[1]):  # boxes over the seam are drawn on both sides
                cv2.rectangle(canvas, (x + shift, y), (x + shift + w, y + h), colour, 2)
                cv2.putText(canvas, "%s %.2f" % (det.instance_id or det.label, det.confidence),
                            (x + shift, max(10, y - 4)), cv2.FONT_HERSHEY_SIMPLEX, 0.4, colour, 1)
        msg = Image(header=header, height=canvas.shape[0], width=canvas.shape[1], encoding="rgb8",
                    step=3 * canvas.shape[1], data=canvas.tobytes())
        return msg


def main():
    rospy.init_node("vision")
    DetectorNode()
    rospy.spin()


if __name__ == "__main__":
    main()
