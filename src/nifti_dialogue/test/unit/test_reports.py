"""Object reports and corrections, plan narration, the dialogue history."""
import json
from dataclasses import dataclass, field, replace
from typing import List

import pytest

from nifti_dialogue.kb import Knowledge, Obj, Region, Robot
from nifti_dialogue.reports import (CANCELLED, FAILED, PENDING, RUNNING, SPEAKER_OPERATOR, SPEAKER_ROBOT, SUCCEEDED,
                                    DialogueHistory, ObjectReporter, PlanNarrator, Report, done_sentence,
                                    parse_report_interpretation, readable_reason, report_interpretation)

REGIONS = [Region(1, 0.0, 0.0), Region(4, 9.0, 2.0), Region(5, 20.0, 2.0)]
CONTAINER = Obj("container_1", "container", "", 8.0, 2.0)
RED_CAR = Obj("car_1", "car", "red", 10.0, 2.0)


def kb_with(objects=()):
    return Knowledge(Robot(0.0, 0.0, 0.0, 1), 1, list(REGIONS), list(objects))


# --- objects ------------------------------------------------------------------------------------------------
def run(reporter, updates):
    """Feeds the updates (lists of Obj) in turn; the reports of each update."""
    return [reporter.update(objects, kb_with(objects)) for objects in updates]


def test_new_object_reported_after_stable_updates_and_only_once():
    reporter = ObjectReporter(stable_updates=3)
    out = run(reporter, [[CONTAINER]] * 5)
    assert out[0] == [] and out[1] == []
    assert out[2] == [Report("container_1", "I found a container in region 4, eight metres east of the start.",
                               False)]
    assert out[3] == [] and out[4] == []


def test_report_places_the_object_relative_to_what_was_reported():
    reporter = ObjectReporter(stable_updates=2)
    run(reporter, [[CONTAINER], [CONTAINER]])
    # the car appears one update later: it is placed relative to the container, already reported
    out = run(reporter, [[CONTAINER, RED_CAR], [CONTAINER, RED_CAR]])
    assert out == [[], [Report("car_1", "I found a red car in region 4, two metres east of the container.", False)]]


def test_unreported_objects_are_no_anchor():
    reporter = ObjectReporter(stable_updates=2)
    # the container is seen once only: the car is not told relative to it
    out = run(reporter, [[CONTAINER, RED_CAR], [RED_CAR]])
    assert out[1] == [Report("car_1", "I found a red car in region 4, ten metres east of the start.", False)]


def test_interrupted_presence_restarts_the_count():
    reporter = ObjectReporter(stable_updates=3)
    out = run(reporter, [[RED_CAR], [RED_CAR], [], [RED_CAR], [RED_CAR], [RED_CAR]])
    assert [len(r) for r in out] == [0, 0, 0, 0, 0, 1]


def test_moved_object_is_corrected_once():
    reporter = ObjectReporter(stable_updates=2, move_threshold=1.5)
    run(reporter, [[CONTAINER], [CONTAINER], [CONTAINER, RED_CAR], [CONTAINER, RED_CAR]])
    small = replace(RED_CAR, x=11.0)  # 1 m: within the threshold
    assert run(reporter, [[CONTAINER, small]] * 3) == [[], [], []]
    moved = replace(RED_CAR, x=20.0, y=4.0)
    out = run(reporter, [[CONTAINER, moved]] * 3)
    assert out[0] == []
    assert out[1] == [Report("car_1", "Correction: the red car is in region 5, twelve metres east of the container.",
                             True)]
    assert out[2] == []


def test_single_noisy_update_makes_no_correction():
    reporter = ObjectReporter(stable_updates=2)
    run(reporter, [[RED_CAR], [RED_CAR]])
    assert run(reporter, [[replace(RED_CAR, x=30.0)], [RED_CAR], [RED_CAR]]) == [[], [], []]


def test_correction_updates_one_corrects_at_once():
    reporter = ObjectReporter(stable_updates=2, correction_updates=1)
    run(reporter, [[RED_CAR], [RED_CAR]])
    out = reporter.update([replace(RED_CAR, x=30.0)], kb_with())
    assert len(out) == 1 and out[0].correction


