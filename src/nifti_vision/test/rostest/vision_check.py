#!/usr/bin/env python3
"""rostest (evaluation node): sim + SLAM + vision in tunnel_accident. While a scripted drive passes behind the
first crashed cars, every car whose rear the robot saw (within ~max_view_range, facing the camera within 60
degrees, in line of sight, in at least ~min_views camera frames) must be localized within 0.5 m of the truth,
with its true colour, and every localized object must lie near a true object of its label (no phantom). Ground truth comes from
the world file and /ground_truth/odom: evaluation only."""
import math
import unittest

import numpy as np
import rospy
import rostest
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Image

from nifti_msgs.msg import LocalizedObjectArray
from nifti_sim.simulator import Simulator
from nifti_sim.world import load_world


def yaw_of(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


class VisionCheck(unittest.TestCase):
    def test_cars_seen_are_localized(self):
        world = load_world(rospy.get_param("~world", "tunnel_accident"))
        duration = float(rospy.get_param("~duration", 120.0))
        max_view_range = float(rospy.get_param("~max_view_range", 10.0))
        min_views = int(rospy.get_param("~min_views", 8))
        sim = Simulator(world)  # ray casting only: which car rears were in line of sight
        start = world.robot_start
        truth = {}
        views = {obj.id: 0 for obj in world.objects if obj.object_class == "car"}
        latest = {}
        rospy.Subscriber("/ground_truth/odom", Odometry, lambda m: truth.update(
            pose=(m.pose.pose.position.x, m.pose.pose.position.y, yaw_of(m.pose.pose.orientation))))
        rospy.Subscriber("/localized_objects", LocalizedObjectArray, lambda m: latest.update(objects=m.objects))

        def on_image(_msg):
            if "pose" not in truth:
                return
            x, y, _ = truth["pose"]
            for obj in world.objects:
                if obj.id not in views:
                    continue
                length = obj.dimensions[0]
                rear = (obj.x - math.cos(obj.yaw) * length / 2, obj.y - math.sin(obj.yaw) * length / 2)
                dx, dy = x - rear[0], y - rear[1]
                distance = math.hypot(dx, dy)
                facing = math.cos(math.atan2(dy, dx) - (obj.yaw + math.pi))
                if distance > max_view_range or facing < math.cos(math.radians(60)):
                    continue
                hit = sim.kernel.cast_rays(x, y, np.array([math.atan2(-dy, -dx)]), distance + 1.0)[0]
                if abs(hit - distance) < 0.3:
                    views[obj.id] += 1

        rospy.Subscriber("/omnicam/image_raw", Image, on_image, queue_size=1, buff_size=2 ** 22)
        rospy.sleep(duration)

        # Map frame = the robot's start pose in the world.
        c, s = math.cos(start[2]), math.sin(start[2])

        def to_world(p):
            return start[0] + c * p.x - s * p.y, start[1] + s * p.x + c * p.y

        found = [(o.id, o.label, to_world(o.pose.position)) for o in latest.get("objects", [])]
        colours = {o.id: next((kv.value for kv in o.attributes if kv.key == "color"), "")
                   for o in latest.get("objects", [])}
        rospy.loginfo("vision_check: rear views %s; localized %s", views,
                      [(i, label, "%.2f,%.2f" % xy) for i, label, xy in found])
        seen = [obj for obj in world.objects if views.get(obj.id, 0) >= min_views]
        self.assertTrue(seen, "the drive showed no car rear often enough: the test drive is wrong")
        for obj in seen:
            errors = [math.hypot(xy[0] - obj.x, xy[1] - obj.y) for _, label, xy in found if label == "car"]
            self.assertTrue(errors and min(errors) < 0.5, "%s (seen %d times) not localized within 0.5 m: "
                            "nearest car estimate %s m" % (obj.id, views[obj.id], min(errors) if errors else None))
            estimate = [i for i, label, xy in found if label == "car" and math.hypot(xy[0] - obj.x, xy[1] - obj.y) < 0.5]
            self.assertEqual(colours.get(estimate[0]), obj.color, "%s is %s, localized as %r" % (
                obj.id, obj.color, colours.get(estimate[0])))
        for object_id, label, xy in found:
            nearest = min((math.hypot(xy[0] - o.x, xy[1] - o.y) for o in world.objects if o.object_class == label),
                          default=math.inf)
            self.assertLess(nearest, 1.5, "%s at (%.1f, %.1f) is a phantom: no true %s within 1.5 m"
                            % (object_id, xy[0], xy[1], label))


if __name__ == "__main__":
    rospy.init_node("vision_check")
    rostest.rosrun("nifti_vision", "vision_check", VisionCheck)
