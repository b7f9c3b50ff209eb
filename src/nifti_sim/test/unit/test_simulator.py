import math

import numpy as np
import pytest

from nifti_sim.simulator import LaserConfig, Simulator
from nifti_sim.world import load_world


@pytest.fixture
def sim(make_world):
    return Simulator(load_world(make_world()), laser=LaserConfig(x=0.0, range_noise=0.01), seed=5)


def beam(sim, angle):
    return int(np.argmin(np.abs(sim.laser_angles() - angle)))


def test_ranges_to_walls_are_within_noise(sim):
    ranges = np.array([sim.scan() for _ in range(200)])
    left = ranges[:, beam(sim, math.pi / 2)]   # north wall inner face at y = 9.5, robot at y = 5
    right = ranges[:, beam(sim, -math.pi / 2)]  # south wall at y = 0.5
    assert left.mean() == pytest.approx(4.5, abs=0.003) and left.std() == pytest.approx(0.01, rel=0.2)
    assert right.mean() == pytest.approx(4.5, abs=0.003)


def test_objects_occlude_and_out_of_range_is_inf(sim):
    ahead = sim.scan()[beam(sim, 0.0)]
    assert ahead == pytest.approx(10.0 - 2.15 - 2.0, abs=0.05)  # the car's rear face, not the wall at 17.5
    sim.laser.range_max = 3.0
    assert math.isinf(sim.scan()[beam(sim, 0.0)])


def test_driving_into_the_car_stops_with_a_collision(sim):
    sim.true_pose = (6.5, 5.0, 0.0)
    collision = None
    for _ in range(500):
        sim.set_command(0.5, 0.0)
        collision = sim.step(0.02)
        if collision:
            break
    assert collision is not None and collision.obstacle == "object"
    assert abs(collision.bearing) < 0.1
    assert sim.true_pose[0] == pytest.approx(7.85 - 0.35, abs=0.02)
    assert sim.velocity == (0.0, 0.0)
    sim.set_command(-0.3, 0.0)  # backing away is allowed
    for _ in range(20):
        assert sim.step(0.02) is None
    assert sim.true_pose[0] < 7.5


def test_bad_commands_are_ignored_and_commands_time_out(sim):
    assert sim.set_command(0.5, 0.0)
    assert not sim.set_command(float("nan"), 0.0)
    assert not sim.set_command(0.1, float("inf"))
    for _ in range(50):
        sim.step(0.02)
    assert sim.true_pose[0] > 2.2  # still driving the last valid command
    for _ in range(100):
        sim.step(0.02)
    assert sim.velocity == (0.0, 0.0)  # 0.5 s without commands: stopped


def test_odometry_starts_at_zero_and_tracks_motion_without_noise(sim):
    sim.set_command(0.5, 0.2)
    for _ in range(25):
        sim.step(0.02)
    x0, y0, _ = (2.0, 5.0, 0.0)
    dx, dy, dth = sim.true_pose[0] - x0, sim.true_pose[1] - y0, sim.true_pose[2]
    assert sim.odom_pose == pytest.approx((dx, dy, dth))


def test_panorama_shape_and_frame_variation(sim):
    a, b = sim.panorama(), sim.panorama()
    assert a.shape == (256, 1024, 3) and a.dtype == np.uint8
    assert not np.array_equal(a, b)  # light and noise vary per frame
    assert np.abs(a.astype(int) - b.astype(int)).mean() < 25
