import numpy as np
import pytest

from nifti_nav.costmap import build_costmap
from nifti_nav.frontiers import (choose_frontier, find_frontiers, frontier_mask, frontier_open_fraction,
                                 frontier_points)

RESOLUTION = 0.1


def half_known_room():
    """40 x 60 cells: the left 30 columns are a known walled room, the rest unknown.

    A wall block on column 29 (rows 15..25) splits the boundary with the unknown part
    into two frontiers: rows 1..14 (14 cells) and rows 26..38 (13 cells). A single
    unknown cell inside the room makes a 4-cell frontier, smaller than min_size.
    """
    grid = np.full((40, 60), -1, dtype=np.int8)
    grid[:, :30] = 0
    grid[0, :30] = grid[39, :30] = grid[:, 0] = 100
    grid[15:26, 29] = 100
    grid[10, 10] = -1
    return grid


def test_frontier_mask_marks_free_cells_next_to_unknown():
    costmap = build_costmap(half_known_room(), RESOLUTION, (0.0, 0.0))
    mask = frontier_mask(costmap)
    assert mask[1:15, 29].all() and mask[26:39, 29].all()
    assert not mask[15:26, 29].any()  # wall, not free
    assert not mask[:, 28].any() and not mask[:, 30:].any()
    assert mask[9, 10] and mask[11, 10] and mask[10, 9] and mask[10, 11]
    assert not mask[9, 9]  # only diagonal to the unknown cell
    assert mask.sum() == 14 + 13 + 4


def test_two_frontiers_found_with_right_sizes():
    costmap = build_costmap(half_known_room(), RESOLUTION, (0.0, 0.0))
    frontiers = find_frontiers(costmap, min_size=5)
    assert [f.size for f in frontiers] == [14, 13]
    lower, upper = frontiers
    assert lower.centroid == pytest.approx((2.95, 0.1 * 7.5 + 0.05))
    assert upper.centroid == pytest.approx((2.95, 0.1 * 32.0 + 0.05))
    assert lower.length_m == pytest.approx(1.4) and upper.length_m == pytest.approx(1.3)
    assert set(upper.cells) == {(row, 29) for row in range(26, 39)}
    # With a smaller min_size the 4-cell diamond (8-connected) shows up too.
    assert sorted(f.size for f in find_frontiers(costmap, min_size=2)) == [4, 13, 14]


def test_choose_frontier_prefers_the_near_one_and_honours_blacklist():
    costmap = build_costmap(half_known_room(), RESOLUTION, (0.0, 0.0))
    frontiers = find_frontiers(costmap, min_size=5)
    lower, upper = frontiers
    robot = (1.0, 3.2)  # close to the upper frontier
    choice = choose_frontier(frontiers, robot, costmap)
    assert choice.frontier is upper
    assert choice.plan.ok and not costmap.is_lethal_point(*choice.target_xy)
    assert np.hypot(choice.target_xy[0] - 2.95, choice.target_xy[1] - 3.25) < 0.8
    assert choice.score == pytest.approx(upper.length_m - choice.plan.length_m)

    blacklisted = choose_frontier(frontiers, robot, costmap, blacklist=[(2.9, 3.2, 0.3)])
    assert blacklisted.frontier is lower
    assert choose_frontier(frontiers, robot, costmap,
                           blacklist=[(2.9, 3.2, 0.3), (2.9, 0.8, 0.3)]) is None
    # A blacklist entry too far away changes nothing.
    assert choose_frontier(frontiers, robot, costmap,
                           blacklist=[(2.9, 2.0, 0.3)]).frontier is upper


def test_gain_weight_can_outweigh_distance():
    grid = half_known_room()
    grid[1:10, 29] = 100  # the lower frontier shrinks to rows 10..14 (5 cells)
    grid[26:39, 29] = 0
    grid[26:39, 30] = 0  # ...and the upper one is pushed one column right
    costmap = build_costmap(grid, RESOLUTION, (0.0, 0.0))
    frontiers = find_frontiers(costmap, min_size=5)
    small = next(f for f in frontiers if f.size == 5)
    robot = (1.5, 1.2)
    assert choose_frontier(frontiers, robot, costmap).frontier is small
    assert choose_frontier(frontiers, robot, costmap, gain_weight=100.0).frontier is not small


