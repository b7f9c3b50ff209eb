"""Costmap built from a ROS-style occupancy grid.

The grid follows the nav_msgs/OccupancyGrid convention: a row-major int8 array whose
row 0 lies at the map origin, rows grow along +y and columns along +x; -1 means unknown
and 0..100 is the occupancy probability in percent.

Cells are classified as obstacles (occupied, or unknown / uncertain unless
unknown_traversable), and every cell gets its clearance: the distance from its centre to
the centre of the nearest obstacle cell, up to clearance_limit(). Cells with clearance <=
robot_radius are lethal (the robot centre may not enter them); beyond that a traversal cost
decays exponentially with clearance and vanishes past inflation_radius.

update_costmap() brings a costmap to a new grid of the same geometry by recomputing only
around the cells that changed (the robot's footprint, a map update near the robot): its
work grows with the change, not with the map.
"""

import math
from dataclasses import dataclass

import numpy as np
from scipy.ndimage import distance_transform_edt

UNKNOWN = -1


@dataclass
class CostmapParams:
    """Tuning of the costmap.

    Attributes:
        robot_radius: radius of the robot footprint [m]; cells closer than this to an
            obstacle are lethal.
        inflation_radius: clearance [m] beyond which the traversal cost is zero.
        cost_scaling: exponential decay rate [1/m] of the cost with clearance beyond
            robot_radius.
        unknown_traversable: whether unknown (and uncertain) cells may be driven through.
        occupied_threshold: occupancy value at or above which a cell is an obstacle.
        free_threshold: occupancy value below which a cell is known free. Values between
            free_threshold and occupied_threshold are uncertain and treated as unknown.
    """

    robot_radius: float = 0.35
    inflation_radius: float = 1.0
    cost_scaling: float = 3.0
    unknown_traversable: bool = False
    occupied_threshold: int = 65
    free_threshold: int = 50

    def validate(self):
        """Raises ValueError when a parameter is out of range."""
        for name in ("robot_radius", "inflation_radius", "cost_scaling"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value)):
                raise ValueError(f"{name} must be a finite number, got {value!r}")
        if self.robot_radius < 0:
            raise ValueError(f"robot_radius must be >= 0, got {self.robot_radius}")
        if self.inflation_radius < self.robot_radius:
            raise ValueError("inflation_radius must be >= robot_radius, got "
                             f"{self.inflation_radius} < {self.robot_radius}")
        if self.cost_scaling <= 0:
            raise ValueError(f"cost_scaling must be > 0, got {self.cost_scaling}")
        if not 0 <= self.free_threshold <= self.occupied_threshold <= 100:
            raise ValueError("thresholds must satisfy 0 <= free_threshold <= occupied_threshold"
                             f" <= 100, got {self.free_threshold}, {self.occupied_threshold}")


@dataclass
class Costmap:
    """Planning view of an occupancy grid; arrays are indexed [row, col] like the grid.

    Attributes:
        grid: the original int8 occupancy grid.
        resolution: cell edge length [m].
        origin: world (x, y) of the corner of cell (0, 0) [m].
        params: the CostmapParams used.
        free: known free cells (0 <= value < free_threshold).
        unknown: unknown cells (value -1).
        obstacle: cells the robot must not overlap (occupied, plus unknown/uncertain cells
            unless unknown_traversable).
        clearance: distance [m] from each cell centre to the nearest obstacle cell centre, at
            most clearance_limit(params, resolution) (nothing farther matters).
        lethal: cells the robot centre may not enter (clearance <= robot_radius).
        cost: traversal cost per cell, in [0, 1] for non-lethal cells and inf for lethal ones.
    """

    grid: np.ndarray
    resolution: float
    origin: tuple
    params: CostmapParams
    free: np.ndarray
    unknown: np.ndarray
    obstacle: np.ndarray
    clearance: np.ndarray
    lethal: np.ndarray
    cost: np.ndarray

    @property
    def shape(self):
        """(rows, cols) of the grid."""
        return self.grid.shape

    def world_to_cell(self, x, y):
        """(row, col) of the cell holding world point (x, y); may lie outside the grid."""
        col = int(math.floor((x - self.origin[0]) / self.resolution))
        row = int(math.floor((y - self.origin[1]) / self.resolution))
        return row, col

    def points_to_cells(self, points):
        """(rows, cols, inside) int/bool arrays for world points ((N, 2)); rows and cols may lie outside."""
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        cols = np.floor((points[:, 0] - self.origin[0]) / self.resolution).astype(int)
        rows = np.floor((points[:, 1] - self.origin[1]) / self.resolution).astype(int)
        inside = (rows >= 0) & (rows < self.grid.shape[0]) & (cols >= 0) & (cols < self.grid.shape[1])
        return rows, cols, inside

    def cell_to_world(self, row, col):
        """World (x, y) of the centre of cell (row, col)."""
        return (self.origin[0] + (col + 0.5) * self.resolution,
                self.origin[1] + (row + 0.5) * self.resolution)

    def contains_cell(self, row, col):
        """Whether (row, col) lies inside the grid."""
        return 0 <= row < self.grid.shape[0] and 0 <= col < self.grid.shape[1]

    def contains_point(self, x, y):
        """Whether world point (x, y) lies inside the grid."""
        return self.contains_cell(*self.world_to_cell(x, y))

    def is_lethal_point(self, x, y):
        """Whether world point (x, y) is lethal; points outside the grid count as lethal."""
        row, col = self.world_to_cell(x, y)
        return not self.contains_cell(row, col) or bool(self.lethal[row, col])


