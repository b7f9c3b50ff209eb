"""The Prolog planner: its plunit suite, and the engine bridge (plans, refusals, updates, restarts)."""
import math
import os
import signal
import subprocess
import time
from pathlib import Path
from types import SimpleNamespace

import pytest

from nifti_planner.engine import (REPO, EngineTimeout, KnowledgeError, PrologEngine, QueryError,
                                  find_swipl)
from nifti_planner.knowledge import Edge, Node, ObjectInfo

ECLIPSE = REPO / "eclipse"

# The small world of eclipse/tests/fixtures.pl: a square 1-2-3-4 (2-3 narrow), approach nodes 5 (back)
# and 6 (front) of car_1 beside 3, and an unconnected region 7.
NODES = [Node(1, "region", 0, 0, 20, 0.9), Node(2, "region", 5, 0, 20, 0.9), Node(3, "region", 5, 5, 20, 0.8),
         Node(4, "region", 0, 5, 20, 0.7), Node(5, "approach", 6, 6, 0, 0, "car_1", "back"),
         Node(6, "approach", 7, 4, 0, 0, "car_1", "front"), Node(7, "region", 30, 30, 10, 0.9)]
EDGES = [Edge(1, 2, 5.0, 2.0), Edge(2, 3, 5.0, 0.8), Edge(3, 4, 5.0, 2.0), Edge(4, 1, 5.5, 2.0),
         Edge(3, 5, 1.5, 1.0), Edge(3, 6, 2.0, 1.0)]
CAR = ObjectInfo("car_1", "car", 6.5, 5.0, 0.0, "red")


def nodes_of(res):
    return [int(s.args[0]) for s in res.steps if s.action == "goto_node"]


@pytest.fixture
def eng():
    e = PrologEngine(timeout_s=5.0)
    e.replace_graph(NODES, EDGES)
    e.upsert_objects([CAR])
    e.set_robot_state(0.0, 0.0, 0.0, 1)
    yield e
    e.close()


