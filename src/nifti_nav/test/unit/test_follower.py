import math

import numpy as np
import pytest

from nifti_nav.follower import (PurePursuit, back_off_clear, clear_alternative, points_blocked, quantized,
                               scan_blocked)

EPS = 1e-9


def integrate_unicycle(pose, v, w, dt):
    x, y, yaw = pose
    if abs(w) < 1e-9:
        return x + v * dt * math.cos(yaw), y + v * dt * math.sin(yaw), yaw
    return (x + v / w * (math.sin(yaw + w * dt) - math.sin(yaw)),
            y - v / w * (math.cos(yaw + w * dt) - math.cos(yaw)),
            yaw + w * dt)


def distance_to_polyline(point, path):
    best = math.inf
    for a, b in zip(path, path[1:]):
        a, b, p = np.array(a), np.array(b), np.array(point)
        t = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
        best = min(best, float(np.linalg.norm(p - (a + t * (b - a)))))
    return best


def test_pure_pursuit_follows_l_shaped_path_within_limits():
    follower = PurePursuit()
    path = [(0.0, 0.0), (3.0, 0.0), (3.0, 3.0)]
    pose, command, dt = (0.0, 0.0, 0.0), (0.0, 0.0), 0.05
    done_at = None
    for step in range(2000):
        v, w, done, remaining = follower.command(pose, path, command, dt)
        assert abs(v) <= follower.max_linear + EPS and abs(w) <= follower.max_angular + EPS
        assert abs(v - command[0]) <= follower.max_linear_accel * dt + EPS
        assert abs(w - command[1]) <= follower.max_angular_accel * dt + EPS
        assert remaining >= 0.0
        command = (v, w)
        if done and done_at is None:
            done_at = step
        if done and v == 0.0 and w == 0.0:
            break
        pose = integrate_unicycle(pose, v, w, dt)
        assert distance_to_polyline(pose[:2], path) < 0.25
    assert done_at is not None and done_at * dt < 30.0
    assert math.dist(pose[:2], path[-1]) <= follower.goal_tolerance
    assert command == (0.0, 0.0)


def test_rotates_in_place_when_heading_error_is_large():
    follower = PurePursuit()
    pose, command, dt = (0.0, 0.0, math.pi - 0.1), (0.0, 0.0), 0.05
    path = [(0.0, 0.0), (3.0, 0.0)]
    turned = 0.0
    for _ in range(200):
        v, w, done, _ = follower.command(pose, path, command, dt)
        assert not done
        error = math.atan2(math.sin(-pose[2]), math.cos(-pose[2]))
        if abs(error) > follower.rotate_in_place_angle + 0.1:
            assert v == 0.0 and w < 0.0  # shorter way round is clockwise
        command = (v, w)
        pose = integrate_unicycle(pose, v, w, dt)
        turned += abs(w) * dt
        if v > 0.0:
            break
    assert v > 0.0 and turned > math.pi - 0.1 - follower.rotate_in_place_angle - 0.1


def test_slows_down_into_the_goal():
    follower = PurePursuit()
    path = [(0.0, 0.0), (0.25, 0.0)]
    v, _, done, remaining = follower.command((0.0, 0.0, 0.0), path, (0.5, 0.0), 0.05)
    assert not done and remaining == pytest.approx(0.25)
    assert v < 0.5 - 0.01
    _, _, done, _ = follower.command((0.1, 0.0, 0.0), path, (0.1, 0.0), 0.05)
    assert done


@pytest.mark.parametrize("kwargs", [dict(dt=0.0), dict(dt=math.nan), dict(path=[])])
def test_follower_bad_input_raises(kwargs):
    arguments = dict(pose=(0.0, 0.0, 0.0), path=[(1.0, 0.0)], previous=(0.0, 0.0), dt=0.1)
    arguments.update(kwargs)
    with pytest.raises(ValueError):
        PurePursuit().command(**arguments)
    with pytest.raises(ValueError, match="lookahead"):
        PurePursuit(lookahead=0.0)


def wall_scan(distance_ahead, beams=181):
    """180 degree scan seeing a wall perpendicular to +x at distance_ahead."""
    angles = np.linspace(-math.pi / 2, math.pi / 2, beams)
    with np.errstate(divide="ignore"):
        ranges = np.where(np.cos(angles) > 0.05, distance_ahead / np.cos(angles), np.inf)
    ranges[ranges > 10.0] = np.inf
    return ranges, float(angles[0]), float(angles[1] - angles[0])


def test_scan_blocked_by_wall_ahead_when_driving_forward():
    ranges, angle_min, increment = wall_scan(0.5)
    assert scan_blocked(ranges, angle_min, increment, 0.5, 0.0, 0.35, 1.0)
    assert scan_blocked(ranges, angle_min, increment, 0.5, 0.5, 0.35, 1.0)  # forward arc
    # Too short a drive to reach 0.35 m from the wall.
    assert not scan_blocked(ranges, angle_min, increment, 0.1, 0.0, 0.35, 1.0)


