"""The Prolog planner (eclipse/) run as a swipl subprocess through SWI-Prolog's machine query interface.

    with PrologEngine() as eng:
        eng.replace_graph(nodes, edges)
        eng.set_robot_state(x=0.0, y=0.0, yaw=0.0, node=1)
        res = eng.plan("visit_node", ["12", "capacity"])
        if res.ok:
            for step in res.steps:  # Step(action, args, earliest_start, latest_end)
                ...

Every change of knowledge is kept in a Python-side snapshot once Prolog has accepted it; a crashed engine
(process gone, connection lost) is restarted, rebuilt from the snapshot, and the call retried once; a hung
one (query timeout, or no answer at all) is killed, restarted and rebuilt, and the call reports the
timeout. ROS-free.
"""
import logging
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import weakref
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, NamedTuple, Optional, Sequence, Tuple

from .knowledge import Edge, Node, ObjectInfo, RobotState, atom, num

_log = logging.getLogger(__name__)

REPO = Path(__file__).resolve().parents[4]
DEFAULT_MODEL = Path(os.environ.get("NIFTI_PLANNER_MODEL", REPO / "eclipse" / "planner.pl"))


def find_swipl() -> str:
    """Path of the swipl executable (PATH first, then Debian's /usr/bin)."""
    path = shutil.which("swipl") or ("/usr/bin/swipl" if os.access("/usr/bin/swipl", os.X_OK) else None)
    if path is None:
        raise EngineError("swipl not found: install swi-prolog-nox (Debian) or put swipl on PATH")
    return path


def _import_swiplserver(swipl: str):
    """swiplserver: an installed package, else the copy shipped with SWI-Prolog (PLBASE/lib)."""
    try:
        import swiplserver  # noqa: F401
        return swiplserver
    except ImportError:
        pass
    out = subprocess.run([swipl, "--dump-runtime-variables"], capture_output=True, text=True,
                         timeout=30).stdout
    base = None
    for line in out.splitlines():
        if line.startswith("PLBASE="):
            base = line.split("=", 1)[1].strip().strip(";").strip('"')
    for cand in ([Path(base) / "lib"] if base else []) + [Path("/usr/lib/swi-prolog/lib")]:
        if (cand / "swiplserver" / "__init__.py").exists():
            sys.path.insert(0, str(cand))
            import swiplserver
            return swiplserver
    raise EngineError("swiplserver not found (neither installed nor in SWI-Prolog's PLBASE/lib)")


_LIVE = weakref.WeakSet()


def _close_all():
    for eng in list(_LIVE):
        try:
            eng.close()
        except Exception:  # shutting down anyway
            pass


# swiplserver's output readers are non-daemon threads: an engine left open would keep the interpreter
# from exiting, so close every engine before Python joins its threads.
if hasattr(threading, "_register_atexit"):
    threading._register_atexit(_close_all)
else:  # pragma: no cover
    import atexit
    atexit.register(_close_all)


class EngineError(RuntimeError):
    """The engine could not answer (it is restarted where it can be)."""


class EngineTimeout(EngineError):
    """A call ran past its time limit; the engine was killed, restarted and rebuilt."""


class KnowledgeError(EngineError, ValueError):
    """A knowledge update was refused; the knowledge base (and the snapshot) are unchanged."""


class QueryError(EngineError):
    """A knowledge-base query could not be run (syntax error, exception in the goal)."""


class Step(NamedTuple):
    action: str               # goto_node, goto_pose, move, explore, detect, or start_<process>
    args: List[str]           # as in nifti_msgs/TaskRequest, e.g. ["12"], ["left", "1.0"]
    earliest_start: float     # s from the plan start
    latest_end: float         # s from the plan start; inf when unbounded


@dataclass
class PlanResult:
    ok: bool
    steps: List[Step] = field(default_factory=list)
    reason: str = ""          # e.g. error(unknown_node(42)), error(inconsistent(before(a,b)))
    notes: List[str] = field(default_factory=list)   # e.g. path([1,4,3]), distance(10.0)


class _GuardedSocket:
    """The MQI client's socket, turning a closed connection into an error (the client would spin)."""

    def __init__(self, sock):
        self._sock = sock

    def recv(self, n):
        data = self._sock.recv(n)
        if not data:
            raise ConnectionResetError("the Prolog engine closed the connection")
        return data

    def __getattr__(self, name):
        return getattr(self._sock, name)


def _num_or_inf(v) -> float:
    return float("inf") if v == "inf" else float(v)


