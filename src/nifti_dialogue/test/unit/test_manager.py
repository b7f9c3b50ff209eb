"""The dialogue manager over a scripted planner: tasks posted, stop interrupts and remembers, resume re-posts,
refusals are said with their reason, reports are made once, and bad input never raises."""
from types import SimpleNamespace

from nifti_dialogue.kb import Knowledge, Obj
from nifti_dialogue.manager import ANSWER, CLARIFICATION, ERROR, REPORT, DialogueManager

KB = Knowledge.from_json({
    "robot": {"x": 0.0, "y": 0.0, "yaw": 0.0, "region": 1}, "start_region": 1,
    "regions": [{"id": 1, "x": 0.0, "y": 0.0}, {"id": 2, "x": 8.0, "y": 0.0}],
    "objects": [{"id": "car_1", "type": "car", "color": "red", "x": 5.0, "y": 2.0, "region": 2},
                {"id": "car_2", "type": "car", "color": "blue", "x": 6.0, "y": -2.0, "region": 2}]})


class ScriptedPlanner:
    """Accepts every task except those named in `refuse`; records what it was asked."""

    def __init__(self, refuse=()):
        self.posted, self.interrupts, self.refuse, self.next_id, self.running = [], [], dict(refuse), 1, False

    def post(self, task, arguments):
        self.posted.append((task, list(arguments)))
        if task in self.refuse:
            return False, 0, self.refuse[task]
        self.next_id += 1
        self.running = True
        return True, self.next_id - 1, ""

    def interrupt(self, reason):
        self.interrupts.append(reason)
        was, self.running = self.running, False
        return (True, "") if was else (False, "no plan 0 to interrupt")


def plan(plan_id, task, arguments, status, reason=""):
    return SimpleNamespace(plan_id=plan_id, task=SimpleNamespace(task=task, arguments=arguments), status=status,
                           reason=reason, steps=[])


def make(planner=None):
    said = []
    planner = planner or ScriptedPlanner()
    manager = DialogueManager(planner, lambda text, kind: said.append((kind, text)), clock=lambda: 12.5)
    manager.set_knowledge(KB)
    return manager, planner, said


def test_task_is_posted_and_answered():
    m, p, said = make()
    m.on_operator("go behind the red car")
    assert p.posted == [("approach_object", ["car_1", "back"])]
    assert said == [(ANSWER, "I will go behind the red car.")]
    turns = m.history.turns()
    assert [t.speaker for t in turns] == [0, 1] and turns[0].interpretation == "task approach_object car_1 back"


def test_sequence_posts_every_task_in_order():
    m, p, _ = make()
    m.on_operator("go to the blue car and then come back")
    assert p.posted == [("approach_object", ["car_2"]), ("goto_node", ["1"])]


def test_planner_refusal_is_said_with_the_reason():
    m, p, said = make(ScriptedPlanner(refuse={"approach_object": "no_approach_node(car_1,back)"}))
    m.on_operator("go behind the red car")
    assert said[-1][0] == ERROR and "Sorry" in said[-1][1] and "car" in said[-1][1]


def test_stop_interrupts_and_resume_reposts_the_running_task():
    m, p, said = make()
    m.on_operator("explore")
    m.on_plan(plan(1, "explore", [], 1))
    m.on_operator("stop")
    assert p.interrupts and said[-1] == (ANSWER, "Stopping.")
    m.on_operator("resume")
    assert p.posted[-1] == ("explore", [])


def test_stop_with_nothing_running():
    m, p, said = make()
    m.on_operator("stop")
    assert said[-1][0] == ANSWER and "not doing anything" in said[-1][1]


def test_clarification_then_answer():
    m, p, said = make()
    m.on_operator("go to the car")
    assert said[-1][0] == CLARIFICATION and not p.posted
    m.on_operator("the blue one")
    assert p.posted == [("approach_object", ["car_2"])]


def test_own_plans_are_not_announced_twice_but_their_end_is():
    m, p, said = make()
    m.on_operator("go to room 2")
    m.on_plan(plan(1, "goto_node", ["2"], 1))
    assert [k for k, _ in said] == [ANSWER]
    m.on_plan(plan(1, "goto_node", ["2"], 2))
    assert said[-1][0] == REPORT


def test_objects_reported_once_when_stable():
    m, _, said = make()
    car = Obj("car_1", "car", "red", 5.0, 2.0, 0.0, 2)
    for _ in range(5):
        m.on_objects([car])
    reports = [t for k, t in said if k == REPORT]
    assert len(reports) == 1 and "red car" in reports[0]
    assert [t.interpretation for t in m.history.turns() if t.kind == REPORT] == ["found car car_1"]


def test_bad_input_never_raises():
    m, p, said = make()
    for text in (None, "", "\x00\x01", "x" * 5000, "shell('rm -rf /')", "go to the car 🚗", 42):
        m.on_operator(text)
    assert not p.posted and all(k in (ERROR, CLARIFICATION) for k, _ in said)
