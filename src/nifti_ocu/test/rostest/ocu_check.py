#!/usr/bin/env python3
"""rostest (evaluation node): the OCU page in headless chromium over the whole stack in tunnel_accident.
Requests without the token get 403; the map canvas shows the walls of /map dark on light free space and the
robot at its pose; the camera image updates; typing "explore" starts an explore plan that the plan panel
shows; a map click alone makes a go_here plan that drives the robot to the point; Stop, clicked while the
robot drives, gives a zero /cmd_vel within 0.5 s; the forward button moves the robot a step through
/planner/direct; holding Talk while the (fake) microphone says "explore the
area" shows the recognized text and starts an explore plan. The page logs no errors. Screenshots:
rospkg.get_test_results_dir()/nifti_ocu/screenshots/ ($ROS_HOME/test_results unless ROS_TEST_RESULTS_DIR is set)."""
import math
import os
import subprocess
import tempfile
import threading
import time
import unittest
import urllib.error
import urllib.request

import numpy as np
from scipy import ndimage
import rospkg
import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import OccupancyGrid, Odometry
from rospy.numpy_msg import numpy_msg

from nifti_msgs.msg import Plan
from nifti_ocu.browser import OcuBrowser
from nifti_ocu.convert import yaw_of

STOP_WITHIN = 0.5      # s, from the click on Stop to a zero velocity command that stays
GOAL_TOLERANCE = 1.0   # m, the robot "is there"
CLEARANCE = 0.6       # m of known free space around a clicked target
TARGET_RANGE = (2.5, 5.0)  # m from the robot


def luma(rgba):
    r, g, b = rgba[:3]
    return 0.299 * r + 0.587 * g + 0.114 * b


