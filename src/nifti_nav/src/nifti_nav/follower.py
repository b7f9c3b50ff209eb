"""Path following (pure pursuit) and a laser-based check of the arc about to be driven.

PurePursuit is stateless between calls apart from the previous command the caller passes
in, so the path may be replaced (replanned) at any time.
"""

import math

import numpy as np


def _wrap_angle(angle):
    return math.atan2(math.sin(angle), math.cos(angle))


def _limit(value, low, high):
    return min(max(value, low), high)


def quantized(value, resolution):
    """value rounded to a multiple of resolution (<= 0: unchanged). Velocity commands go out quantized: numpy's
    vectorized math can differ in the last bit from run to run (its SIMD loops depend on memory alignment),
    and a closed loop would grow that into a different run; a motor controller's resolution is coarser anyway."""
    if resolution <= 0 or not math.isfinite(value):
        return value
    return round(value / resolution) * resolution


class PurePursuit:
    """Pure pursuit controller for a differential-drive robot.

    Args:
        lookahead: distance along the path of the point steered to [m].
        max_linear: maximum forward speed [m/s].
        max_angular: maximum turn rate magnitude [rad/s].
        max_linear_accel: maximum change of linear speed [m/s^2].
        max_angular_accel: maximum change of turn rate [rad/s^2].
        goal_tolerance: distance to the last path point at which the goal is reached [m].
        rotate_in_place_angle: heading error [rad] above which the robot turns on the spot.
        min_linear: speed [m/s] kept while approaching the goal so it is reached in finite
            time (capped by max_linear).
    """

    def __init__(self, lookahead=0.6, max_linear=0.5, max_angular=1.0, max_linear_accel=0.5,
                 max_angular_accel=1.5, goal_tolerance=0.2, rotate_in_place_angle=0.8,
                 min_linear=0.05):
        values = dict(lookahead=lookahead, max_linear=max_linear, max_angular=max_angular,
                      max_linear_accel=max_linear_accel, max_angular_accel=max_angular_accel,
                      goal_tolerance=goal_tolerance, rotate_in_place_angle=rotate_in_place_angle)
        for name, value in values.items():
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
        if not (math.isfinite(min_linear) and min_linear >= 0):
            raise ValueError(f"min_linear must be a finite number >= 0, got {min_linear!r}")
        self.lookahead = lookahead
        self.max_linear = max_linear
        self.max_angular = max_angular
        self.max_linear_accel = max_linear_accel
        self.max_angular_accel = max_angular_accel
        self.goal_tolerance = goal_tolerance
        self.rotate_in_place_angle = rotate_in_place_angle
        self.min_linear = min(min_linear, max_linear)

    def command(self, pose, path, previous=(0.0, 0.0), dt=0.1):
        """Velocity command to follow path from pose.

        Args:
            pose: (x, y, yaw) of the robot in the path frame.
            path: list of (x, y) points, at least one.
            previous: (v, w) commanded at the previous step (for acceleration limits).
            dt: time until the next command [s].

        Returns:
            (v, w, done, distance_remaining): done is True once within goal_tolerance of
            the last point, after which (v, w) ramp down to zero; distance_remaining is the
            distance along the path from the robot's closest point to the end [m].
        """
        if not (math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be a finite number > 0, got {dt!r}")
        points = np.asarray(path, dtype=float)
        if points.ndim != 2 or points.shape[1] != 2 or len(points) == 0:
            raise ValueError("path must be a non-empty list of (x, y) points")
        x, y, yaw = (float(v) for v in pose)
        previous_v, previous_w = (float(v) for v in previous)

        closest, remaining, progress = self._project(points, x, y)
        goal = points[-1]
        goal_distance = math.hypot(goal[0] - x, goal[1] - y)
        # Near the end of the path (not merely near its end point on a loop): goal reached.
        done = goal_distance <= self.goal_tolerance and remaining <= self.lookahead
        if done:
            return (*self._ramp(previous_v, previous_w, 0.0, 0.0, dt), True, remaining)

        target = self._lookahead_point(points, closest, progress)
        dx, dy = target[0] - x, target[1] - y
        # Target in the robot frame.
        ahead = math.cos(yaw) * dx + math.sin(yaw) * dy
        left = -math.sin(yaw) * dx + math.cos(yaw) * dy
        heading_error = math.atan2(left, ahead)

        if abs(heading_error) > self.rotate_in_place_angle:
            # Turn on the spot; slow down the turn early enough not to overshoot much.
            turn_rate = min(self.max_angular,
                            math.sqrt(2.0 * self.max_angular_accel * abs(heading_error)))
            v_target, w_target = 0.0, math.copysign(turn_rate, heading_error)
        else:
            distance_sq = ahead * ahead + left * left
            curvature = 2.0 * left / distance_sq if distance_sq > 1e-12 else 0.0
            # Slow down so the robot can stop at the goal within the acceleration limit.
            stopping_speed = math.sqrt(2.0 * self.max_linear_accel
                                       * max(0.0, goal_distance - 0.5 * self.goal_tolerance))
            v_target = min(self.max_linear, max(stopping_speed, self.min_linear))
            if abs(curvature) * v_target > self.max_angular:
                v_target = self.max_angular / abs(curvature)  # keep the curvature
            w_target = curvature * v_target
        v, w = self._ramp(previous_v, previous_w, v_target, w_target, dt)
        return v, w, False, remaining

    def _ramp(self, previous_v, previous_w, v_target, w_target, dt):
        """Moves towards the target within the acceleration and speed limits."""
        dv = self.max_linear_accel * dt
        dw = self.max_angular_accel * dt
        v = _limit(v_target, previous_v - dv, previous_v + dv)
        w = _limit(w_target, previous_w - dw, previous_w + dw)
        return (_limit(v, -self.max_linear, self.max_linear),
                _limit(w, -self.max_angular, self.max_angular))

    @staticmethod
    def _project(points, x, y):
        """Closest path point to (x, y): (point, length from it to the end, (segment, t))."""
        if len(points) == 1:
            return points[0], 0.0, (0, 0.0)
        starts, ends = points[:-1], points[1:]
        deltas = ends - starts
        lengths_sq = np.maximum((deltas ** 2).sum(axis=1), 1e-12)
        t = np.clip(((np.array([x, y]) - starts) * deltas).sum(axis=1) / lengths_sq, 0.0, 1.0)
        projections = starts + t[:, None] * deltas
        distances = np.hypot(projections[:, 0] - x, projections[:, 1] - y)
        segment = int(np.argmin(distances))
        lengths = np.sqrt(lengths_sq)
        remaining = (1.0 - t[segment]) * lengths[segment] + lengths[segment + 1:].sum()
        return projections[segment], float(remaining), (segment, float(t[segment]))

    def _lookahead_point(self, points, closest, progress):
        """Point lookahead metres along the path after closest (the end point if shorter)."""
        segment, _ = progress
        left_to_walk = self.lookahead
        current = closest
        for index in range(segment + 1, len(points)):
            step = math.hypot(points[index][0] - current[0], points[index][1] - current[1])
            if step >= left_to_walk:
                fraction = left_to_walk / step
                return current + fraction * (points[index] - current)
            left_to_walk -= step
            current = points[index]
        return points[-1]


def scan_blocked(ranges, angle_min, angle_increment, v, w, robot_radius, horizon_s,
                 range_min=0.0, range_max=math.inf, sensor_pose=(0.0, 0.0, 0.0)):
    """Whether driving at (v, w) for horizon_s brings the robot onto a laser point.

    sensor_pose: (x, y, yaw) of the laser in base_link, whose origin is the centre of the
    circular footprint of radius robot_radius. The arc is sampled; a point blocks the motion when it
    comes within robot_radius of a sampled centre that is closer to it than the current
    centre is, so turning on the spot or moving away from something already too close is
    never blocked. Invalid readings (non-finite, <= range_min, > range_max) are ignored.
    """
    if not (math.isfinite(robot_radius) and robot_radius > 0):
        raise ValueError(f"robot_radius must be a finite number > 0, got {robot_radius!r}")
    if not (math.isfinite(horizon_s) and horizon_s >= 0):
        raise ValueError(f"horizon_s must be a finite number >= 0, got {horizon_s!r}")
    if not all(math.isfinite(value) for value in (angle_min, angle_increment, v, w)):
        raise ValueError("angle_min, angle_increment, v and w must be finite")
    points = scan_points(ranges, angle_min, angle_increment, range_min, range_max, sensor_pose)
    return points_blocked(points, v, w, robot_radius, horizon_s)


def scan_points(ranges, angle_min, angle_increment, range_min=0.0, range_max=math.inf, sensor_pose=(0.0, 0.0, 0.0)):
    """Valid laser returns as (N, 2) points in base_link."""
    readings = np.asarray(ranges, dtype=float).ravel()
    angles = angle_min + angle_increment * np.arange(len(readings))
    with np.errstate(invalid="ignore"):
        valid = np.isfinite(readings) & (readings > range_min) & (readings <= range_max)
    sx, sy, syaw = sensor_pose
    beam = angles[valid] + syaw
    return np.stack([sx + readings[valid] * np.cos(beam), sy + readings[valid] * np.sin(beam)], axis=1)


def points_blocked(points, v, w, robot_radius, horizon_s):
    """Whether driving at (v, w) for horizon_s brings the round footprint onto one of `points` ((N, 2), base_link);
    a point only blocks when the motion brings the footprint closer to it (see scan_blocked)."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    if len(points) == 0 or abs(v) * horizon_s == 0.0:
        return False
    travel = abs(v) * horizon_s
    samples = int(math.ceil(travel / (0.25 * robot_radius))) + 1
    times = np.linspace(0.0, horizon_s, samples + 1)[1:]
    if abs(w) < 1e-9:
        centres = np.stack([v * times, np.zeros_like(times)], axis=1)
    else:
        turn = w * times
        centres = np.stack([v / w * np.sin(turn), v / w * (1.0 - np.cos(turn))], axis=1)

    current_distance = np.hypot(points[:, 0], points[:, 1])
    distances = np.hypot(points[None, :, 0] - centres[:, None, 0],
                         points[None, :, 1] - centres[:, None, 1])
    hits = (distances < robot_radius) & (distances < current_distance[None, :] - 1e-9)
    return bool(hits.any())


def back_off_clear(points, robot_radius, distance=0.3, near=0.15):
    """Whether a recovery should first back off `distance` [m]: some point ((N, 2), base_link) lies within
    `near` of the round footprint, and the straight way back is clear of all of them (points_blocked)."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    if len(points) == 0 or not (np.hypot(points[:, 0], points[:, 1]) < robot_radius + near).any():
        return False
    return not points_blocked(points, -distance, 0.0, robot_radius, 1.0)


def clear_alternative(points, v, w, robot_radius, horizon_s, max_angular, speed_scales=(1.0, 0.6),
                      turn_steps=(0.15, 0.3, 0.45, 0.6, 0.8)):
    """The command nearest (v, w) whose arc is clear of `points` ((N, 2), base_link), or None.

    Tried in order of deviation: the same speed with gentler or sharper turns, then slower speeds, each over the
    distance the blocked command would have covered (a slower command is not cleared merely by looking less
    far). Used when pure pursuit cuts a corner the laser sees closer than the map does.
    """
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    travel = abs(v) * horizon_s
    if travel == 0.0:
        return None
    near = points[np.hypot(points[:, 0], points[:, 1]) <= travel + robot_radius + 0.1]
    candidates = []
    for scale in speed_scales:
        for dw in (0.0,) + tuple(s for t in turn_steps for s in (t, -t)):
            if scale == 1.0 and dw == 0.0:
                continue  # the blocked command itself
            cw = _limit(w + dw, -max_angular, max_angular)
            candidates.append((abs(dw) + 2.0 * (1.0 - scale), v * scale, cw))
    candidates.sort(key=lambda c: c[0])
    for _, cv, cw in candidates:
        if not points_blocked(near, cv, cw, robot_radius, travel / abs(cv)):
            return cv, cw
    return None
