"""The robot's phrases: distances, compass words, object names, places and tasks."""
import math

import pytest

from nifti_dialogue.describe import (compass, location_phrase, object_name, object_phrase, plan_phrase,
                                     relative_phrase, robot_sentence, spoken_distance, spoken_id, where_sentence)
from nifti_dialogue.kb import Knowledge, Obj, Region, Robot
from nifti_dialogue.lexicon import normalize_words, parse_number

REGIONS = [Region(1, 0.0, 0.0, 30.0), Region(3, 20.0, 0.0, 30.0), Region(4, 9.0, 2.0, 30.0)]
RED_CAR = Obj("car_1", "car", "red", 10.0, 2.0)
CONTAINER = Obj("container_1", "container", "", 8.0, 2.0)
BLUE_CAR = Obj("car_2", "car", "blue", 30.0, 30.0)


def kb_with(objects, robot=Robot(0.0, 0.0, 0.0, 1), start_region=1):
    return Knowledge(robot, start_region, list(REGIONS), list(objects))


@pytest.mark.parametrize("metres, words", [
    (0.5, "half a metre"), (0.6, "half a metre"), (1.0, "one metre"), (1.2, "one metre"),
    (1.3, "one and a half metres"), (2.0, "two metres"), (2.5, "two and a half metres"),
    (2.74, "two and a half metres"),
    (2.76, "three metres"), (9.5, "nine and a half metres"), (9.8, "ten metres"), (12.0, "twelve metres"),
    (12.4, "twelve metres"), (12.5, "thirteen metres"), (21.0, "twenty one metres"), (-3.0, "three metres"),
    (0.2, "twenty centimetres"), (0.01, "a few centimetres"), (1500.0, "two kilometres")])
def test_spoken_distance(metres, words):
    assert spoken_distance(metres) == words


def test_spoken_distance_has_no_digits_and_reads_back():
    """Every distance is words, and the understanding's number parser reads the value back as rounded."""
    for tenth in range(3, 300):
        metres = tenth / 10.0
        words = spoken_distance(metres)
        assert not any(c.isdigit() for c in words), words
        tokens = normalize_words(words)
        value, used = parse_number(tokens, 0)
        rounded = math.floor(metres * 2 + 0.5) / 2 if metres < 9.75 else math.floor(metres + 0.5)
        assert value == pytest.approx(rounded), (metres, words)
        assert tokens[used] in ("metre", "metres"), words


def test_spoken_distance_refuses_non_finite():
    with pytest.raises(ValueError):
        spoken_distance(float("nan"))


@pytest.mark.parametrize("dx, dy, word", [
    (1, 0, "east"), (1, 1, "north-east"), (0, 1, "north"), (-1, 1, "north-west"), (-1, 0, "west"),
    (-1, -1, "south-west"), (0, -1, "south"), (1, -1, "south-east"), (10, 4, "east"), (10, 4.2, "north-east"),
    (-3, -0.1, "west"), (0.2, -5, "south")])
def test_compass(dx, dy, word):
    assert compass(dx, dy) == word


def test_compass_of_nothing_is_empty():
    assert compass(0.0, 0.0) == ""


def test_object_phrase_articles():
    assert object_phrase(RED_CAR) == "a red car"
    assert object_phrase(Obj("car_3", "car", "orange")) == "an orange car"
    assert object_phrase(CONTAINER) == "a container"
    assert object_phrase(Obj("c", "container", "blue"), "the") == "the blue container"
    assert object_phrase(Obj("c", "container", "blue"), "") == "blue container"
    assert object_phrase(Obj("x", "old_engine", "")) == "an old engine"


def test_object_names_tell_objects_apart():
    kb = kb_with([RED_CAR, CONTAINER, BLUE_CAR])
    assert object_name(RED_CAR, kb) == "the red car"
    assert object_name("car_2", kb) == "the blue car"
    assert object_name(CONTAINER, kb, brief=True) == "the container"
    assert object_name(RED_CAR, kb, brief=True) == "the red car"  # two cars: the colour is needed
    twins = kb_with([RED_CAR, Obj("car_2", "car", "red", 30.0, 0.0)])
    assert object_name("car_1", twins) == "the first red car"
    assert object_name("car_2", twins) == "the second red car"
    assert object_name("car_9", twins) == "car nine"
    assert spoken_id("container_12") == "container twelve"


def test_relative_phrase_uses_the_nearest_other_object():
    kb = kb_with([RED_CAR, CONTAINER, BLUE_CAR])
    assert relative_phrase(RED_CAR, kb) == "two metres east of the container"
    assert relative_phrase(CONTAINER, kb) == "two metres west of the red car"


def test_relative_phrase_names_a_shared_type_by_colour():
    green = Obj("car_3", "car", "green", 10.0, 6.0)
    kb = kb_with([RED_CAR, green, Obj("container_1", "container", "", 40.0, 40.0)])
    assert relative_phrase(green, kb) == "four metres north of the red car"


def test_relative_phrase_falls_back_to_the_start_then_the_robot_then_nothing():
    far = Obj("car_2", "car", "blue", 30.0, 30.0)
    kb = kb_with([RED_CAR, far])
    assert relative_phrase(far, kb) == "forty two metres north-east of the start"
    no_start = Knowledge(Robot(30.0, 20.0, math.pi / 2), None, list(REGIONS), [RED_CAR, far])
    assert relative_phrase(far, no_start) == "ten metres ahead of me"
    assert relative_phrase(far, Knowledge(None, None, [], [far])) == ""


