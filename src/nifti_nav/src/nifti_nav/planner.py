"""A* path planning on a Costmap, plus line-of-sight path shortcutting.

The search is 8-connected with an octile heuristic; moving into a cell costs the step
length times (1 + that cell's cost), so paths keep away from walls when it is cheap to.
Diagonal steps may not cut the corner of a lethal cell. The search itself is C++
(nifti_nav/grid_astar.h, bound as nifti_nav._search): past one allocation of per-cell
arrays, its work grows with the cells it expands, not with the size of the map.
"""

import math
from dataclasses import dataclass, field

import numpy as np

from nifti_nav import _search

STATUSES = ("ok", "start_blocked", "goal_blocked", "no_path", "outside")


@dataclass
class PlanResult:
    """Outcome of plan().

    Attributes:
        status: one of "ok", "start_blocked", "goal_blocked", "no_path", "outside".
        path: world (x, y) points [m] from start to goal; empty unless status is "ok".
        length_m: length of the polyline path [m] (0 unless status is "ok").
    """

    status: str
    path: list = field(default_factory=list)
    length_m: float = 0.0

    @property
    def ok(self):
        return self.status == "ok"


def path_length(path):
    """Length [m] of a polyline given as (x, y) points."""
    return sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(path, path[1:]))


def _entry_costs(costmap):
    """float32 (rows, cols) cost of entering each cell: 1 + cost, inf on lethal cells. Kept on the costmap
    for its next search (the frontier choice plans many times on one costmap)."""
    if getattr(costmap, "_entry_costs", None) is None:
        costmap._entry_costs = np.ascontiguousarray(1.0 + costmap.cost, dtype=np.float32)
    return costmap._entry_costs


def _astar(costmap, start_cell, goal_cell):
    """List of (row, col) cells from start to goal, or None when unreachable."""
    return _search.astar(_entry_costs(costmap), tuple(map(int, start_cell)), tuple(map(int, goal_cell)))


def _nearest_non_lethal_cell(costmap, row, col, max_distance_m):
    """Closest non-lethal cell to (row, col) within max_distance_m, or None."""
    reach = int(math.ceil(max_distance_m / costmap.resolution)) + 1
    r0, r1 = max(0, row - reach), min(costmap.shape[0], row + reach + 1)
    c0, c1 = max(0, col - reach), min(costmap.shape[1], col + reach + 1)
    candidates = np.argwhere(~costmap.lethal[r0:r1, c0:c1])
    if candidates.size == 0:
        return None
    candidates += (r0, c0)
    distances = np.hypot(candidates[:, 0] - row, candidates[:, 1] - col)
    best = int(np.argmin(distances))
    if distances[best] * costmap.resolution > max_distance_m:
        return None
    return int(candidates[best, 0]), int(candidates[best, 1])


def nearest_free_point(costmap, xy, max_distance_m):
    """The centre of the non-lethal cell closest to world point xy within max_distance_m (xy itself when it is
    free), or None: a goal for a place, such as a region's centroid, that may lie in the inflated zone."""
    row, col = costmap.world_to_cell(*xy)
    if costmap.contains_cell(row, col) and not costmap.lethal[row, col]:
        return tuple(xy)
    row = min(max(row, 0), costmap.shape[0] - 1)
    col = min(max(col, 0), costmap.shape[1] - 1)
    cell = _nearest_non_lethal_cell(costmap, row, col, max_distance_m)
    if cell is None:
        return None
    x, y = costmap.cell_to_world(*cell)
    return (x, y) if math.hypot(x - xy[0], y - xy[1]) <= max_distance_m + costmap.resolution else None


def plan(costmap, start_xy, goal_xy, smooth=False):
    """Plans a path from start_xy to goal_xy (world metres) on the costmap.

    A start inside the inflated zone (lethal but not an obstacle cell) is allowed: the
    search starts from the nearest non-lethal cell and the path still begins at start_xy.
    The path ends exactly at goal_xy. With smooth=True the path is shortcut with
    smooth_path().
    """
    start_cell = costmap.world_to_cell(*start_xy)
    goal_cell = costmap.world_to_cell(*goal_xy)
    if not (costmap.contains_cell(*start_cell) and costmap.contains_cell(*goal_cell)):
        return PlanResult("outside")
    if costmap.obstacle[start_cell]:
        return PlanResult("start_blocked")
    if costmap.lethal[goal_cell]:
        return PlanResult("goal_blocked")

    search_start = start_cell
    if costmap.lethal[start_cell]:
        # Escape the inflation: at most robot_radius (plus a cell) away from the start.
        search_start = _nearest_non_lethal_cell(
            costmap, *start_cell, costmap.params.robot_radius + costmap.resolution)
        if search_start is None:
            return PlanResult("start_blocked")

    cells = _astar(costmap, search_start, goal_cell)
    if cells is None:
        return PlanResult("no_path")

    points = [costmap.cell_to_world(row, col) for row, col in cells]
    start_point = (float(start_xy[0]), float(start_xy[1]))
    goal_point = (float(goal_xy[0]), float(goal_xy[1]))
    if search_start == start_cell:
        points[0] = start_point  # replace the start cell centre by the exact start
    else:
        points.insert(0, start_point)  # keep the escape cell centre
    if len(points) > 1:
        points[-1] = goal_point
    else:
        points.append(goal_point)
    if smooth:
        points = smooth_path(costmap, points)
    return PlanResult("ok", points, path_length(points))


def line_of_sight(costmap, a, b):
    """Whether the straight segment a -> b (world points) crosses only non-lethal cells."""
    distance = math.hypot(b[0] - a[0], b[1] - a[1])
    samples = max(2, int(math.ceil(distance / (0.25 * costmap.resolution))) + 1)
    fractions = np.linspace(0.0, 1.0, samples)
    xs = a[0] + fractions * (b[0] - a[0])
    ys = a[1] + fractions * (b[1] - a[1])
    cols = np.floor((xs - costmap.origin[0]) / costmap.resolution).astype(int)
    rows = np.floor((ys - costmap.origin[1]) / costmap.resolution).astype(int)
    inside = (rows >= 0) & (rows < costmap.shape[0]) & (cols >= 0) & (cols < costmap.shape[1])
    if not inside.all():
        return False
    return not costmap.lethal[rows, cols].any()


def smooth_path(costmap, path):
    """Shortcuts a path: from each kept point jump as far ahead as line of sight allows.

    The first and last points are kept; consecutive points are always kept (so a start
    inside the inflated zone still leaves it along the planned escape step).
    """
    if len(path) <= 2:
        return list(path)
    smoothed = [path[0]]
    anchor = 0
    while anchor < len(path) - 1:
        # Greedy: extend the shortcut until line of sight first breaks.
        reach = anchor + 1
        while reach + 1 < len(path) and line_of_sight(costmap, path[anchor], path[reach + 1]):
            reach += 1
        smoothed.append(path[reach])
        anchor = reach
    return smoothed