def test_changed_type_and_colour_are_corrections():
    reporter = ObjectReporter(stable_updates=1)
    run(reporter, [[CONTAINER, RED_CAR]])
    as_container = replace(RED_CAR, type="container", color="")
    out = reporter.update([CONTAINER, as_container], kb_with())
    # two containers now, both without colour: told apart by the order found
    assert out == [Report("car_1", "Correction: what I reported as a red car is a container, in region 4, "
                                   "two metres east of the first container.", True)]
    blue = replace(CONTAINER, color="blue")
    out = reporter.update([blue, as_container], kb_with())
    assert [r.text for r in out] == ["Correction: what I reported as a container is a blue container, in region 4, "
                                     "two metres west of the container."]


def test_object_that_comes_back_unchanged_is_not_reported_again():
    reporter = ObjectReporter(stable_updates=2)
    out = run(reporter, [[RED_CAR], [RED_CAR], [], [], [RED_CAR], [RED_CAR], [RED_CAR]])
    assert [len(r) for r in out] == [0, 1, 0, 0, 0, 0, 0]
    moved = replace(RED_CAR, x=25.0)
    out = run(reporter, [[], [moved], [moved]])
    assert [len(r) for r in out] == [0, 0, 1] and out[2][0].correction


def test_reported_seeds_a_restarted_reporter():
    first = ObjectReporter(stable_updates=1)
    run(first, [[CONTAINER, RED_CAR]])
    saved = json.loads(json.dumps(first.reported()))
    assert [r["id"] for r in saved] == ["container_1", "car_1"]
    restarted = ObjectReporter(stable_updates=1, reported=saved)
    assert run(restarted, [[CONTAINER, RED_CAR]]) == [[]]
    out = restarted.update([CONTAINER, replace(RED_CAR, y=9.0)], kb_with())
    assert len(out) == 1 and out[0].correction and out[0].object_id == "car_1"


def test_another_object_of_the_same_kind():
    reporter = ObjectReporter(stable_updates=1)
    reporter.update([RED_CAR], kb_with())
    other = Obj("car_2", "car", "red", 20.0, 3.0)
    out = reporter.update([RED_CAR, other], kb_with())
    assert out[0].text == "I found another red car in region 5, ten metres east of the first red car."


def test_several_new_objects_in_one_update_in_order_found():
    reporter = ObjectReporter(stable_updates=1)
    out = reporter.update([RED_CAR, CONTAINER], kb_with())
    # container_1 and car_1 both end in 1: the list order decides; the second is placed relative to the first
    assert [r.object_id for r in out] == ["car_1", "container_1"]
    assert out[1].text == "I found a container in region 4, two metres west of the car."


# --- planner reasons ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("reason, readable", [
    ("error(unreachable_object(car_1))", "I cannot reach the red car"),
    ("error(no_approach_node(car_1,back))", "I know no way to get behind the red car"),
    ("error(no_approach_node(car_1,nearest))", "I know no place from which to approach the red car"),
    ("blocked", "the way is blocked"),
    ("timeout", "it took too long"),
    ("interrupted by the operator", "you interrupted me"),
    ("stopped by the operator", "you asked me to stop"),
    ("replaced by the operator's new task", "you gave me a new task"),
    ("goto_node failed: blocked", "the way is blocked"),
    ("goto_node failed: not reached in 120 s", "I did not get there within 120 seconds"),
    ("precondition of goto_node failed: error(unknown_node(42))", "region 42 is not in my map"),
    ("refused when its turn came: error(no_path(2,7))", "there is no path from region 2 to region 7"),
    ("goto_node missed its deadline (120 s after the plan start)", "it took longer than planned"),
    ("goto_node reported success but error(not_at_node(4,3))", "I ended up in region 3, not in region 4"),
    ("error(timeout): the engine did not answer", "planning took too long"),
    ("error(too_far(5.0,3.0))", "five metres is more than I may move at once"),
    ("error(bad_side('on top'))", "objects have no side called on top"),
    ("re-planned after: goto_node failed: blocked; goto_node failed: blocked; re-planning failed: "
     "error(no_path(2,4))", "the way is blocked, and I found no other way"),
    ("queued: planned when plan 3 ends; interrupted by the operator", "you interrupted me"),
    ("all 3 actions done", ""),
    ("some_new_failure(car_1,x_y)", "some new failure the red car x y"),
    ("the_camera_is_dirty", "the camera is dirty"),
])
def test_readable_reason(reason, readable):
    assert readable_reason(reason, kb_with([RED_CAR, CONTAINER])) == readable


