"""The execution monitor over the real Prolog engine, with a scripted robot standing in for the RRN."""
import pytest

from nifti_planner.engine import PrologEngine
from nifti_planner.knowledge import Edge, Node, ObjectInfo
from nifti_planner.monitor import (CANCELLED, FAILED, PENDING, RUNNING, SUCCEEDED, ExecutionMonitor,
                                   TaskRefused)

# A corridor 1-2-3 with a detour 1-4-3, and approach node 10 (back of car_1) beside 3.
CENTRES = {1: (0.0, 0.0), 2: (5.0, 0.0), 3: (10.0, 0.0), 4: (5.0, 6.0), 10: (12.0, 1.0)}
NODES = [Node(i, "region", x, y, 20.0, 0.9) for i, (x, y) in CENTRES.items() if i < 10] + [
    Node(10, "approach", 12.0, 1.0, 0.0, 0.0, "car_1", "back")]
EDGES = [Edge(1, 2, 5.0, 2.0), Edge(2, 3, 5.0, 2.0), Edge(1, 4, 7.8, 2.0), Edge(4, 3, 7.8, 2.0),
         Edge(3, 10, 2.2, 1.0)]


class Clock:
    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


class Handle:
    def __init__(self, robot, action, args):
        self.robot, self.action, self.args = robot, action, args
        self.ticks, self.cancelled = 0, False

    def poll(self):
        self.ticks += 1
        if self.cancelled:
            return FAILED, "preempted", "preempted"
        if self.ticks < 2:
            return RUNNING, "", ""
        outcome = self.robot.outcomes.pop(0) if self.robot.outcomes else (SUCCEEDED, "done", "")
        if outcome[0] == SUCCEEDED and self.action == "goto_node":
            node = int(self.args[0])
            self.robot.engine.set_robot_state(*CENTRES[node], 0.0, node)  # the RRN's next snapshot
        return outcome

    def cancel(self):
        self.cancelled = True


class Robot:
    """Runs each dispatched action for two polls; `outcomes` scripts the results in order."""

    def __init__(self, engine):
        self.engine, self.outcomes, self.dispatched, self.handles = engine, [], [], []

    def dispatch(self, action, args, timeout):
        self.dispatched.append((action, tuple(args)))
        self.handles.append(Handle(self, action, args))
        return self.handles[-1]


@pytest.fixture
def world():
    engine = PrologEngine(timeout_s=10.0)
    engine.replace_graph(NODES, EDGES)
    engine.upsert_objects([ObjectInfo("car_1", "car", 13.0, 1.0, 0.0)])
    engine.set_robot_state(0.0, 0.0, 0.0, 1)
    robot, clock, changes = Robot(engine), Clock(), []
    monitor = ExecutionMonitor(engine, robot, clock, on_change=changes.append)
    yield monitor, robot, clock, changes
    engine.close()


def run(monitor, clock, ticks=60):
    for _ in range(ticks):
        clock.now += 1.0
        monitor.tick()
        if monitor.current is None and not monitor.queue:
            return


def test_visit_node_runs_every_step_in_order(world):
    monitor, robot, clock, changes = world
    record = monitor.submit("visit_node", ["3", "distance"])
    assert [(s.action, s.arguments) for s in record.steps] == [("goto_node", ["2"]), ("goto_node", ["3"])]
    run(monitor, clock)
    assert record.status == SUCCEEDED and all(s.status == SUCCEEDED for s in record.steps)
    assert robot.dispatched == [("goto_node", ("2",)), ("goto_node", ("3",))]
    assert monitor.history[-1] is record and changes[-1] is record
    assert monitor.planner.processes()["navigation"] == []


def test_unknown_node_is_refused_with_the_planners_reason(world):
    monitor, robot, _, _ = world
    with pytest.raises(TaskRefused, match="unknown_node"):
        monitor.submit("visit_node", ["42", "distance"])
    assert robot.dispatched == [] and monitor.current is None


