"""One colour per region id, the same in rviz markers, the OCU and saved images."""
import colorsys

import numpy as np

__all__ = ["region_rgb", "label_image_rgba"]


def region_rgb(region_id):
    """A distinct, stable (r, g, b) in [0, 1] for a region id (golden-ratio hue walk)."""
    return colorsys.hsv_to_rgb((region_id * 0.618034) % 1.0, 0.65, 0.95)


def label_image_rgba(labels, alpha=110):
    """Region labels (ids, 0 = no region) -> uint8 RGBA image, each region in its colour at `alpha`
    (0..255), transparent outside regions."""
    labels = np.asarray(labels)
    ids, inverse = np.unique(labels, return_inverse=True)
    palette = np.zeros((len(ids), 4), dtype=np.uint8)
    for i, region_id in enumerate(ids.tolist()):
        if region_id > 0:
            palette[i, :3] = np.round(np.array(region_rgb(region_id)) * 255)
            palette[i, 3] = alpha
    return palette[inverse.reshape(labels.shape)]