def test_plunit_suite():
    r = subprocess.run([find_swipl(), "-q", str(ECLIPSE / "tests" / "run_tests.pl")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, f"plunit failed:\n{r.stdout}\n{r.stderr}"
    assert "ERROR" not in r.stderr, r.stderr


def test_task_request_conventions(eng):
    # every example of nifti_msgs/TaskRequest plans (go_here inside this small map)
    for task, args in [("goto_node", ["3"]), ("visit_node", ["3", "capacity"]),
                       ("approach_object", ["car_1", "back"]), ("go_here", ["3.0", "4.0"]),
                       ("move", ["left", "1.0"]), ("visit_graph", []), ("explore", [])]:
        res = eng.plan(task, args)
        assert res.ok, (task, res.reason)
        assert res.steps and res.reason == ""


def test_visit_node_by_distance_and_capacity(eng):
    d = eng.plan("visit_node", ["3", "distance"])
    c = eng.plan("visit_node", ["3", "capacity"])
    assert nodes_of(d) == [2, 3]             # 10 m through the 0.8 m passage
    assert nodes_of(c) == [4, 3]             # 10.5 m, 2 m wide all along
    assert "bottleneck(2.0)" in c.notes
    for res in (d, c):
        ends = [s.latest_end for s in res.steps]
        starts = [s.earliest_start for s in res.steps]
        assert starts == sorted(starts) and ends == sorted(ends)
        assert all(math.isfinite(x) and x > 0 for x in ends)
        assert all(s.earliest_start < s.latest_end for s in res.steps)


def test_approach_object_sides(eng):
    back = eng.plan("approach_object", ["car_1", "back"])
    assert nodes_of(back) == [2, 3, 5] and back.steps[-1].action == "detect" and back.steps[-1].args == ["car_1"]
    nearest = eng.plan("approach_object", ["car_1"])
    assert "approach_node(5,back)" in nearest.notes


def test_refusals_name_the_problem(eng):
    cases = {("goto_node", ("42",)): "error(unknown_node(42))",
             ("visit_node", ("7",)): "error(no_path(1,7))",
             ("approach_object", ("car_9", "back")): "error(unknown_object(car_9))",
             ("approach_object", ("car_1", "left")): "error(no_approach_node(car_1,left))",
             ("approach_object", ("car_1", "under")): "error(bad_side(under))",
             ("visit_node", ("abc",)): "error(bad_node_id(abc))",
             ("visit_node", ("3", "fastest")): "error(bad_criterion(fastest))",
             ("move", ("up", "1.0")): "error(bad_direction(up))",
             ("move", ("left",)): "error(bad_arguments(move,[left]))",
             ("go_here", ("x", "1")): "error(bad_number(x))",
             ("fly", ()): "error(unknown_task(fly))"}
    for (task, args), reason in cases.items():
        res = eng.plan(task, list(args))
        assert not res.ok and res.steps == [] and res.reason == reason, (task, args, res.reason)


def test_inconsistent_constraints_are_named(eng):
    res = eng.plan("visit_node", ["3"], constraints=["before(goto_node(3), goto_node(2))"])
    assert not res.ok and res.reason == "error(inconsistent(before(goto_node(3),goto_node(2))))"
    res = eng.plan("visit_node", ["3"], constraints=["deadline(15)"])
    assert res.reason == "error(inconsistent(deadline(15)))"
    res = eng.plan("visit_node", ["3"], constraints=["deadline(25)"])
    assert res.ok and res.steps[-1].latest_end == 25
    assert eng.plan("visit_node", ["3"], constraints=["before(("]).reason.startswith("error(bad_constraint(")


def test_knowledge_updates_without_restart(eng):
    pid = eng.pid
    eng.upsert_nodes([Node(8, "region", 30, 25, 9, 0.9)])
    eng.upsert_edges([Edge(8, 7, 5.0, 1.0), Edge(8, 3, 30.0, 1.0)])
    assert nodes_of(eng.plan("visit_node", ["7"])) == [2, 3, 8, 7]
    eng.remove_edges([(2, 3)])                       # a blocked passage
    assert nodes_of(eng.plan("visit_node", ["3"])) == [4, 3]
    eng.remove_nodes([8])
    assert eng.plan("visit_node", ["7"]).reason == "error(no_path(1,7))"
    eng.upsert_objects([ObjectInfo("car_1", "car", 0, 0, 0, "blue")])
    assert eng.query("object(car_1, _, C, _, _, _)") == ["C = blue"]
    eng.remove_objects(["car_1"])
    assert eng.plan("approach_object", ["car_1"]).reason == "error(unknown_object(car_1))"
    assert eng.pid == pid and eng.restarts == 0


def test_refused_update_changes_nothing(eng):
    with pytest.raises(KnowledgeError, match=r"unknown_node\(9\)"):
        eng.replace_graph(NODES, EDGES + [Edge(1, 9, 1.0, 1.0)])
    with pytest.raises(KnowledgeError, match="duplicate_edge"):
        eng.upsert_edges([Edge(1, 2, 1.0, 1.0), Edge(2, 1, 2.0, 1.0)])
    with pytest.raises(KnowledgeError, match=r"unknown_node\(99\)"):
        eng.set_robot_state(node=99)
    assert len(eng.snapshot()["edges"]) == len(EDGES)
    assert eng.query("aggregate_all(count, edge(_,_,_,_), N)") == [f"N = {2 * len(EDGES)}"]
    assert eng.plan("visit_node", ["3"]).ok


def test_bad_values_are_refused_in_python():
    with pytest.raises(ValueError, match="finite"):
        Node(1, "region", float("nan"), 0.0)
    with pytest.raises(ValueError, match="kind"):
        Node(1, "corridor")
    with pytest.raises(ValueError, match="side"):
        Node(1, "approach", object_id="car_1", side="top")
    with pytest.raises(ValueError, match="integer"):
        Edge("a", 2, 1.0, 1.0)


def test_from_msg_duck_typed():
    p = SimpleNamespace
    n = Node.from_msg(p(id=4, kind=1, centroid=p(x=1.0, y=2.0, z=0.0), area=0.0, convexity=0.0,
                        object_id="car_1", side="back"))
    assert n.kind == "approach" and n.side == "back"
    o = ObjectInfo.from_msg(p(id="car_1", label="car", pose=p(position=p(x=1.0, y=2.0, z=0.0),
                              orientation=p(x=0.0, y=0.0, z=math.sin(0.25), w=math.cos(0.25))),
                              attributes=[p(key="color", value="red")]))
    assert abs(o.yaw - 0.5) < 1e-12 and o.colour == "red"


def test_quoting_of_odd_names(eng):
    eng.upsert_objects([ObjectInfo("it's \\ odd", "car", 1.0, 1.0)])
    assert eng.query("object(Id, car, none, _, _, _), Id \\== car_1") == ["Id = 'it\\'s \\\\ odd'"]


def test_check_progress_and_processes(eng):
    assert eng.processes() == {"slam": [], "navigation": [], "vision": []}
    assert eng.check("explore") == (False, "error(requires(slam,toposeg))")
    assert eng.progress("start_toposeg", [], 1.0) == (True, "")
    assert eng.check("explore") == (True, "")
    assert eng.check("goto_node", ["42"]) == (False, "error(unknown_node(42))")
    assert eng.check("end_goto_node", ["2"]) == (False, "error(not_running(navigation,goto_node(2)))")
    assert eng.progress("start_goto_node", ["2"], 2.0) == (True, "")
    assert eng.processes() == {"slam": ["toposeg"], "navigation": ["goto_node(2)"], "vision": []}
    # a plan needs navigation idle
    assert eng.plan("visit_node", ["3"]).reason == "error(busy(navigation,goto_node(2)))"
    assert eng.progress("end_goto_node", ["2"], 1.5)[1] == "error(too_early(1.5,2.0))"
    assert eng.progress("end_goto_node", ["2"], 9.0) == (True, "")
    assert eng.progress("goto_node", ["2"], 9.0)[0] is False     # needs start_/end_
    assert eng.processes()["navigation"] == []
    # plans start from the time of the situation; earlier is refused
    assert eng.plan("visit_node", ["3"]).ok
    assert eng.plan("visit_node", ["3"], now=5.0).reason == "error(too_early(5.0,9.0))"


def test_monitor_phases_and_effects(eng):
    # the execution monitor's calls: check, progress with a phase, effects once a step is done
    plan = eng.plan("explore", [])
    assert [s.action for s in plan.steps] == ["start_toposeg", "explore"]
    assert eng.progress("start_toposeg", [], 0.0, "start") == (True, "")
    assert eng.progress("start_toposeg", [], 0.5, "end") == (True, "")       # instantaneous: nothing
    assert eng.processes()["slam"] == ["toposeg"]
    assert eng.progress("goto_node", ["2"], 1.0, "start") == (True, "")
    assert eng.processes()["navigation"] == ["goto_node(2)"]
    assert eng.effects_hold("goto_node", ["2"]) == (False, "error(not_at_node(2,1))")
    eng.set_robot_state(4.9, 0.2, 0.0)
    assert eng.effects_hold("goto_node", ["2"]) == (True, "")
    assert eng.progress("goto_node", ["2"], 20.0, "end") == (True, "")
    assert eng.processes()["navigation"] == []
    assert eng.effects_hold("detect", ["car_1"]) == (True, "")
    eng.remove_objects(["car_1"])
    assert eng.effects_hold("detect", ["car_1"]) == (False, "error(object_lost(car_1))")
    assert eng.effects_hold("start_toposeg", []) == (True, "")
    assert eng.progress("goto_node", ["2"], 21.0, "later")[0] is False


def test_query(eng):
    assert eng.query("region(N)", 2) == ["N = 1", "N = 2"]
    assert eng.query("edge(1, 2, D, C)") == ["D = 5.0, C = 2.0"]
    assert eng.query("node(99, _, _, _, _, _, _, _)") == []
    assert eng.query("true") == ["true"]
    assert eng.query("assertz(node(50, region, 0, 0, 1, 1, none, none))") == ["true"]
    assert eng.query("node(50, _, _, _, _, _, _, _)") == []           # queries cannot change knowledge
    with pytest.raises(QueryError, match="syntax_error"):
        eng.query("node(")
    with pytest.raises(QueryError, match="existence_error"):
        eng.query("no_such_predicate(1)")


def test_restart_after_kill_keeps_knowledge(eng):
    eng.set_param("speed", 0.6)
    eng.progress("start_toposeg", [], 1.0)
    before = eng.plan("approach_object", ["car_1", "back"])
    old = eng.pid
    os.kill(old, signal.SIGKILL)
    time.sleep(0.2)
    after = eng.plan("approach_object", ["car_1", "back"])
    assert eng.restarts == 1 and eng.pid != old
    assert after == before
    assert eng.processes()["slam"] == ["toposeg"]
    assert eng.query("par(speed, V)") == ["V = 0.6"]
    assert eng.query("robot_node(N)") == ["N = 1"]


def test_socket_directory_is_private_and_removed(tmp_path, monkeypatch):
    # A stale directory named as Prolog's own default (by pid) cannot block the start: ours is fresh each
    # time. pytest's tmp_path is too deep for a socket path (92 bytes): the engine falls back to /tmp.
    monkeypatch.setattr("tempfile.tempdir", str(tmp_path))
    first, second = PrologEngine(timeout_s=5.0), PrologEngine(timeout_s=5.0)
    dirs = [Path(first._socket_dir), Path(second._socket_dir)]
    assert dirs[0] != dirs[1] and all(d.parent == Path("/tmp") for d in dirs)
    assert oct(dirs[0].stat().st_mode & 0o777) == "0o700"
    assert first.query("X = 1") == ["X = 1"] and second.query("X = 2") == ["X = 2"]
    first.close()
    second.close()
    assert not any(d.exists() for d in dirs)


def test_hung_query_is_timed_out_and_engine_restarted(eng):
    eng.progress("start_toposeg", [], 1.0)
    old = eng.pid
    t0 = time.monotonic()
    with pytest.raises(EngineTimeout):
        eng.query("repeat, fail", timeout_s=1.0)
    assert time.monotonic() - t0 < 10.0
    assert eng.restarts == 1 and eng.pid != old
    assert nodes_of(eng.plan("visit_node", ["3"])) == [2, 3]
    assert eng.processes()["slam"] == ["toposeg"]


def test_frozen_engine_is_killed_and_restarted(eng):
    old = eng.pid
    os.kill(old, signal.SIGSTOP)          # no answer at all, not even the query time limit
    try:
        res = eng.plan("visit_node", ["3"], timeout_s=1.0)
    finally:
        try:
            os.kill(old, signal.SIGKILL)
        except ProcessLookupError:
            pass
    assert not res.ok and res.reason.startswith("error(timeout)")
    assert eng.restarts == 1 and eng.pid != old
    assert eng.plan("visit_node", ["3"]).ok


def test_model_path_argument(tmp_path):
    with pytest.raises(Exception, match="not found"):
        PrologEngine(model=tmp_path / "nothing.pl", start=False)
    e = PrologEngine(model=ECLIPSE, start=False)
    assert Path(e.model).name == "planner.pl"
    e.close()