def test_unrecoverable_failure_aborts_the_rest_with_the_reason(world):
    monitor, robot, clock, _ = world
    robot.outcomes = [(FAILED, "the navigation node stopped answering", "component_down")]
    record = monitor.submit("visit_node", ["3", "distance"])
    run(monitor, clock)
    assert record.status == FAILED and "stopped answering" in record.reason
    assert [s.status for s in record.steps] == [FAILED, CANCELLED]
    assert robot.dispatched == [("goto_node", ("2",))]


def test_blocked_passage_is_replanned_once_from_the_current_state(world):
    monitor, robot, clock, _ = world
    robot.outcomes = [(SUCCEEDED, "reached", ""), (FAILED, "obstacle on the way", "blocked")]
    record = monitor.submit("visit_node", ["3", "distance"])
    run(monitor, clock)
    assert record.status == SUCCEEDED, record.reason
    assert record.replans == 1 and "re-planned after" in record.notes[0]
    # From node 2 the new plan goes to 3 again (one attempt more), then is done.
    assert robot.dispatched == [("goto_node", ("2",)), ("goto_node", ("3",)), ("goto_node", ("3",))]
    assert [s.status for s in record.steps] == [SUCCEEDED, FAILED, SUCCEEDED]


def test_replanning_is_bounded(world):
    monitor, robot, clock, _ = world
    robot.outcomes = [(FAILED, "no path", "unreachable")] * 3
    record = monitor.submit("goto_node", ["3"])
    run(monitor, clock)
    assert record.status == FAILED and record.replans == monitor.replan_limit == 2 and "no path" in record.reason
    assert len(robot.dispatched) == 3


def test_success_without_the_effect_counts_as_a_failure(world):
    monitor, robot, clock, _ = world

    class Liar(Handle):
        def poll(self):
            return SUCCEEDED, "reached", ""  # but the robot state never changes

    robot.dispatch = lambda action, args, timeout: Liar(robot, action, args)
    record = monitor.submit("goto_node", ["3"])
    run(monitor, clock)
    assert record.status == FAILED and "not_at_node" in record.reason and record.replans == 2


def test_interrupt_cancels_the_running_action(world):
    monitor, robot, clock, _ = world
    record = monitor.submit("approach_object", ["car_1", "back"])
    clock.now += 1.0
    monitor.tick()
    monitor.tick()
    assert record.steps[0].status == RUNNING
    assert monitor.interrupt(0, "stop!")
    assert robot.handles[-1].cancelled
    assert record.status == CANCELLED and all(s.status == CANCELLED for s in record.steps)
    assert monitor.current is None and monitor.planner.processes()["navigation"] == []
    assert not monitor.interrupt(0)


def test_task_posted_while_busy_is_planned_when_its_turn_comes(world):
    monitor, robot, clock, _ = world
    first = monitor.submit("goto_node", ["2"])
    clock.now += 1.0
    monitor.tick()
    second = monitor.submit("approach_object", ["car_1", "back"])
    assert second.steps is None and "queued" in second.notes[0]
    run(monitor, clock)
    assert first.status == SUCCEEDED and second.status == SUCCEEDED, second.reason
    # Planned from node 2, where the first plan left the robot.
    assert robot.dispatched[1:] == [("goto_node", ("3",)), ("goto_node", ("10",)), ("detect", ("car_1",))]


def test_queued_task_that_became_impossible_fails_with_a_reason(world):
    monitor, robot, clock, _ = world
    monitor.submit("goto_node", ["2"])
    clock.now += 1.0
    monitor.tick()
    queued = monitor.submit("goto_node", ["4"])
    monitor.planner.remove_nodes([4])
    run(monitor, clock)
    assert queued.status == FAILED and "unknown_node" in queued.reason
    assert monitor.history[-1] is queued


