#!/usr/bin/env python3
"""Drive the robot by hand or along scripted waypoints.

    rosrun nifti_sim teleop.py                       keyboard: w/x faster/slower, a/d turn, s or space stop, q quit
    rosrun nifti_sim teleop.py _waypoints:="[[4,0],[4,3]]"   drive through (x, y) points of the odom frame

Parameters: ~linear_speed (0.5 m/s), ~angular_speed (0.8 rad/s), ~waypoints ([]), ~tolerance (0.3 m),
~rate (10 Hz, wall or sim time as the system uses).
"""
import math
import select
import sys
import termios
import tty

import rospy
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry

from nifti_sim.motion import waypoint_command

KEYS = {"w": (1, 0), "x": (-1, 0), "a": (0, 1), "d": (0, -1)}


def yaw_of(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


def run_waypoints(pub, waypoints, linear_speed, angular_speed, tolerance, rate):
    pose = []
    rospy.Subscriber("odom", Odometry, lambda m: pose.__setitem__(slice(None), [
        m.pose.pose.position.x, m.pose.pose.position.y, yaw_of(m.pose.pose.orientation)]))
    r = rospy.Rate(rate)
    for target in waypoints:
        rospy.loginfo("teleop: heading for (%.2f, %.2f)", *target)
        while not rospy.is_shutdown():
            if pose and math.hypot(target[0] - pose[0], target[1] - pose[1]) < tolerance:
                break
            cmd = Twist()
            if pose:
                cmd.linear.x, cmd.angular.z = waypoint_command(pose, target, linear_speed, angular_speed)
            pub.publish(cmd)
            r.sleep()
    pub.publish(Twist())
    rospy.loginfo("teleop: all %d waypoints reached", len(waypoints))


def run_keyboard(pub, linear_speed, angular_speed, rate):
    if not sys.stdin.isatty():
        rospy.logerr("teleop: keyboard mode needs a terminal; give ~waypoints for scripted driving")
        return
    print(__doc__)
    settings = termios.tcgetattr(sys.stdin)
    v = w = 0.0
    try:
        tty.setcbreak(sys.stdin.fileno())
        while not rospy.is_shutdown():
            if select.select([sys.stdin], [], [], 1.0 / rate)[0]:
                key = sys.stdin.read(1)
                if key == "q":
                    break
                if key in ("s", " "):
                    v = w = 0.0
                elif key in KEYS:
                    dv, dw = KEYS[key]
                    v = max(-linear_speed, min(linear_speed, v + 0.25 * linear_speed * dv))
                    w = max(-angular_speed, min(angular_speed, w + 0.25 * angular_speed * dw)) if dw else 0.0
            cmd = Twist()
            cmd.linear.x, cmd.angular.z = v, w
            pub.publish(cmd)
    finally:
        termios.tcsetattr(sys.stdin, termios.TCSADRAIN, settings)
        pub.publish(Twist())


def main():
    rospy.init_node("teleop")
    pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
    linear_speed = float(rospy.get_param("~linear_speed", 0.5))
    angular_speed = float(rospy.get_param("~angular_speed", 0.8))
    rate = float(rospy.get_param("~rate", 10.0))
    waypoints = rospy.get_param("~waypoints", [])
    if any(not isinstance(p, (list, tuple)) or len(p) != 2 for p in waypoints):
        rospy.logfatal("teleop: ~waypoints must be a list of [x, y] pairs, got %r", waypoints)
        raise SystemExit(2)
    if waypoints:
        run_waypoints(pub, [tuple(map(float, p)) for p in waypoints], linear_speed, angular_speed,
                      float(rospy.get_param("~tolerance", 0.3)), rate)
    else:
        run_keyboard(pub, linear_speed, angular_speed, rate)


if __name__ == "__main__":
    try:
        main()
    except rospy.ROSInterruptException:
        pass  # shut down while driving: the node is done
