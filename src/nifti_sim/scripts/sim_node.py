#!/usr/bin/env python3
"""ROS adapter of the NIFTi simulator: publishes /clock, /odom + tf, /scan, /omnicam/image_raw and
camera_info, /collision and /ground_truth/*; drives on /cmd_vel. All tuning comes from private parameters
(see the package README for the table)."""
import math
import threading
import time

import rospy
import tf2_ros
from diagnostic_msgs.msg import KeyValue
from geometry_msgs.msg import Quaternion, TransformStamped, Twist
from nav_msgs.msg import MapMetaData, OccupancyGrid, Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, Image, LaserScan
from visualization_msgs.msg import Marker, MarkerArray

from nifti_msgs.msg import Collision, LocalizedObject, LocalizedObjectArray, SyncAck
from nifti_sim.camera_model import DISTORTION_MODEL, EquirectangularCamera
from nifti_sim.motion import DriveLimits
from nifti_sim.simulator import CameraConfig, LaserConfig, Simulator
from nifti_sim.sync import Barrier
from nifti_sim.world import WorldError, load_world


def quaternion_from_yaw(yaw):
    return Quaternion(0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))


def positive(name, default):
    value = float(rospy.get_param("~" + name, default))
    if not (math.isfinite(value) and value > 0):
        raise ValueError("parameter ~%s must be a positive number, got %r" % (name, value))
    return value