def test_scan_not_blocked_when_turning_in_place_or_backing_off():
    ranges, angle_min, increment = wall_scan(0.5)
    assert not scan_blocked(ranges, angle_min, increment, 0.0, 1.0, 0.35, 2.0)
    assert not scan_blocked(ranges, angle_min, increment, -0.3, 0.0, 0.35, 1.0)
    # Already too close: backing away is free, going on is blocked.
    close, angle_min, increment = wall_scan(0.2)
    assert not scan_blocked(close, angle_min, increment, -0.2, 0.0, 0.35, 1.0)
    assert not scan_blocked(close, angle_min, increment, -0.2, 0.5, 0.35, 1.0)
    assert scan_blocked(close, angle_min, increment, 0.05, 0.0, 0.35, 1.0)


def test_scan_ignores_invalid_readings_and_validates_input():
    ranges, angle_min, increment = wall_scan(0.5)
    ranges[:] = np.nan
    assert not scan_blocked(ranges, angle_min, increment, 0.5, 0.0, 0.35, 1.0)
    with pytest.raises(ValueError, match="robot_radius"):
        scan_blocked(ranges, angle_min, increment, 0.5, 0.0, 0.0, 1.0)
    with pytest.raises(ValueError, match="horizon_s"):
        scan_blocked(ranges, angle_min, increment, 0.5, 0.0, 0.35, -1.0)


def test_scan_blocked_takes_the_sensor_mount_into_account():
    # A point 0.6 m ahead of the laser; driving 0.3 m ahead. Laser at the centre: the point ends 0.3 m from the
    # centre (blocked); laser mounted 0.2 m ahead: 0.5 m (free); laser mounted 0.2 m behind: 0.1 m (blocked).
    ranges = np.full(181, np.inf)
    ranges[90] = 0.6
    args = (-math.pi / 2, math.pi / 180, 0.3, 0.0, 0.35, 1.0)
    assert scan_blocked(ranges, *args)
    assert not scan_blocked(ranges, *args, sensor_pose=(0.2, 0.0, 0.0))
    assert scan_blocked(ranges, *args, sensor_pose=(-0.2, 0.0, 0.0))
    # A mount turned by 90 degrees puts the point to the left, off the straight path.
    assert not scan_blocked(ranges, *args, sensor_pose=(0.0, 0.0, math.pi / 2))


def test_clear_alternative_steers_round_a_corner_the_arc_would_clip():
    # A post 0.55 m ahead and 0.25 m to the left: driving straight clips it, turning right clears it.
    points = np.array([[0.55, 0.25]])
    assert points_blocked(points, 0.4, 0.0, 0.4, 1.0)
    alternative = clear_alternative(points, 0.4, 0.0, 0.4, 1.0, max_angular=1.0)
    assert alternative is not None
    v, w = alternative
    assert w < 0.0 and v > 0.0
    assert not points_blocked(points, v, w, 0.4, 0.4 / v)


def test_clear_alternative_none_when_a_wall_blocks_every_arc():
    wall = np.array([[0.5, y] for y in np.linspace(-2.0, 2.0, 81)])
    assert clear_alternative(wall, 0.4, 0.0, 0.4, 1.0, max_angular=1.0) is None


def test_clear_alternative_keeps_the_look_ahead_distance_at_lower_speed():
    # Slower commands are checked over the same distance: an obstacle dead ahead stays blocking.
    points = np.array([[0.7, 0.0], [0.7, 0.3], [0.7, -0.3], [0.5, 0.5], [0.5, -0.5]])
    assert clear_alternative(points, 0.5, 0.0, 0.4, 1.0, max_angular=1.0, turn_steps=()) is None


def test_back_off_only_when_wedged_and_the_way_back_is_clear():
    corner = np.array([[0.45, 0.2], [0.5, -0.1]])  # an obstacle 0.1 m from a 0.4 m footprint, ahead
    assert back_off_clear(corner, 0.4)
    assert not back_off_clear(corner + [1.0, 0.0], 0.4)  # nothing near: just turn
    behind = np.vstack([corner, [[-0.6, 0.0]]])  # ... and something 0.6 m behind: backing 0.3 m would touch it
    assert not back_off_clear(behind, 0.4)
    assert not back_off_clear(np.zeros((0, 2)), 0.4)


def test_commands_quantized_hide_last_bit_noise():
    a, b = -0.046739832739586026, -0.04673983273958677  # one command of two runs, computed alike
    assert a != b and quantized(a, 1e-4) == quantized(b, 1e-4)
    assert abs(quantized(0.123456, 1e-4) - 0.1235) < 1e-12
    assert quantized(0.3, 0.0) == 0.3 and quantized(0.74, 0.5) == 0.5
