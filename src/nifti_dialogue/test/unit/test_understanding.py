"""The understanding against a small knowledge base: every form the dialogue takes, and bad input."""
import math
from pathlib import Path

import pytest

from nifti_dialogue.evaluation import load_set, score_set
from nifti_dialogue.kb import Knowledge
from nifti_dialogue.understanding import Conversation, interpret

DATA = Path(__file__).resolve().parents[1] / "data"

KB = Knowledge.from_json({
    "robot": {"x": 1.0, "y": 2.0, "yaw": 0.0, "region": 3}, "start_region": 1,
    "regions": [{"id": 1, "x": 0.0, "y": 0.0}, {"id": 3, "x": 1.0, "y": 2.0}, {"id": 4, "x": 6.0, "y": 1.0},
                {"id": 5, "x": 6.0, "y": 8.0}, {"id": 12, "x": 12.0, "y": 8.0}],
    "objects": [{"id": "car_1", "type": "car", "color": "red", "x": 5.0, "y": 1.0, "region": 4},
                {"id": "car_2", "type": "car", "color": "blue", "x": 6.0, "y": 9.0, "region": 5},
                {"id": "container_1", "type": "container", "x": 7.0, "y": 1.5, "region": 4}],
    "plan": {"task": "explore", "state": "running"}})


def task(text, kb=KB, **kw):
    r = interpret(text, kb, **kw)
    assert r.kind == "task", (text, r.to_json())
    return [r.task] + r.arguments


@pytest.mark.parametrize("text, expected", [
    ("go to the red car", ["approach_object", "car_1"]),
    ("please can you drive to the blue vehicle", ["approach_object", "car_2"]),
    ("go behind the red car", ["approach_object", "car_1", "back"]),
    ("approach the blue car from the left", ["approach_object", "car_2", "left"]),
    ("go to the front of the container", ["approach_object", "container_1", "front"]),
    ("go to the right side of the box", ["approach_object", "container_1", "right"]),
    ("go to the second car", ["approach_object", "car_2"]),
    ("go to the closest car", ["approach_object", "car_1"]),
    ("go to the car near the container", ["approach_object", "car_1"]),
    ("go to the car in room 5", ["approach_object", "car_2"]),
    ("go to room 5", ["goto_node", "5"]),
    ("head to area twelve", ["goto_node", "12"]),
    ("visit region 4", ["visit_node", "4", "distance"]),
    ("visit room 12 along the widest passages", ["visit_node", "12", "capacity"]),
    ("go back to the start", ["goto_node", "1"]),
    ("go home", ["goto_node", "1"]),
    ("move forward two metres", ["move", "forward", "2.0"]),
    ("back up a bit", ["move", "back", "1.0"]),
    ("go left a little", ["move", "left", "1.0"]),
    ("move right 1.5 m", ["move", "right", "1.5"]),
    ("go back three meters", ["move", "back", "3.0"]),
    ("visit all the rooms", ["visit_graph"]),
    ("explore", ["explore"]),
    ("explore the area and tell me what you find", ["explore"]),
    ("continue exploring", ["explore"]),
])
def test_tasks(text, expected):
    assert task(text) == expected


def test_click_and_here():
    assert task("go here", point=(3.25, -4.0)) == ["go_here", "3.25", "-4.0"]
    assert task("", point=(2.0, 1.0)) == ["go_here", "2.0", "1.0"]
    assert interpret("go there", KB).kind == "clarify"


def test_selected_object_and_it():
    assert task("go behind it", selected="car_2") == ["approach_object", "car_2", "back"]
    c = Conversation()
    assert c.interpret("where is the blue car", KB).kind == "query"
    r = c.interpret("go to the left of it", KB)
    assert (r.kind, r.arguments) == ("task", ["car_2", "left"])


def test_sequence():
    r = interpret("go to the red car and then come back", KB)
    assert r.kind == "sequence"
    assert r.tasks == [{"task": "approach_object", "arguments": ["car_1"]}, {"task": "goto_node", "arguments": ["1"]}]


def test_stop_and_resume():
    c = Conversation()
    c.note_interrupted("explore", [])
    assert c.interpret("stop", KB).control == "stop"
    r = c.interpret("resume", KB)
    assert (r.kind, r.control, r.task) == ("control", "resume", "explore")
    assert interpret("resume", KB).kind == "refuse"  # nothing interrupted in a fresh conversation