class PrologEngine:
    """The planner engine. Thread-safe (one call at a time)."""

    def __init__(self, model: Optional[os.PathLike] = None, timeout_s: float = 5.0,
                 swipl: Optional[str] = None, start: bool = True):
        self.model = Path(model) if model is not None else DEFAULT_MODEL
        if self.model.is_dir():
            self.model = self.model / "planner.pl"
        if not self.model.exists():
            raise EngineError(f"planner model not found: {self.model}")
        self.timeout_s = float(timeout_s)
        self.swipl = swipl or find_swipl()
        self._sp = _import_swiplserver(self.swipl)
        self._lock = threading.RLock()
        self._mqi = None
        self._thread = None
        self._socket_dir = None
        self.restarts = 0
        # snapshot of everything Prolog has accepted
        self._nodes: Dict[int, Node] = {}
        self._edges: Dict[Tuple[int, int], Edge] = {}
        self._objects: Dict[str, ObjectInfo] = {}
        self._robot = RobotState()
        self._params: Dict[str, float] = {}
        self._situation: Tuple[float, list] = (0.0, [])
        _LIVE.add(self)
        if start:
            self.start()

    # ---- lifecycle ----

    def start(self):
        with self._lock:
            if self._mqi is None:
                self._launch()

    def close(self):
        with self._lock:
            self._kill()

    def __enter__(self):
        self.start()
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        try:
            self._kill()
        except Exception:  # interpreter shutdown
            pass

    @property
    def pid(self) -> Optional[int]:
        return self._mqi.process_id() if self._mqi is not None else None

    def _launch(self):
        # A Unix domain socket: no Nagle delay (TCP adds about 40 ms per query here). In a private directory
        # of our own: Prolog's default one is named by its pid, and one left by a killed engine whose pid comes
        # round again makes the start fail ("make_directory/1: ... File exists").
        # Socket paths must stay under 92 bytes: /tmp when TMPDIR is too deep.
        socket_dir = tempfile.mkdtemp(prefix="nifti_mqi_")
        socket_file = self._sp.PrologMQI.unix_domain_socket_file(socket_dir)
        if len(socket_file.encode()) >= 92:
            os.rmdir(socket_dir)
            socket_dir = tempfile.mkdtemp(prefix="nifti_mqi_", dir="/tmp")
            socket_file = self._sp.PrologMQI.unix_domain_socket_file(socket_dir)
        mqi = self._sp.PrologMQI(prolog_path=str(Path(self.swipl).parent), unix_domain_socket=socket_file)
        thread = mqi.create_thread()
        try:
            thread.start()
        except Exception as e:
            mqi.stop(kill=True)
            shutil.rmtree(socket_dir, ignore_errors=True)
            raise EngineError(f"could not start swipl: {e}") from e
        thread._socket = _GuardedSocket(thread._socket)
        self._mqi, self._thread, self._socket_dir = mqi, thread, socket_dir
        try:
            self._raw(f"consult({atom(self.model)})", 60.0)
            if self._raw("current_predicate(api_plan/5)", 5.0) is not True:
                raise EngineError(f"{self.model} did not define the planner API")
        except Exception:
            self._kill()
            raise

    def _kill(self):
        mqi, thread, socket_dir = self._mqi, self._thread, self._socket_dir
        self._mqi = self._thread = self._socket_dir = None
        if mqi is None:
            return
        mqi.connection_failed = True
        if thread is not None and thread._socket is not None:
            try:
                thread._socket.close()
            except OSError:
                pass
            thread._socket = None
        mqi.stop(kill=True)
        shutil.rmtree(socket_dir, ignore_errors=True)

    def _alive(self) -> bool:
        return self._mqi is not None and self._mqi._process is not None and self._mqi._process.poll() is None

    def _restart(self, why: str):
        _log.warning("restarting the Prolog engine (%s)", why)
        self._kill()
        self._launch()
        self.restarts += 1
        self._rebuild()

    def _rebuild(self):
        for name, value in self._params.items():
            self._ok(f"api_set_param({atom(name)},{num(value)},R)", retry=False)
        self._ok(self._graph_goal(list(self._nodes.values()), list(self._edges.values())), retry=False)
        if self._objects:
            self._ok(self._list_goal("api_upsert_objects", self._objects.values()), retry=False)
        self._ok(f"api_set_robot({self._robot.prolog_args()},R)", retry=False)
        t, running = self._situation
        runs = ",".join(f"[{atom(c)},{atom(p)},{num(t0)}]" for c, p, t0 in running)
        self._ok(f"api_restore({num(t)},[{runs}],R)", retry=False)

    # ---- calls ----

    def _raw(self, goal: str, timeout: float):
        """One query on the live engine; no recovery."""
        self._thread._socket.settimeout(timeout + 2.0)
        return self._thread.query(goal, query_timeout_seconds=timeout)

    def _call(self, goal: str, timeout: Optional[float] = None, retry: bool = True):
        """The binding of R in goal; restarts the engine when it crashed or hung."""
        timeout = self.timeout_s if timeout is None else float(timeout)
        sp = self._sp
        with self._lock:
            if self._mqi is None:
                self._launch()
            elif not self._alive():
                self._restart("process gone")
            try:
                ans = self._raw(goal, timeout)
            except (sp.PrologQueryTimeoutError, socket.timeout) as e:
                self._restart(f"timeout: {type(e).__name__}")
                raise EngineTimeout(f"no answer within {timeout:.1f} s; engine restarted") from None
            except (OSError, sp.PrologConnectionFailedError, sp.PrologLaunchError) as e:
                self._restart(f"connection: {e}")
                if not retry:
                    raise EngineError(f"engine failed: {e}") from e
                return self._call(goal, timeout, retry=False)
            except sp.PrologError as e:
                raise EngineError(f"Prolog error: {e.prolog()}") from e
        if not isinstance(ans, list) or len(ans) != 1 or "R" not in ans[0]:
            raise EngineError(f"unexpected answer to {goal[:80]}: {ans!r}")
        return ans[0]["R"]

    def _ok(self, goal: str, timeout: Optional[float] = None, retry: bool = True):
        """Value of ok(Value), or KnowledgeError(reason) for fail(Reason)."""
        ok, value = self._result(self._call(goal, timeout, retry))
        if not ok:
            raise KnowledgeError(value)
        return value

    @staticmethod
    def _result(r):
        if isinstance(r, dict) and r.get("functor") in ("ok", "fail") and len(r["args"]) == 1:
            return r["functor"] == "ok", r["args"][0]
        raise EngineError(f"unexpected result term {r!r}")

    @staticmethod
    def _list_goal(pred: str, items) -> str:
        return f"{pred}([{','.join(i.prolog() for i in items)}],R)"

    @staticmethod
    def _graph_goal(nodes, edges) -> str:
        return (f"api_replace_graph([{','.join(n.prolog() for n in nodes)}],"
                f"[{','.join(e.prolog() for e in edges)}],R)")

    # ---- knowledge ----

    def replace_graph(self, nodes: Sequence[Node], edges: Sequence[Edge]):
        """The whole topological graph (as TopologicalGraph); refused as a whole on bad input."""
        nodes, edges = list(nodes), list(edges)
        with self._lock:
            self._ok(self._graph_goal(nodes, edges))
            self._nodes = {n.id: n for n in nodes}
            self._edges = {e.key: e for e in edges}
            if self._robot.node is not None and self._robot.node not in self._nodes:
                self._robot = RobotState(self._robot.x, self._robot.y, self._robot.yaw, None)

    def upsert_nodes(self, nodes: Sequence[Node]):
        nodes = list(nodes)
        with self._lock:
            self._ok(self._list_goal("api_upsert_nodes", nodes))
            self._nodes.update((n.id, n) for n in nodes)

    def remove_nodes(self, ids: Sequence[int]):
        ids = [Node(i).id for i in ids]
        with self._lock:
            self._ok(f"api_remove_nodes([{','.join(map(str, ids))}],R)")
            gone = set(ids)
            for i in ids:
                self._nodes.pop(i, None)
            self._edges = {k: e for k, e in self._edges.items() if not (set(k) & gone)}
            if self._robot.node in gone:
                self._robot = RobotState(self._robot.x, self._robot.y, self._robot.yaw, None)

    def upsert_edges(self, edges: Sequence[Edge]):
        edges = list(edges)
        with self._lock:
            self._ok(self._list_goal("api_upsert_edges", edges))
            self._edges.update((e.key, e) for e in edges)

    def remove_edges(self, pairs: Sequence[Tuple[int, int]]):
        pairs = [Edge(a, b, 0, 0) for a, b in pairs]
        with self._lock:
            self._ok(f"api_remove_edges([{','.join(f'{e.a}-{e.b}' for e in pairs)}],R)")
            for e in pairs:
                self._edges.pop(e.key, None)

    def upsert_objects(self, objects: Sequence[ObjectInfo]):
        objects = list(objects)
        with self._lock:
            self._ok(self._list_goal("api_upsert_objects", objects))
            self._objects.update((o.id, o) for o in objects)

    def remove_objects(self, ids: Sequence[str]):
        ids = [str(i) for i in ids]
        with self._lock:
            self._ok(f"api_remove_objects([{','.join(atom(i) for i in ids)}],R)")
            for i in ids:
                self._objects.pop(i, None)

    def set_robot_state(self, x: Optional[float] = None, y: Optional[float] = None,
                        yaw: Optional[float] = None, node: Optional[int] = None):
        state = RobotState(x, y, yaw, node)
        with self._lock:
            self._ok(f"api_set_robot({state.prolog_args()},R)")
            self._robot = state

    def set_param(self, name: str, value: float):
        """A nominal figure of the model (speed, max_speed, slack, gap_s, min_capacity, ...)."""
        with self._lock:
            self._ok(f"api_set_param({atom(name)},{num(value)},R)")
            self._params[name] = float(value)

    def snapshot(self) -> dict:
        """A copy of the knowledge the engine is rebuilt from."""
        with self._lock:
            return {"nodes": dict(self._nodes), "edges": dict(self._edges), "objects": dict(self._objects),
                    "robot": self._robot, "params": dict(self._params), "situation": self._situation}

    # ---- planning and execution ----

    def plan(self, task: str, args: Sequence = (), now: Optional[float] = None,
             constraints: Sequence[str] = (), timeout_s: Optional[float] = None) -> PlanResult:
        """Plan a task (names and text arguments as nifti_msgs/TaskRequest) from the current situation.

        now: the plan start (s, the clock of progress()); None: the time of the last progressed action.
        constraints: extra temporal constraints as Prolog text over the plan's activities, named by
        their process: before/meets/overlaps/during/starts/finishes/equals(A, B) (and their inverses),
        deadline(T), deadline(A, T), release(A, T), duration(A, Lo, Hi); times in s from the start.
        """
        when = "now" if now is None else num(now)
        goal = (f"api_plan({atom(task)},[{','.join(atom(a) for a in args)}],{when},"
                f"[{','.join(atom(c) for c in constraints)}],R)")
        try:
            ok, value = self._result(self._call(goal, timeout_s))
        except EngineTimeout as e:
            return PlanResult(False, [], f"error(timeout): {e}")
        if not ok:
            return PlanResult(False, [], value)
        steps_json, notes = value["args"]
        steps = [Step(a, list(map(str, xs)), float(e), _num_or_inf(l)) for a, xs, e, l in steps_json]
        return PlanResult(True, steps, "", list(notes))

    def check(self, action: str, args: Sequence = (), time: Optional[float] = None) -> Tuple[bool, str]:
        """Can the action (P for its start, start_P or end_P) be done now? (ok, reason)."""
        when = "now" if time is None else num(time)
        ok, value = self._result(self._call(
            f"api_check({atom(action)},[{','.join(atom(a) for a in args)}],{when},R)"))
        return (True, "") if ok else (False, value)

    def progress(self, action: str, args: Sequence = (), time: Optional[float] = None,
                 phase: Optional[str] = None) -> Tuple[bool, str]:
        """Apply an executed action to the current situation. (ok, reason).

        action start_P / end_P; or a step's action with phase "start" / "end" (a step that is itself
        an instantaneous start_P is applied at its "start" phase, its "end" phase changes nothing).
        """
        if phase is not None:
            if phase not in ("start", "end"):
                return False, f"error(bad_phase({phase}))"
            if action.startswith(("start_", "end_")):
                if phase == "end":
                    return True, ""
            else:
                action = f"{phase}_{action}"
        when = "now" if time is None else num(time)
        with self._lock:
            ok, value = self._result(self._call(
                f"api_progress({atom(action)},[{','.join(atom(a) for a in args)}],{when},R)"))
            if not ok:
                return False, value
            t, running = value["args"]
            self._situation = (float(t), [(c, p, float(t0)) for c, p, t0 in running])
            return True, ""

    def effects_hold(self, action: str, args: Sequence = ()) -> Tuple[bool, str]:
        """Do the expected effects of a finished step hold in the current knowledge? (ok, reason).

        goto_node(N): the robot's reported node is N, or its pose is within goal_tolerance (or the
        region's radius) of N's centroid; goto_pose: within goal_tolerance; detect(Obj): Obj still known;
        move, explore, start_* steps: nothing to check.
        """
        if action.startswith("start_"):
            return True, ""
        ok, value = self._result(self._call(
            f"api_effects({atom(action)},[{','.join(atom(a) for a in args)}],R)"))
        return (True, "") if ok else (False, value)

    def processes(self) -> Dict[str, List[str]]:
        """The processes running on each component, e.g. {"slam": ["toposeg"], "navigation": [], ...}."""
        ok, value = self._result(self._call("api_processes(R)"))
        if not ok:
            raise EngineError(value)
        return {c: list(ps) for c, ps in value}

    def query(self, goal: str, max_solutions: int = 0, timeout_s: Optional[float] = None) -> List[str]:
        """Solutions of a Prolog goal over the knowledge base, as text ("X = 1, Y = a", or "true").

        max_solutions = 0: all. The goal cannot change the knowledge base (its changes are undone).
        Raises QueryError (bad goal) or EngineTimeout (the engine is restarted).
        """
        ok, value = self._result(self._call(
            f"api_query({atom(goal)},{int(max_solutions)},R)", timeout_s))
        if not ok:
            raise QueryError(value)
        return [str(v) for v in value]
