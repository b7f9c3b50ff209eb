"""Approach nodes: for every localized object, places the poses from which the robot can look at its front,
back, left and right side, keeps those that lie in known free space, and links each to the region node(s)
around it, so that the planner can "approach the car from behind" over the topological graph.

An object's local frame follows REP 103: x along its length, pointing where it faces (a car's front), y to
its left. The approach node of side `front` lies on +x at half the length plus the stand-off distance, and so
on; when that point is not free, the stand-off grows in steps up to `max_standoff`.
"""
import math
from dataclasses import dataclass, field

import numpy as np
from scipy import ndimage

SIDES = ("front", "back", "left", "right")
_SIDE_AXES = {"front": (1.0, 0.0), "back": (-1.0, 0.0), "left": (0.0, 1.0), "right": (0.0, -1.0)}

# Footprint of each label (length, width), m; others use `default_size`.
DEFAULT_SIZES = {"car": (4.2, 1.8), "container": (6.0, 2.4)}


@dataclass
class ApproachParams:
    standoff: float = 2.0          # m from the object's surface: the camera still sees a whole car's side
    max_standoff: float = 3.5      # m; the stand-off grows up to this when the point is not free
    standoff_step: float = 0.25    # m
    clearance: float = 0.45        # m of known free space needed around an approach point (robot radius+)
    free_threshold: int = 50       # occupancy values in [0, free_threshold) are free; -1 is unknown
    link_distance: float = 1.0     # m; besides its own region, link regions whose cells lie this close
    id_base: int = 100000          # approach node ids start here (region ids are below)
    sizes: dict = field(default_factory=lambda: dict(DEFAULT_SIZES))
    default_size: tuple = (1.0, 1.0)

    def validate(self):
        for name in ("standoff", "max_standoff", "standoff_step", "clearance", "link_distance"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError("%s must be a finite non-negative number, got %r" % (name, value))
        if self.standoff_step <= 0.0:
            raise ValueError("standoff_step must be positive, got %r" % self.standoff_step)
        if self.max_standoff < self.standoff:
            raise ValueError("max_standoff (%r) must be at least standoff (%r)" % (self.max_standoff, self.standoff))
        if not 0 < self.free_threshold <= 100:
            raise ValueError("free_threshold must be in (0, 100], got %r" % self.free_threshold)
        return self


@dataclass
class GridLayer:
    """A row-major grid aligned like nav_msgs/OccupancyGrid: cell (0, 0) at origin, rows along +y."""
    data: np.ndarray
    resolution: float
    origin: tuple  # (x, y) of cell (0, 0)'s corner

    def __post_init__(self):
        self.data = np.asarray(self.data)
        if self.data.ndim != 2 or self.data.size == 0:
            raise ValueError("grid must be a non-empty 2D array, got shape %r" % (self.data.shape,))
        if not (math.isfinite(self.resolution) and self.resolution > 0):
            raise ValueError("grid resolution must be positive, got %r" % self.resolution)

    def cell(self, x, y):
        return (int(math.floor((y - self.origin[1]) / self.resolution)),
                int(math.floor((x - self.origin[0]) / self.resolution)))


@dataclass
class ObjectPose:
    id: str
    label: str
    x: float
    y: float
    yaw: float


@dataclass
class ApproachNode:
    id: int
    object_id: str
    side: str
    x: float
    y: float
    standoff: float
    regions: list  # (region id, distance m, capacity m) of the linked region nodes


class ApproachNodeBuilder:
    """Keeps approach node ids stable per (object id, side) across calls."""

    def __init__(self, params=None):
        self.params = (params or ApproachParams()).validate()
        self._ids = {}

    def node_id(self, object_id, side):
        key = (object_id, side)
        if key not in self._ids:
            self._ids[key] = self.params.id_base + len(self._ids)
        return self._ids[key]

    def build(self, objects, occupancy, labels, region_centroids):
        """Approach nodes of `objects` (ObjectPose) on `occupancy` (GridLayer of int8 occupancy values) and
        `labels` (GridLayer of region ids, 0 = none; its own geometry: the map may have grown since it was
        segmented); `region_centroids` maps region id -> (x, y). Sides whose approach point is never free,
        or that lie in no region, are left out."""
        p = self.params
        free = (occupancy.data >= 0) & (occupancy.data < p.free_threshold)
        # Distance (m) from every cell to the nearest cell that is not known free.
        clearance = ndimage.distance_transform_edt(free) * occupancy.resolution
        nodes = []
        for obj in objects:
            if not all(math.isfinite(v) for v in (obj.x, obj.y, obj.yaw)):
                raise ValueError("object %r has a non-finite pose" % obj.id)
            length, width = p.sizes.get(obj.label, p.default_size)
            c, s = math.cos(obj.yaw), math.sin(obj.yaw)
            for side in SIDES:
                ax, ay = _SIDE_AXES[side]
                half = length / 2.0 if ax else width / 2.0
                standoff = p.standoff
                while standoff <= p.max_standoff + 1e-9:
                    lx, ly = ax * (half + standoff), ay * (half + standoff)
                    x, y = obj.x + c * lx - s * ly, obj.y + s * lx + c * ly
                    row, col = occupancy.cell(x, y)
                    if _inside(occupancy, row, col) and clearance[row, col] >= p.clearance:
                        regions = self._linked_regions(labels, 2.0 * float(clearance[row, col]), x, y,
                                                       region_centroids)
                        if regions:
                            nodes.append(ApproachNode(self.node_id(obj.id, side), obj.id, side, x, y, standoff,
                                                      regions))
                        break
                    standoff += p.standoff_step
        return nodes

    def _linked_regions(self, labels, capacity, x, y, region_centroids):
        row, col = labels.cell(x, y)
        reach = int(math.ceil(self.params.link_distance / labels.resolution))
        r0, r1 = max(0, row - reach), min(labels.data.shape[0], row + reach + 1)
        c0, c1 = max(0, col - reach), min(labels.data.shape[1], col + reach + 1)
        candidates = set()
        if r0 < r1 and c0 < c1:
            window = labels.data[r0:r1, c0:c1]
            rows, cols = np.mgrid[r0:r1, c0:c1]
            near = np.hypot(rows - row, cols - col) * labels.resolution <= self.params.link_distance
            candidates = set(int(v) for v in np.unique(window[near & (window > 0)]))
        own = int(labels.data[row, col]) if _inside(labels, row, col) else 0
        linked = []
        for region_id in sorted(candidates | ({own} if own > 0 else set())):
            if region_id not in region_centroids:
                continue
            cx, cy = region_centroids[region_id]
            linked.append((region_id, math.hypot(cx - x, cy - y), capacity))
        return linked


def _inside(grid, row, col):
    return 0 <= row < grid.data.shape[0] and 0 <= col < grid.data.shape[1]
