import math

import numpy as np
import pytest

from nifti_nav.costmap import build_costmap
from nifti_nav.frontiers import (FrontierScoring, choose_frontier, find_frontiers, frontier_mask,
                                 frontier_open_fraction, frontier_points, skipped_summary, visible_unknown_area)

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
    assert choice.gain_m2 > 1.0 and choice.turn == 0.0
    assert choice.score == pytest.approx(choice.gain_m2 / (choice.plan.length_m + FrontierScoring().travel_offset))

    blacklisted = choose_frontier(frontiers, robot, costmap, blacklist=[(2.9, 3.2, 0.3)])
    assert blacklisted.frontier is lower
    assert choose_frontier(frontiers, robot, costmap,
                           blacklist=[(2.9, 3.2, 0.3), (2.9, 0.8, 0.3)]) is None
    # A blacklist entry too far away changes nothing.
    assert choose_frontier(frontiers, robot, costmap,
                           blacklist=[(2.9, 2.0, 0.3)]).frontier is upper


def test_a_frontier_onto_more_unknown_area_wins_over_a_nearer_one():
    # A 1.2 m niche of unknown right next to the robot, and a frontier onto the big unknown half further away.
    grid = half_known_room()
    grid[10, 10] = 0
    grid[1:39, 29] = 100
    grid[28:35, 29] = 0  # a gap in the right wall onto the unknown half
    grid[18:24, 12:19] = 100
    grid[19:23, 13:18] = -1
    grid[19:23, 12] = 0  # the niche opens towards the robot
    costmap = build_costmap(grid, RESOLUTION, (0.0, 0.0))
    frontiers = find_frontiers(costmap, min_size=2)
    assert len(frontiers) == 2
    robot, every_gain = (0.7, 2.1), FrontierScoring(min_gain=0.0)
    choice = choose_frontier(frontiers, robot, costmap, scoring=every_gain)
    assert choice.frontier.centroid[0] > 2.5
    niche = next(f for f in frontiers if f.centroid[0] < 2.0)
    assert choose_frontier([niche], robot, costmap, scoring=every_gain).gain_m2 < 0.2 * choice.gain_m2


def test_visible_unknown_area_stops_at_walls_and_range():
    grid = np.full((100, 100), -1, dtype=np.int8)  # 10 x 10 m, all unknown
    costmap = build_costmap(grid, RESOLUTION, (0.0, 0.0))
    disc = visible_unknown_area(costmap, (5.0, 5.0), 3.0)
    assert disc == pytest.approx(math.pi * 9.0, rel=0.1)
    grid[:, 60] = 100  # a wall 1 m to the right: the half beyond it is hidden
    walled = visible_unknown_area(build_costmap(grid, RESOLUTION, (0.0, 0.0)), (5.0, 5.0), 3.0)
    assert 0.55 * disc < walled < 0.75 * disc
    # Off the grid counts as unknown: a point near the edge sees about as much as one in the middle.
    assert visible_unknown_area(costmap, (0.5, 5.0), 3.0) == pytest.approx(disc, rel=0.15)


def test_turning_back_costs():
    # A corridor with a frontier at each end; the robot stands a little nearer the left one, facing right.
    grid = np.full((20, 120), -1, dtype=np.int8)
    grid[5:15, 10:110] = 0
    grid[5, 10:110] = grid[14, 10:110] = 100
    costmap = build_costmap(grid, RESOLUTION, (0.0, 0.0))
    frontiers = find_frontiers(costmap, min_size=3)
    assert len(frontiers) == 2
    robot = (5.5, 1.0)
    facing_right = choose_frontier(frontiers, robot, costmap, robot_yaw=0.0)
    assert facing_right.frontier.centroid[0] > 6.0 and facing_right.turn < 0.3
    facing_left = choose_frontier(frontiers, robot, costmap, robot_yaw=math.pi)
    assert facing_left.frontier.centroid[0] < 6.0
    # Without a turning cost the nearer one wins whatever the heading.
    free_turns = FrontierScoring(turn_cost=0.0)
    assert choose_frontier(frontiers, robot, costmap, scoring=free_turns, robot_yaw=0.0).frontier.centroid[0] < 6.0