# --- plans --------------------------------------------------------------------------------------------------
@dataclass
class Task:
    task: str
    arguments: List[str] = field(default_factory=list)


@dataclass
class Step:
    index: int
    action: str
    arguments: List[str]
    status: int = PENDING
    reason: str = ""


@dataclass
class Plan:
    plan_id: int
    task: Task
    steps: List[Step]
    status: int = PENDING
    reason: str = ""


def approach_plan(status=PENDING, reason="", steps=None):
    steps = steps or [Step(0, "goto_node", ["4"]), Step(1, "goto_node", ["10"]), Step(2, "detect", ["car_1"])]
    return Plan(7, Task("approach_object", ["car_1", "back"]), steps, status, reason)


def narrator():
    kb = kb_with([RED_CAR, CONTAINER])
    return PlanNarrator(lambda: kb)


def test_plan_accepted_then_done_once_each():
    n = narrator()
    assert n.update(approach_plan(PENDING)) == ["OK, I will go behind the red car."]
    assert n.update(approach_plan(RUNNING)) == []
    assert n.update(approach_plan(RUNNING)) == []
    assert n.update(approach_plan(SUCCEEDED, "all 3 actions done")) == ["I am behind the red car."]
    assert n.update(approach_plan(SUCCEEDED, "all 3 actions done")) == []


def test_plan_events_carry_their_kind():
    n = narrator()
    events = n.update(approach_plan(RUNNING)) + n.update(approach_plan(RUNNING, "re-planned after: blocked")) + \
        n.update(approach_plan(FAILED, "timeout"))
    assert [e.kind for e in events] == ["accepted", "replanned", "failed"]
    assert [e.text for e in events] == ["OK, I will go behind the red car.", "I had to re-plan: the way is blocked.",
                                        "I could not go behind the red car: it took too long."]
    assert all(isinstance(e, str) for e in events)
    assert n.task_phrase("approach_object", ["car_1", "left"]) == "go to the left side of the red car"


def test_plan_failed_with_readable_reason():
    n = narrator()
    n.update(approach_plan(RUNNING))
    out = n.update(approach_plan(FAILED, "goto_node failed: blocked; re-planning failed: "
                                         "error(no_approach_node(car_1,back))"))
    assert out == ["I could not go behind the red car: the way is blocked, and I found no other way."]


def test_plan_refused_when_its_turn_came():
    n = narrator()
    plan = Plan(3, Task("goto_node", ["9"]), [], PENDING, "queued: planned when plan 2 ends")
    assert n.update(plan) == ["OK, I will go to region 9 after the current task."]
    plan.status, plan.reason = FAILED, "queued: planned when plan 2 ends; refused when its turn came: " \
                                       "error(unknown_node(9))"
    assert n.update(plan) == ["I could not go to region 9: region 9 is not in my map."]


def test_plan_cancelled():
    n = narrator()
    n.update(approach_plan(RUNNING))
    assert n.update(approach_plan(CANCELLED, "interrupted by the operator")) == ["I stopped: you interrupted me."]
    queued = Plan(8, Task("explore"), [], PENDING, "queued: planned when plan 7 ends")
    n.update(queued)
    queued.status, queued.reason = CANCELLED, "queued: planned when plan 7 ends; interrupted by the operator"
    assert n.update(queued) == ["I will not explore the area: you cancelled it."]


def test_replan_note_is_told_once():
    n = narrator()
    n.update(approach_plan(RUNNING))
    failed = Step(0, "goto_node", ["4"], FAILED, "goto_node failed: blocked")
    new_steps = [failed, Step(1, "goto_node", ["5"]), Step(2, "goto_node", ["10"]), Step(3, "detect", ["car_1"])]
    replanned = approach_plan(RUNNING, "re-planned after: goto_node failed: blocked", new_steps)
    assert n.update(replanned) == ["I had to re-plan: the way is blocked."]
    assert n.update(replanned) == []
    assert n.update(approach_plan(SUCCEEDED, "re-planned after: goto_node failed: blocked; all 4 actions done",
                                  new_steps)) == ["I am behind the red car."]


def test_replan_seen_from_the_steps_alone():
    n = narrator()
    n.update(approach_plan(RUNNING))
    failed = Step(0, "goto_node", ["4"], FAILED, "error(unknown_node(4))")
    assert n.update(approach_plan(RUNNING, "", [failed, Step(1, "goto_node", ["10"])])) == \
        ["I had to re-plan: region 4 is not in my map."]


