import numpy as np
import pytest

from nifti_sim.camera_model import EquirectangularCamera
from nifti_sim.world import COLORS
from nifti_vision import render_dataset as rd
from nifti_vision.colors import COLOR_NAMES, box_color, dominant_color


def car_patch(rgb, shade=0.55):
    """A car's rear as the renders show it, dimmed by `shade`: paint with a dark window and dark tyres."""
    patch = np.empty((40, 48, 3), np.float32)
    patch[:] = np.asarray(rgb, np.float32) * shade
    patch[4:14, 6:42] = 25.0    # rear window
    patch[34:, :10] = patch[34:, 38:] = 20.0  # tyres
    return np.clip(patch, 0, 255).astype(np.uint8)


@pytest.mark.parametrize("name", sorted(COLORS))
def test_the_worlds_colours_are_named(name):
    assert name in COLOR_NAMES
    assert dominant_color(car_patch(COLORS[name])) == name


def test_empty_patches_have_no_colour():
    assert dominant_color(np.zeros((0, 5, 3), np.uint8)) == ""
    assert box_color(np.zeros((10, 10, 3), np.uint8), (3, 3, 0, 0)) == ""


def test_a_box_over_the_seam_wraps():
    image = np.full((60, 200, 3), 70, np.uint8)
    image[20:50, 190:] = image[20:50, :15] = COLORS["blue"]
    assert box_color(image, (188, 18, 30, 34)) == "blue"   # runs over the right edge into column 0
    assert box_color(image, (80, 18, 30, 34)) == "grey"


@pytest.mark.parametrize("name,distance,yaw_offset,seed", [
    ("red", 5.0, 0.0, 1), ("blue", 9.0, 0.3, 2), ("yellow", 12.0, -0.4, 3), ("white", 6.0, 0.2, 4),
    ("black", 8.0, 0.0, 5), ("orange", 10.0, 0.3, 6)])
def test_rendered_cars_by_their_rear_box(name, distance, yaw_offset, seed):
    camera = EquirectangularCamera()
    frame = rd.render(rd.scene_with_car(distance, bearing=0.6 * seed, yaw_offset=yaw_offset, color=name, seed=seed),
                      camera)
    assert frame.rears, "the car's rear is in view"
    assert box_color(frame.image, frame.rears[0].box) == name
