#!/usr/bin/env python3
"""Navigation node: the ROS layer over nifti_nav (costmap, A*, pure pursuit, frontiers, primitives).

Action servers (actionlib, nifti_msgs): ~goto_pose (GotoPose), ~goto_node (GotoNode: a node of the latest
planner_graph, regions and approach nodes, or of topological_graph), ~move (Move: forward/back/left/right/turn), ~explore (Explore: frontier exploration).
One motion runs at a time; a goal sent while another runs is aborted with a reason.
In: map (nav_msgs/OccupancyGrid), scan (sensor_msgs/LaserScan), topological_graph, planner_graph,
tf map -> base_link.
~goal (geometry_msgs/PoseStamped, e.g. rviz's 2D Nav Goal on /nav/goal) starts a GotoPose to it.
~halt (std_msgs/Empty, e.g. the OCU's Stop on /nav/halt): an emergency stop that bypasses the planner: a zero
command at once and only zero commands until the next goal starts (the running goal ends when cancelled).
Out: cmd_vel (geometry_msgs/Twist), ~path (nav_msgs/Path), ~frontiers (visualization_msgs/MarkerArray),
diagnostics (diagnostic_msgs/DiagnosticArray every 5 s: "nav: map computations", count, mean, max and last ms of
costmap updates, frontier detection, frontier choice and planning, and map_cells).
Parameters (defaults): ~robot_radius 0.45 m (planning: footprint + margin), ~footprint_radius 0.40 m (the
laser check of the arc ahead: the simulated robot's 0.35 m plus 5 cm for its unseen sides),
~inflation_radius 1.0 m, ~unknown_traversable false, ~control_rate 10 Hz, ~max_linear 0.5 m/s,
~max_angular 1.0 rad/s, ~max_linear_accel 0.5 m/s^2, ~max_angular_accel 1.5 rad/s^2, ~lookahead 0.6 m,
~goal_tolerance 0.25 m, ~default_timeout 120 s, ~replan_period 2.0 s, ~blocked_horizon 1.0 s (capped at the
path length left, but never shorter than the stopping distance plus ~control_latency 0.3 s of travel; a block
within twice the goal tolerance of the goal ends the drive there), ~max_recoveries 2 (per drive; and in explore,
before it gives up when frontiers are left but none is reachable from where the robot stands), ~recovery_back_off
0.3 m (a recovery first backs off this far when an obstacle is within 0.15 m of the footprint and the way back
is clear), ~frontier_min_size 5 cells, ~frontier_timeout 90 s, ~node_goal_radius 2.0 m (GotoNode drives to the
free point nearest the node's centroid within this),
~footprint_clearing_radius (robot_radius + 0.15 m: unknown cells this close to the robot count as free),
~scan_memory 1.5 m (laser points kept in the odom frame for the arc check, the sides the laser does not see,
until the robot has travelled this far since, a radian of turning counting as 0.5 m: standing still forgets
nothing),
~obstacle_memory 15 s (laser points near the robot where the way was blocked are marked in the costmap this long),
~frontier_seen_fraction 0.25 (explore: the drive to a frontier ends once less of it than this is still open),
~frontier_max_pocket_area 16 m^2 (explore: enclosed unknown pockets this small, inside objects or in their
shadow, are no frontiers), ~frontier_wall_gap 0.15 m (explore: unknown cells this close to an occupied one are
no frontier: gaps in a wall mapped at a grazing angle),
~frontier_time_per_m 2.0 s (explore: a frontier's timeout is frontier_timeout plus this per metre of path over
max_linear), ~frontier_gain_range 10 m, ~frontier_turn_cost 1.0 m/rad, ~frontier_travel_offset 2.0 m,
~frontier_min_gain 1.0 m^2 (explore: a frontier scores the unknown area seen from it within the gain range per
metre of path, turn and offset; one seeing less than the minimum gain is not visited; see
nifti_nav.frontiers.FrontierScoring), ~unreachable_retry 120 s (explore: a frontier without a path may be
tried again after this),
~command_resolution 1e-4 (m/s and rad/s: commands go out rounded to it, so that floating-point noise of the
last bit does not make two runs differ), ~max_input_age 0.5 s (a command that would move the robot is sent
only while the latest scan and the pose from tf are younger than this; otherwise zero, with the reason in the
log),
~sync (default: /sim_sync/enabled, set by sim.launch at rate 0): take part in the simulator's synchronous
mode, acking on /sim_sync/ack the simulated time up to which the simulator may step without a new command,
and each map, scan and SLAM map -> odom transform it has taken in (as consumers `<name>/map`, `<name>/scan`,
`<name>/map_to_odom`), so that a control cycle at time t acts on the newest map and scan stamped before t and
the pose at that scan in every run; a motion starts at the first control period boundary after its goal came;
~sync_tf_wait 3.0 s (synchronous mode: wall seconds to wait for the transforms of a scan's stamp);
otherwise control cycles that start more than a period late are counted and warned about every 10 s (the stack
lags behind the clock),
~map_frame map, ~odom_frame odom, ~base_frame base_link.
"""
import collections
import concurrent.futures
import math
import threading
import time

import actionlib
import numpy as np
import rospy
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point, PoseStamped, Twist
from nav_msgs.msg import OccupancyGrid, Path
from rospy.numpy_msg import numpy_msg
from sensor_msgs.msg import LaserScan
from std_msgs.msg import ColorRGBA, Empty
from visualization_msgs.msg import Marker, MarkerArray

from nifti_msgs.msg import (Collision, ExploreAction, ExploreFeedback, ExploreResult, GotoNodeAction, GotoNodeFeedback,
                            GotoNodeResult, GotoPoseAction, GotoPoseFeedback, GotoPoseGoal,
                            GotoPoseResult, MoveAction,
                            MoveFeedback, MoveGoal, MoveResult, SyncAck, TopologicalGraph)
from nifti_nav.costmap import CostmapParams, build_costmap, clear_footprint_cells, update_costmap
from nifti_nav.follower import (PurePursuit, back_off_clear, clear_alternative, points_blocked, quantized,
                                 scan_points)
from nifti_nav.freshness import CycleLag, Inbox, stale_input
from nifti_nav.frontiers import (FrontierScoring, choose_frontier, find_frontiers, frontier_open_fraction,
                                 frontier_points, skipped_summary)
from nifti_nav.planner import nearest_free_point, plan
from nifti_nav.primitives import motion_is_free, plan_motion
from nifti_nav.timing import Timings

