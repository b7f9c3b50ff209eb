import math

import numpy as np
import pytest

from nifti_sim.camera_model import EquirectangularCamera
from nifti_vision.bearings import box_centre, box_ray, quaternion_matrix


def yaw_quaternion(yaw):
    return (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))


def test_ray_through_a_projected_point_passes_through_it():
    camera = EquirectangularCamera()
    position, yaw = np.array([2.0, -1.0, 0.8]), 0.7
    target = np.array([6.0, 3.0, 1.2])
    local = quaternion_matrix(yaw_quaternion(yaw)).T @ (target - position)
    u, v = camera.bearing_to_pixel(local)
    origin, direction = box_ray(camera, (u - 10, v - 5, 20, 10), position, yaw_quaternion(yaw))
    offset = target - origin
    assert np.linalg.norm(direction) == pytest.approx(1.0)
    assert np.linalg.norm(np.cross(offset, direction)) < 1e-6 and offset @ direction > 0


def test_box_over_the_seam_uses_the_wrapped_centre():
    camera = EquirectangularCamera(width=1024, height=256)
    assert box_centre((1014, 100, 20, 10), 1024) == (0.0, 105.0)
    # Centre at column 0 looks straight behind the camera.
    _, direction = box_ray(camera, (1014, 123, 20, 10), (0, 0, 0), (0, 0, 0, 1))
    assert direction[0] == pytest.approx(-1.0, abs=1e-2)


@pytest.mark.parametrize("box", [(0, 0, 0, 10), (float("nan"), 0, 5, 5)])
def test_bad_boxes_are_rejected(box):
    with pytest.raises(ValueError):
        box_ray(EquirectangularCamera(), box, (0, 0, 0), (0, 0, 0, 1))


def test_bad_poses_are_rejected():
    with pytest.raises(ValueError, match="quaternion"):
        box_ray(EquirectangularCamera(), (10, 10, 5, 5), (0, 0, 0), (0, 0, 0, 0))
    with pytest.raises(ValueError, match="position"):
        box_ray(EquirectangularCamera(), (10, 10, 5, 5), (0, float("inf"), 0), (0, 0, 0, 1))