def _validate_grid(grid):
    if not isinstance(grid, np.ndarray):
        raise ValueError(f"grid must be a numpy array, got {type(grid).__name__}")
    if grid.dtype != np.int8:
        raise ValueError(f"grid must have dtype int8, got {grid.dtype}")
    if grid.ndim != 2 or grid.shape[0] == 0 or grid.shape[1] == 0:
        raise ValueError(f"grid must be a non-empty 2-D array, got shape {grid.shape}")
    bad = (grid < UNKNOWN) | (grid > 100)
    if bad.any():
        raise ValueError(f"grid values must be -1 or 0..100, found {int(grid[bad][0])}")


def _validate_geometry(resolution, origin):
    if not (isinstance(resolution, (int, float, np.floating, np.integer))
            and math.isfinite(resolution) and resolution > 0):
        raise ValueError(f"resolution must be a finite number > 0, got {resolution!r}")
    try:
        origin_xy = tuple(float(v) for v in origin)
    except TypeError as error:
        raise ValueError(f"origin must be a sequence (x, y), got {origin!r}") from error
    if len(origin_xy) != 2 or not all(math.isfinite(v) for v in origin_xy):
        raise ValueError(f"origin must be two finite numbers (x, y), got {origin!r}")
    return float(resolution), origin_xy


def clearance_limit(params, resolution):
    """Clearance [m] past which a cell's cost is zero and its value is not needed: inflation radius plus
    two cells."""
    return max(params.inflation_radius, params.robot_radius) + 2.0 * resolution


def _classify(grid, params):
    """(free, unknown, obstacle) masks of a grid (or of a window of one)."""
    free = (grid >= 0) & (grid < params.free_threshold)
    unknown = grid == UNKNOWN
    # Uncertain cells (between the thresholds) are handled like unknown ones.
    obstacle = (grid >= params.occupied_threshold) if params.unknown_traversable else ~free
    return free, unknown, obstacle


def _clearance(obstacle, resolution, limit):
    """Distance [m] to the nearest obstacle cell, capped at limit."""
    if not obstacle.any():
        return np.full(obstacle.shape, limit)
    # EDT measures the distance to the nearest zero, i.e. to the nearest obstacle cell.
    return np.minimum(distance_transform_edt(~obstacle) * resolution, limit)


def _costs(clearance, params):
    """(lethal, cost) from clearance."""
    # A small tolerance keeps e.g. 7 * 0.05 m from counting as more than 0.35 m.
    lethal = clearance <= params.robot_radius + 1e-9
    cost = np.exp(-params.cost_scaling * np.where(lethal, 0.0, clearance - params.robot_radius))
    cost[clearance > params.inflation_radius + 1e-9] = 0.0
    cost[lethal] = np.inf
    return lethal, cost


def build_costmap(grid, resolution, origin=(0.0, 0.0), params=None):
    """Builds a Costmap from an int8 occupancy grid.

    Args:
        grid: 2-D int8 array in ROS convention (-1 unknown, 0..100 occupancy).
        resolution: cell edge length [m], finite and > 0.
        origin: world (x, y) of the corner of cell (0, 0) [m].
        params: CostmapParams (defaults when None).

    Raises:
        ValueError: on a wrong dtype, shape or values, or bad resolution/origin/params.
    """
    params = params or CostmapParams()
    params.validate()
    _validate_grid(grid)
    resolution, origin_xy = _validate_geometry(resolution, origin)

    grid = grid.copy()
    free, unknown, obstacle = _classify(grid, params)
    clearance = _clearance(obstacle, resolution, clearance_limit(params, resolution))
    lethal, cost = _costs(clearance, params)
    return Costmap(grid=grid, resolution=resolution, origin=origin_xy, params=params,
                   free=free, unknown=unknown, obstacle=obstacle, clearance=clearance,
                   lethal=lethal, cost=cost)


