import math

import pytest

from nifti_nav.costmap import CostmapParams, build_costmap
from nifti_nav.planner import line_of_sight, path_length, plan, smooth_path

RESOLUTION = 0.1


def octile(dx, dy):
    dx, dy = abs(dx), abs(dy)
    return max(dx, dy) + (math.sqrt(2.0) - 1.0) * min(dx, dy)


def test_open_grid_length_is_octile_distance(free_grid):
    costmap = build_costmap(free_grid(50, 60), RESOLUTION, (0.0, 0.0))
    start, goal = (0.52, 0.61), (4.37, 1.88)
    result = plan(costmap, start, goal)
    assert result.status == "ok"
    assert result.path[0] == start and result.path[-1] == goal
    assert result.length_m == pytest.approx(path_length(result.path))
    expected = octile(goal[0] - start[0], goal[1] - start[1])
    assert abs(result.length_m - expected) < RESOLUTION


def test_closed_wall_gives_no_path(free_grid):
    grid = free_grid(40, 40)
    grid[:, 20] = 100
    result = plan(build_costmap(grid, RESOLUTION, (0.0, 0.0)), (0.5, 2.0), (3.5, 2.0))
    assert result.status == "no_path" and result.path == [] and result.length_m == 0.0


def test_wall_with_gap_is_passed_through_gap(free_grid):
    grid = free_grid(40, 40)
    grid[:, 20] = 100
    grid[30:39, 20] = 0  # gap wide enough for the 0.35 m radius robot
    costmap = build_costmap(grid, RESOLUTION, (0.0, 0.0))
    result = plan(costmap, (0.5, 0.5), (3.5, 0.5))
    assert result.status == "ok"
    assert max(y for _, y in result.path) > 3.0  # went up to the gap
    assert not any(costmap.is_lethal_point(x, y) for x, y in result.path)


def test_diagonal_steps_do_not_cut_wall_corners(free_grid):
    grid = free_grid(20, 20)
    for row in range(20):
        grid[row, 19 - row] = 100  # anti-diagonal wall, closed only without corner cutting
    params = CostmapParams(robot_radius=0.0, inflation_radius=0.0)
    costmap = build_costmap(grid, RESOLUTION, (0.0, 0.0), params)
    assert plan(costmap, (0.15, 0.15), (1.85, 1.85)).status == "no_path"
    grid[10, 9] = 0  # open one cell of the wall
    costmap = build_costmap(grid, RESOLUTION, (0.0, 0.0), params)
    assert plan(costmap, (0.15, 0.15), (1.85, 1.85)).status == "ok"


def test_goal_or_start_in_wall_is_blocked(free_grid):
    grid = free_grid(40, 40)
    grid[10:30, 20] = 100
    costmap = build_costmap(grid, RESOLUTION, (0.0, 0.0))
    assert plan(costmap, (0.5, 0.5), (2.05, 2.0)).status == "goal_blocked"
    assert plan(costmap, (0.5, 0.5), (2.25, 2.0)).status == "goal_blocked"  # inflated zone
    assert plan(costmap, (2.05, 2.0), (0.5, 0.5)).status == "start_blocked"


def test_start_in_inflated_zone_plans_from_nearest_free_cell(free_grid):
    grid = free_grid(40, 40)
    grid[10:30, 20] = 100
    costmap = build_costmap(grid, RESOLUTION, (0.0, 0.0))
    start = (2.15, 2.0)  # 0.05 m from the wall: lethal, not an obstacle
    assert costmap.is_lethal_point(*start)
    result = plan(costmap, start, (3.5, 0.5))
    assert result.status == "ok"
    assert result.path[0] == start
    assert not costmap.is_lethal_point(*result.path[1])
    assert math.dist(result.path[0], result.path[1]) <= 0.35 + RESOLUTION


def test_outside_map(free_grid):
    costmap = build_costmap(free_grid(20, 20), RESOLUTION, (0.0, 0.0))
    assert plan(costmap, (-0.1, 0.5), (1.0, 1.0)).status == "outside"
    assert plan(costmap, (0.5, 0.5), (1.0, 2.01)).status == "outside"


def test_unknown_blocks_unless_traversable(free_grid):
    grid = free_grid(40, 40)
    grid[:, 18:22] = -1
    start, goal = (0.5, 2.0), (3.5, 2.0)
    assert plan(build_costmap(grid, RESOLUTION, (0.0, 0.0)), start, goal).status == "no_path"
    params = CostmapParams(unknown_traversable=True)
    result = plan(build_costmap(grid, RESOLUTION, (0.0, 0.0), params), start, goal)
    assert result.status == "ok"
    assert abs(result.length_m - 3.0) < RESOLUTION


def test_path_keeps_clear_of_walls_when_cheap(free_grid):
    # A corridor 2 m wide: the cost term pulls the path towards the middle.
    grid = free_grid(20, 60)
    grid[0, :] = grid[-1, :] = 100
    costmap = build_costmap(grid, RESOLUTION, (0.0, 0.0))
    result = plan(costmap, (0.5, 0.6), (5.5, 0.6))
    assert result.status == "ok"
    middle_points = [y for x, y in result.path if 2.0 < x < 4.0]
    assert middle_points and all(abs(y - 1.0) < 0.15 for y in middle_points)


def test_large_serpentine_grid_is_solved(free_grid):
    grid = free_grid(400, 400)
    grid[0, :] = grid[-1, :] = grid[:, 0] = grid[:, -1] = 100
    for k in range(1, 8):  # serpentine walls force a long search
        if k % 2:
            grid[0:350, k * 50] = 100
        else:
            grid[50:400, k * 50] = 100
    costmap = build_costmap(grid, 0.05, (0.0, 0.0))
    result = plan(costmap, (1.0, 1.0), (19.0, 19.0))
    assert result.status == "ok" and result.length_m > 100.0


def test_smooth_path_shortcuts_with_line_of_sight(free_grid):
    grid = free_grid(60, 60)
    grid[0:40, 30] = 100
    costmap = build_costmap(grid, RESOLUTION, (0.0, 0.0))
    raw = plan(costmap, (1.0, 1.0), (5.0, 1.0))
    smoothed = smooth_path(costmap, raw.path)
    assert smoothed[0] == raw.path[0] and smoothed[-1] == raw.path[-1]
    assert len(smoothed) < len(raw.path) / 4
    assert path_length(smoothed) < raw.length_m
    assert all(line_of_sight(costmap, a, b) for a, b in zip(smoothed, smoothed[1:]))
    # Straight start to goal would cross the wall.
    assert not line_of_sight(costmap, smoothed[0], smoothed[-1])
    assert plan(costmap, (1.0, 1.0), (5.0, 1.0), smooth=True).path == smoothed


def test_nearest_free_point_moves_a_goal_out_of_the_inflation(free_grid):
    from nifti_nav.planner import nearest_free_point

    grid = free_grid(60, 60)
    grid[:, 30] = 100  # a wall at x = 1.5 m
    costmap = build_costmap(grid, 0.05, (0.0, 0.0))
    assert nearest_free_point(costmap, (0.5, 1.0), 1.0) == (0.5, 1.0)
    x, y = nearest_free_point(costmap, (1.52, 1.0), 1.0)
    assert not costmap.is_lethal_point(x, y) and abs(y - 1.0) < 0.05
    assert abs(x - 1.52) <= costmap.params.robot_radius + 0.1
    assert nearest_free_point(costmap, (1.52, 1.0), 0.1) is None