def test_relative_phrase_next_to():
    kb = kb_with([RED_CAR, Obj("container_1", "container", "", 10.3, 2.2)])
    assert relative_phrase(RED_CAR, kb) == "next to the container"


def test_where_sentence_with_region_anchor_and_robot():
    kb = kb_with([RED_CAR, CONTAINER], robot=Robot(2.0, 6.0, 0.0, 1))
    # red car at (10, 2): 8 m ahead, 4 m to the right of a robot facing east: ahead of me on the right
    assert where_sentence(RED_CAR, kb) == ("The red car is in region 4, two metres east of the container, "
                                           "and nine metres ahead of me on the right.")


def test_where_sentence_robot_relative_terms():
    kb = kb_with([RED_CAR], robot=Robot(10.0, -3.0, math.pi / 2, 4), start_region=None)
    # the robot faces north; the car is 5 m north of it: ahead; no other object, no start: told from the robot
    assert where_sentence(RED_CAR, kb) == "The red car is in region 4, five metres ahead of me."
    kb = kb_with([RED_CAR], robot=Robot(10.0, 5.0, 0.0, 4), start_region=None)
    assert where_sentence(RED_CAR, kb) == "The red car is in region 4, three metres to my right."
    kb = kb_with([RED_CAR], robot=Robot(13.0, 5.0, 0.0, 4), start_region=None)
    assert where_sentence(RED_CAR, kb) == "The red car is in region 4, four metres behind me on the right."


def test_where_sentence_without_robot_or_regions():
    kb = Knowledge(None, None, [], [RED_CAR, CONTAINER])
    assert where_sentence(RED_CAR, kb) == "The red car is two metres east of the container."
    lone = Knowledge(None, None, [], [Obj("car_1", "car", "red", 0.0, 12.0)])
    assert where_sentence(lone.objects[0], lone) == "The red car is twelve metres north of the map origin."


def test_location_phrase():
    kb = kb_with([RED_CAR, CONTAINER])
    assert location_phrase(RED_CAR, kb) == "in region 4, two metres east of the container"


def test_robot_sentence():
    kb = kb_with([], robot=Robot(22.0, 0.0, math.pi / 2, 3))
    assert robot_sentence(kb) == "I am in region 3, about two metres from its centre, facing north."
    kb = kb_with([], robot=Robot(0.2, 0.1, math.pi, 1))
    assert robot_sentence(kb) == "I am in region 1, near its centre, facing west."
    # the robot's node unknown: the region whose centre is nearest
    kb = kb_with([], robot=Robot(19.0, 1.0, -math.pi / 4, None))
    assert robot_sentence(kb).startswith("I am in region 3, about one and a half metres from its centre")
    assert robot_sentence(kb).endswith("facing south-east.")
    assert robot_sentence(Knowledge()) == "I do not know where I am right now."
    assert "facing east" in robot_sentence(Knowledge(Robot(5.0, 0.0, 0.0, None)))


@pytest.mark.parametrize("task, arguments, phrase", [
    ("explore", [], "explore the area"),
    ("goto_node", ["4"], "go to region 4"),
    ("goto_node", ["1"], "go back to the start"),
    ("visit_node", ["4", "capacity"], "visit region 4 along the widest passages"),
    ("visit_node", ["4", "distance"], "visit region 4 by the shortest way"),
    ("visit_node", ["4"], "visit region 4"),
    ("approach_object", ["car_1", "back"], "go behind the red car"),
    ("approach_object", ["car_1", "front"], "go to the front of the red car"),
    ("approach_object", ["container_1", "left"], "go to the left side of the container"),
    ("approach_object", ["car_1", "right"], "go to the right side of the red car"),
    ("approach_object", ["car_1", "nearest"], "go to the red car"),
    ("approach_object", ["car_1"], "go to the red car"),
    ("approach_object", ["car_7", "back"], "go behind car seven"),
    ("go_here", ["12.5", "4.0"], "go to the point you showed me"),
    ("move", ["left", "1.0"], "move one metre to the left"),
    ("move", ["forward", "2.5"], "move two and a half metres forward"),
    ("move", ["back", "0.5"], "move half a metre back"),
    ("visit_graph", [], "visit every region"),
    ("look_around", ["slowly"], "look around slowly"),
])
def test_plan_phrase(task, arguments, phrase):
    assert plan_phrase(task, arguments, kb_with([RED_CAR, CONTAINER])) == phrase


def test_plan_phrase_without_knowledge():
    assert plan_phrase("goto_node", ["1"]) == "go to region 1"
    assert plan_phrase("approach_object", ["car_1", "back"]) == "go behind car one"


def test_object_name_ranks_by_the_knowledge_not_the_given_copy():
    twins = kb_with([RED_CAR, Obj("car_2", "car", "red", 30.0, 0.0)])
    outside_copy = Obj("car_2", "car", "red", 30.0, 0.0)  # order 0 as constructed, second in the knowledge
    assert object_name(outside_copy, twins) == "the second red car"