def clear_footprint_cells(grid, origin, resolution, xy, radius):
    """Sets the unknown cells of `grid` (in place) whose centres lie within radius of world point xy to free
    (0): the robot stands there, and a forward-looking laser never sees them. Touches only the window
    around xy."""
    reach = int(math.ceil(radius / resolution)) + 1
    row = int(math.floor((xy[1] - origin[1]) / resolution))
    col = int(math.floor((xy[0] - origin[0]) / resolution))
    r0, r1 = max(0, row - reach), min(grid.shape[0], row + reach + 1)
    c0, c1 = max(0, col - reach), min(grid.shape[1], col + reach + 1)
    if r0 >= r1 or c0 >= c1:
        return
    rows, cols = np.ogrid[r0:r1, c0:c1]
    dx = origin[0] + (cols + 0.5) * resolution - xy[0]
    dy = origin[1] + (rows + 0.5) * resolution - xy[1]
    window = grid[r0:r1, c0:c1]
    window[(dx * dx + dy * dy <= radius * radius) & (window < 0)] = 0


def changed_box(before, after):
    """(row0, row1, col0, col1), half-open, bounding the cells where two grids of one shape differ, or None."""
    rows = np.flatnonzero((before != after).any(axis=1))
    if len(rows) == 0:
        return None
    cols = np.flatnonzero((before[rows[0]:rows[-1] + 1] != after[rows[0]:rows[-1] + 1]).any(axis=0))
    return int(rows[0]), int(rows[-1]) + 1, int(cols[0]), int(cols[-1]) + 1


def update_costmap(previous, grid, origin=None, resolution=None):
    """The costmap of `grid`, computed from `previous` where only the cells that changed and those within
    clearance_limit of them are recomputed. A grid of another shape, origin or resolution is built afresh
    (build_costmap). `previous` is left as it is (a planner may still hold it). Returns (costmap, box): the
    changed (row0, row1, col0, col1) box, or None when nothing changed or the whole map was rebuilt."""
    origin = previous.origin if origin is None else tuple(float(v) for v in origin)
    resolution = previous.resolution if resolution is None else resolution
    if (not isinstance(grid, np.ndarray) or grid.shape != previous.shape or grid.dtype != np.int8
            or origin != previous.origin or resolution != previous.resolution):
        return build_costmap(grid, resolution, origin, previous.params), None
    box = changed_box(previous.grid, grid)
    if box is None:
        return previous, None
    rows, cols = grid.shape
    row0, row1, col0, col1 = box
    _validate_grid(grid[row0:row1, col0:col1])
    params, resolution = previous.params, previous.resolution
    reach = int(math.ceil(clearance_limit(params, resolution) / resolution)) + 1
    # Cells within reach of a change may get another clearance; their nearest obstacle within the limit lies
    # within reach of them: the window is the change grown by twice the reach.
    inner = (max(0, row0 - reach), min(rows, row1 + reach), max(0, col0 - reach), min(cols, col1 + reach))
    outer = (max(0, row0 - 2 * reach), min(rows, row1 + 2 * reach),
             max(0, col0 - 2 * reach), min(cols, col1 + 2 * reach))
    fields = {name: getattr(previous, name).copy()
              for name in ("free", "unknown", "obstacle", "clearance", "lethal", "cost")}
    fields["grid"] = grid.copy()
    window = (slice(outer[0], outer[1]), slice(outer[2], outer[3]))
    free, unknown, obstacle = _classify(fields["grid"][window], params)
    fields["free"][window], fields["unknown"][window], fields["obstacle"][window] = free, unknown, obstacle
    clearance = _clearance(obstacle, resolution, clearance_limit(params, resolution))
    keep = (slice(inner[0] - outer[0], inner[1] - outer[0]), slice(inner[2] - outer[2], inner[3] - outer[2]))
    target = (slice(inner[0], inner[1]), slice(inner[2], inner[3]))
    fields["clearance"][target] = clearance[keep]
    fields["lethal"][target], fields["cost"][target] = _costs(clearance[keep], params)
    return Costmap(resolution=resolution, origin=previous.origin, params=params, **fields), box
