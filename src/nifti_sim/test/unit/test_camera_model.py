import math

import numpy as np
import pytest

from nifti_sim.camera_model import EquirectangularCamera


def test_pixel_bearing_round_trip():
    cam = EquirectangularCamera(1024, 256)
    rng = np.random.default_rng(1)
    u = rng.uniform(0, 1024, 1000)
    v = rng.uniform(0, 256, 1000)
    bearing = cam.pixel_to_bearing(u, v)
    np.testing.assert_allclose(np.linalg.norm(bearing, axis=-1), 1.0)
    u2, v2 = cam.bearing_to_pixel(bearing)
    np.testing.assert_allclose(u2, u, atol=1e-9)
    np.testing.assert_allclose(v2, v, atol=1e-9)


def test_axes_follow_rep103():
    cam = EquirectangularCamera(1024, 256, -math.pi / 4, math.pi / 4)
    np.testing.assert_allclose(cam.pixel_to_bearing(512, 128), [1, 0, 0], atol=1e-12)   # centre: forward
    np.testing.assert_allclose(cam.pixel_to_bearing(256, 128), [0, 1, 0], atol=1e-12)   # left half: +y
    np.testing.assert_allclose(cam.pixel_to_bearing(768, 128), [0, -1, 0], atol=1e-12)  # right half: -y
    assert cam.pixel_to_bearing(512, 0)[2] == pytest.approx(math.sin(math.pi / 4))      # top row looks up
    assert cam.column_azimuths()[0] == pytest.approx(math.pi - math.pi / 1024)


def test_camera_info_encoding_round_trip():
    cam = EquirectangularCamera(800, 300, math.radians(-50), math.radians(30))
    again = EquirectangularCamera.from_intrinsics(800, 300, "equirectangular", cam.intrinsics())
    assert again.elevation_min == pytest.approx(cam.elevation_min)
    assert again.elevation_max == pytest.approx(cam.elevation_max)
    with pytest.raises(ValueError):
        EquirectangularCamera.from_intrinsics(800, 300, "plumb_bob", cam.intrinsics())
