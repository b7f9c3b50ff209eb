import math

import numpy as np
import pytest

from nifti_nav.costmap import (CostmapParams, build_costmap, changed_box, clear_footprint_cells, clearance_limit,
                               update_costmap)


def test_inflation_radius_around_single_obstacle(free_grid):
    grid = free_grid(41, 41)
    grid[20, 20] = 100
    params = CostmapParams(robot_radius=0.35, inflation_radius=1.0, cost_scaling=3.0)
    costmap = build_costmap(grid, 0.05, (0.0, 0.0), params)
    # Cells 7 cells (0.35 m) away are lethal, 8 cells (0.40 m) away are not.
    assert costmap.lethal[20, 27] and costmap.lethal[13, 20]
    assert not costmap.lethal[20, 28] and not costmap.lethal[28, 20]
    assert costmap.lethal.sum() == sum(
        1 for r in range(41) for c in range(41) if math.hypot(r - 20, c - 20) <= 7.0)
    # Cost decays with clearance and is zero beyond the inflation radius.
    row = costmap.cost[20, 28:]
    assert np.isinf(costmap.cost[20, 27])
    assert row[0] == pytest.approx(math.exp(-3.0 * 0.05))
    assert np.all(np.diff(row[:12]) < 0)
    assert costmap.cost[20, 40] == pytest.approx(math.exp(-3.0 * 0.65))  # exactly 1.0 m
    assert costmap.cost[40, 40] == 0.0  # 1.41 m, beyond the inflation radius
    assert costmap.cost[20, 20 + 21 - 1] > 0.0 and costmap.cost[3, 3] == 0.0


def test_unknown_is_obstacle_unless_traversable(free_grid):
    grid = free_grid(20, 20)
    grid[:, 10:] = -1
    blocked = build_costmap(grid, 0.1, (0.0, 0.0))
    assert blocked.obstacle[5, 15] and blocked.lethal[5, 8]
    open_map = build_costmap(grid, 0.1, (0.0, 0.0), CostmapParams(unknown_traversable=True))
    assert not open_map.lethal.any()


def test_world_cell_conversion_follows_ros_convention(free_grid):
    costmap = build_costmap(free_grid(10, 20), 0.5, (-2.0, 1.0))
    assert costmap.world_to_cell(-2.0 + 0.1, 1.0 + 0.1) == (0, 0)
    # Rows grow along +y, columns along +x.
    assert costmap.world_to_cell(-2.0 + 3 * 0.5 + 0.2, 1.0 + 7 * 0.5 + 0.2) == (7, 3)
    assert costmap.cell_to_world(7, 3) == pytest.approx((-0.25, 4.75))
    assert not costmap.contains_point(-2.1, 1.5)
    assert costmap.contains_point(7.9, 5.9)


@pytest.mark.parametrize("grid, reason", [
    (np.zeros((5, 5), dtype=np.int16), "dtype"),
    (np.zeros(25, dtype=np.int8), "2-D"),
    (np.zeros((0, 5), dtype=np.int8), "2-D"),
    (np.full((5, 5), 101, dtype=np.int8), "values"),
    (np.full((5, 5), -2, dtype=np.int8), "values"),
    ([[0, 0], [0, 0]], "numpy"),
])
def test_bad_grid_raises(grid, reason):
    with pytest.raises(ValueError, match=reason):
        build_costmap(grid, 0.05, (0.0, 0.0))


@pytest.mark.parametrize("resolution", [0.0, -0.1, math.nan, math.inf])
def test_bad_resolution_raises(free_grid, resolution):
    with pytest.raises(ValueError, match="resolution"):
        build_costmap(free_grid(5, 5), resolution, (0.0, 0.0))


def test_bad_params_and_origin_raise(free_grid):
    with pytest.raises(ValueError, match="inflation_radius"):
        build_costmap(free_grid(5, 5), 0.1, (0.0, 0.0), CostmapParams(inflation_radius=0.1))
    with pytest.raises(ValueError, match="origin"):
        build_costmap(free_grid(5, 5), 0.1, (0.0, math.nan))


