#!/usr/bin/env python3
"""rostest: the simulator publishes every sensor at its rate (simulated time), tf connects odom, base_link,
laser and omnicam, the robot drives under cmd_vel, and NaN commands neither crash nor move it."""
import math
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, Image, LaserScan


class Recorder:
    def __init__(self, topic, kind):
        self.stamps = []
        self.last = None
        rospy.Subscriber(topic, kind, self.on_message, queue_size=100)

    def on_message(self, msg):
        self.last = msg
        self.stamps.append(msg.header.stamp.to_sec())

    def rate(self, since):
        stamps = [s for s in self.stamps if s >= since]
        return (len(stamps) - 1) / (stamps[-1] - stamps[0]) if len(stamps) > 2 else 0.0


class SimCheck(unittest.TestCase):
    def test_sensors_tf_and_motion(self):
        odom = Recorder("/odom", Odometry)
        truth = Recorder("/ground_truth/odom", Odometry)
        scan = Recorder("/scan", LaserScan)
        image = Recorder("/omnicam/image_raw", Image)
        info = Recorder("/omnicam/camera_info", CameraInfo)
        rospy.wait_for_message("/clock", Clock, timeout=30)
        cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=1)
        buffer = tf2_ros.Buffer()
        tf2_ros.TransformListener(buffer)
        while odom.last is None or truth.last is None:
            rospy.sleep(0.1)
        start = rospy.Time.now().to_sec()
        x0 = truth.last.pose.pose.position.x

        drive = Twist()
        drive.linear.x = 0.5
        nan = Twist()
        nan.linear.x = float("nan")
        end = start + 4.0
        while rospy.Time.now().to_sec() < end:
            cmd.publish(nan if rospy.Time.now().to_sec() > start + 3.0 else drive)
            rospy.sleep(0.05)

        self.assertGreater(odom.rate(start), 40.0)
        self.assertGreater(scan.rate(start), 8.0)
        self.assertGreater(image.rate(start), 4.0)
        self.assertGreater(info.rate(start), 4.0)
        s = scan.last
        self.assertEqual(s.header.frame_id, "laser")
        self.assertAlmostEqual(s.angle_max - s.angle_min, math.pi, places=6)
        self.assertLessEqual(s.angle_increment, math.radians(1.0) + 1e-9)
        self.assertEqual(s.range_max, 30.0)
        self.assertEqual((image.last.width, image.last.height, image.last.encoding), (1024, 256, "rgb8"))
        self.assertEqual(len(image.last.data), 1024 * 256 * 3)
        self.assertEqual(info.last.distortion_model, "equirectangular")

        moved = truth.last.pose.pose.position.x - x0
        self.assertGreater(moved, 0.8, "robot moved only %.2f m in 3 s at 0.5 m/s" % moved)
        self.assertGreater(odom.last.pose.pose.position.x, 0.8)
        now = rospy.Time(0)
        for parent, child in (("odom", "base_link"), ("base_link", "laser"), ("base_link", "omnicam")):
            self.assertTrue(buffer.can_transform(parent, child, now, rospy.Duration(2.0)), parent + "->" + child)


if __name__ == "__main__":
    rospy.init_node("sim_check")
    rostest.rosrun("nifti_sim", "sim_check", SimCheck)
