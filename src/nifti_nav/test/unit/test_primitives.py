import math

import pytest

from nifti_nav.costmap import build_costmap
from nifti_nav.primitives import ROTATE, TRANSLATE, Segment, apply_segments, motion_is_free, plan_motion

RESOLUTION = 0.05


@pytest.fixture
def room(free_grid):
    """4 x 4 m room with a wall on its right side at x = 3.0 m."""
    grid = free_grid(80, 80)
    grid[0, :] = grid[-1, :] = grid[:, 0] = grid[:, -1] = 100
    grid[:, 60] = 100
    return build_costmap(grid, RESOLUTION, (0.0, 0.0))


def test_plan_motion_segments():
    assert plan_motion("forward", 1.0) == [Segment(TRANSLATE, 1.0)]
    assert plan_motion("back", 0.5) == [Segment(TRANSLATE, -0.5)]
    assert plan_motion("turn", -0.7) == [Segment(ROTATE, -0.7)]
    assert plan_motion("left", 0.4) == [Segment(ROTATE, math.pi / 2), Segment(TRANSLATE, 0.4),
                                        Segment(ROTATE, -math.pi / 2)]
    right = plan_motion("right", 0.4)
    assert [s.amount for s in right] == [-math.pi / 2, 0.4, math.pi / 2]


def test_apply_segments_left_move_ends_beside_start():
    poses = apply_segments((1.0, 1.0, 0.0), plan_motion("left", 0.5))
    assert poses[-1] == pytest.approx((1.0, 1.5, 0.0), abs=1e-12)
    poses = apply_segments((1.0, 1.0, math.pi / 2), plan_motion("right", 0.5))
    assert poses[-1] == pytest.approx((1.5, 1.0, math.pi / 2), abs=1e-12)


def test_move_into_wall_is_refused_and_free_move_accepted(room):
    pose = (2.0, 2.0, 0.0)  # 1 m from the wall, facing it
    assert motion_is_free(room, pose, plan_motion("forward", 0.5))
    assert not motion_is_free(room, pose, plan_motion("forward", 0.7))  # 0.3 m from wall
    assert not motion_is_free(room, pose, plan_motion("forward", 2.0))  # through it
    assert motion_is_free(room, pose, plan_motion("back", 1.0))
    assert motion_is_free(room, pose, plan_motion("turn", math.pi))
    facing_up = (2.0, 2.0, math.pi / 2)
    assert not motion_is_free(room, facing_up, plan_motion("right", 0.8))
    assert motion_is_free(room, facing_up, plan_motion("left", 0.8))


def test_backing_out_of_inflated_zone_is_allowed(room):
    pose = (2.75, 2.0, 0.0)  # 0.25 m from the wall: inside the inflation
    assert room.is_lethal_point(2.75, 2.0)
    assert motion_is_free(room, pose, plan_motion("back", 0.5))
    assert motion_is_free(room, pose, plan_motion("turn", 1.0))
    assert not motion_is_free(room, pose, plan_motion("forward", 0.1))


def test_motion_leaving_the_map_is_refused(free_grid):
    open_map = build_costmap(free_grid(40, 40), RESOLUTION, (0.0, 0.0))  # no walls
    assert motion_is_free(open_map, (1.0, 1.0, math.pi), plan_motion("forward", 0.9))
    assert not motion_is_free(open_map, (1.0, 1.0, math.pi), plan_motion("forward", 1.1))
    assert not motion_is_free(open_map, (1.0, 1.0, 0.0), plan_motion("right", 1.1))


@pytest.mark.parametrize("motion, amount", [("jump", 1.0), ("forward", -1.0),
                                            ("left", math.nan), ("turn", math.inf)])
def test_bad_motion_raises(motion, amount):
    with pytest.raises(ValueError):
        plan_motion(motion, amount)
