"""Map images (8-bit, image row 0 at the top) <-> occupancy grids in ROS row order, and 16-bit label
images."""
import os

import cv2
import numpy as np
from PIL import Image


def load_map_image(path, free_min=250, occupied_max=160):
    """int8 occupancy grid (ROS row order) from a map image: grey >= free_min -> 0 (free),
    grey <= occupied_max -> 100 (occupied), anything between -> -1 (unknown). Raises ValueError when
    the file is missing or unreadable."""
    if not os.path.isfile(path):
        raise ValueError("map image not found: %s" % path)
    try:
        with Image.open(path) as im:
            grey = np.asarray(im.convert("L"))
    except Exception as exc:  # PIL raises several types for broken files
        raise ValueError("cannot read map image %s: %s" % (path, exc))
    return grey_to_grid(grey, free_min, occupied_max)


def grey_to_grid(grey, free_min=250, occupied_max=160):
    """int8 occupancy grid in ROS row order from an 8-bit grey image (row 0 at the top)."""
    grid = np.full(grey.shape, -1, dtype=np.int8)
    grid[grey >= free_min] = 0
    grid[grey <= occupied_max] = 100
    return np.ascontiguousarray(np.flipud(grid))


def save_label_image(path, labels):
    """Write ROS-order int32 labels as a 16-bit PNG with row 0 at the top (ids must be < 65536)."""
    if labels.size and labels.max() > 65535:
        raise ValueError("region ids above 65535 do not fit a 16-bit PNG")
    img = np.ascontiguousarray(np.flipud(labels).astype(np.uint16))
    if not cv2.imwrite(path, img):
        raise ValueError("cannot write label image %s" % path)


def load_label_image(path):
    """Labels of a 16-bit label PNG, in image row order (row 0 at the top)."""
    img = cv2.imread(path, cv2.IMREAD_UNCHANGED)
    if img is None:
        raise ValueError("cannot read label image %s" % path)
    return img.astype(np.int32)