@pytest.mark.parametrize("text, query", [
    ("what have you seen", "objects"), ("how many cars did you find", "count"), ("where is the red car", "where"),
    ("where are you", "self"), ("what are you doing", "status"), ("what is your plan", "status"),
])
def test_queries(text, query):
    r = interpret(text, KB)
    assert (r.kind, r.query) == ("query", query), r.to_json()
    assert r.say and len(r.say) < 200


def test_count_answer_counts():
    assert "two cars" in interpret("how many cars", KB).say
    assert "one container" in interpret("how many boxes have you seen", KB).say


def test_clarification_and_its_answers():
    for answer, expected in [("the red one", "car_1"), ("the second one", "car_2"), ("the one near the container", "car_1")]:
        c = Conversation()
        q = c.interpret("go behind the car", KB)
        assert q.kind == "clarify" and "red" in q.say and "blue" in q.say
        r = c.interpret(answer, KB)
        assert (r.kind, r.arguments) == ("task", [expected, "back"]), (answer, r.to_json())
    c = Conversation()
    c.interpret("go to the car", KB)
    r = c.interpret("", KB, point=(6.2, 8.7))  # a click next to the blue car
    assert r.arguments == ["car_2"]
    c = Conversation()
    assert c.interpret("go here", KB).kind == "clarify"
    assert c.interpret("", KB, point=(4.0, 4.0)).arguments == ["4.0", "4.0"]


def test_a_new_command_drops_the_question():
    c = Conversation()
    c.interpret("go to the car", KB)
    assert task("go to room 5") == ["goto_node", "5"]
    assert c.interpret("go to room 5", KB).task == "goto_node"


@pytest.mark.parametrize("text, reason", [
    ("go to the tree", "tree"), ("go to the purple car", "purple"), ("go to room 9", "no room 9"),
    ("go under the red car", "front, back, left or right"), ("make me a coffee", ""), ("asdf qwer zxcv", "understand"),
    ("move forward twenty metres", "at most"), ("", "command"),
])
def test_refusals_have_reasons(text, reason):
    r = interpret(text, KB)
    assert r.kind == "refuse", r.to_json()
    assert reason in r.reason and r.say


@pytest.mark.parametrize("text", [
    "x" * 301, "stop\x07now", "gö to the cär", "去汽车那里", "shell('rm -rf /').", "'; DROP TABLE objects; --",
    "$(reboot)", "go to `touch /tmp/x`", "\x00", "go to the car\x1b[31m",
])
def test_bad_input_is_refused_not_raised(text):
    r = interpret(text, KB)
    assert r.kind == "refuse" and r.reason


def test_empty_knowledge():
    kb = Knowledge.from_json({})
    assert interpret("go to the car", kb).kind == "refuse"
    assert interpret("where are you", kb).kind == "query"
    assert interpret("what have you seen", kb).say == "I have not found anything yet."
    assert interpret("go home", kb).kind == "refuse"


def test_left_and_right_follow_the_robot_heading():
    kb = Knowledge.from_json({"robot": {"x": 0.0, "y": 0.0, "yaw": math.pi / 2},
                              "objects": [{"id": "car_1", "type": "car", "x": -3.0, "y": 1.0},
                                          {"id": "car_2", "type": "car", "x": 3.0, "y": 1.0}]})
    assert task("go to the car on your left", kb) == ["approach_object", "car_1"]  # facing north: left is west
    assert task("go to the car on your right", kb) == ["approach_object", "car_2"]


def test_politeness_does_not_matter():
    plain = interpret("go behind the red car", KB).to_json()
    for polite in ("please go behind the red car", "robot, could you please go behind the red car, thanks",
                   "can you go behind the red car please"):
        assert {k: v for k, v in interpret(polite, KB).to_json().items() if k != "utterance"} == \
            {k: v for k, v in plain.items() if k != "utterance"}


def test_development_set_accuracy():
    score = score_set(*load_set(DATA / "dialogue_cases.yaml"))
    assert score.cases >= 200
    assert score.intent_accuracy >= 0.95, [f["case"].get("utterance") for f in score.failures]
    assert score.grounding_accuracy >= 0.95
