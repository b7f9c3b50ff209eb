#!/usr/bin/env python3
"""rostest (evaluation node): while the scripted drive runs, tf map->base_link stays within 0.3 m of the
true pose relative to the start, /map marks the driven path as known free space, and SLAM sends each
map -> odom stamp once (a repeated stamp makes tf2 warn TF_REPEATED_DATA in every listener)."""
import math
import unittest

import rospy
import rostest
import tf2_ros
from nav_msgs.msg import OccupancyGrid, Odometry
from tf2_msgs.msg import TFMessage


def yaw_of(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


def relative(origin, pose):
    dx, dy = pose[0] - origin[0], pose[1] - origin[1]
    c, s = math.cos(origin[2]), math.sin(origin[2])
    return c * dx + s * dy, -s * dx + c * dy


class SlamCheck(unittest.TestCase):
    def test_pose_error_and_map_coverage(self):
        latest = {}

        def on_truth(m):
            p = m.pose.pose
            latest["pose"] = (p.position.x, p.position.y, yaw_of(p.orientation))

        def on_odom(m):
            latest["odom"] = (m.pose.pose.position.x, m.pose.pose.position.y)

        rospy.Subscriber("/ground_truth/odom", Odometry, on_truth)
        rospy.Subscriber("/odom", Odometry, on_odom)
        map_odom_stamps = []

        def on_tf(m):
            map_odom_stamps.extend(t.header.stamp for t in m.transforms
                                   if t.header.frame_id == "map" and t.child_frame_id == "odom")

        rospy.Subscriber("/tf", TFMessage, on_tf, queue_size=1000)
        buffer = tf2_ros.Buffer()
        tf2_ros.TransformListener(buffer)
        while "pose" not in latest and not rospy.is_shutdown():
            rospy.sleep(0.1)
        start = latest["pose"]
        goal = (14.0, 3.5)  # the drive's last waypoint, in the odom frame

        errors, driven, odom = [], [], (0.0, 0.0)
        deadline = rospy.Time.now() + rospy.Duration(90.0)
        while rospy.Time.now() < deadline and not rospy.is_shutdown():
            rospy.sleep(0.5)
            expected = relative(start, latest["pose"])
            try:
                t = buffer.lookup_transform("map", "base_link", rospy.Time(0), rospy.Duration(1.0))
            except tf2_ros.TransformException:
                continue
            got = (t.transform.translation.x, t.transform.translation.y)
            errors.append(math.hypot(got[0] - expected[0], got[1] - expected[1]))
            driven.append(expected)
            odom = latest.get("odom", (0.0, 0.0))
            if math.hypot(odom[0] - goal[0], odom[1] - goal[1]) < 0.5:
                break
        self.assertGreater(len(errors), 20, "map->base_link was rarely available")
        self.assertTrue(buffer.can_transform("map", "odom", rospy.Time(0), rospy.Duration(1.0)))
        self.assertLess(max(errors), 0.3, "max pose error %.3f m" % max(errors))
        self.assertLess(math.hypot(odom[0] - goal[0], odom[1] - goal[1]), 0.5, "drive did not finish")
        self.assertGreater(math.hypot(*driven[-1]), 10.0, "the robot hardly moved")
        stamps = list(map_odom_stamps)
        repeated = sum(1 for a, b in zip(stamps, stamps[1:]) if b <= a)
        self.assertGreater(len(stamps), 50)
        self.assertEqual(repeated, 0, "%d of %d map -> odom transforms repeat or precede the stamp before them"
                         % (repeated, len(stamps)))

        grid = rospy.wait_for_message("/map", OccupancyGrid, timeout=30)
        info = grid.info
        known_free = 0
        for x, y in driven:
            col = int((x - info.origin.position.x) / info.resolution)
            row = int((y - info.origin.position.y) / info.resolution)
            inside = 0 <= col < info.width and 0 <= row < info.height
            if inside and 0 <= grid.data[row * info.width + col] < 50:
                known_free += 1
        self.assertGreater(known_free / len(driven), 0.9, "driven path mapped as free: %d of %d" % (known_free, len(driven)))


if __name__ == "__main__":
    rospy.init_node("slam_check")
    rostest.rosrun("nifti_slam", "slam_check", SlamCheck)
