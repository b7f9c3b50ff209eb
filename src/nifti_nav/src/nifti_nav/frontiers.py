"""Frontier detection and selection for exploration.

A frontier cell is a known free cell with an unknown 4-neighbour. Frontier cells are
grouped into 8-connected clusters; small clusters are dropped. choose_frontier() scores each
frontier next-best-view style: the unknown area a sensor would see from the point the robot
drives to (rays cast up to the sensor's range, stopped by occupied cells), per metre of
travel to it (A* path, plus a cost for turning away from the robot's heading).
"""

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np
from scipy.ndimage import binary_dilation, distance_transform_edt, label
from scipy.spatial import cKDTree

from nifti_nav.planner import PlanResult, plan

_EIGHT_CONNECTED = np.ones((3, 3), dtype=bool)


@dataclass
class Frontier:
    """One cluster of frontier cells.

    Attributes:
        centroid: world (x, y) mean of the cluster cell centres [m].
        size: number of cells.
        cells: (row, col) tuples of the cluster cells.
        length_m: size times resolution, an estimate of the frontier length [m].
    """

    centroid: tuple
    size: int
    cells: tuple
    length_m: float


@dataclass
class FrontierScoring:
    """How choose_frontier() values a frontier: score = gain / (path length + turn_cost * turn + travel_offset).

    Attributes:
        gain_range: sensor range [m] within which unknown area counts as seen from a target.
        rays: rays cast over 360 degrees to find that area.
        turn_cost: metres of travel that one radian of turning, from the robot's heading to the path's first
            metre, costs (turning back costs pi times this).
        travel_offset: metres added to every travel cost, so that a frontier next to the robot does not
            score without bound.
        min_gain: m^2; a frontier from which less unknown area would be seen is not worth the drive (a
            hole in a mapped wall, the unseen inside of a wall or an object).
    """

    gain_range: float = 10.0
    rays: int = 360
    turn_cost: float = 1.0
    travel_offset: float = 2.0
    min_gain: float = 1.0

    def validate(self):
        for name in ("gain_range", "turn_cost", "travel_offset", "min_gain"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise ValueError(f"{name} must be a finite number >= 0, got {value!r}")
        if self.gain_range <= 0 or self.travel_offset <= 0:
            raise ValueError("gain_range and travel_offset must be > 0")
        if not (isinstance(self.rays, int) and self.rays >= 8):
            raise ValueError(f"rays must be an integer >= 8, got {self.rays!r}")


@dataclass
class FrontierChoice:
    """The frontier picked by choose_frontier().

    Attributes:
        frontier: the chosen Frontier.
        target_xy: reachable world point on the frontier the robot should drive to [m].
        plan: the PlanResult from the robot to target_xy.
        gain_m2: unknown area visible from target_xy [m^2] (visible_unknown_area).
        turn: radians the robot turns from its heading onto the path (0 without a heading).
        score: gain_m2 / (plan.length_m + turn_cost * turn + travel_offset) (FrontierScoring).
    """

    frontier: Frontier
    target_xy: tuple
    plan: PlanResult
    gain_m2: float
    turn: float
    score: float


def frontier_mask(costmap, max_pocket_area=0.0, wall_gap=0.0):
    """Boolean [row, col] mask of known free cells with an unknown 4-neighbour. Unknown pockets enclosed by
    known cells (not touching the grid's edge) of at most max_pocket_area m^2 do not count: the inside of an
    object, or a shadow behind it, that no viewpoint reveals. Nor do unknown cells within wall_gap [m] of an
    occupied cell: a wall seen at a grazing angle is mapped with gaps up to twice that wide, and behind a gap
    lies the wall's inside, not a way on (a door is far wider)."""
    unknown = costmap.unknown
    if max_pocket_area > 0:
        unknown = unknown & ~_small_pockets(unknown, max_pocket_area / costmap.resolution ** 2)
    if wall_gap > 0:
        unknown = unknown & ~_near_occupied(costmap, wall_gap)
    near_unknown = np.zeros_like(unknown)
    near_unknown[1:, :] |= unknown[:-1, :]
    near_unknown[:-1, :] |= unknown[1:, :]
    near_unknown[:, 1:] |= unknown[:, :-1]
    near_unknown[:, :-1] |= unknown[:, 1:]
    return costmap.free & near_unknown


def _near_occupied(costmap, distance):
    """Mask of the cells whose centres lie within distance [m] of an occupied cell's centre."""
    reach = int(math.floor(distance / costmap.resolution + 1e-9))
    occupied = costmap.grid >= costmap.params.occupied_threshold
    if reach < 1:
        return occupied
    offsets = np.arange(-reach, reach + 1)
    disk = np.hypot(offsets[:, None], offsets[None, :]) <= reach + 1e-9
    return binary_dilation(occupied, structure=disk)


def _small_pockets(unknown, max_cells):
    """Mask of the 4-connected unknown components of at most max_cells cells that do not touch the edge."""
    labels, count = label(unknown)
    if count == 0:
        return np.zeros_like(unknown)
    sizes = np.bincount(labels.ravel(), minlength=count + 1)
    small = sizes <= max_cells
    edge = np.unique(np.concatenate([labels[0], labels[-1], labels[:, 0], labels[:, -1]]))
    small[edge] = False
    small[0] = False
    return small[labels]


def find_frontiers(costmap, min_size=5, max_pocket_area=0.0, wall_gap=0.0):
    """Frontier clusters of at least min_size cells, largest first (max_pocket_area, wall_gap: see
    frontier_mask)."""
    if min_size < 1:
        raise ValueError(f"min_size must be >= 1, got {min_size}")
    labels, count = label(frontier_mask(costmap, max_pocket_area, wall_gap), structure=_EIGHT_CONNECTED)
    every = np.argwhere(labels > 0)  # one pass over the grid, then grouped by label
    order = np.argsort(labels[every[:, 0], every[:, 1]], kind="stable")
    every = every[order]
    bounds = np.searchsorted(labels[every[:, 0], every[:, 1]], np.arange(1, count + 2))
    frontiers = []
    for index in range(count):
        cells = every[bounds[index]:bounds[index + 1]]
        if len(cells) < min_size:
            continue
        mean_row, mean_col = cells.mean(axis=0)
        centroid = (costmap.origin[0] + (mean_col + 0.5) * costmap.resolution,
                    costmap.origin[1] + (mean_row + 0.5) * costmap.resolution)
        frontiers.append(Frontier(centroid=centroid, size=len(cells),
                                  cells=tuple((int(r), int(c)) for r, c in cells),
                                  length_m=len(cells) * costmap.resolution))
    frontiers.sort(key=lambda frontier: -frontier.size)
    return frontiers


def _is_blacklisted(point, blacklist):
    return any(math.hypot(point[0] - x, point[1] - y) <= radius for x, y, radius in blacklist)


def _frontier_target(frontier, costmap, reach_m):
    """World centre of the non-lethal cell within reach_m of the frontier cells that is
    nearest to the centroid, or None. Frontier cells next to unknown space are usually
    lethal themselves (unknown counts as obstacle), hence the reach."""
    cells = np.array(frontier.cells)
    reach = int(math.ceil(reach_m / costmap.resolution))
    r0 = max(0, cells[:, 0].min() - reach)
    c0 = max(0, cells[:, 1].min() - reach)
    r1 = min(costmap.shape[0], cells[:, 0].max() + reach + 1)
    c1 = min(costmap.shape[1], cells[:, 1].max() + reach + 1)
    not_frontier = np.ones((r1 - r0, c1 - c0), dtype=bool)
    not_frontier[cells[:, 0] - r0, cells[:, 1] - c0] = False
    near = distance_transform_edt(not_frontier) * costmap.resolution <= reach_m + 1e-9
    candidates = np.argwhere(near & ~costmap.lethal[r0:r1, c0:c1]) + (r0, c0)
    if len(candidates) == 0:
        return None
    centre_col = (frontier.centroid[0] - costmap.origin[0]) / costmap.resolution - 0.5
    centre_row = (frontier.centroid[1] - costmap.origin[1]) / costmap.resolution - 0.5
    distances = np.hypot(candidates[:, 0] - centre_row, candidates[:, 1] - centre_col)
    nearest = candidates[int(np.argmin(distances))]
    return costmap.cell_to_world(int(nearest[0]), int(nearest[1]))


def visible_unknown_area(costmap, xy, max_range, rays=360):
    """Area [m^2] of the unknown cells within max_range of world point xy that a sensor there would see:
    along `rays` rays over 360 degrees up to the first occupied cell (unknown cells do not block: they may
    be free). Each cell counts once."""
    angles = np.linspace(0.0, 2.0 * math.pi, rays, endpoint=False)
    steps = np.arange(0.5, max_range / costmap.resolution, 0.7) * costmap.resolution
    xs = xy[0] + np.cos(angles)[:, None] * steps[None, :]
    ys = xy[1] + np.sin(angles)[:, None] * steps[None, :]
    rows, cols, inside = costmap.points_to_cells(np.stack([xs.ravel(), ys.ravel()], axis=1))
    rows, cols, inside = rows.reshape(xs.shape), cols.reshape(xs.shape), inside.reshape(xs.shape)
    rows, cols = np.where(inside, rows, 0), np.where(inside, cols, 0)
    occupied = inside & (costmap.grid[rows, cols] >= costmap.params.occupied_threshold)
    open_ray = ~np.logical_or.accumulate(occupied, axis=1)  # a ray ends at its first occupied cell
    seen = open_ray & inside & costmap.unknown[rows, cols]
    cells = np.unique(rows[seen] * costmap.shape[1] + cols[seen])
    # Off the grid all is unknown: each ray sample there stands for its share of the annulus.
    sample_area = (0.7 * costmap.resolution) * (2.0 * math.pi / rays) * steps
    off_grid = float(np.sum(np.where(open_ray & ~inside, sample_area[None, :], 0.0)))
    return len(cells) * costmap.resolution ** 2 + off_grid


def _turn(path, robot_yaw, look=1.0):
    """Radians from robot_yaw to the direction of the path's first `look` metres (0 for a path too short)."""
    if robot_yaw is None or len(path) < 2:
        return 0.0
    x0, y0 = path[0]
    for x, y in path[1:]:
        if math.hypot(x - x0, y - y0) >= look:
            break
    if math.hypot(x - x0, y - y0) < 1e-6:
        return 0.0
    heading = math.atan2(y - y0, x - x0)
    return abs(math.atan2(math.sin(heading - robot_yaw), math.cos(heading - robot_yaw)))


def _mostly_visited(frontier, costmap, visited, radius):
    """Whether at least half of the frontier's cells lie within radius of a point of the cKDTree `visited`."""
    distances, _ = visited.query(frontier_points(frontier, costmap), distance_upper_bound=radius)
    return np.count_nonzero(np.isfinite(distances)) * 2 >= len(distances)


def choose_frontier(frontiers, robot_xy, costmap, blacklist=(), scoring=None,
                    robot_yaw=None, skipped=None, visited=None, visited_radius=1.0) -> Optional[FrontierChoice]:
    """Picks the frontier with the most unknown area seen per metre of travel (FrontierScoring).

    The robot drives to the non-lethal cell nearest to the centroid among those within
    robot_radius + 2 cells of the frontier; the gain is the unknown area visible from there.
    Frontiers whose centroid lies within a blacklist entry (x, y, radius) are skipped, as are
    unreachable ones and those seeing less than min_gain. visited: world points ((N, 2)) of
    frontiers already driven to in vain (frontier_points); a frontier with half its cells or more
    within visited_radius of them is skipped: a long frontier along a wall breaks into pieces whose
    centroids move, but its cells stay where they were. Returns None when no frontier is left.
    skipped, a dict when given, counts the frontiers left out by reason: "blacklisted", "visited",
    "unreachable" (no target, or none connected to the robot), "small_gain".
    """
    skipped = {} if skipped is None else skipped
    visited = np.asarray(visited if visited is not None else (), dtype=float).reshape(-1, 2)
    visited = cKDTree(visited) if len(visited) else None
    scoring = scoring or FrontierScoring()
    scoring.validate()
    reach_m = costmap.params.robot_radius + 2.0 * costmap.resolution
    reachable = _reachable_cells(costmap, robot_xy)
    candidates = []
    for frontier in frontiers:
        if _is_blacklisted(frontier.centroid, blacklist):
            skipped["blacklisted"] = skipped.get("blacklisted", 0) + 1
            continue
        if visited is not None and _mostly_visited(frontier, costmap, visited, visited_radius):
            skipped["visited"] = skipped.get("visited", 0) + 1
            continue
        target = _frontier_target(frontier, costmap, reach_m)
        if target is None or (reachable is not None and not reachable[costmap.world_to_cell(*target)]):
            skipped["unreachable"] = skipped.get("unreachable", 0) + 1
            continue
        gain = visible_unknown_area(costmap, target, scoring.gain_range, scoring.rays)
        if gain < scoring.min_gain:
            skipped["small_gain"] = skipped.get("small_gain", 0) + 1
            continue
        # A path is never shorter than the straight line, nor a turn below 0: this bounds the score from above.
        bound = gain / (math.hypot(target[0] - robot_xy[0], target[1] - robot_xy[1]) + scoring.travel_offset)
        candidates.append((bound, gain, frontier, target))
    candidates.sort(key=lambda c: -c[0])
    best = None
    for bound, gain, frontier, target in candidates:
        if best is not None and bound <= best.score:
            break  # no remaining frontier can beat the best one
        result = plan(costmap, robot_xy, target)
        if not result.ok:
            continue
        turn = _turn(result.path, robot_yaw)
        score = gain / (result.length_m + scoring.turn_cost * turn + scoring.travel_offset)
        if best is None or score > best.score:
            best = FrontierChoice(frontier=frontier, target_xy=target, plan=result, gain_m2=gain, turn=turn,
                                  score=score)
    return best


def skipped_summary(skipped):
    """", 2 small gain, 1 visited" for choose_frontier's skipped counts ("" when none was left out)."""
    return "".join(", %d %s" % (n, why.replace("_", " ")) for why, n in sorted(skipped.items()))


def _reachable_cells(costmap, robot_xy):
    """bool mask of the non-lethal cells 8-connected to the robot's cell (the robot's own cell counts even
    when lethal: the planner steps out of the inflated zone), or None when the robot is off the map."""
    row, col = costmap.world_to_cell(*robot_xy)
    if not costmap.contains_cell(row, col):
        return None
    open_cells = ~costmap.lethal
    open_cells[row, col] = True
    labels, _ = label(open_cells, structure=np.ones((3, 3), dtype=bool))
    if costmap.lethal[row, col]:
        # In the inflated zone the planner escapes to a nearby free cell: take every component near it.
        reach = 2 * int(math.ceil(costmap.params.robot_radius / costmap.resolution))
        window = labels[max(0, row - reach):row + reach + 1, max(0, col - reach):col + reach + 1]
        return np.isin(labels, np.unique(window[window > 0]))
    return labels == labels[row, col]


def frontier_points(frontier, costmap):
    """World (x, y) centres of a frontier's cells, (N, 2): they outlive the costmap they came from."""
    cells = np.array(frontier.cells, dtype=float).reshape(-1, 2)
    return np.stack(costmap.cell_to_world(cells[:, 0], cells[:, 1]), axis=1)


def frontier_open_fraction(points, costmap, max_pocket_area=0.0, wall_gap=0.0):
    """Fraction of the world points (a frontier's cells, see frontier_points) that are still frontier cells of
    costmap, or next to one (the map may shift by a cell). Points off the map count as closed."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    if len(points) == 0:
        return 0.0
    grown = binary_dilation(frontier_mask(costmap, max_pocket_area, wall_gap), structure=_EIGHT_CONNECTED)
    rows, cols, inside = costmap.points_to_cells(points)
    return float(np.count_nonzero(grown[rows[inside], cols[inside]])) / len(points)
