"""The one pixel <-> bearing model of the omnidirectional camera (equirectangular panorama).

Frame ``omnicam`` follows REP 103: x forward, y left, z up. A pixel (u, v) with u the column and v the
row, both continuous with pixel centres at integer + 0.5, looks along

    azimuth   = pi - 2 pi u / width                      (u = 0: behind, from the left; centre: forward;
                                                           azimuth decreases to the right, as in REP 103)
    elevation = elevation_max - (elevation_max - elevation_min) v / height

and the unit bearing is (cos el cos az, cos el sin az, sin el). The simulator renders with exactly these
angles and the vision package turns detections into bearings with the same functions.

In sensor_msgs/CameraInfo the model is written as distortion_model "equirectangular" with
K = [fx 0 cx; 0 fy cy; 0 0 1], fx = width / 2pi (pixels per radian), cx = width / 2,
fy = height / (elevation_max - elevation_min), cy = elevation_max * fy, and D empty.
"""
import math

import numpy as np

DISTORTION_MODEL = "equirectangular"


class EquirectangularCamera:
    def __init__(self, width=1024, height=256, elevation_min=-math.pi / 4, elevation_max=math.pi / 4):
        if int(width) != width or int(height) != height or width <= 0 or height <= 0:
            raise ValueError("image width and height must be positive integers, got %r x %r" % (width, height))
        if not (-math.pi / 2 < elevation_min < elevation_max < math.pi / 2):
            raise ValueError("need -pi/2 < elevation_min < elevation_max < pi/2, got %r, %r"
                             % (elevation_min, elevation_max))
        self.width = int(width)
        self.height = int(height)
        self.elevation_min = float(elevation_min)
        self.elevation_max = float(elevation_max)

    # --- angles ---------------------------------------------------------------------------------------
    def pixel_to_angles(self, u, v):
        """(azimuth, elevation) in radians of continuous pixel coordinates; array friendly."""
        u = np.asarray(u, dtype=float)
        v = np.asarray(v, dtype=float)
        azimuth = math.pi - 2.0 * math.pi * u / self.width
        elevation = self.elevation_max - (self.elevation_max - self.elevation_min) * v / self.height
        return azimuth, elevation

    def angles_to_pixel(self, azimuth, elevation):
        """Continuous (u, v) of a direction; the azimuth is wrapped to the image's (-pi, pi]."""
        azimuth = np.asarray(azimuth, dtype=float)
        wrapped = math.pi - np.mod(math.pi - azimuth, 2.0 * math.pi)
        u = (math.pi - wrapped) * self.width / (2.0 * math.pi)
        v = (self.elevation_max - np.asarray(elevation, dtype=float)) * self.height / (
            self.elevation_max - self.elevation_min)
        return u, v

    # --- bearings -------------------------------------------------------------------------------------
    def pixel_to_bearing(self, u, v):
        """Unit bearing vector(s) in the omnicam frame, shape (..., 3)."""
        azimuth, elevation = self.pixel_to_angles(u, v)
        ce = np.cos(elevation)
        return np.stack([ce * np.cos(azimuth), ce * np.sin(azimuth), np.sin(elevation)], axis=-1)

    def bearing_to_pixel(self, direction):
        """Continuous (u, v) of direction vector(s) (..., 3) in the omnicam frame; need not be unit length."""
        d = np.asarray(direction, dtype=float)
        azimuth = np.arctan2(d[..., 1], d[..., 0])
        elevation = np.arctan2(d[..., 2], np.hypot(d[..., 0], d[..., 1]))
        return self.angles_to_pixel(azimuth, elevation)

    def column_azimuths(self):
        """Azimuth of every column centre (what the renderer casts)."""
        return self.pixel_to_angles(np.arange(self.width) + 0.5, 0.0)[0]

    def row_elevations(self):
        """Elevation of every row centre, top row first."""
        return self.pixel_to_angles(0.0, np.arange(self.height) + 0.5)[1]

    # --- CameraInfo encoding --------------------------------------------------------------------------
    def intrinsics(self):
        """K as a row-major 9-list, as sensor_msgs/CameraInfo.K holds it."""
        fx = self.width / (2.0 * math.pi)
        fy = self.height / (self.elevation_max - self.elevation_min)
        return [fx, 0.0, self.width / 2.0, 0.0, fy, self.elevation_max * fy, 0.0, 0.0, 1.0]

    @classmethod
    def from_intrinsics(cls, width, height, distortion_model, k):
        """Inverse of intrinsics(): the model a CameraInfo message describes."""
        if distortion_model != DISTORTION_MODEL:
            raise ValueError("camera model %r is not %r" % (distortion_model, DISTORTION_MODEL))
        fy, cy = k[4], k[5]
        if fy <= 0:
            raise ValueError("K[4] (pixels per radian of elevation) must be positive, got %r" % fy)
        elevation_max = cy / fy
        return cls(width, height, elevation_max - height / fy, elevation_max)
