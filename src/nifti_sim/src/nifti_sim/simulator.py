"""The simulator core without ROS: a world, a differential-drive robot with noisy odometry, a planar laser
and an omnidirectional camera. The sim node wraps it with topics, tf and the clock."""
import math
import zlib
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from nifti_sim import _kernels
from nifti_sim.camera_model import EquirectangularCamera
from nifti_sim.motion import DriveLimits, OdometryNoise, integrate_pose, limit_velocity, wrap_angle
from nifti_sim.world import cell_center

_KERNEL_CLASS = {"car": _kernels.ObjectClass.CAR, "container": _kernels.ObjectClass.CONTAINER}


@dataclass
class LaserConfig:
    x: float = 0.2  # mount in base_link, metres
    y: float = 0.0
    z: float = 0.3
    field_of_view: float = math.pi  # 180 degrees
    angular_resolution: float = math.radians(0.5)
    range_min: float = 0.05
    range_max: float = 30.0
    range_noise: float = 0.01  # std-dev, metres

    @property
    def angles(self):
        count = int(round(self.field_of_view / self.angular_resolution)) + 1
        return -0.5 * self.field_of_view + self.angular_resolution * np.arange(count)


@dataclass
class CameraConfig:
    x: float = 0.0  # mount in base_link, metres
    y: float = 0.0
    z: float = 0.8
    wall_height: float = 3.0
    pixel_noise: float = 3.0  # std-dev of additive noise, 0..255
    light_variation: float = 0.06  # std-dev of the per-frame brightness gain


@dataclass
class Collision:
    bearing: float  # in base_link, rad
    obstacle: str  # "wall" or "object"


def _object_seed(object_id):
    return zlib.crc32(object_id.encode()) & 0xFFFFFFFF


class Simulator:
    def __init__(self, world, limits=None, robot_radius=0.35, odometry_alphas=(0.0, 0.0, 0.0, 0.0), seed=0,
                 laser=None, camera=None, camera_model=None, command_timeout=0.5):
        self.world = world
        self.limits = limits or DriveLimits()
        self.robot_radius = float(robot_radius)
        self.laser = laser or LaserConfig()
        self.camera = camera or CameraConfig()
        self.camera_model = camera_model or EquirectangularCamera()
        self.command_timeout = float(command_timeout)
        self._rng = np.random.default_rng(seed)
        self._odometry_noise = OdometryNoise(odometry_alphas, seed=seed + 1)

        self.kernel = _kernels.WorldModel(world.occupied.astype(np.uint8), world.resolution, *world.origin)
        for obj in world.objects:
            length, width, height = obj.dimensions
            self.kernel.add_object(_KERNEL_CLASS[obj.object_class], obj.x, obj.y, obj.yaw, length, width, height,
                                   obj.rgb, _object_seed(obj.id))
        # Distance (cells) from every free pixel to the nearest wall pixel, and which pixel that is.
        self._wall_distance, self._wall_index = ndimage.distance_transform_edt(~world.occupied, return_indices=True)
        self._laser_angles = self.laser.angles
        self._azimuths = self.camera_model.column_azimuths()
        self._elevations = self.camera_model.row_elevations()

        self.time = 0.0
        self.true_pose = tuple(world.robot_start)
        self.odom_pose = (0.0, 0.0, 0.0)
        self.velocity = (0.0, 0.0)
        self._command = (0.0, 0.0)
        self._command_time = -math.inf
        self._frame = 0

    # --- commands and motion --------------------------------------------------------------------------
    def set_command(self, linear, angular):
        """Accept a velocity command; returns False (and keeps the previous one) for NaN or infinite values."""
        if not (math.isfinite(linear) and math.isfinite(angular)):
            return False
        self._command = (float(linear), float(angular))
        self._command_time = self.time
        return True

    def step(self, dt):
        """Advance by dt seconds; returns a Collision when the footprint would hit something, else None."""
        active = self.time - self._command_time <= self.command_timeout
        target = self._command if active else (0.0, 0.0)
        v, w = limit_velocity(self.velocity, target, self.limits, dt)
        self.time += dt
        proposed = integrate_pose(self.true_pose, v, w, dt)
        clearance, bearing, obstacle = self.clearance(proposed[0], proposed[1])
        if clearance < self.robot_radius and clearance < self.clearance(*self.true_pose[:2])[0]:
            self.velocity = (0.0, 0.0)
            return Collision(wrap_angle(bearing - self.true_pose[2]), obstacle)
        self.odom_pose = self._odometry_noise.advance(self.odom_pose, self.true_pose, proposed)
        self.true_pose = proposed
        self.velocity = (v, w)
        return None

    def clearance(self, x, y):
        """(distance to the nearest obstacle surface, its world bearing from (x, y), 'wall' or 'object')."""
        if not self.world.contains(x, y):
            return 0.0, 0.0, "wall"
        row, col = self.world.world_to_cell(x, y)
        distance = max(0.0, (self._wall_distance[row, col] - 0.5) * self.world.resolution)
        wx, wy = cell_center(self.world, self._wall_index[0, row, col], self._wall_index[1, row, col])
        best = (distance, math.atan2(wy - y, wx - x), "wall")
        for obj in self.world.objects:
            length, width, _ = obj.dimensions
            c, s = math.cos(obj.yaw), math.sin(obj.yaw)
            lx, ly = c * (x - obj.x) + s * (y - obj.y), -s * (x - obj.x) + c * (y - obj.y)
            nx = max(-length / 2, min(length / 2, lx))
            ny = max(-width / 2, min(width / 2, ly))
            d = math.hypot(lx - nx, ly - ny)
            if d < best[0]:
                px, py = obj.x + c * nx - s * ny, obj.y + s * nx + c * ny
                best = (d, math.atan2(py - y, px - x), "object")
        return best

    # --- sensors --------------------------------------------------------------------------------------
    def _mount_position(self, mount):
        x, y, th = self.true_pose
        return x + math.cos(th) * mount.x - math.sin(th) * mount.y, y + math.sin(th) * mount.x + math.cos(th) * mount.y

    def laser_angles(self):
        return self._laser_angles

    def scan(self):
        """Ranges of one laser sweep (REP 117: +inf where nothing is within range_max)."""
        lx, ly = self._mount_position(self.laser)
        ranges = self.kernel.cast_rays(lx, ly, self._laser_angles + self.true_pose[2], self.laser.range_max)
        hit = np.isfinite(ranges)
        noisy = ranges[hit] + self.laser.range_noise * self._rng.standard_normal(int(hit.sum()))
        ranges[hit] = np.clip(noisy, self.laser.range_min, self.laser.range_max)
        return ranges

    def panorama(self):
        """One equirectangular RGB frame (height x width x 3, uint8), with per-frame light and noise."""
        cx, cy = self._mount_position(self.camera)
        gain = float(np.clip(1.0 + self.camera.light_variation * self._rng.standard_normal(), 0.7, 1.3))
        self._frame += 1
        return self.kernel.render_panorama(cx, cy, self.true_pose[2], self._azimuths, self._elevations,
                                           camera_height=self.camera.z, wall_height=self.camera.wall_height,
                                           light_gain=gain, pixel_noise=self.camera.pixel_noise,
                                           frame_seed=self._frame)