class OcuCheck(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.plans, self.odom, self.commands, self.latest = {}, [], [], {}
        rospy.Subscriber("/planner/plan", Plan, self.on_plan)
        rospy.Subscriber("/map", numpy_msg(OccupancyGrid), lambda m: self.latest.update(map=m), queue_size=1,
                         buff_size=1 << 24)
        rospy.Subscriber("/odom", Odometry, self.on_odom)
        rospy.Subscriber("/cmd_vel", Twist, lambda m: self.commands.append(
            (rospy.get_time(), m.linear.x == 0.0 and m.angular.z == 0.0)))
        self.url, self.token = rospy.get_param("~url"), rospy.get_param("~token")
        self.shots = os.path.join(rospkg.get_test_results_dir(), "nifti_ocu", "screenshots")
        os.makedirs(self.shots, exist_ok=True)

    def on_plan(self, msg):
        with self.lock:
            self.plans[msg.plan_id] = msg

    def on_odom(self, msg):
        with self.lock:
            p = msg.pose.pose.position
            self.odom.append((msg.header.stamp.to_sec(), abs(msg.twist.twist.linear.x), p.x, p.y,
                              yaw_of(msg.pose.pose.orientation)))
            del self.odom[:-400]

    def wait(self, predicate, timeout, what):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and not rospy.is_shutdown():
            value = predicate()
            if value:
                return value
            time.sleep(0.1)
        self.fail("%s within %.0f s" % (what, timeout))

    def running(self, task, newer_than=0):
        with self.lock:
            return next((p for i, p in self.plans.items() if i > newer_than and p.task.task == task
                         and p.status == Plan.RUNNING), None)

    def ended(self, newer_than):
        with self.lock:
            return next((p for i, p in self.plans.items() if i > newer_than and p.status in (
                Plan.SUCCEEDED, Plan.FAILED, Plan.CANCELLED)), None)

    def latest_plan_id(self):
        with self.lock:
            return max(self.plans, default=0)

    def robot(self):
        with self.lock:
            return self.odom[-1] if self.odom else None

    def shot(self, browser, name):
        path = os.path.join(self.shots, name + ".png")
        browser.screenshot(path)
        rospy.loginfo("ocu_check: screenshot %s", path)

    def test_token_is_required(self):
        for path in ("", "?token=wrong", "ws", "static/js/main.js"):
            with self.assertRaises(urllib.error.HTTPError) as raised:
                urllib.request.urlopen(self.url + path, timeout=30)
            self.assertEqual(raised.exception.code, 403, path)

    def check_map_drawn(self, browser):
        grid = self.latest["map"]
        info = grid.info
        cells = grid.data.reshape(info.height, info.width)
        rng = np.random.default_rng(0)
        samples = {}
        for name, mask in (("occupied", cells >= 90), ("free", cells == 0)):
            rows, cols = np.nonzero(mask)
            pick = rng.permutation(len(rows))[:3000]
            world = [[info.origin.position.x + (c + 0.5) * info.resolution,
                      info.origin.position.y + (r + 0.5) * info.resolution] for r, c in zip(rows[pick], cols[pick])]
            canvas = browser.evaluate("(pts) => pts.map(([x, y]) => window.ocu.worldToCanvas(x, y))", world)
            box = browser.page.locator("#map").bounding_box()
            inside = [p for p in canvas if 2 <= p[0] < box["width"] - 2 and 2 <= p[1] < box["height"] - 2][:300]
            self.assertGreater(len(inside), 20, "too few %s cells in view" % name)
            samples[name] = [luma(px) for px in browser.canvas_pixels("#map", inside)]
        dark, light = np.median(samples["occupied"]), np.median(samples["free"])
        rospy.loginfo("ocu_check: map canvas median luma: walls %.0f, free space %.0f", dark, light)
        self.assertLess(dark + 60, light, "the walls are not drawn darker than the free space")

    def check_robot_drawn(self, browser):
        pose = browser.evaluate("window.ocu.state.pose")
        x, y, yaw = pose["x"], pose["y"], pose["yaw"]
        ahead = browser.evaluate("([x, y]) => window.ocu.worldToCanvas(x, y)",
                                 [x + 0.15 * math.cos(yaw), y + 0.15 * math.sin(yaw)])
        behind_far = browser.evaluate("([x, y]) => window.ocu.worldToCanvas(x, y)", [x, y])
        rgba = browser.canvas_pixels("#map", [ahead, behind_far])
        rospy.loginfo("ocu_check: robot pixels %s", rgba)
        robot_colour = browser.evaluate("window.ocu.style && window.ocu.style.robot")
        self.assertTrue(robot_colour, "the page does not say which colour the robot is drawn in")
        want = [int(robot_colour[i:i + 2], 16) for i in (1, 3, 5)]
        self.assertTrue(any(max(abs(a - b) for a, b in zip(px[:3], want)) < 40 for px in rgba),
                        "no robot-coloured pixel %s at the robot's pose on the map canvas: %s" % (robot_colour, rgba))

    def free_target(self, avoid=None):
        """A point of the current map TARGET_RANGE from the robot, CLEARANCE inside known free space that is
        connected to the robot's, in view of a 20 px/m map; the most open one (farthest from `avoid`)."""
        grid = self.latest["map"]
        info = grid.info
        free = grid.data.reshape(info.height, info.width) == 0
        clearance = ndimage.distance_transform_edt(free) * info.resolution
        open_space = clearance >= CLEARANCE
        components, _ = ndimage.label(open_space)
        x, y = self.robot()[2:4]
        rows, cols = np.nonzero(open_space)
        px = info.origin.position.x + (cols + 0.5) * info.resolution
        py = info.origin.position.y + (rows + 0.5) * info.resolution
        near = np.argmin(np.hypot(px - x, py - y))
        distance = np.hypot(px - x, py - y)
        ok = (components[rows, cols] == components[rows[near], cols[near]]) & (distance >= TARGET_RANGE[0]) & \
             (distance <= TARGET_RANGE[1])
        self.assertTrue(ok.any(), "no open free space %.1f-%.1f m from the robot" % TARGET_RANGE)
        score = clearance[rows, cols] + (0.0 if avoid is None else 0.2 * np.hypot(px - avoid[0], py - avoid[1]))
        best = np.flatnonzero(ok)[np.argmax(score[ok])]
        return (round(float(px[best]), 2), round(float(py[best]), 2))

    def free_run(self, sign):
        """Metres of known free space, CLEARANCE wide, straight ahead (sign 1) or behind (-1) the robot."""
        grid = self.latest["map"]
        info = grid.info
        free = grid.data.reshape(info.height, info.width) == 0
        clearance = ndimage.distance_transform_edt(free) * info.resolution
        _, _, x, y, yaw = self.robot()
        run = 0.0
        for step in np.arange(0.1, 2.0, 0.05):
            col = int((x + sign * step * math.cos(yaw) - info.origin.position.x) / info.resolution)
            row = int((y + sign * step * math.sin(yaw) - info.origin.position.y) / info.resolution)
            if not (0 <= row < info.height and 0 <= col < info.width) or clearance[row, col] < CLEARANCE:
                break
            run = step
        return run

    def drive_to_click(self, browser, target, label):
        known = self.latest_plan_id()
        self.assertTrue(browser.click_world(*target), "%s: the point %s is not in view" % (label, target))
        plan = self.wait(lambda: self.running("go_here", known), 20, "%s: no go_here plan after the click" % label)
        args = [float(a) for a in plan.task.arguments]
        self.assertLess(math.hypot(args[0] - target[0], args[1] - target[1]), 0.15,
                        "%s: go_here to %s, not to the clicked %s" % (label, args, target))
        browser.wait_for("document.querySelector('#plan-current[data-task=\"go_here\"]')", 10,
                         "%s: the plan panel does not show go_here" % label)
        return plan

    def stop_and_check(self, browser, task):
        """Click Stop while the robot drives under `task`: a zero /cmd_vel within STOP_WITHIN that stays, the
        robot at rest, and no running plan on the page."""
        self.wait(lambda: self.running(task) and self.robot()[1] > 0.1, 120,
                  "the robot is not driving under the %s plan" % task)
        stop_sent = rospy.get_time()
        browser.page.click("#btn-stop")
        self.wait(lambda: rospy.get_time() > stop_sent + 2.0, 20, "no time passes")
        with self.lock:
            after = [(t, still) for t, still in self.commands if t >= stop_sent]
        last_drive = max((i for i, (_, still) in enumerate(after) if not still), default=-1)
        zero = next((t for t, still in after[last_drive + 1:] if still), None)
        self.assertIsNotNone(zero, "no zero velocity command after Stop (%s)" % task)
        rospy.loginfo("ocu_check: Stop (%s) reached /cmd_vel %.3f s after the click", task, zero - stop_sent)
        self.assertLessEqual(zero - stop_sent, STOP_WITHIN, "Stop took %.2f s to reach /cmd_vel" % (zero - stop_sent))
        self.wait(lambda: self.robot()[1] < 0.01, 5, "the robot did not come to rest after Stop")
        self.wait(lambda: not self.running(task), 10, "the %s plan still runs after Stop" % task)
        browser.wait_for("!document.querySelector('#plan-current[data-status=\"running\"]')", 15,
                         "the plan panel still shows a running plan after Stop")
        time.sleep(1.0)

    def test_page_end_to_end(self):
        self.wait(lambda: "map" in self.latest and self.robot(), 120, "no map and odometry")
        with OcuBrowser(self.url, self.token) as browser:
            browser.wait_for("window.ocu.stats.tiles > 0 && window.ocu.state.pose", 60, "no map tiles and pose")
            time.sleep(1.0)
            self.shot(browser, "01_connected")
            self.check_map_drawn(browser)
            self.check_robot_drawn(browser)

            frames = browser.evaluate("window.ocu.stats.camera_frames")
            time.sleep(3.0)
            new = browser.evaluate("window.ocu.stats.camera_frames") - frames
            rospy.loginfo("ocu_check: %d camera frames drawn in 3 s", new)
            self.assertGreaterEqual(new, 3, "the camera image does not update")
            self.shot(browser, "02_camera")

            known = self.latest_plan_id()
            browser.page.fill("#utterance", "explore")
            browser.page.press("#utterance", "Enter")
            self.wait(lambda: self.running("explore", known), 30, "no explore plan after typing 'explore'")
            browser.wait_for("document.querySelector('#plan-current[data-task=\"explore\"]')", 10,
                             "the plan panel does not show the explore plan")
            self.wait(lambda: self.robot()[1] > 0.05, 60, "the robot does not drive while exploring")
            time.sleep(3.0)
            self.shot(browser, "03_explore")

            self.stop_and_check(browser, "explore")
            self.shot(browser, "04_explore_stopped")

            target = self.free_target()
            plan = self.drive_to_click(browser, target, "go here")
            self.wait(lambda: math.hypot(self.robot()[2] - target[0], self.robot()[3] - target[1]) < GOAL_TOLERANCE,
                      120, "the robot did not reach the clicked point %s" % (target,))
            self.shot(browser, "05_went_there")
            rospy.loginfo("ocu_check: went to the clicked point %s (plan %d)", target, plan.plan_id)
            self.wait(lambda: not self.running("go_here"), 60, "the go_here plan does not end at the point")

            self.drive_to_click(browser, self.free_target(avoid=target), "second click")
            self.wait(lambda: self.robot()[1] > 0.1, 60, "the robot does not drive to the second click")
            self.stop_and_check(browser, "go_here")
            self.shot(browser, "06_go_here_stopped")

            # Where Stop left the robot, a wall may be right ahead: the arrow with room in front of it.
            button = max(("forward", 1), ("back", -1), key=lambda b: self.free_run(b[1]))[0]
            known, (x0, y0) = self.latest_plan_id(), self.robot()[2:4]
            browser.page.click("#btn-" + button)
            direct = self.wait(lambda: self.ended(known), 60, "no direct-control plan ended after the %s button" % button)
            self.assertEqual(direct.status, Plan.SUCCEEDED, direct.reason)
            self.assertIn("move", [s.action for s in direct.steps])
            moved = math.hypot(self.robot()[2] - x0, self.robot()[3] - y0)
            rospy.loginfo("ocu_check: the %s button moved the robot %.2f m (plan %d)", button, moved, direct.plan_id)
            self.assertGreater(moved, 0.3, "the %s button did not move the robot" % button)
            self.assertEqual(browser.console_errors, [], "the page logged errors")

    def test_push_to_talk(self):
        self.wait(lambda: "map" in self.latest and self.robot(), 120, "no map and odometry")
        folder = tempfile.mkdtemp(prefix="ocu_check_")
        raw, wav = os.path.join(folder, "raw.wav"), os.path.join(folder, "explore.wav")
        subprocess.run(["espeak-ng", "-v", "en-us", "-s", "150", "-w", raw, "explore the area"], check=True)
        subprocess.run(["sox", raw, "-r", "16000", "-c", "1", "-b", "16", wav, "pad", "0.4", "3.0"], check=True)
        spoken = float(subprocess.run(["soxi", "-D", raw], capture_output=True, text=True, check=True).stdout)
        args = ["--use-fake-device-for-media-stream", "--use-file-for-fake-audio-capture=" + wav]
        with OcuBrowser(self.url, self.token, chromium_args=args) as browser:
            known = self.latest_plan_id()
            browser.page.hover("#ptt")
            browser.page.mouse.down()
            time.sleep(spoken + 1.0)
            browser.page.mouse.up()
            heard = browser.wait_for("(document.querySelector('#recognized') || {}).textContent", 30,
                                     "no recognized text on the page")
            rospy.loginfo("ocu_check: the page shows %r", heard)
            browser.wait_for("/explore the area/.test(document.querySelector('#recognized').textContent)", 30,
                             "the page does not show the recognized 'explore the area'")
            self.wait(lambda: self.running("explore", known), 30, "no explore plan after speaking 'explore the area'")
            time.sleep(1.0)
            self.shot(browser, "07_push_to_talk")
            self.assertEqual(browser.console_errors, [], "the page logged errors")


if __name__ == "__main__":
    rospy.init_node("ocu_check")
    rostest.rosrun("nifti_ocu", "ocu_check", OcuCheck)
