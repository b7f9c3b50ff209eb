"""Differential-drive kinematics with velocity/acceleration limits and the four-alpha odometry model."""
import math
from dataclasses import dataclass

import numpy as np


def wrap_angle(a):
    return math.atan2(math.sin(a), math.cos(a))


@dataclass
class DriveLimits:
    max_linear_speed: float = 1.0  # m/s
    max_angular_speed: float = 1.5  # rad/s
    max_linear_accel: float = 1.0  # m/s^2
    max_angular_accel: float = 3.0  # rad/s^2


def _approach(current, target, max_step):
    return current + max(-max_step, min(max_step, target - current))


def limit_velocity(current, command, limits, dt):
    """Next (v, w): the command clamped to the speed limits, reached no faster than the accelerations allow."""
    v_cmd = max(-limits.max_linear_speed, min(limits.max_linear_speed, command[0]))
    w_cmd = max(-limits.max_angular_speed, min(limits.max_angular_speed, command[1]))
    return (_approach(current[0], v_cmd, limits.max_linear_accel * dt),
            _approach(current[1], w_cmd, limits.max_angular_accel * dt))


def integrate_pose(pose, v, w, dt):
    """Exact unicycle motion over dt at constant (v, w)."""
    x, y, th = pose
    if abs(w) < 1e-9:
        return x + v * dt * math.cos(th), y + v * dt * math.sin(th), th
    th2 = th + w * dt
    r = v / w
    return x + r * (math.sin(th2) - math.sin(th)), y - r * (math.cos(th2) - math.cos(th)), wrap_angle(th2)


def waypoint_command(pose, target, linear_speed, angular_speed):
    """(v, w) steering from pose (x, y, yaw) towards target (x, y): turn first, then drive and correct."""
    dx, dy = target[0] - pose[0], target[1] - pose[1]
    heading_error = wrap_angle(math.atan2(dy, dx) - pose[2])
    w = max(-angular_speed, min(angular_speed, 2.0 * heading_error))
    v = linear_speed * max(0.0, math.cos(heading_error)) ** 4 * min(1.0, math.hypot(dx, dy))
    return v, w


def odometry_increment(before, after):
    """(rot1, trans, rot2) of the motion before -> after (Probabilistic Robotics, Table 5.5); backward motion
    gives a negative translation rather than a half turn."""
    dx, dy = after[0] - before[0], after[1] - before[1]
    trans = math.hypot(dx, dy)
    rot1 = wrap_angle(math.atan2(dy, dx) - before[2]) if trans > 1e-9 else 0.0
    if abs(rot1) > math.pi / 2:
        rot1 = wrap_angle(rot1 - math.pi)
        trans = -trans
    rot2 = wrap_angle(after[2] - before[2] - rot1)
    return rot1, trans, rot2


def apply_increment(pose, rot1, trans, rot2):
    x, y, th = pose
    return x + trans * math.cos(th + rot1), y + trans * math.sin(th + rot1), wrap_angle(th + rot1 + rot2)


class OdometryNoise:
    """Four-alpha odometry model (Thrun, Burgard, Fox 2005, sample_motion_model_odometry): each odometry
    update perturbs the true increment (rot1, trans, rot2) by zero-mean Gaussians with variances
        rot1, rot2: alpha1 * rot^2 + alpha2 * trans^2
        trans:      alpha3 * trans^2 + alpha4 * (rot1^2 + rot2^2)
    The simulator applies it once per odometry update, so the alphas refer to that update period."""

    def __init__(self, alphas=(0.0, 0.0, 0.0, 0.0), seed=0):
        alphas = tuple(float(a) for a in alphas)
        if len(alphas) != 4 or any(not math.isfinite(a) or a < 0 for a in alphas):
            raise ValueError("odometry noise needs four finite alphas >= 0, got %r" % (alphas,))
        self.alphas = alphas
        self.rng = np.random.default_rng(seed)

    def variances(self, rot1, trans, rot2):
        a1, a2, a3, a4 = self.alphas
        return (a1 * rot1 ** 2 + a2 * trans ** 2,
                a3 * trans ** 2 + a4 * (rot1 ** 2 + rot2 ** 2),
                a1 * rot2 ** 2 + a2 * trans ** 2)

    def noisy_increment(self, rot1, trans, rot2):
        s1, st, s2 = (math.sqrt(v) for v in self.variances(rot1, trans, rot2))
        n1, nt, n2 = self.rng.standard_normal(3)
        return rot1 + s1 * n1, trans + st * nt, rot2 + s2 * n2

    def advance(self, odom_pose, true_before, true_after):
        """The odometry pose after the robot truly moved true_before -> true_after."""
        return apply_increment(odom_pose, *self.noisy_increment(*odometry_increment(true_before, true_after)))