class SimNode:
    def __init__(self):
        self.world = load_world(rospy.get_param("~world", "tunnel_accident"))
        self.rate = float(rospy.get_param("~rate", 1.0))
        if not (math.isfinite(self.rate) and self.rate >= 0):
            raise ValueError("parameter ~rate must be >= 0 (0 = synchronous, as fast as the stack allows), got %r"
                             % self.rate)
        self.step = positive("step", 0.02)
        self.scan_period = 1.0 / positive("scan_rate", 10.0)
        self.camera_period = 1.0 / positive("camera_rate", 5.0)
        self.frames = {k: rospy.get_param("~%s_frame" % k, d) for k, d in
                       (("odom", "odom"), ("base", "base_link"), ("laser", "laser"), ("camera", "omnicam"),
                        ("world", "world"))}
        self.publish_world_tf = bool(rospy.get_param("~publish_world_tf", False))
        self.start_time = float(rospy.get_param("~start_time", 1.0))

        limits = DriveLimits(positive("max_linear_speed", 1.0), positive("max_angular_speed", 1.5),
                             positive("max_linear_accel", 1.0), positive("max_angular_accel", 3.0))
        laser_mount = rospy.get_param("~laser_mount", [0.2, 0.0, 0.3])
        laser = LaserConfig(*[float(v) for v in laser_mount],
                            field_of_view=math.radians(positive("laser_fov_deg", 180.0)),
                            angular_resolution=math.radians(positive("laser_resolution_deg", 0.5)),
                            range_min=positive("laser_range_min", 0.05), range_max=positive("laser_range_max", 30.0),
                            range_noise=float(rospy.get_param("~laser_range_noise", 0.01)))
        camera_mount = rospy.get_param("~camera_mount", [0.0, 0.0, 0.8])
        camera = CameraConfig(*[float(v) for v in camera_mount], wall_height=positive("wall_height", 3.0),
                              pixel_noise=float(rospy.get_param("~pixel_noise", 3.0)),
                              light_variation=float(rospy.get_param("~light_variation", 0.06)))
        self.camera_model = EquirectangularCamera(
            int(rospy.get_param("~image_width", 1024)), int(rospy.get_param("~image_height", 256)),
            math.radians(float(rospy.get_param("~elevation_min_deg", -45.0))),
            math.radians(float(rospy.get_param("~elevation_max_deg", 45.0))))
        self.sim = Simulator(self.world, limits, robot_radius=positive("robot_radius", 0.35),
                             odometry_alphas=rospy.get_param("~odometry_alphas", [0.02, 0.01, 0.02, 0.01]),
                             seed=int(rospy.get_param("~seed", 0)), laser=laser, camera=camera,
                             camera_model=self.camera_model, command_timeout=positive("cmd_timeout", 0.5))
        self.lock = threading.Lock()

        self.clock_pub = rospy.Publisher("/clock", Clock, queue_size=10)
        self.odom_pub = rospy.Publisher("odom", Odometry, queue_size=10)
        self.scan_pub = rospy.Publisher("scan", LaserScan, queue_size=5)
        self.image_pub = rospy.Publisher("omnicam/image_raw", Image, queue_size=2)
        self.info_pub = rospy.Publisher("omnicam/camera_info", CameraInfo, queue_size=2)
        self.collision_pub = rospy.Publisher("collision", Collision, queue_size=10)
        self.truth_pub = rospy.Publisher("ground_truth/odom", Odometry, queue_size=10)
        self.truth_objects_pub = rospy.Publisher("ground_truth/objects", LocalizedObjectArray, queue_size=1, latch=True)
        self.truth_markers_pub = rospy.Publisher("ground_truth/markers", MarkerArray, queue_size=1, latch=True)
        self.truth_map_pub = rospy.Publisher("ground_truth/map", OccupancyGrid, queue_size=1, latch=True)
        self.tf = tf2_ros.TransformBroadcaster()
        self.static_tf = tf2_ros.StaticTransformBroadcaster()
        # Synchronous mode (rate 0): participants ack on /sim_sync/ack (README, "Synchronous stepping"); the
        # simulator itself consumes the commands nav announces, so that each step uses the command of its cycle.
        self.barrier = Barrier(positive("sync_timeout", 5.0))
        self.command_consumer = rospy.get_name() + "/cmd_vel"
        if self.rate == 0:
            self.consume_commands()
        rospy.Subscriber("cmd_vel", Twist, self.on_cmd_vel, queue_size=20)
        self.sync_expect = [n for n in str(rospy.get_param("~sync_expect", "")).replace(",", " ").split() if n]
        self.sync_startup_timeout = positive("sync_startup_timeout", 120.0)
        self._clock_sent = -math.inf
        self.last_scan = self.last_image = None
        if self.rate == 0:
            rospy.Subscriber("/sim_sync/ack", SyncAck, self.on_sync_ack, queue_size=1000)
        self._last_bad_command = -math.inf
        rospy.loginfo("nifti_sim: world '%s' (%s), %.0f x %.0f m, %d objects, rate %s", self.world.name,
                      self.world.path, *self.world.size_m, len(self.world.objects),
                      "synchronous" if self.rate == 0 else "%gx" % self.rate)

    # --- input ----------------------------------------------------------------------------------------
    def on_cmd_vel(self, msg):
        with self.lock:
            accepted = self.sim.set_command(msg.linear.x, msg.angular.z)
            if self.rate == 0:
                if self.command_consumer in self.barrier.participants:
                    self.barrier.took_one(self.command_consumer)
                else:  # dropped after a timeout: take part again from the next command announced
                    self.consume_commands()
        if not accepted and time.monotonic() - self._last_bad_command > 2.0:
            self._last_bad_command = time.monotonic()
            rospy.logwarn("nifti_sim: ignoring cmd_vel with non-finite velocity (linear.x=%r, angular.z=%r)",
                          msg.linear.x, msg.angular.z)

    def consume_commands(self):
        """Synchronous mode: join the barrier as the counting consumer of the commands nav announces."""
        self.barrier.ack(self.command_consumer, 0.0, 0.0, product="cmd_vel", counted=True)

    def on_sync_ack(self, msg):
        with self.lock:
            if msg.published:
                self.barrier.published(msg.product, msg.stamp.to_sec())
                return
            change = self.barrier.ack(msg.participant, msg.stamp.to_sec(), msg.period, msg.leaving, msg.product)
        if change:
            rospy.loginfo("nifti_sim: sync participant %s %s (%s)", msg.participant, change,
                          "every %s" % (msg.product or "scan") if msg.period == 0 else "period %.3f s" % msg.period)

    def wait_for_stack(self, now):
        """Synchronous mode: block until every participant lets the simulator step on from `now`. A scan or
        image still not acked after a second is sent again (a subscriber that connected late missed it)."""
        resent = time.monotonic()
        while not rospy.is_shutdown():
            with self.lock:
                waiting, dropped = self.barrier.blocking(now, time.monotonic())
            for name in dropped:
                rospy.logerr("nifti_sim: sync participant %s did not ack for %.1f s: dropped from the barrier "
                             "(it joins again with its next ack)", name, self.barrier.timeout)
            if not waiting:
                return
            self.repeat_clock()
            if time.monotonic() - resent > 1.0:
                resent = time.monotonic()
                with self.lock:
                    products = self.barrier.awaited_products(waiting)
                if "scan" in products and self.last_scan is not None:
                    self.scan_pub.publish(self.last_scan)
                if "image" in products and self.last_image is not None:
                    self.info_pub.publish(self.last_image[1])
                    self.image_pub.publish(self.last_image[0])
            time.sleep(0.0005)

    def repeat_clock(self):
        """While the simulator waits, /clock is repeated, so that nodes that start now learn the time."""
        now = time.monotonic()
        if now - self._clock_sent > 0.1:
            self.clock_pub.publish(Clock(clock=self.stamp()))
            self._clock_sent = now

    def wait_for_participants(self):
        """Synchronous mode: before the first step, wait for the expected participants' first acks."""
        deadline = time.monotonic() + self.sync_startup_timeout
        while not rospy.is_shutdown() and time.monotonic() < deadline:
            with self.lock:
                missing = [n for n in self.sync_expect if n not in self.barrier.participants]
            if not missing:
                return
            self.repeat_clock()
            time.sleep(0.05)
        rospy.logerr("nifti_sim: sync participants %s did not join within %.0f s; stepping without them",
                     ", ".join(missing), self.sync_startup_timeout)

    # --- output ---------------------------------------------------------------------------------------
    def stamp(self):
        return rospy.Time.from_sec(self.start_time + self.sim.time)

    def transform(self, parent, child, x, y, z, yaw, stamp):
        t = TransformStamped()
        t.header.stamp = stamp
        t.header.frame_id = parent
        t.child_frame_id = child
        t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = x, y, z
        t.transform.rotation = quaternion_from_yaw(yaw)
        return t

    def odometry(self, frame, pose, stamp):
        msg = Odometry()
        msg.header.stamp = stamp
        msg.header.frame_id = frame
        msg.child_frame_id = self.frames["base"]
        msg.pose.pose.position.x, msg.pose.pose.position.y = pose[0], pose[1]
        msg.pose.pose.orientation = quaternion_from_yaw(pose[2])
        msg.twist.twist.linear.x, msg.twist.twist.angular.z = self.sim.velocity
        return msg

    def publish_static(self):
        stamp = self.stamp()
        laser, camera = self.sim.laser, self.sim.camera
        self.static_tf.sendTransform([
            self.transform(self.frames["base"], self.frames["laser"], laser.x, laser.y, laser.z, 0.0, stamp),
            self.transform(self.frames["base"], self.frames["camera"], camera.x, camera.y, camera.z, 0.0, stamp),
        ])
        self.publish_ground_truth_world(stamp)

    def publish_ground_truth_world(self, stamp):
        world_frame = self.frames["world"]
        objects = LocalizedObjectArray()
        objects.header.stamp, objects.header.frame_id = stamp, world_frame
        markers = MarkerArray()
        for i, obj in enumerate(self.world.objects):
            length, width, height = obj.dimensions
            o = LocalizedObject()
            o.header = objects.header
            o.id, o.label, o.support, o.confidence = obj.id, obj.object_class, 0, 1.0
            o.pose.position.x, o.pose.position.y, o.pose.position.z = obj.x, obj.y, height / 2
            o.pose.orientation = quaternion_from_yaw(obj.yaw)
            o.attributes = [KeyValue("color", obj.color), KeyValue("size", "%g %g %g" % obj.dimensions)]
            objects.objects.append(o)
            m = Marker()
            m.header = objects.header
            m.ns, m.id, m.type, m.action = "ground_truth_objects", i, Marker.CUBE, Marker.ADD
            m.pose = o.pose
            m.scale.x, m.scale.y, m.scale.z = length, width, height
            r, g, b = obj.rgb
            m.color.r, m.color.g, m.color.b, m.color.a = r / 255.0, g / 255.0, b / 255.0, 0.8
            markers.markers.append(m)
            label = Marker()
            label.header, label.ns, label.id = objects.header, "ground_truth_labels", i
            label.type, label.action, label.text = Marker.TEXT_VIEW_FACING, Marker.ADD, obj.id
            label.pose.position.x, label.pose.position.y, label.pose.position.z = obj.x, obj.y, height + 0.6
            label.pose.orientation.w = 1.0
            label.scale.z, label.color.r, label.color.g, label.color.b, label.color.a = 0.8, 1.0, 1.0, 1.0, 1.0
            markers.markers.append(label)
        self.truth_objects_pub.publish(objects)
        self.truth_markers_pub.publish(markers)

        grid = OccupancyGrid()
        grid.header.stamp, grid.header.frame_id = stamp, world_frame
        rows, cols = self.world.occupied.shape
        ox, oy, oyaw = self.world.origin
        grid.info = MapMetaData(map_load_time=stamp, resolution=self.world.resolution, width=cols, height=rows)
        grid.info.origin.position.x, grid.info.origin.position.y = ox, oy
        grid.info.origin.orientation = quaternion_from_yaw(oyaw)
        grid.data = (self.world.occupied[::-1].astype("int8") * 100).ravel().tolist()
        self.truth_map_pub.publish(grid)

    def publish_scan(self, stamp):
        with self.lock:
            ranges = self.sim.scan()
        laser = self.sim.laser
        angles = self.sim.laser_angles()
        msg = LaserScan()
        msg.header.stamp, msg.header.frame_id = stamp, self.frames["laser"]
        msg.angle_min, msg.angle_max = float(angles[0]), float(angles[-1])
        msg.angle_increment = laser.angular_resolution
        msg.scan_time = self.scan_period
        msg.range_min, msg.range_max = laser.range_min, laser.range_max
        msg.ranges = ranges.tolist()
        self.scan_pub.publish(msg)
        self.last_scan = msg

    def publish_image(self, stamp):
        with self.lock:
            pixels = self.sim.panorama()
        cam = self.camera_model
        img = Image()
        img.header.stamp, img.header.frame_id = stamp, self.frames["camera"]
        img.height, img.width, img.encoding, img.step = cam.height, cam.width, "rgb8", cam.width * 3
        img.data = pixels.tobytes()
        info = CameraInfo()
        info.header = img.header
        info.height, info.width = cam.height, cam.width
        info.distortion_model = DISTORTION_MODEL
        info.K = cam.intrinsics()
        info.R = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
        self.info_pub.publish(info)  # before the image: a consumer needs it to take the image
        self.image_pub.publish(img)
        self.last_image = (img, info)

    def publish_motion(self, stamp):
        odom = self.sim.odom_pose
        true_pose = self.sim.true_pose
        self.odom_pub.publish(self.odometry(self.frames["odom"], odom, stamp))
        self.truth_pub.publish(self.odometry(self.frames["world"], true_pose, stamp))
        transforms = [self.transform(self.frames["odom"], self.frames["base"], odom[0], odom[1], 0.0, odom[2], stamp)]
        if self.publish_world_tf:
            # world -> odom such that world -> base_link is the true pose (standalone viewing only).
            dth = true_pose[2] - odom[2]
            c, s = math.cos(dth), math.sin(dth)
            tx = true_pose[0] - (c * odom[0] - s * odom[1])
            ty = true_pose[1] - (s * odom[0] + c * odom[1])
            transforms.append(self.transform(self.frames["world"], self.frames["odom"], tx, ty, 0.0, dth, stamp))
        self.tf.sendTransform(transforms)

    # --- main loop ------------------------------------------------------------------------------------
    def run(self):
        self.clock_pub.publish(Clock(clock=self.stamp()))
        self.publish_static()
        next_scan = next_image = 0.0
        if self.rate == 0 and self.sync_expect:
            self.wait_for_participants()
        wall_start = time.monotonic()
        while not rospy.is_shutdown():
            if self.rate == 0:
                self.wait_for_stack(self.stamp().to_sec())  # the clock as published, to the nanosecond
            with self.lock:
                collision = self.sim.step(self.step)
            stamp = self.stamp()
            self.clock_pub.publish(Clock(clock=stamp))
            self.publish_motion(stamp)
            if collision is not None:
                msg = Collision(bearing=collision.bearing, obstacle=collision.obstacle)
                msg.header.stamp, msg.header.frame_id = stamp, self.frames["base"]
                self.collision_pub.publish(msg)
            if self.sim.time + 1e-9 >= next_scan:
                next_scan += self.scan_period
                if self.rate == 0:
                    with self.lock:
                        self.barrier.scan_published(stamp.to_sec())
                self.publish_scan(stamp)
            if self.sim.time + 1e-9 >= next_image:
                next_image += self.camera_period
                if self.rate == 0:
                    with self.lock:
                        self.barrier.published("image", stamp.to_sec())
                self.publish_image(stamp)
            if self.rate > 0:
                delay = wall_start + self.sim.time / self.rate - time.monotonic()
                if delay > 0:
                    time.sleep(delay)


def main():
    rospy.init_node("nifti_sim")
    try:
        node = SimNode()
    except (WorldError, FileNotFoundError, ValueError) as exc:
        rospy.logfatal("nifti_sim: %s", exc)
        raise SystemExit(1)
    node.run()


if __name__ == "__main__":
    main()
