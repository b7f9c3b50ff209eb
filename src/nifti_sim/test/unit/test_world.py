import pytest

from nifti_sim.world import (OBJECT_DIMENSIONS, WorldError, load_world, occupancy_with_objects, reachable_free_area,
                             resolve_world, shipped_worlds)


def test_loads_a_valid_world(make_world):
    world = load_world(make_world())
    assert world.occupied.shape == (200, 400)
    assert world.robot_start == (2.0, 5.0, 0.0)
    assert [o.id for o in world.objects] == ["car_1"]
    assert world.objects[0].dimensions == OBJECT_DIMENSIONS["car"] == (4.3, 1.8, 1.5)
    assert world.is_wall(0.2, 5.0) and not world.is_wall(5.0, 5.0)


@pytest.mark.parametrize("body, field, expected", [
    ("map: map.png\nresolution: -1\norigin: [0, 0, 0]\nrobot: {x: 2, y: 5, yaw: 0}\n", "resolution", "> 0"),
    ("map: map.png\nresolution: 0.05\norigin: [0, 0]\nrobot: {x: 2, y: 5, yaw: 0}\n", "origin", "[x, y, yaw]"),
    ("map: map.png\nresolution: 0.05\norigin: [0, 0, 0]\n", "robot", "missing"),
    ("map: map.png\nresolution: 0.05\norigin: [0, 0, 0]\nrobot: {x: 2, y: 5}\n", "robot.yaw", "missing"),
    ("map: map.png\nresolution: 0.05\norigin: [0, 0, 0]\nrobot: {x: 0.1, y: 5, yaw: 0}\n", "robot", "free space"),
    ("map: nope.png\nresolution: 0.05\norigin: [0, 0, 0]\nrobot: {x: 2, y: 5, yaw: 0}\n", "map", "readable image"),
    ("map: map.png\nresolution: 0.05\norigin: [0, 0, 0]\nrobot: {x: 2, y: 5, yaw: 0}\nscale: 2\n", "scale", "unknown"),
    ("map: map.png\nresolution: 0.05\norigin: [0, 0, 0]\nrobot: {x: 2, y: 5, yaw: 0}\n"
     "objects:\n  - {id: a, class: truck, x: 5, y: 5, yaw: 0}\n", "objects[0].class", "car, container"),
    ("map: map.png\nresolution: 0.05\norigin: [0, 0, 0]\nrobot: {x: 2, y: 5, yaw: 0}\n"
     "objects:\n  - {id: a, class: car, x: 5, y: 5, yaw: 0, color: pink}\n", "objects[0].color", "red"),
    ("map: map.png\nresolution: 0.05\norigin: [0, 0, 0]\nrobot: {x: 2, y: 5, yaw: 0}\n"
     "objects:\n  - {id: a, class: car, x: 5, y: 5, yaw: 0}\n  - {id: a, class: car, x: 9, y: 5, yaw: 0}\n",
     "objects[1].id", "unique"),
    ("map: map.png\nresolution: 0.05\norigin: [0, 0, 0]\nrobot: {x: 2, y: 5, yaw: .nan}\n", "robot.yaw", "finite"),
    ("map: [unclosed\n", "(file)", "valid YAML"),
])
def test_malformed_files_name_file_field_and_expectation(make_world, body, field, expected):
    path = make_world(body)
    with pytest.raises(WorldError) as err:
        load_world(path)
    assert err.value.field == field
    assert str(path) in str(err.value)
    assert expected in str(err.value)


def test_unknown_world_name_lists_the_shipped_worlds():
    with pytest.raises(FileNotFoundError) as err:
        resolve_world("atlantis")
    assert "tunnel_accident" in str(err.value) and "office_rescue" in str(err.value)


def test_shipped_worlds_meet_the_scenario():
    assert {"tunnel_accident", "office_rescue"} <= set(shipped_worlds())
    tunnel = load_world("tunnel_accident")
    width, height = tunnel.size_m
    assert 55 <= width <= 65 and 35 <= height <= 45
    classes = [o.object_class for o in tunnel.objects]
    assert classes.count("car") >= 4 and classes.count("container") >= 2
    office = load_world("office_rescue")
    assert len(office.objects) >= 2


def test_ground_truth_occupancy_holds_the_objects_and_the_reachable_area_leaves_them_out(make_world):
    world = load_world(make_world())
    occupied = occupancy_with_objects(world)
    row, col = world.world_to_cell(10.0, 5.0)
    assert occupied[row, col] and not world.occupied[row, col]        # the car, not a wall
    free_cells = 380 * 180 - 86 * 36                                   # inside the walls, less the 4.3 x 1.8 m car
    assert reachable_free_area(world) == pytest.approx(free_cells * 0.05 ** 2, rel=0.01)
