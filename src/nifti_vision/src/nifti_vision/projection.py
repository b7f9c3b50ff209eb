"""Ground-truth image boxes of simulator objects in the equirectangular panorama.

A box is (x, y, w, h) in pixels, x the left column in [0, width), and x + w may exceed the width: the box then
wraps over the seam (azimuth +-pi) and continues at column 0. The silhouette is computed the way the renderer
draws it: for every column whose ray enters the object's footprint first, the object spans the elevations from
its foot to its top at the distance where the ray enters it.
"""
import math

import numpy as np


def _ray_box_entry(px, py, angles, obj):
    """Distance at which rays from (px, py) along world angles enter obj's footprint rectangle (inf: miss)."""
    length, width, _ = obj.dimensions
    c, s = math.cos(obj.yaw), math.sin(obj.yaw)
    ox, oy = c * (px - obj.x) + s * (py - obj.y), -s * (px - obj.x) + c * (py - obj.y)
    dx = np.cos(angles - obj.yaw)
    dy = np.sin(angles - obj.yaw)
    near = np.zeros_like(dx)
    far = np.full_like(dx, np.inf)
    for o, d, half in ((ox, dx, length / 2), (oy, dy, width / 2)):
        with np.errstate(divide="ignore", invalid="ignore"):
            t1 = (-half - o) / d
            t2 = (half - o) / d
        parallel = np.abs(d) < 1e-12
        lo = np.where(parallel, np.where(abs(o) <= half, -np.inf, np.inf), np.minimum(t1, t2))
        hi = np.where(parallel, np.where(abs(o) <= half, np.inf, -np.inf), np.maximum(t1, t2))
        near = np.maximum(near, lo)
        far = np.minimum(far, hi)
    return np.where((near <= far) & (far > 0), near, np.inf)


def circular_span(mask):
    """(start, count) of the shortest circular run of columns covering all True entries; None if none."""
    mask = np.asarray(mask, dtype=bool)
    n = mask.size
    idx = np.flatnonzero(mask)
    if idx.size == 0:
        return None
    if idx.size == n:
        return 0, n
    gaps = np.diff(np.concatenate([idx, [idx[0] + n]]))  # gap after each True column, circularly
    k = int(np.argmax(gaps))  # the largest gap of False columns is outside the span
    start = int(idx[(k + 1) % idx.size])
    end = int(idx[k])
    return start, (end - start) % n + 1


def object_box_in_panorama(camera_model, camera_pose_xy_yaw, camera_height, obj, kernel=None,
                           min_visible=0.3, max_range=200.0):
    """Image box (x, y, w, h) of world object obj seen from a camera at (x, y, yaw), camera_height metres
    above the floor, or None when it is not in view.

    kernel: the simulator's WorldModel (Simulator.kernel); when given, a column counts only if no wall or other
    object is hit before this object (2D ray casting, kernel.cast_rays), and the object is reported only if at
    least min_visible of its columns are unoccluded; the box then spans the unoccluded columns.
    """
    cx, cy, yaw = (float(v) for v in camera_pose_xy_yaw)
    azimuths = camera_model.column_azimuths()
    angles = yaw + azimuths
    entry = _ray_box_entry(cx, cy, angles, obj)
    hit = np.isfinite(entry) & (entry > 1e-6)
    if not hit.any():
        return None
    seen = hit.copy()
    if kernel is not None:
        ranges = np.asarray(kernel.cast_rays(cx, cy, angles, max_range), dtype=float)
        seen &= ranges >= entry - 0.05  # the first thing this ray meets is obj itself
        if seen.sum() < min_visible * hit.sum() or not seen.any():
            return None
    span = circular_span(seen)
    start, count = span
    cols = (start + np.arange(count)) % camera_model.width
    d = entry[cols]
    d = d[np.isfinite(d)]
    height = obj.dimensions[2]
    top_el = np.arctan2(height - camera_height, d)
    foot_el = np.arctan2(-camera_height, d)
    _, v_top = camera_model.angles_to_pixel(0.0, top_el.max())
    _, v_foot = camera_model.angles_to_pixel(0.0, foot_el.min())
    v_top = float(np.clip(v_top, 0.0, camera_model.height))
    v_foot = float(np.clip(v_foot, 0.0, camera_model.height))
    if v_foot - v_top < 1.0:
        return None
    return float(start), v_top, float(count), v_foot - v_top
