import math

import numpy as np
import pytest

from nifti_nav.costmap import CostmapParams, build_costmap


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
