import math

import numpy as np
import pytest

from nifti_sim.motion import (DriveLimits, OdometryNoise, integrate_pose, limit_velocity, odometry_increment,
                              apply_increment)


def test_limits_clamp_speed_and_acceleration():
    limits = DriveLimits(max_linear_speed=1.0, max_angular_speed=1.0, max_linear_accel=0.5, max_angular_accel=2.0)
    assert limit_velocity((0.0, 0.0), (5.0, -5.0), limits, 0.1) == pytest.approx((0.05, -0.2))
    v = (0.0, 0.0)
    for _ in range(100):
        v = limit_velocity(v, (5.0, -5.0), limits, 0.1)
    assert v == pytest.approx((1.0, -1.0))


def test_integration_drives_arcs():
    x, y, th = integrate_pose((0.0, 0.0, 0.0), 1.0, math.pi / 2, 1.0)  # quarter circle of radius 2/pi
    assert (x, y, th) == pytest.approx((2 / math.pi, 2 / math.pi, math.pi / 2))


def test_increment_round_trip_including_reverse():
    for before, after in [((0, 0, 0), (1, 0.2, 0.3)), ((1, 1, 1), (0.8, 0.9, 1.1))]:
        assert apply_increment(before, *odometry_increment(before, after)) == pytest.approx(after)
    assert odometry_increment((0, 0, 0), (-0.1, 0, 0))[1] == pytest.approx(-0.1)


def test_noise_statistics_match_the_four_alpha_model():
    alphas = (0.1, 0.05, 0.2, 0.02)
    noise = OdometryNoise(alphas, seed=3)
    rot1, trans, rot2 = 0.2, 0.5, -0.1
    samples = np.array([noise.noisy_increment(rot1, trans, rot2) for _ in range(20000)])
    expected = noise.variances(rot1, trans, rot2)
    assert expected[0] == pytest.approx(0.1 * 0.04 + 0.05 * 0.25)
    np.testing.assert_allclose(samples.mean(axis=0), [rot1, trans, rot2], atol=0.004)
    np.testing.assert_allclose(samples.var(axis=0), expected, rtol=0.05)


def test_noise_is_reproducible_and_zero_alphas_are_exact():
    a = OdometryNoise((0.1,) * 4, seed=7).advance((0, 0, 0), (0, 0, 0), (1, 0, 0))
    b = OdometryNoise((0.1,) * 4, seed=7).advance((0, 0, 0), (0, 0, 0), (1, 0, 0))
    assert a == b
    assert OdometryNoise(seed=7).advance((0, 0, 0), (0, 0, 0), (1, 0.5, 0.2)) == pytest.approx((1, 0.5, 0.2))
    with pytest.raises(ValueError):
        OdometryNoise((0.1, -1, 0, 0))
