import math

import numpy as np
import pytest

from nifti_vision.approach_nodes import ApproachNodeBuilder, ApproachParams, GridLayer, ObjectPose


def _room(width_m=20.0, height_m=10.0, resolution=0.1):
    rows, cols = int(height_m / resolution), int(width_m / resolution)
    occupancy = np.zeros((rows, cols), dtype=np.int8)
    occupancy[0, :] = occupancy[-1, :] = 100
    occupancy[:, 0] = occupancy[:, -1] = 100
    labels = np.ones((rows, cols), dtype=np.int32)
    labels[:, cols // 2:] = 2
    labels[occupancy == 100] = 0
    return GridLayer(occupancy, resolution, (0.0, 0.0)), GridLayer(labels, resolution, (0.0, 0.0))


def _draw_car(occupancy, x, y, yaw, length=4.2, width=1.8):
    rows, cols = np.mgrid[0:occupancy.data.shape[0], 0:occupancy.data.shape[1]]
    px, py = (cols + 0.5) * occupancy.resolution - x, (rows + 0.5) * occupancy.resolution - y
    lx, ly = math.cos(yaw) * px + math.sin(yaw) * py, -math.sin(yaw) * px + math.cos(yaw) * py
    occupancy.data[(abs(lx) <= length / 2) & (abs(ly) <= width / 2)] = 100


CENTROIDS = {1: (5.0, 5.0), 2: (15.0, 5.0)}


def builder():
    return ApproachNodeBuilder(ApproachParams(standoff=1.0, max_standoff=2.5))


def test_four_sides_placed_around_a_car_in_free_space():
    occupancy, labels = _room()
    _draw_car(occupancy, 10.0, 5.0, 0.0)
    nodes = builder().build([ObjectPose("car_1", "car", 10.0, 5.0, 0.0)], occupancy, labels, CENTROIDS)
    by_side = {n.side: n for n in nodes}
    assert set(by_side) == {"front", "back", "left", "right"}
    assert by_side["front"].x == pytest.approx(10.0 + 2.1 + 1.0) and by_side["front"].y == pytest.approx(5.0)
    assert by_side["back"].x == pytest.approx(10.0 - 3.1)
    assert by_side["left"].y == pytest.approx(5.0 + 0.9 + 1.0)
    assert by_side["right"].y == pytest.approx(5.0 - 1.9)
    # back lies in region 1, front in region 2; left/right sit on the boundary and link both.
    assert [r[0] for r in by_side["back"].regions] == [1]
    assert [r[0] for r in by_side["front"].regions] == [2]
    assert {r[0] for r in by_side["left"].regions} == {1, 2}
    assert all(n.id >= 100000 for n in nodes) and len({n.id for n in nodes}) == 4


def test_rotated_object_sides_follow_its_yaw():
    occupancy, labels = _room()
    nodes = builder().build([ObjectPose("car_1", "car", 10.0, 5.0, math.pi / 2)], occupancy, labels,
                                        CENTROIDS)
    by_side = {n.side: n for n in nodes}
    # Facing +y: the front is up (until the wall), the left side towards -x.
    assert by_side["left"].x == pytest.approx(10.0 - 1.9) and by_side["left"].y == pytest.approx(5.0)
    assert "front" in by_side and by_side["front"].y > 5.0 + 2.1


def test_side_against_a_wall_grows_standoff_or_is_left_out():
    occupancy, labels = _room()
    # A car parked 0.6 m from the top wall, facing +x: its left side has no room at any stand-off.
    _draw_car(occupancy, 10.0, 10.0 - 0.1 - 0.6 - 0.9, 0.0)
    nodes = builder().build([ObjectPose("car_1", "car", 10.0, 8.4, 0.0)], occupancy, labels, CENTROIDS)
    assert {n.side for n in nodes} == {"front", "back", "right"}
    # An obstacle right behind the back approach point pushes the back node further out.
    occupancy, labels = _room()
    occupancy.data[45:55, 68:71] = 100  # x 6.8..7.1 m
    nodes = builder().build([ObjectPose("car_1", "car", 10.0, 5.0, 0.0)], occupancy, labels, CENTROIDS)
    back = [n for n in nodes if n.side == "back"][0]
    assert back.standoff > 1.0 and back.x < 6.8 - 0.45


def test_labels_on_a_smaller_older_grid_are_looked_up_by_position():
    occupancy, labels = _room()
    # Labels of an earlier, smaller map: only x >= 5 m, with its own origin; region 2 from x = 10 m.
    old = GridLayer(labels.data[:, 50:].copy(), 0.1, (5.0, 0.0))
    nodes = builder().build([ObjectPose("car_1", "car", 10.0, 5.0, 0.0)], occupancy, old, CENTROIDS)
    by_side = {n.side: n for n in nodes}
    assert [r[0] for r in by_side["back"].regions] == [1]
    assert [r[0] for r in by_side["front"].regions] == [2]
    # Outside the old grid there is no region to link to: that side is left out.
    nodes = builder().build([ObjectPose("car_1", "car", 5.0, 5.0, 0.0)], occupancy, old, CENTROIDS)
    assert "back" not in {n.side for n in nodes}


def test_unknown_space_is_not_free():
    occupancy, labels = _room()
    occupancy.data[:, 125:] = -1  # x >= 12.5 m: the front point (13.1 m and beyond) is unknown
    nodes = builder().build([ObjectPose("car_1", "car", 10.0, 5.0, 0.0)], occupancy, labels, CENTROIDS)
    assert "front" not in {n.side for n in nodes}


def test_ids_stay_stable_across_calls_and_objects():
    occupancy, labels = _room()
    ids = builder()
    first = ids.build([ObjectPose("car_1", "car", 10.0, 5.0, 0.0)], occupancy, labels, CENTROIDS)
    second = ids.build([ObjectPose("container_1", "container", 6.0, 5.0, 0.0),
                            ObjectPose("car_1", "car", 10.1, 5.0, 0.0)], occupancy, labels, CENTROIDS)
    ids_first = {(n.object_id, n.side): n.id for n in first}
    ids_second = {(n.object_id, n.side): n.id for n in second}
    assert all(ids_second[key] == value for key, value in ids_first.items())
    assert len(set(ids_second.values())) == len(ids_second)


def test_bad_input_is_rejected():
    occupancy, labels = _room()
    with pytest.raises(ValueError, match="non-finite"):
        builder().build([ObjectPose("car_1", "car", float("nan"), 5.0, 0.0)], occupancy, labels, {})
    with pytest.raises(ValueError, match="max_standoff"):
        ApproachParams(standoff=2.0, max_standoff=1.0).validate()
    with pytest.raises(ValueError, match="2D"):
        GridLayer(np.zeros(5), 0.1, (0.0, 0.0))


def test_default_standoff_leaves_room_for_the_camera():
    params = ApproachParams()
    assert params.standoff >= 2.0 and params.max_standoff > params.standoff