# Outcome codes shared by GotoPose and GotoNode.
REACHED, UNREACHABLE, BLOCKED, TIMEOUT, PREEMPTED = 0, 1, 2, 3, 4


def yaw_of(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


class AnnouncingTransformListener(tf2_ros.TransformListener):
    """A tf listener that calls on_transform(stamp) once each `parent` -> `child` transform is in its buffer
    (synchronous mode: nav acks SLAM's map -> odom, so that the simulator steps on only once nav can look its
    pose up at the scan the transform belongs to)."""

    def __init__(self, buffer, parent, child, on_transform):
        self.parent, self.child, self.on_transform = parent, child, on_transform
        super().__init__(buffer)

    def callback(self, data):
        super().callback(data)
        stamps = [t.header.stamp for t in data.transforms
                  if t.header.frame_id.lstrip("/") == self.parent and t.child_frame_id.lstrip("/") == self.child]
        if stamps:
            self.on_transform(max(stamps))


class NavNode:
    def __init__(self):
        p = lambda name, default: rospy.get_param("~" + name, default)  # noqa: E731
        # 0.45 m: the laser check's 0.40 m footprint plus a map cell, so that no gap the planner takes is one
        # the laser check refuses (0.42 m let it into a 0.83 m gap beside a car, where it stuck).
        self.costmap_params = CostmapParams(robot_radius=float(p("robot_radius", 0.45)),
                                            inflation_radius=float(p("inflation_radius", 1.0)),
                                            unknown_traversable=bool(p("unknown_traversable", False)))
        self.costmap_params.validate()
        self.follower = PurePursuit(lookahead=float(p("lookahead", 0.6)), max_linear=float(p("max_linear", 0.5)),
                                    max_angular=float(p("max_angular", 1.0)),
                                    max_linear_accel=float(p("max_linear_accel", 0.5)),
                                    max_angular_accel=float(p("max_angular_accel", 1.5)),
                                    goal_tolerance=float(p("goal_tolerance", 0.25)))
        self.footprint_radius = float(p("footprint_radius", 0.40))
        if not 0.0 < self.footprint_radius <= self.costmap_params.robot_radius:
            raise ValueError("footprint_radius must be in (0, robot_radius], got %r" % self.footprint_radius)
        self.footprint_clearing = float(p("footprint_clearing_radius", self.costmap_params.robot_radius + 0.15))
        self.rate_hz = float(p("control_rate", 10.0))
        self.command_resolution = float(p("command_resolution", 1e-4))
        self.cycle_lag = CycleLag(1.0 / self.rate_hz)  # free-running simulation: warn when cycles run late
        self.default_timeout = float(p("default_timeout", 120.0))
        self.replan_period = float(p("replan_period", 2.0))
        self.blocked_horizon = float(p("blocked_horizon", 1.0))
        self.latency = float(p("control_latency", 0.3))
        self.max_input_age = float(p("max_input_age", 0.5))
        self.sync_pub, self.tf_wait = None, rospy.Duration(0.2)
        self.sync_tf_wait = float(p("sync_tf_wait", 3.0))
        if bool(rospy.get_param("~sync", rospy.get_param("/sim_sync/enabled", False))):
            self.sync_pub = rospy.Publisher("/sim_sync/ack", SyncAck, queue_size=200, latch=True)
            self.tf_wait = rospy.Duration(0)  # simulated time stands while this node computes: wait in wall time
        self.max_recoveries = int(p("max_recoveries", 2))
        self.frontier_min_size = int(p("frontier_min_size", 5))
        self.frontier_timeout = float(p("frontier_timeout", 90.0))
        self.frontier_seen_fraction = float(p("frontier_seen_fraction", 0.25))
        self.frontier_max_pocket = float(p("frontier_max_pocket_area", 16.0))
        self.frontier_wall_gap = float(p("frontier_wall_gap", 0.15))
        self.frontier_time_per_m = float(p("frontier_time_per_m", 2.0))
        self.recovery_back_off = float(p("recovery_back_off", 0.3))
        self.frontier_scoring = FrontierScoring(gain_range=float(p("frontier_gain_range", 10.0)),
                                                turn_cost=float(p("frontier_turn_cost", 1.0)),
                                                travel_offset=float(p("frontier_travel_offset", 2.0)),
                                                min_gain=float(p("frontier_min_gain", 1.0)))
        self.frontier_scoring.validate()
        self.unreachable_retry = float(p("unreachable_retry", 120.0))
        self.obstacle_memory = float(p("obstacle_memory", 15.0))
        self.node_goal_radius = float(p("node_goal_radius", 2.0))
        self.map_frame = p("map_frame", "map")
        self.base_frame = p("base_frame", "base_link")
        self.odom_frame = p("odom_frame", "odom")
        self.scan_memory = float(p("scan_memory", 1.5))
        self.memory = collections.deque()  # (odometer, odom pose, (N, 2) points in odom)
        self.odometer = 0.0
        self.obstacles = collections.deque()  # (expiry, (N, 2) map points) where the way was blocked
        # Replanning runs beside the control loop, which keeps following the old path meanwhile.
        self.planner_pool = concurrent.futures.ThreadPoolExecutor(max_workers=1)

        self.lock = threading.Lock()
        self.motion_lock = threading.Lock()
        # A cancel halts the robot from the action server's thread at once; the running goal's loop sends
        # nothing more until the next goal starts (it may be busy with a costmap or a plan meanwhile).
        self.command_lock = threading.Lock()
        self.halted = False
        self.maps, self.scans = Inbox(), Inbox()
        self.pose_stamp = None
        self.graphs = {}
        self.last_collision = None
        self.sensor_mounts = {}
        self.costmap = self.costmap_map = self.costmap_pose = None
        self.last_costmap = None  # the base of the next incremental update, also after self.costmap is dropped
        self.timings = Timings()
        self.tf_buffer = tf2_ros.Buffer()
        self.tf_listener = AnnouncingTransformListener(self.tf_buffer, self.map_frame, self.odom_frame,
                                                       lambda stamp: self.ack_consumed("map_to_odom", stamp))
        # A queue, not 1: at rate 0 the simulator counts every command announced (a dropped one stalls it).
        self.cmd_pub = rospy.Publisher("cmd_vel", Twist, queue_size=10)
        self.path_pub = rospy.Publisher("~path", Path, queue_size=1, latch=True)
        self.frontier_pub = rospy.Publisher("~frontiers", MarkerArray, queue_size=1, latch=True)
        self.diagnostics_pub = rospy.Publisher("diagnostics", DiagnosticArray, queue_size=1)
        rospy.Timer(rospy.Duration(5.0), self.publish_timings)
        # numpy_msg: the cells arrive as an int8 array (a tuple of millions of ints would cost more than a costmap)
        rospy.Subscriber("map", numpy_msg(OccupancyGrid), self.on_map, queue_size=1, buff_size=1 << 24)
        rospy.Subscriber("scan", LaserScan, self.on_scan, queue_size=1)
        # Regions from the segmentation; approach nodes of objects only in the planner's graph.
        rospy.Subscriber("topological_graph", TopologicalGraph, self.on_graph, callback_args="regions", queue_size=1)
        rospy.Subscriber("planner_graph", TopologicalGraph, self.on_graph, callback_args="planner", queue_size=1)
        rospy.Subscriber("collision", Collision, self.on_collision, queue_size=1)
        self.servers = {
            "goto_pose": actionlib.SimpleActionServer("~goto_pose", GotoPoseAction, self.execute_goto_pose, False),
            "goto_node": actionlib.SimpleActionServer("~goto_node", GotoNodeAction, self.execute_goto_node, False),
            "move": actionlib.SimpleActionServer("~move", MoveAction, self.execute_move, False),
            "explore": actionlib.SimpleActionServer("~explore", ExploreAction, self.execute_explore, False),
        }
        for server in self.servers.values():
            server.register_preempt_callback(self.halt)
            server.start()
        if self.sync_pub is not None:  # join the synchronous barrier; idle cycles ack from a timer
            while rospy.get_time() == 0.0 and not rospy.is_shutdown():
                time.sleep(0.01)  # the simulator repeats /clock while it waits for us
            for product in ("map", "scan", "map_to_odom"):  # consumers from the start
                self.ack_consumed(product, rospy.Time(0))
            threading.Thread(target=self.idle_acks, daemon=True).start()
        # rviz's "2D Nav Goal" tool: a pose on ~goal becomes a GotoPose goal (replacing the one running).
        self.goal_client = actionlib.SimpleActionClient(rospy.resolve_name("~goto_pose"), GotoPoseAction)
        rospy.Subscriber("~goal", PoseStamped, self.on_goal, queue_size=1)
        rospy.Subscriber("~halt", Empty, self.on_halt, queue_size=1)
        rospy.loginfo("nav: robot radius %.2f m, %.1f Hz control, unknown space %s",
                      self.costmap_params.robot_radius, self.rate_hz,
                      "traversable" if self.costmap_params.unknown_traversable else "blocked")

    # --- inputs -------------------------------------------------------------------------------------------
    def on_map(self, msg):
        if len(msg.data) != msg.info.width * msg.info.height:
            rospy.logwarn_throttle(5.0, "nav: map rejected: %d cells for %d x %d", len(msg.data), msg.info.width,
                                   msg.info.height)
            self.ack_consumed("map", msg.header.stamp)
            return
        with self.lock:
            self.maps.put(msg.header.stamp.to_sec(), msg)
        self.ack_consumed("map", msg.header.stamp)

    def on_scan(self, msg):
        with self.lock:
            self.scans.put(msg.header.stamp.to_sec(), msg)
        self.ack_consumed("scan", msg.header.stamp)

    def latest(self, inbox):
        """The newest message of an inbox; in synchronous mode the newest stamped before now (Inbox)."""
        with self.lock:
            return inbox.latest(before=rospy.get_time() if self.sync_pub is not None else None)

    def on_graph(self, msg, source):
        with self.lock:
            self.graphs[source] = msg

    def on_goal(self, msg):
        if msg.header.frame_id.lstrip("/") != self.map_frame:
            rospy.logwarn("nav: goal in frame %r ignored: goals must be in %r", msg.header.frame_id, self.map_frame)
            return
        if not all(math.isfinite(v) for v in (msg.pose.position.x, msg.pose.position.y)):
            rospy.logwarn("nav: goal with a non-finite position ignored")
            return
        rospy.loginfo("nav: goal (%.2f, %.2f) from ~goal", msg.pose.position.x, msg.pose.position.y)
        self.goal_client.send_goal(GotoPoseGoal(target=msg, align_heading=True))

    def on_collision(self, msg):
        with self.lock:
            self.last_collision = rospy.Time.now()

    def sensor_mount(self, frame):
        """(x, y, yaw) of a sensor frame in base_link, from tf (cached), or None while unknown."""
        if frame not in self.sensor_mounts:
            try:
                t = self.tf_buffer.lookup_transform(self.base_frame, frame, rospy.Time(0), self.tf_wait)
            except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
                return None
            self.sensor_mounts[frame] = (t.transform.translation.x, t.transform.translation.y,
                                         yaw_of(t.transform.rotation))
        return self.sensor_mounts[frame]

    def current_costmap(self, pose=None, clear_footprint=True):
        """Costmap of the latest map, None without a map. Unknown cells within footprint_clearing_radius of
        pose count as free (the robot stands there; a forward-looking laser never sees them). Rebuilt when a new
        map arrived or the robot moved a quarter metre since the last build. With clear_footprint false the
        map is taken as it is (built afresh, not cached)."""
        msg = self.latest(self.maps)
        if msg is None:
            return None
        if not clear_footprint:
            info = msg.info
            grid = np.asarray(msg.data, dtype=np.int8).reshape(info.height, info.width)
            return build_costmap(grid, info.resolution, (info.origin.position.x, info.origin.position.y),
                                 self.costmap_params)
        pose = pose if pose is not None else self.costmap_pose
        moved = pose is not None and (self.costmap_pose is None or
                                      math.hypot(pose[0] - self.costmap_pose[0], pose[1] - self.costmap_pose[1]) > 0.25)
        now = rospy.Time.now().to_sec()
        expired = bool(self.obstacles) and self.obstacles[0][0] < now
        while self.obstacles and self.obstacles[0][0] < now:
            self.obstacles.popleft()
        if self.costmap is None or self.costmap_map is not msg or moved or expired:
            started = time.monotonic()
            info = msg.info
            grid = np.asarray(msg.data, dtype=np.int8).reshape(info.height, info.width)
            origin = (info.origin.position.x, info.origin.position.y)
            if pose is not None or self.obstacles:
                grid = grid.copy()
            if pose is not None:
                clear_footprint_cells(grid, origin, info.resolution, pose[:2], self.footprint_clearing)
            for _, points in self.obstacles:
                cols = np.floor((points[:, 0] - origin[0]) / info.resolution).astype(int)
                rows = np.floor((points[:, 1] - origin[1]) / info.resolution).astype(int)
                inside = (rows >= 0) & (rows < info.height) & (cols >= 0) & (cols < info.width)
                grid[rows[inside], cols[inside]] = 100
            try:
                if self.last_costmap is not None:
                    self.costmap, _ = update_costmap(self.last_costmap, grid, origin, info.resolution)
                else:
                    self.costmap = build_costmap(grid, info.resolution, origin, self.costmap_params)
                self.costmap_map, self.costmap_pose = msg, pose
                self.last_costmap = self.costmap
                self.timings.add("costmap", time.monotonic() - started)
            except ValueError as e:
                rospy.logwarn_throttle(5.0, "nav: map rejected: %s", e)
        return self.costmap

    def robot_pose(self):
        """(x, y, yaw) of base_link in the map frame, or None. In synchronous mode at the stamp of the scan a
        control cycle acts on (SLAM's map -> odom for it went out before the simulator stepped on), else the
        latest."""
        scan = self.latest(self.scans) if self.sync_pub is not None else None
        t = self.transform_at(self.map_frame, scan.header.stamp if scan is not None else rospy.Time(0))
        if t is None:
            return None
        self.pose_stamp = t.header.stamp.to_sec()
        return t.transform.translation.x, t.transform.translation.y, yaw_of(t.transform.rotation)

    def transform_at(self, target, stamp):
        """tf target -> base_link at `stamp` (rospy.Time(0): the latest), or None. In synchronous mode a stamp of a
        scan in hand is waited for in wall time (~sync_tf_wait: the simulator's odom -> base_link of that stamp
        may still be on its way, and the clock stands meanwhile), so that every run gets the same transform."""
        if self.sync_pub is not None and not stamp.is_zero():
            deadline = time.monotonic() + self.sync_tf_wait
            while (not self.tf_buffer.can_transform(target, self.base_frame, stamp) and
                   time.monotonic() < deadline and not rospy.is_shutdown()):
                time.sleep(0.0005)
        try:
            return self.tf_buffer.lookup_transform(target, self.base_frame, stamp, self.tf_wait)
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException) as error:
            if not stamp.is_zero():
                rospy.logwarn_throttle(5.0, "nav: no %s -> %s at %.3f s: %s", target, self.base_frame,
                                       stamp.to_sec(), error)
            return None

    def stamped(self, pose):
        msg = PoseStamped()
        msg.header.frame_id, msg.header.stamp = self.map_frame, rospy.Time.now()
        if pose is not None:
            msg.pose.position.x, msg.pose.position.y = pose[0], pose[1]
            msg.pose.orientation.z, msg.pose.orientation.w = math.sin(pose[2] / 2), math.cos(pose[2] / 2)
        return msg

    def ack_until(self, horizon):
        """Synchronous mode: the simulator may step up to `horizon` (rospy.Time) without this node."""
        if self.sync_pub is not None:
            self.sync_pub.publish(SyncAck(participant=rospy.get_name(), stamp=horizon, period=1.0 / self.rate_hz))

    def ack_consumed(self, product, stamp):
        """Synchronous mode: this node has taken in the `product` message stamped `stamp`."""
        if self.sync_pub is not None:
            self.sync_pub.publish(SyncAck(participant="%s/%s" % (rospy.get_name(), product), stamp=stamp,
                                          period=0.0, product=product))

    def tick(self, rate):
        """rate.sleep() of a motion loop; in synchronous mode this control cycle is done (sleep_until)."""
        if self.sync_pub is None:
            now = rospy.get_time()
            self.cycle_lag.cycle((rate.last_time + rate.sleep_dur).to_sec(), now)
            lag = self.cycle_lag.report(now)
            if lag:
                rospy.logwarn("nav: %s", lag)
            rate.sleep()
            return
        wake = max(rate.last_time + rate.sleep_dur, rospy.Time.now())
        self.sleep_until(wake)
        rate.last_time = wake

    def pause(self, seconds):
        """rospy.sleep(seconds); in synchronous mode acked (sleep_until)."""
        if self.sync_pub is None:
            rospy.sleep(seconds)
            return
        self.sleep_until(rospy.Time.now() + rospy.Duration(seconds))

    def sleep_until(self, wake, meanwhile=None):
        """Synchronous mode: ack `wake`, then wait for the clock to reach exactly it (rospy's sleep may aim
        a hair later than the time acked, and the simulator would then wait on us for ever). meanwhile() is
        called every half second of wall time while the clock has not come."""
        self.ack_until(wake)
        called = time.monotonic()
        while not rospy.is_shutdown() and rospy.Time.now() < wake:
            if meanwhile is not None and time.monotonic() - called > 0.5:
                meanwhile()
                called = time.monotonic()
            time.sleep(0.0005)

    def idle_acks(self):
        """Synchronous mode, a thread: while no motion runs, each control period is acked as done (and at
        once when a motion ends mid-period, so the simulator never waits on a loop that has returned)."""
        period = rospy.Duration(1.0 / self.rate_hz)
        wake, acked = rospy.Time.now(), False
        while not rospy.is_shutdown():
            now = rospy.Time.now()
            if now >= wake:
                wake, acked = max(wake + period, now), False
            if not acked and not self.motion_lock.locked():
                self.ack_until(wake)
                acked = True
            time.sleep(0.0005)

    def send(self, v, w):
        cmd = Twist()
        if v != 0.0 or w != 0.0:
            scan = self.latest(self.scans)
            scan_stamp = scan.header.stamp.to_sec() if scan is not None else None
            why = stale_input(rospy.get_time(), scan_stamp, self.pose_stamp, self.max_input_age)
            if why:
                rospy.logwarn_throttle(2.0, "nav: not driving on stale input: %s", why)
                v = w = 0.0
        with self.command_lock:
            if not self.halted:
                cmd.linear.x = quantized(v, self.command_resolution)
                cmd.angular.z = quantized(w, self.command_resolution)
            self.publish_command(cmd)

    def publish_command(self, cmd):
        """cmd_vel; in synchronous mode announced, so that the simulator steps on only once it has it."""
        self.cmd_pub.publish(cmd)
        if self.sync_pub is not None:
            self.sync_pub.publish(SyncAck(participant=rospy.get_name(), stamp=rospy.Time.now(), product="cmd_vel",
                                          published=True))

    def halt(self):
        """Preempt callback: a zero command now, and only zero commands until the next goal is claimed."""
        with self.command_lock:
            self.halted = True
            self.publish_command(Twist())

    def on_halt(self, _msg):
        self.halt()
        rospy.logwarn("nav: halted on ~halt: zero commands until the next goal")

    def stop(self):
        self.send(0.0, 0.0)

    def blocked(self, v, w, remaining=math.inf):
        """Whether the live scan blocks the arc of (v, w) over the blocked horizon, but not beyond the
        `remaining` path length (a goal near a wall is not blocked by it), or /collision fired just now."""
        scan = self.latest(self.scans)
        if v != 0.0 and self.touched():
            return True
        if scan is None or (v == 0.0 and w == 0.0):
            return False
        points = self.remembered_points(scan)
        if points is None:
            return True  # cannot place the scan: do not drive blind
        return points_blocked(points, v, w, self.footprint_radius, self.horizon(v, remaining))

    def touched(self):
        """Whether /collision reported a contact during the last 0.5 s."""
        with self.lock:
            collision = self.last_collision
        return collision is not None and (rospy.Time.now() - collision).to_sec() < 0.5

    def horizon(self, v, remaining):
        """Seconds of the arc to check: blocked_horizon, but not beyond the path left (a goal near a wall is
        not blocked by it), and never less than the distance to stop in (braking plus a control latency)."""
        speed = max(abs(v), 1e-3)
        stopping = speed * speed / (2.0 * self.follower.max_linear_accel) + speed * self.latency
        return min(self.blocked_horizon, max(remaining + 0.1, stopping) / speed)

    def alternative(self, v, w, remaining):
        """A clear command near the blocked (v, w), or None (see clear_alternative)."""
        scan = self.latest(self.scans)
        points = self.remembered_points(scan) if scan is not None else None
        if points is None:
            return None
        return clear_alternative(points, v, w, self.footprint_radius, self.horizon(v, remaining),
                                 self.follower.max_angular)

    def remember_obstacles(self, pose, costmap):
        """Marks the laser points within 2 m of the robot that the map does not show (farther than 0.15 m from
        any mapped obstacle) in the costmap for obstacle_memory seconds, so that the next plan goes round what
        blocked the way. Points on mapped walls are left out: a few centimetres of SLAM offset would narrow
        every passage."""
        scan = self.latest(self.scans)
        points = self.remembered_points(scan) if scan is not None else None
        if points is None or self.obstacle_memory <= 0:
            return
        points = points[np.hypot(points[:, 0], points[:, 1]) <= 2.0]
        c, s = math.cos(pose[2]), math.sin(pose[2])
        world = np.stack([pose[0] + c * points[:, 0] - s * points[:, 1],
                          pose[1] + s * points[:, 0] + c * points[:, 1]], axis=1)
        rows, cols, inside = costmap.points_to_cells(world)
        unmapped = ~inside
        unmapped[inside] = costmap.clearance[rows[inside], cols[inside]] > 0.15
        world = world[unmapped]
        if len(world):
            rospy.loginfo("nav: %d laser points off the map's obstacles kept for %.0f s", len(world),
                          self.obstacle_memory)
            self.obstacles.append((rospy.Time.now().to_sec() + self.obstacle_memory, world))
            self.costmap = None

    def forget_obstacles(self):
        if self.obstacles:
            self.obstacles.clear()
            self.costmap = None
            return True
        return False

    def remembered_points(self, scan):
        """Laser points seen during the last ~scan_memory of travel, in the current base_link frame (points that
        left the forward field of view still guard the robot's sides), or None while the laser cannot be placed."""
        mount = self.sensor_mount(scan.header.frame_id)
        t = self.transform_at(self.odom_frame, scan.header.stamp)  # where the robot stood for this scan
        if mount is None:
            return None
        points = scan_points(np.asarray(scan.ranges), scan.angle_min, scan.angle_increment, scan.range_min,
                             scan.range_max, sensor_pose=mount)
        if t is None or self.scan_memory <= 0:
            return points
        x, y, th = t.transform.translation.x, t.transform.translation.y, yaw_of(t.transform.rotation)
        c, s = math.cos(th), math.sin(th)  # this scan in odom
        in_odom = np.stack([x + c * points[:, 0] - s * points[:, 1], y + s * points[:, 0] + c * points[:, 1]], axis=1)
        if self.memory:
            _, (px, py, pth), _ = self.memory[-1]
            step = math.hypot(x - px, y - py) + 0.5 * abs(wrap(th - pth))
            if step < 0.01:
                self.memory[-1] = (self.odometer, self.memory[-1][1], in_odom)  # standing still: the newest scan
            else:
                self.odometer += step
                self.memory.append((self.odometer, (x, y, th), in_odom))
        else:
            self.memory.append((self.odometer, (x, y, th), in_odom))
        while self.memory and self.memory[0][0] < self.odometer - self.scan_memory:
            self.memory.popleft()
        every = np.concatenate([p for _, _, p in self.memory])
        c, s = math.cos(th), math.sin(th)  # odom -> current base_link
        dx, dy = every[:, 0] - x, every[:, 1] - y
        return np.stack([c * dx + s * dy, -s * dx + c * dy], axis=1)

    def publish_path(self, path):
        msg = Path()
        msg.header.frame_id, msg.header.stamp = self.map_frame, rospy.Time.now()
        for x, y in path:
            pose = PoseStamped(header=msg.header)
            pose.pose.position.x, pose.pose.position.y = x, y
            pose.pose.orientation.w = 1.0
            msg.poses.append(pose)
        self.path_pub.publish(msg)

    # --- driving --------------------------------------------------------------------------------------------
    def drive_to(self, goal_xy, timeout, preempted, feedback=None, done_early=None, goal_slack=0.0,
                 initial_path=None):
        """Plan and follow a path to goal_xy. Returns (outcome, reason); the robot is stopped at the end.
        done_early(pose, costmap), checked about once a second, may end the drive as reached by returning a
        reason (exploration: the frontier got seen on the way). goal_slack: when the map update puts the goal
        into the inflated zone, drive to the nearest free point within this distance of it instead.
        initial_path: a path to goal_xy just planned from the robot's pose, followed until the first replan."""
        wanted, shifts = tuple(goal_xy), 0
        rate = rospy.Rate(self.rate_hz)
        dt = 1.0 / self.rate_hz
        deadline = rospy.Time.now() + rospy.Duration(timeout if timeout > 0 else self.default_timeout)
        path, planned_at, recoveries, command = None, None, 0, (0.0, 0.0)
        replanning, checked_at = None, rospy.Time.now()
        if initial_path:
            path, planned_at = list(initial_path), rospy.Time.now()
            self.publish_path(path)
        try:
            while not rospy.is_shutdown():
                if preempted():
                    return PREEMPTED, "preempted"
                now = rospy.Time.now()
                if now > deadline:
                    return TIMEOUT, "not reached in %.0f s" % (timeout if timeout > 0 else self.default_timeout)
                pose = self.robot_pose()
                costmap = self.current_costmap(pose) if pose is not None else None
                if pose is None or costmap is None:
                    self.stop()
                    self.tick(rate)
                    continue
                if done_early is not None and (now - checked_at).to_sec() >= 1.0:
                    checked_at = now
                    reason = done_early(pose, costmap)
                    if reason:
                        return REACHED, reason
                result = None
                if path is None:
                    result = self.plan(costmap, pose[:2], goal_xy, True)  # standing still: plan here
                    planned_at = now
                elif replanning is None and (now - planned_at).to_sec() >= self.replan_period:
                    if self.sync_pub is not None:  # synchronous: the clock waits for the plan, so a run repeats
                        result = self.plan(costmap, pose[:2], goal_xy, True)
                    else:
                        replanning = self.planner_pool.submit(self.plan, costmap, pose[:2], goal_xy, True)
                    planned_at = now
                elif replanning is not None and replanning.done():
                    result, replanning = replanning.result(), None
                if result is not None:
                    if result.status == "goal_blocked" and goal_slack > 0 and shifts < 3:
                        shifted = nearest_free_point(costmap, wanted, goal_slack)
                        if shifted is not None and shifted != tuple(goal_xy):
                            goal_xy, shifts = shifted, shifts + 1
                            planned_at = now - rospy.Duration(self.replan_period)  # plan again at once
                            continue
                    if not result.ok:
                        if path is None and recoveries == 0:
                            return UNREACHABLE, "no path (%s)" % result.status
                        recoveries += 1
                        if recoveries > self.max_recoveries:
                            return BLOCKED, "path lost (%s) after %d recoveries" % (result.status, recoveries - 1)
                        self.recover(preempted)
                        path, command = None, (0.0, 0.0)
                        continue
                    path = result.path
                    self.publish_path(path)
                pose = self.robot_pose() or pose  # the costmap and planning above may have taken a while
                v, w, done, remaining = self.follower.command(pose, path, command, dt)
                if feedback is not None:
                    feedback(remaining, pose)
                if done and abs(command[0]) < 1e-3:
                    return REACHED, "reached within %.2f m" % self.follower.goal_tolerance
                if self.blocked(v, w, remaining):
                    if remaining <= 2.0 * self.follower.goal_tolerance:
                        return REACHED, "stopped %.2f m before the goal: obstacle ahead" % remaining
                    # After a contact the laser has missed something: no alternative arc, recover.
                    alternative = None if self.touched() else self.alternative(v, w, remaining)
                    if alternative is None:
                        recoveries += 1
                        if recoveries > self.max_recoveries:
                            return BLOCKED, "obstacle on the way after %d recoveries" % (recoveries - 1)
                        rospy.loginfo("nav: obstacle ahead, recovery %d", recoveries)
                        self.remember_obstacles(pose, costmap)
                        self.recover(preempted)
                        path, command, replanning = None, (0.0, 0.0), None
                        continue
                    v, w = alternative
                command = (v, w)
                self.send(v, w)
                self.tick(rate)
            return PREEMPTED, "shutting down"
        finally:
            self.stop()

    def recover(self, preempted):
        """Stop; when wedged (an obstacle within a hand's breadth of the footprint) back off ~recovery_back_off
        metres if the laser points remembered from the way here leave the way back clear; then turn a quarter
        turn on the spot (safe for the round footprint)."""
        self.stop()
        scan = self.latest(self.scans)
        points = self.remembered_points(scan) if scan is not None else None
        if self.recovery_back_off > 0 and points is not None and back_off_clear(
                points, self.footprint_radius, self.recovery_back_off):
            rospy.loginfo("nav: recovery: backing off %.2f m", self.recovery_back_off)
            self.run_segments(plan_motion("back", self.recovery_back_off), preempted)
        self.run_segments(plan_motion("turn", math.pi / 2), preempted, check_scan=False)

    def run_segments(self, segments, preempted, progress=None, check_scan=True):
        """Drive segments closed-loop on the map pose. Returns DONE, BLOCKED or PREEMPTED (Move codes)."""
        rate = rospy.Rate(self.rate_hz)
        total = sum(abs(s.amount) for s in segments) or 1.0
        done_amount = 0.0
        try:
            for segment in segments:
                start = self.robot_pose()
                while start is None and not rospy.is_shutdown():
                    self.tick(rate)
                    start = self.robot_pose()
                while not rospy.is_shutdown():
                    if preempted():
                        return MoveResult.PREEMPTED
                    pose = self.robot_pose()
                    if pose is None:
                        self.stop()
                        self.tick(rate)
                        continue
                    if segment.kind == "translate":
                        covered = math.hypot(pose[0] - start[0], pose[1] - start[1])
                        left = abs(segment.amount) - covered
                        v = math.copysign(min(self.follower.max_linear, max(0.05, left)), segment.amount)
                        command = (v, 0.0)
                    else:
                        covered = abs(wrap(pose[2] - start[2]))
                        left = abs(segment.amount) - covered
                        w = math.copysign(min(self.follower.max_angular, max(0.15, 1.5 * left)), segment.amount)
                        command = (0.0, w)
                    if left <= (0.02 if segment.kind == "translate" else 0.03):
                        break
                    if check_scan and self.blocked(*command):
                        return MoveResult.BLOCKED
                    self.send(*command)
                    if progress is not None:
                        progress(min(1.0, (done_amount + covered) / total))
                    self.tick(rate)
                done_amount += abs(segment.amount)
            return MoveResult.DONE
        finally:
            self.stop()

    def claim(self, server, result, taken=None):
        """Take the motion lock, or abort the goal with a reason when another motion runs. In synchronous
        mode the motion then starts at the next control period's boundary on the clock, so that a run repeats
        whenever the goal arrived within that period; taken() is called before that wait and every half second
        during it (the explore bench holds the clock until nav has taken its goal in, and a first feedback can
        reach a SimpleActionClient before it knows its own goal)."""
        if self.motion_lock.acquire(blocking=False):
            with self.command_lock:
                self.halted = False
            if self.sync_pub is not None:
                period = 1.0 / self.rate_hz
                start = rospy.Time.from_sec((math.floor(rospy.get_time() / period + 1e-6) + 1) * period)
                if taken is not None:
                    taken()
                self.sleep_until(start, meanwhile=taken)
            return True
        result.reason = "another motion is running"
        server.set_aborted(result, result.reason)
        return False

    # --- action servers -------------------------------------------------------------------------------------
    def finish_goto(self, server, result, outcome, reason):
        result.outcome, result.reason = outcome, reason
        result.final_pose = self.stamped(self.robot_pose())
        rospy.loginfo("nav: %s: %s", server.action_server.ns, reason)
        if outcome == REACHED:
            server.set_succeeded(result, reason)
        elif outcome == PREEMPTED:
            server.set_preempted(result, reason)
        else:
            server.set_aborted(result, reason)

    def goto_feedback(self, server, feedback_type):
        def send(remaining, pose):
            server.publish_feedback(feedback_type(distance_remaining=remaining, current_pose=self.stamped(pose)))
        return send

    def execute_goto_pose(self, goal):
        server, result = self.servers["goto_pose"], GotoPoseResult()
        if not self.claim(server, result):
            return
        try:
            target = goal.target.pose.position
            frame = goal.target.header.frame_id or self.map_frame
            if frame != self.map_frame or not (math.isfinite(target.x) and math.isfinite(target.y)):
                self.finish_goto(server, result, UNREACHABLE, "target must be a finite point in frame %s, got %s"
                                 % (self.map_frame, frame))
                return
            outcome, reason = self.drive_to((target.x, target.y), goal.timeout, server.is_preempt_requested,
                                            self.goto_feedback(server, GotoPoseFeedback))
            if outcome == REACHED and goal.align_heading:
                pose = self.robot_pose()
                turn = wrap(yaw_of(goal.target.pose.orientation) - pose[2]) if pose else 0.0
                if self.run_segments(plan_motion("turn", turn), server.is_preempt_requested) == MoveResult.PREEMPTED:
                    outcome, reason = PREEMPTED, "preempted while aligning"
            self.finish_goto(server, result, outcome, reason)
        finally:
            self.motion_lock.release()

    def execute_goto_node(self, goal):
        server, result = self.servers["goto_node"], GotoNodeResult()
        if not self.claim(server, result):
            return
        try:
            with self.lock:
                graphs = [self.graphs.get("planner"), self.graphs.get("regions")]
            nodes = (n for graph in graphs if graph is not None for n in graph.nodes)
            node = next((n for n in nodes if n.id == goal.node_id), None)
            if node is None:
                self.finish_goto(server, result, GotoNodeResult.UNKNOWN_NODE,
                                 "node %d is not in the topological graph" % goal.node_id)
                return
            # A region's centroid may lie in the inflated zone (or outside an L-shaped region): drive to the
            # nearest free point instead.
            target = (node.centroid.x, node.centroid.y)
            costmap = self.current_costmap(self.robot_pose())
            if costmap is not None:
                target = nearest_free_point(costmap, target, self.node_goal_radius) or target
            outcome, reason = self.drive_to(target, goal.timeout, server.is_preempt_requested,
                                            self.goto_feedback(server, GotoNodeFeedback))
            self.finish_goto(server, result, outcome, reason)
        finally:
            self.motion_lock.release()

    def execute_move(self, goal):
        server, result = self.servers["move"], MoveResult()
        if not self.claim(server, result):
            return
        try:
            try:
                segments = plan_motion(goal.motion, goal.amount)
            except ValueError as e:
                result.outcome, result.reason = MoveResult.REFUSED, str(e)
                server.set_aborted(result, result.reason)
                return
            # Backing up is checked on the map as it is, without the footprint clearing: what the laser never
            # saw (behind the robot) stays an obstacle, so backing into it is refused.
            pose = self.robot_pose()
            costmap = self.current_costmap(pose, clear_footprint=goal.motion != MoveGoal.BACK) if pose else None
            if pose is None or costmap is None or not motion_is_free(costmap, pose, segments):
                result.outcome = MoveResult.REFUSED
                result.reason = "no map or pose yet" if pose is None or costmap is None else "the motion would collide"
                server.set_aborted(result, result.reason)
                return
            result.outcome = self.run_segments(segments, server.is_preempt_requested,
                                               lambda f: server.publish_feedback(MoveFeedback(progress=f)),
                                               check_scan=goal.motion != "back")
            result.reason = {MoveResult.DONE: "done", MoveResult.BLOCKED: "obstacle on the way",
                             MoveResult.PREEMPTED: "preempted"}[result.outcome]
            {MoveResult.DONE: server.set_succeeded, MoveResult.PREEMPTED: server.set_preempted}.get(
                result.outcome, server.set_aborted)(result, result.reason)
        finally:
            self.motion_lock.release()

    def execute_explore(self, goal):
        server, result = self.servers["explore"], ExploreResult()
        if not self.claim(server, result, taken=lambda: server.publish_feedback(ExploreFeedback())):
            return
        try:
            self.explore(goal, server, result)
        finally:
            self.motion_lock.release()

    def explore(self, goal, server, result):
        started = rospy.Time.now()
        # blacklist: (x, y, radius, until); unreachable: no-path failures per metre cell (the first is retried)
        # visited: cells (world points) of frontiers reached without new area, never chosen again
        blacklist, unreachable, path_length, last = [], {}, [0.0], [self.robot_pose()]
        visited = np.zeros((0, 2))
        escapes = 0  # recoveries since the last frontier reached, when no frontier was reachable from here

        def explored_area(costmap):
            return float(np.count_nonzero(costmap.free)) * costmap.resolution ** 2

        def track(remaining, pose):
            if last[0] is not None:
                path_length[0] += math.hypot(pose[0] - last[0][0], pose[1] - last[0][1])
            last[0] = pose
            costmap = self.costmap
            server.publish_feedback(ExploreFeedback(explored_area=explored_area(costmap) if costmap else 0.0,
                                                    path_length=path_length[0]))

        def finish(outcome, reason):
            costmap = self.current_costmap()
            result.outcome, result.reason = outcome, reason
            result.explored_area = explored_area(costmap) if costmap else 0.0
            result.path_length = path_length[0]
            rospy.loginfo("nav: explore: %s (%.0f m^2, %.1f m driven); timings: %s", reason, result.explored_area,
                          result.path_length, self.timings)
            {ExploreResult.PREEMPTED: server.set_preempted, ExploreResult.FAILED: server.set_aborted}.get(
                outcome, server.set_succeeded)(result, reason)

        while not rospy.is_shutdown():
            if server.is_preempt_requested():
                return finish(ExploreResult.PREEMPTED, "preempted")
            pose = self.robot_pose()
            costmap = self.current_costmap(pose) if pose is not None else None
            if costmap is None or pose is None:
                self.pause(0.5)
                continue
            if goal.time_budget > 0 and (rospy.Time.now() - started).to_sec() >= goal.time_budget:
                return finish(ExploreResult.BUDGET_REACHED, "time budget of %.0f s spent" % goal.time_budget)
            if goal.area_budget > 0 and explored_area(costmap) >= goal.area_budget:
                return finish(ExploreResult.BUDGET_REACHED, "%.0f m^2 explored" % explored_area(costmap))
            clock = time.monotonic()
            frontiers = find_frontiers(costmap, self.frontier_min_size, self.frontier_max_pocket, self.frontier_wall_gap)
            self.timings.add("frontiers", time.monotonic() - clock)
            self.publish_frontiers(frontiers)
            now = rospy.Time.now().to_sec()
            blacklist = [entry for entry in blacklist if entry[3] > now]
            clock, skipped = time.monotonic(), {}
            choice = choose_frontier(frontiers, pose[:2], costmap, [entry[:3] for entry in blacklist],
                                     self.frontier_scoring, robot_yaw=pose[2], skipped=skipped, visited=visited)
            self.timings.add("frontier_choice", time.monotonic() - clock)
            if choice is None and self.forget_obstacles():
                continue  # what the laser marked may have closed the way: look again on the map alone
            if choice is None and any(math.isfinite(entry[3]) for entry in blacklist):
                blacklist = [entry for entry in blacklist if not math.isfinite(entry[3])]  # retry them now
                continue
            if choice is None and skipped.get("unreachable") and escapes < self.max_recoveries:
                # Frontiers the map shows but no path to them: the robot may have wedged itself where its
                # inflated footprint closes every way out. Back off and turn, then look again.
                escapes += 1
                rospy.loginfo("nav: explore: %d frontiers unreachable from here: recovery %d of %d before giving up",
                              skipped["unreachable"], escapes, self.max_recoveries)
                self.recover(server.is_preempt_requested)
                continue
            if choice is None:
                return finish(ExploreResult.COMPLETE, "no reachable frontier left (%d frontiers%s; %d blacklisted)"
                              % (len(frontiers), skipped_summary(skipped), len(blacklist)))
            area_before = explored_area(costmap)
            rospy.loginfo("nav: explore: to the frontier at (%.1f, %.1f): %.1f m^2 to see, %.1f m of path, %.0f deg "
                          "of turn (%d frontiers%s)", *choice.target_xy, choice.gain_m2, choice.plan.length_m,
                          math.degrees(choice.turn), len(frontiers), skipped_summary(skipped))
            seen = frontier_points(choice.frontier, costmap)

            def frontier_seen(pose, costmap):
                if frontier_open_fraction(seen, costmap, self.frontier_max_pocket,
                                          self.frontier_wall_gap) < self.frontier_seen_fraction:
                    return "frontier seen on the way"
                return None

            timeout = self.frontier_timeout + self.frontier_time_per_m * choice.plan.length_m / self.follower.max_linear
            outcome, reason = self.drive_to(choice.target_xy, timeout, server.is_preempt_requested, track,
                                            done_early=frontier_seen, goal_slack=1.0,
                                            initial_path=choice.plan.path)
            if outcome == PREEMPTED:
                return finish(ExploreResult.PREEMPTED, "preempted")
            costmap = self.current_costmap()
            gained = explored_area(costmap) - area_before
            if outcome == REACHED:
                escapes = 0
            if outcome == REACHED and gained < self.frontier_scoring.min_gain:
                # Driven there in vain: its cells are not a frontier worth a visit, however the map splits them.
                visited = np.vstack([visited, seen])
                rospy.loginfo("nav: explore: frontier at (%.1f, %.1f) dropped: %.1f m^2 of new area there",
                              *choice.target_xy, max(0.0, gained))
            elif outcome != REACHED:
                place = (round(choice.frontier.centroid[0]), round(choice.frontier.centroid[1]))
                unreachable[place] = unreachable.get(place, 0) + (outcome == UNREACHABLE)
                retry = now + self.unreachable_retry if outcome == UNREACHABLE and unreachable[place] == 1 else math.inf
                rospy.loginfo("nav: explore: frontier at (%.1f, %.1f) blacklisted%s: %s", *choice.target_xy,
                              " for %.0f s" % self.unreachable_retry if math.isfinite(retry) else "", reason)
                blacklist.append((choice.frontier.centroid[0], choice.frontier.centroid[1], 1.0, retry))
        finish(ExploreResult.PREEMPTED, "shutting down")

    def plan(self, costmap, start, goal, smooth):
        """nifti_nav.planner.plan, timed."""
        started = time.monotonic()
        try:
            return plan(costmap, start, goal, smooth=smooth)
        finally:
            self.timings.add("plan", time.monotonic() - started)

    def publish_timings(self, _event):
        """DiagnosticArray on diagnostics: the map-sized computations' durations and the map's size."""
        costmap = self.last_costmap
        status = DiagnosticStatus(level=DiagnosticStatus.OK, name="nav: map computations",
                                  hardware_id=rospy.get_name(), message=str(self.timings))
        status.values = [KeyValue(key, "%.3f" % value if isinstance(value, float) else str(value))
                         for key, value in self.timings.flat()]
        if costmap is not None:
            status.values.append(KeyValue("map_cells", str(costmap.grid.size)))
        out = DiagnosticArray(status=[status])
        out.header.stamp = rospy.Time.now()
        self.diagnostics_pub.publish(out)

    def publish_frontiers(self, frontiers):
        out = MarkerArray()
        out.markers.append(Marker(action=Marker.DELETEALL))
        for i, f in enumerate(frontiers):
            m = Marker(ns="frontiers", id=i, type=Marker.SPHERE, action=Marker.ADD)
            m.header.frame_id, m.header.stamp = self.map_frame, rospy.Time.now()
            m.pose.position = Point(f.centroid[0], f.centroid[1], 0.2)
            m.pose.orientation.w = 1.0
            m.scale.x = m.scale.y = m.scale.z = 0.2 + min(1.0, 0.1 * f.length_m)
            m.color = ColorRGBA(1.0, 0.4, 0.0, 0.8)
            out.markers.append(m)
        self.frontier_pub.publish(out)


def main():
    rospy.init_node("nav")
    NavNode()
    rospy.spin()


if __name__ == "__main__":
    main()