def test_points_to_cells_matches_world_to_cell_and_flags_outside_points():
    costmap = build_costmap(np.zeros((4, 6), dtype=np.int8), 0.5, (-1.0, 2.0))
    points = [(-0.9, 2.1), (1.9, 3.9), (-1.1, 2.1), (0.0, 4.01)]
    rows, cols, inside = costmap.points_to_cells(points)
    assert [(int(r), int(c)) for r, c in zip(rows, cols)] == [costmap.world_to_cell(*p) for p in points]
    assert inside.tolist() == [True, True, False, False]


FIELDS = ("grid", "free", "unknown", "obstacle", "clearance", "lethal", "cost")


def random_rooms(rng, rows=160, cols=200):
    grid = np.full((rows, cols), -1, dtype=np.int8)
    grid[10:150, 10:190] = 0
    for _ in range(25):
        r, c = rng.integers(0, rows - 10), rng.integers(0, cols - 10)
        grid[r:r + rng.integers(1, 10), c:c + rng.integers(1, 10)] = rng.choice([100, -1, 70])
    return grid


def test_update_equals_a_fresh_build_after_local_changes():
    rng = np.random.default_rng(4)
    params = CostmapParams(robot_radius=0.42, inflation_radius=1.0)
    grid = random_rooms(rng)
    costmap = build_costmap(grid, 0.07, (-3.0, 2.0), params)
    for step in range(12):
        grid = grid.copy()
        r, c = rng.integers(0, 150), rng.integers(0, 190)
        # the footprint cleared, a wall seen, a patch forgotten
        grid[r:r + rng.integers(1, 12), c:c + rng.integers(1, 12)] = rng.choice([0, 100, -1])
        updated, box = update_costmap(costmap, grid)
        fresh = build_costmap(grid, 0.07, (-3.0, 2.0), params)
        for name in FIELDS:
            assert np.array_equal(getattr(updated, name), getattr(fresh, name)), (step, name)
        assert box is None or (box[1] - box[0]) * (box[3] - box[2]) <= 144
        costmap = updated


def test_update_leaves_the_previous_costmap_and_rebuilds_on_new_geometry(free_grid):
    grid = free_grid(50, 60)
    grid[20, 20] = 100
    before = build_costmap(grid, 0.1)
    moved = grid.copy()
    moved[20, 20], moved[30, 40] = 0, 100
    after, box = update_costmap(before, moved)
    assert box == (20, 31, 20, 41)
    assert before.lethal[20, 20] and not after.lethal[20, 20] and after.lethal[30, 40]
    same, box = update_costmap(after, moved.copy())
    assert same is after and box is None
    grown, box = update_costmap(after, free_grid(60, 60))
    assert box is None and grown.shape == (60, 60) and not grown.lethal.any()
    shifted, box = update_costmap(after, moved, origin=(1.0, 0.0))
    assert box is None and shifted.origin == (1.0, 0.0)
    finer, box = update_costmap(after, moved, resolution=0.05)
    assert box is None and finer.resolution == 0.05 and finer.lethal.sum() > after.lethal.sum()
    assert changed_box(grid, grid) is None


def test_clearance_stops_at_its_limit(free_grid):
    grid = free_grid(100, 100)
    grid[0, 0] = 100
    params = CostmapParams(robot_radius=0.35, inflation_radius=1.0)
    costmap = build_costmap(grid, 0.05, (0.0, 0.0), params)
    limit = clearance_limit(params, 0.05)
    assert costmap.clearance.max() == pytest.approx(limit)
    assert costmap.clearance[0, 10] == pytest.approx(0.5)
    assert build_costmap(free_grid(10, 10), 0.05, (0.0, 0.0), params).clearance.max() == pytest.approx(limit)


def test_footprint_clearing_frees_only_unknown_cells_in_the_disc():
    grid = np.full((40, 40), -1, dtype=np.int8)
    grid[20, 22] = 100
    clear_footprint_cells(grid, (-1.0, -1.0), 0.05, (0.0, 0.0), 0.2)  # the cell (20, 20) holds (0, 0)
    rows, cols = np.nonzero(grid == 0)
    centres = np.hypot(-1.0 + (cols + 0.5) * 0.05, -1.0 + (rows + 0.5) * 0.05)
    assert len(rows) > 40 and centres.max() <= 0.2
    assert grid[20, 22] == 100 and grid[20, 30] == -1
    clear_footprint_cells(grid, (-1.0, -1.0), 0.05, (50.0, 50.0), 0.2)  # off the grid: nothing