def test_missed_deadline_cancels_the_action(world):
    monitor, robot, clock, _ = world

    class Stuck(Handle):
        def poll(self):
            return (FAILED, "preempted", "preempted") if self.cancelled else (RUNNING, "", "")

    robot.dispatch = lambda action, args, timeout: robot.handles.append(Stuck(robot, action, args)) or robot.handles[-1]
    record = monitor.submit("goto_node", ["2"])
    for _ in range(200):
        clock.now += 5.0
        monitor.tick()
    assert record.status == FAILED and "deadline" in record.reason and robot.handles[0].cancelled


def test_direct_steps_run_first(world):
    monitor, robot, clock, _ = world
    monitor.submit("goto_node", ["2"])
    direct = monitor.submit_steps("direct", ["move", "forward", "1.0"], [("move", ["forward", "1.0"], 0.0, 30.0)],
                                  first=True)
    assert monitor.queue[0] is direct and direct.steps[0].status == PENDING
    run(monitor, clock)
    assert robot.dispatched[0] == ("move", ("forward", "1.0"))


def test_effects_that_show_a_moment_later_count(world):
    monitor, robot, clock, _ = world

    class Late(Handle):
        def poll(self):
            if self.ticks == 0:  # the knowledge arrives one tick after the result
                clock.later = lambda: robot.engine.set_robot_state(*CENTRES[2], 0.0, 2)
            self.ticks += 1
            return SUCCEEDED, "reached", ""

    robot.dispatch = lambda action, args, timeout: Late(robot, action, args)
    record = monitor.submit("goto_node", ["2"])
    clock.now += 1.0
    monitor.tick()  # dispatch
    monitor.tick()  # success reported, effect not yet visible
    assert record.status == RUNNING and record.steps[0].status == RUNNING
    clock.later()
    clock.now += 1.0
    monitor.tick()
    assert record.steps[0].status == SUCCEEDED


def test_a_node_that_left_the_graph_is_followed_to_its_place(world):
    monitor, robot, clock, _ = world
    asked = []

    def remap(task, args):
        asked.append((task, list(args)))
        return ["33"] + args[1:], "node 3 left the graph: now 33"

    monitor.remap = remap
    record = monitor.submit("visit_node", ["3", "distance"])
    # The segmentation renames region 3 to 33 while the robot drives to 2.
    monitor.planner.replace_graph(
        [n for n in NODES if n.id not in (3, 10)] + [Node(33, "region", 10.0, 0.5, 20.0, 0.9)],
        [e for e in EDGES if 3 not in (e.a, e.b)] + [Edge(2, 33, 5.0, 2.0), Edge(4, 33, 7.8, 2.0)])
    CENTRES[33] = (10.0, 0.5)
    run(monitor, clock)
    assert asked == [("visit_node", ["3", "distance"])]
    assert record.status == SUCCEEDED, record.reason
    assert record.arguments == ["33", "distance"] and "now 33" in record.notes[0]
    assert robot.dispatched == [("goto_node", ("2",)), ("goto_node", ("33",))]


def test_inconsistent_temporal_constraints_are_refused_by_name(world):
    monitor, robot, clock, _ = world
    with pytest.raises(TaskRefused, match=r"inconsistent\(deadline\(1\)\)"):
        monitor.submit("visit_node", ["3", "distance"], constraints=["deadline(1)"])
    with pytest.raises(TaskRefused, match=r"inconsistent\(before\(goto_node\(3\),goto_node\(2\)\)\)"):
        monitor.submit("visit_node", ["3", "distance"], constraints=["before(goto_node(3),goto_node(2))"])
    record = monitor.submit("visit_node", ["3", "distance"], constraints=["deadline(300)"])
    assert record.constraints == ["deadline(300)"]
    run(monitor, clock)
    assert record.status == SUCCEEDED and robot.dispatched == [("goto_node", ("2",)), ("goto_node", ("3",))]