def test_bad_scoring_raises():
    costmap = build_costmap(half_known_room(), RESOLUTION, (0.0, 0.0))
    for bad in (FrontierScoring(gain_range=0.0), FrontierScoring(rays=3), FrontierScoring(turn_cost=-1.0)):
        with pytest.raises(ValueError):
            choose_frontier(find_frontiers(costmap), (1.0, 1.0), costmap, scoring=bad)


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
    for scoring in (FrontierScoring(travel_offset=0.5), FrontierScoring(), FrontierScoring(travel_offset=20.0)):
        choice = choose_frontier(frontiers, robot, costmap, scoring=scoring)
        scores = []
        for f in frontiers:
            alone = choose_frontier([f], robot, costmap, scoring=scoring)
            result = plan(costmap, robot, alone.target_xy) if alone else None
            gain = visible_unknown_area(costmap, alone.target_xy, scoring.gain_range) if alone else 0.0
            scores.append(gain / (result.length_m + scoring.travel_offset) if result and result.ok else -np.inf)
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


def test_a_frontier_seeing_too_little_is_left_out_and_counted():
    # A hole in a mapped wall: the free cell in front of it touches the unknown inside of the wall.
    grid = np.full((40, 60), 0, dtype=np.int8)
    grid[0, :] = grid[-1, :] = grid[:, 0] = grid[:, -1] = 100
    grid[20:24, 10:50] = 100
    grid[21:23, 11:49] = -1  # the wall's unseen inside
    grid[20, 30:33] = 0  # a hole in its face
    costmap = build_costmap(grid, RESOLUTION, (0.0, 0.0))
    frontiers = find_frontiers(costmap, min_size=2)
    assert len(frontiers) == 1
    skipped = {}
    assert choose_frontier(frontiers, (1.0, 1.0), costmap, skipped=skipped) is None
    assert skipped == {"small_gain": 1}
    assert choose_frontier(frontiers, (1.0, 1.0), costmap, scoring=FrontierScoring(min_gain=0.0)) is not None
    skipped = {}
    assert choose_frontier(frontiers, (1.0, 1.0), costmap, blacklist=[(3.1, 2.0, 1.0)], skipped=skipped) is None
    assert skipped == {"blacklisted": 1}


def test_a_frontier_mostly_on_visited_cells_is_skipped_whatever_its_centroid():
    costmap = build_costmap(half_known_room(), RESOLUTION, (0.0, 0.0))
    frontiers = find_frontiers(costmap, min_size=5)
    lower, upper = frontiers
    robot = (1.0, 3.2)
    visited = frontier_points(upper, costmap)[:9] + [0.05, 0.0]  # most of it, a little shifted
    skipped = {}
    choice = choose_frontier(frontiers, robot, costmap, visited=visited, skipped=skipped)
    assert choice.frontier is lower and skipped == {"visited": 1}
    few = frontier_points(upper, costmap)[:3]  # its end only: still worth the visit
    assert choose_frontier(frontiers, robot, costmap, visited=few, visited_radius=0.2).frontier is upper
    assert choose_frontier(frontiers, robot, costmap, visited=np.zeros((0, 2))).frontier is upper


def test_skipped_summary_reads_as_a_list():
    assert skipped_summary({"visited": 1, "small_gain": 2}) == ", 2 small gain, 1 visited"
    assert skipped_summary({}) == ""


def test_gaps_in_a_mapped_wall_are_no_frontier_but_a_door_is():
    grid = np.zeros((40, 80), dtype=np.int8)
    grid[20:, :] = -1  # unknown beyond the wall
    grid[20, :] = 100  # the wall's face ...
    grid[20, 10:12] = -1  # ... with a 0.2 m gap where it was seen at a grazing angle
    grid[20, 40:50] = -1  # and a 1 m door
    costmap = build_costmap(grid, RESOLUTION, (0.0, 0.0))
    assert frontier_mask(costmap)[19, 10:12].all()  # without the rule the gap is a frontier
    mask = frontier_mask(costmap, wall_gap=0.15)
    assert not mask[19, 5:20].any()
    assert mask[19, 42:48].all()  # the door's middle stays a frontier
    assert [f.size for f in find_frontiers(costmap, min_size=3, wall_gap=0.15)] == [8]  # a cell off each side