def test_replan_after_the_map_changed():
    n = PlanNarrator()
    plan = Plan(2, Task("goto_node", ["4"]), [Step(0, "goto_node", ["4"])], RUNNING)
    assert n.update(plan) == ["OK, I will go to region 4."]
    plan.task.arguments = ["7"]
    plan.steps = [Step(0, "goto_node", ["4"], FAILED), Step(1, "goto_node", ["7"])]
    plan.reason = ("node 4 left the graph (segmentation changed): its place is now node 7; re-planned after: "
                   "precondition of goto_node failed: error(unknown_node(4))")
    assert n.update(plan) == ["I had to re-plan: the map changed and region 4 is now region 7."]


def test_queued_plan_getting_its_steps_is_no_replan():
    n = narrator()
    plan = Plan(4, Task("goto_node", ["4"]), [], PENDING, "queued: planned when plan 3 ends")
    n.update(plan)
    plan.status, plan.steps = RUNNING, [Step(0, "goto_node", ["4"], RUNNING)]
    assert n.update(plan) == []


def test_plan_first_seen_finished_is_told_once():
    n = narrator()
    done = Plan(5, Task("goto_node", ["1"]), [Step(0, "goto_node", ["1"], SUCCEEDED)], SUCCEEDED, "all 1 actions done")
    assert n.update(done) == ["I am back at the start."]
    assert n.update(done) == []


@pytest.mark.parametrize("task, arguments, sentence", [
    ("goto_node", ["4"], "I have reached region 4."),
    ("visit_node", ["5", "capacity"], "I have reached region 5."),
    ("approach_object", ["car_1", "front"], "I am at the front of the red car."),
    ("approach_object", ["container_1", "left"], "I am at the left side of the container."),
    ("approach_object", ["car_1"], "I have reached the red car."),
    ("go_here", ["1", "2"], "I have reached the point you showed me."),
    ("move", ["right", "2"], "I have moved two metres to the right."),
    ("visit_graph", [], "I have visited every region."),
    ("explore", [], "I have finished exploring."),
    ("dance", [], "Done: dance."),
])
def test_done_sentence(task, arguments, sentence):
    assert done_sentence(task, arguments, kb_with([RED_CAR, CONTAINER])) == sentence


# --- history ------------------------------------------------------------------------------------------------
def test_dialogue_history_is_bounded_oldest_first():
    history = DialogueHistory(size=3)
    history.operator("go behind the car", stamp=1.0, interpretation="task approach_object car_1 back")
    history.robot("OK, I will go behind the red car.", kind=0, stamp=2.0)
    history.operator("stop", stamp=3.0)
    history.robot("I stopped: you interrupted me.", stamp=4.0)
    turns = history.turns()
    assert [t.stamp for t in turns] == [2.0, 3.0, 4.0]
    assert [t.speaker for t in turns] == [SPEAKER_ROBOT, SPEAKER_OPERATOR, SPEAKER_ROBOT]
    assert turns[0].text == "OK, I will go behind the red car." and len(history) == 3


def test_dialogue_history_times_turns_with_its_clock():
    now = [100.0]
    history = DialogueHistory(clock=lambda: now[0])
    history.operator("where are you")
    now[0] = 101.5
    history.robot("I am in region 3.", kind=1)
    assert [(t.stamp, t.kind) for t in history.turns()[:2]] == [(100.0, 0), (101.5, 1)]
    history.add(SPEAKER_OPERATOR, "thanks", 102.0, source=1, interpretation="none")
    assert history.turns()[-1].source == 1 and history.turns()[-1].interpretation == "none"
    with pytest.raises(ValueError):
        history.append(7, "who")
    with pytest.raises(ValueError):
        DialogueHistory(size=0)


def test_report_interpretations_read_back():
    found, corrected = Report("car_2", "I found a car."), Report("car_2", "I was wrong.", correction=True)
    assert report_interpretation(found, "car") == "found car car_2"
    assert parse_report_interpretation(report_interpretation(found, "car")) == (False, "car", "car_2")
    assert parse_report_interpretation(report_interpretation(corrected, "car")) == (True, "car", "car_2")
    for other in ("", None, "task explore", "found car", "found a red car"):
        assert parse_report_interpretation(other) is None