def test_unreachable_frontier_is_skipped():
    grid = half_known_room()
    grid[20, :30] = 100  # wall between the two halves of the room
    costmap = build_costmap(grid, RESOLUTION, (0.0, 0.0))
    frontiers = find_frontiers(costmap, min_size=5)
    choice = choose_frontier(frontiers, (1.0, 3.2), costmap, blacklist=[(2.9, 3.2, 0.3)])
    assert choice is None
    assert choose_frontier(frontiers, (1.0, 3.2), costmap).frontier.centroid[1] > 2.0


def test_choice_equals_exhaustive_search_over_all_frontiers():
    # The straight-line bound only prunes frontiers that cannot win: scoring every one by its A* path agrees.
    from nifti_nav.planner import plan
    grid = half_known_room()
    grid[20, 5:30] = 100  # a long wall makes the lower frontier a detour
    costmap = build_costmap(grid, RESOLUTION, (0.0, 0.0))
    frontiers = find_frontiers(costmap, min_size=5)
    robot = (1.0, 1.5)
    for gain_weight in (0.5, 1.0, 3.0):
        choice = choose_frontier(frontiers, robot, costmap, gain_weight=gain_weight)
        scores = []
        for f in frontiers:
            alone = choose_frontier([f], robot, costmap)
            result = plan(costmap, robot, alone.target_xy) if alone else None
            scores.append(gain_weight * f.length_m - result.length_m if result and result.ok else -np.inf)
        assert choice.frontier is frontiers[int(np.argmax(scores))]


def test_bad_min_size_raises():
    costmap = build_costmap(half_known_room(), RESOLUTION, (0.0, 0.0))
    with pytest.raises(ValueError, match="min_size"):
        find_frontiers(costmap, min_size=0)


def test_frontier_open_fraction_follows_the_frontier_across_map_growth():
    costmap = build_costmap(half_known_room(), RESOLUTION, (0.0, 0.0))
    lower = find_frontiers(costmap, min_size=5)[0]
    points = frontier_points(lower, costmap)
    assert frontier_open_fraction(points, costmap) == 1.0
    # The map grows by 10 columns on the left (origin moves) and a walled bay behind the lower frontier gets
    # seen (its own far end, 2 m away, is a new frontier).
    grown = np.full((40, 70), -1, dtype=np.int8)
    grown[:, 10:] = half_known_room()
    grown[0:16, 39:50] = 100
    grown[1:15, 39:50] = 0
    grown_map = build_costmap(grown, RESOLUTION, (-1.0, 0.0))
    assert frontier_open_fraction(points, grown_map) == 0.0
    assert frontier_open_fraction(frontier_points(find_frontiers(costmap, 5)[1], costmap), grown_map) == 1.0


def test_frontier_open_fraction_of_nothing_or_off_the_map_is_zero():
    costmap = build_costmap(half_known_room(), RESOLUTION, (0.0, 0.0))
    assert frontier_open_fraction(np.zeros((0, 2)), costmap) == 0.0
    assert frontier_open_fraction([[100.0, 100.0]], costmap) == 0.0


def test_small_enclosed_unknown_pocket_is_no_frontier():
    # A known room with a 5 x 5 cell unknown pocket (0.25 m^2) inside a box, and the unknown outside.
    grid = half_known_room()
    grid[10, 10] = 0
    grid[19:26, 9:16] = 100  # the box
    grid[20:25, 10:15] = -1  # its unknown inside
    grid[22, 9] = 0  # a gap in its wall: the pocket borders free space
    costmap = build_costmap(grid, RESOLUTION, (0.0, 0.0))
    assert frontier_mask(costmap)[22, 9]
    assert not frontier_mask(costmap, max_pocket_area=0.3)[22, 9]
    assert frontier_mask(costmap, max_pocket_area=0.2)[22, 9]  # larger than that: still a frontier
    # The open side towards the unknown part of the grid touches the edge: never a pocket.
    assert [f.size for f in find_frontiers(costmap, 5, max_pocket_area=100.0)] == [14, 13]
