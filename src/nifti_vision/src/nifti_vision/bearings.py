"""Detections -> bearing rays: the box centre through the camera model, rotated into the map frame by the
camera's pose at the image stamp (ROS-free; the node supplies the pose from tf)."""
import math

import numpy as np


def box_centre(box, image_width):
    """Centre (u, v) of an (x, y, w, h) box; boxes may run over the panorama's right edge (seam)."""
    x, y, w, h = (float(v) for v in box)
    if not all(math.isfinite(v) for v in (x, y, w, h)) or w <= 0 or h <= 0:
        raise ValueError("box must have finite coordinates and a positive size, got %r" % (box,))
    return (x + w / 2.0) % image_width, y + h / 2.0


def quaternion_matrix(q):
    """3 x 3 rotation of a unit quaternion (x, y, z, w)."""
    x, y, z, w = (float(v) for v in q)
    n = math.sqrt(x * x + y * y + z * z + w * w)
    if not math.isfinite(n) or n < 1e-9:
        raise ValueError("quaternion must be finite and non-zero, got %r" % (q,))
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def box_ray(camera_model, box, camera_position, camera_rotation):
    """(origin, unit direction) in the map frame of the ray from the camera centre through the box centre.
    camera_position: (x, y, z) of the camera frame's origin in the map; camera_rotation: its quaternion."""
    u, v = box_centre(box, camera_model.width)
    direction = quaternion_matrix(camera_rotation) @ camera_model.pixel_to_bearing(u, v)
    origin = np.asarray(camera_position, dtype=float)
    if origin.shape != (3,) or not np.all(np.isfinite(origin)):
        raise ValueError("camera position must be three finite numbers, got %r" % (camera_position,))
    return origin, direction / np.linalg.norm(direction)
