"""What the robot tells the operator unasked: objects it found (and corrections), how its plans go, and the
dialogue history.

ROS-free. `ObjectReporter.update` takes the localized objects (kb.Obj) at each update and returns the
reports due; `PlanNarrator.update` takes a plan (nifti_msgs/Plan or anything with its attribute names) at
each change and returns the sentences due; `DialogueHistory` keeps the last turns of both speakers.
"""
import math
import re
import time
from collections import OrderedDict, deque
from dataclasses import dataclass
from typing import Dict, List, Optional

from .describe import compass, location_phrase, object_name, object_phrase, plan_phrase, spoken_distance, \
    spoken_id
from .kb import Knowledge, Obj

__all__ = ["Report", "report_interpretation", "parse_report_interpretation", "ObjectReporter", "PlanEvent", "PlanNarrator", "readable_reason", "done_sentence", "Turn",
           "DialogueHistory", "SPEAKER_OPERATOR", "SPEAKER_ROBOT", "PENDING", "RUNNING", "SUCCEEDED", "FAILED",
           "CANCELLED"]

PENDING, RUNNING, SUCCEEDED, FAILED, CANCELLED = range(5)  # as nifti_msgs/Plan
SPEAKER_OPERATOR, SPEAKER_ROBOT = 0, 1                     # as nifti_msgs/DialogueTurn


# --- objects ------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Report:
    object_id: str
    text: str
    correction: bool = False


def report_interpretation(report: Report, object_type: str) -> str:
    """The history's interpretation of an object report: "found TYPE ID" or "corrected TYPE ID"."""
    return "%s %s %s" % ("corrected" if report.correction else "found", object_type, report.object_id)


def parse_report_interpretation(text: str):
    """(correction, type, id) of an interpretation report_interpretation wrote, None for any other text."""
    words = (text or "").split()
    if len(words) != 3 or words[0] not in ("found", "corrected"):
        return None
    return words[0] == "corrected", words[1], words[2]


def _as_obj(item) -> Obj:
    if isinstance(item, Obj):
        return item
    return Obj(str(item["id"]), str(item["type"]), str(item.get("color") or ""), float(item.get("x", 0.0)),
               float(item.get("y", 0.0)), float(item.get("yaw", 0.0)), item.get("region"))


class ObjectReporter:
    """Reports each object once it has been present (same id) in `stable_updates` successive updates, and
    again, as a correction, when a reported object moved more than `move_threshold` m from where it was
    reported or changed type or colour, in `correction_updates` successive updates (default: stable_updates,
    so that one noisy estimate does not make the robot take back what it said). An object that disappears
    and comes back unchanged is not reported again. `reported` seeds what was already said (the list
    `reported()` returns, or kb.Obj), so that a restarted node does not repeat itself."""

    def __init__(self, stable_updates=3, move_threshold=1.5, reported=None, correction_updates=None):
        self.stable_updates = max(1, int(stable_updates))
        self.move_threshold = float(move_threshold)
        self.correction_updates = max(1, int(stable_updates if correction_updates is None else correction_updates))
        self._reported: Dict[str, Obj] = OrderedDict((o.id, o) for o in map(_as_obj, reported or ()))
        self._present: Dict[str, int] = {}   # id -> successive updates present
        self._changed: Dict[str, int] = {}   # id -> successive updates differing from what was reported

    def reported(self) -> List[dict]:
        """What was reported, as said last (JSON-ready dicts, in the order reported)."""
        return [{"id": o.id, "type": o.type, "color": o.color, "x": o.x, "y": o.y, "yaw": o.yaw, "region": o.region}
                for o in self._reported.values()]

    def update(self, objects, kb: Optional[Knowledge] = None) -> List[Report]:
        kb = kb or Knowledge()
        current = OrderedDict((o.id, o) for o in objects)
        self._present = {oid: self._present.get(oid, 0) + 1 for oid in current}
        self._changed = {oid: n for oid, n in self._changed.items() if oid in current}
        reports = []
        for obj in sorted(Knowledge(objects=list(current.values())).objects, key=lambda o: o.order):
            obj = current[obj.id]  # as given: the region field is kept
            if obj.id not in self._reported:
                if self._present[obj.id] >= self.stable_updates:
                    reports.append(Report(obj.id, self._found_text(obj, kb, current)))
                    self._reported[obj.id] = obj
                continue
            old = self._reported[obj.id]
            if not self._differs(old, obj):
                self._changed.pop(obj.id, None)
                continue
            self._changed[obj.id] = self._changed.get(obj.id, 0) + 1
            if self._changed[obj.id] >= self.correction_updates:
                reports.append(Report(obj.id, self._correction_text(old, obj, kb, current), True))
                self._reported[obj.id] = obj
                del self._changed[obj.id]
        return reports

    def _differs(self, old, new):
        return (old.type != new.type or old.color != new.color
                or math.hypot(new.x - old.x, new.y - old.y) > self.move_threshold)

    def _context(self, obj, kb, current):
        """The knowledge as the operator has heard it: the objects reported so far (where they are now) and obj."""
        known = [current.get(oid, o) for oid, o in self._reported.items() if oid != obj.id] + [obj]
        return Knowledge(kb.robot, kb.start_region, kb.regions, known, kb.plan)

    def _found_text(self, obj, kb, current):
        context = self._context(obj, kb, current)
        again = any(o.type == obj.type and o.color == obj.color for o in context.objects if o.id != obj.id)
        what = f"another {object_phrase(obj, '')}" if again else object_phrase(obj)
        where = location_phrase(obj, context)
        return f"I found {what}{' ' + where if where else ''}."

    def _correction_text(self, old, new, kb, current):
        context = self._context(new, kb, current)
        where = location_phrase(new, context)
        if old.type != new.type or old.color != new.color:
            return f"Correction: what I reported as {object_phrase(old)} is {object_phrase(new)}" + \
                (f", {where}." if where else ".")
        name = object_name(new, context)
        if where:
            return f"Correction: {name} is {where}."
        dx, dy = new.x - old.x, new.y - old.y
        return f"Correction: {name} is {spoken_distance(math.hypot(dx, dy))} {compass(dx, dy)} of where I said."


# --- planner reasons ----------------------------------------------------------------------------------------
_TOKEN = re.compile(r"\s*(?:('(?:[^'\\]|\\.)*')|([A-Za-z0-9_.+\-]+)|([(),\[\]]))")


def _parse_term(text):
    """A Prolog-ish term: 'name(a,b(c),[d])' -> ('name', ['a', ('b', ['c']), ('[]', ['d'])]), an atom -> 'a';
    None when the text is no single term (plain English)."""
    tokens, pos, text = [], 0, text.strip()
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m or m.end() == pos:
            return None
        quoted, word, punct = m.groups()
        tokens.append(("a", quoted[1:-1]) if quoted else ("a", word) if word else ("p", punct))
        pos = m.end()

    def term(i):
        if i >= len(tokens):
            raise ValueError
        kind, value = tokens[i]
        if kind == "p" and value == "[":
            args, i = arguments(i + 1, "]")
            return ("[]", args), i
        if kind != "a":
            raise ValueError
        if i + 1 < len(tokens) and tokens[i + 1] == ("p", "("):
            args, j = arguments(i + 2, ")")
            return (value, args), j
        return value, i + 1

    def arguments(i, close):
        args = []
        if i < len(tokens) and tokens[i] == ("p", close):
            return args, i + 1
        while True:
            arg, i = term(i)
            args.append(arg)
            if i < len(tokens) and tokens[i] == ("p", ","):
                i += 1
                continue
            if i < len(tokens) and tokens[i] == ("p", close):
                return args, i + 1
            raise ValueError

    try:
        result, end = term(0)
    except ValueError:
        return None
    return result if end == len(tokens) else None


def _words(arg, kb):
    """A term argument in words: an object id the knowledge knows by its name, numbers as they are."""
    if isinstance(arg, tuple):
        name, args = arg
        inner = " ".join(_words(a, kb) for a in args)
        return inner if name == "[]" else f"{name.replace('_', ' ')} {inner}".strip()
    if kb is not None and kb.object(arg) is not None:
        return object_name(arg, kb)
    if re.fullmatch(r"[a-z]+_\d+", arg):
        return spoken_id(arg)
    return arg.replace("_", " ")


def _metres(arg):
    try:
        return spoken_distance(float(arg))
    except (TypeError, ValueError):
        return f"{arg} metres"


_SIDE_PLACES = {"back": "behind", "front": "to the front of", "left": "to the left side of",
                "right": "to the right side of"}

# Term name -> function(args as words, raw args) -> plain English.
_TERMS = {
    "unreachable_object": lambda w, a: f"I cannot reach {w[0]}",
    "no_approach_node": lambda w, a: (f"I know no place from which to approach {w[0]}"
                                      if len(a) < 2 or a[1] == "nearest"
                                      else f"I know no way to get {_SIDE_PLACES.get(a[1], 'to')} {w[0]}"),
    "no_path": lambda w, a: f"there is no path from region {w[0]} to region {w[1]}",
    "unknown_node": lambda w, a: f"region {w[0]} is not in my map",
    "unknown_object": lambda w, a: f"I do not know {w[0]}",
    "object_lost": lambda w, a: f"{w[0]} is no longer in my map",
    "unknown_robot_position": lambda w, a: "I do not know where I am",
    "outside_map": lambda w, a: "that point is outside the map",
    "bad_pose": lambda w, a: "that point is not a valid place",
    "no_regions": lambda w, a: "I do not have any regions in my map yet",
    "bad_distance": lambda w, a: f"I cannot move {_metres(a[0])}",
    "too_far": lambda w, a: f"{_metres(a[0])} is more than I may move at once",
    "bad_direction": lambda w, a: f"I cannot move {w[0]}",
    "bad_side": lambda w, a: f"objects have no side called {w[0]}",
    "bad_criterion": lambda w, a: f"I do not know how to choose passages by {w[0]}",
    "bad_node_id": lambda w, a: f"{w[0]} is not a region number",
    "bad_number": lambda w, a: f"{w[0]} is not a number",
    "unknown_task": lambda w, a: f"I do not know how to {w[0]}",
    "bad_arguments": lambda w, a: f"the task {w[0]} was given the wrong arguments",
    "inconsistent": lambda w, a: "the timing you asked for cannot be met",
    "busy": lambda w, a: f"my {w[0]} was busy",
    "too_early": lambda w, a: "it was too early to start",
    "requires": lambda w, a: f"{w[1]} must be running first",
    "not_running": lambda w, a: f"{w[1]} is not running",
    "not_at_node": lambda w, a: f"I ended up in region {w[1]}, not in region {w[0]}",
    "not_at_pose": lambda w, a: f"I stopped {_metres(a[2]) if len(a) > 2 else 'away'} from the point",
    "exception": lambda w, a: "the planner had an internal error",
    "timeout": lambda w, a: "it took too long",
    "blocked": lambda w, a: "the way is blocked",
    "unreachable": lambda w, a: "I cannot get there",
    "preempted": lambda w, a: "it was interrupted",
    "component_down": lambda w, a: "one of my components stopped working",
    "object_moved": lambda w, a: "the object was not where I expected it",
    "effect_not_reached": lambda w, a: "it did not have the expected effect",
    "graph_changed": lambda w, a: "the map changed",
    "refused": lambda w, a: "the motion was refused",
    "rejected": lambda w, a: "the action was rejected",
    "failed": lambda w, a: "it failed",
}

_TEXT_RULES = [
    (re.compile(r"^interrupted by the operator$"), lambda m, kb: "you interrupted me"),
    (re.compile(r"^stopped by the operator$"), lambda m, kb: "you asked me to stop"),
    (re.compile(r"^replaced by the operator's new task$"), lambda m, kb: "you gave me a new task"),
    (re.compile(r"^error\(timeout\)(?::.*)?$"), lambda m, kb: "planning took too long"),
    (re.compile(r"^refused when its turn came: (.*)$"), lambda m, kb: _part(m.group(1), kb)),
    (re.compile(r"^precondition of \w+ failed: (.*)$"), lambda m, kb: _part(m.group(1), kb)),
    (re.compile(r"^(\w+) missed its deadline\b.*$"), lambda m, kb: "it took longer than planned"),
    (re.compile(r"^not reached in (\d+) s$"), lambda m, kb: f"I did not get there within {m.group(1)} seconds"),
    (re.compile(r"^\w+ reported success but (.*)$"),
     lambda m, kb: _part(m.group(1), kb) if _parse_term(m.group(1)) else "it did not have the expected effect"),
    (re.compile(r"^(\w+) failed(?:: (.*))?$"),
     lambda m, kb: _part(m.group(2), kb) if m.group(2) else f"{m.group(1).replace('_', ' ')} failed"),
    (re.compile(r"^re-?planned after: (.*)$"), lambda m, kb: _part(m.group(1), kb)),
    (re.compile(r"^node (\d+) left the graph.*(?:is now|belongs to) node (\d+)$"),
     lambda m, kb: f"the map changed and region {m.group(1)} is now region {m.group(2)}"),
]


def _part(text, kb):
    """One reason (no '; ' notes) in plain English."""
    text = text.strip().rstrip(".")
    for pattern, say in _TEXT_RULES:
        m = pattern.match(text)
        if m:
            return say(m, kb)
    term = _parse_term(text)
    return text.replace("_", " ") if term is None else _say_term(term, kb)


def _say_term(term, kb):
    name, args = (term, []) if isinstance(term, str) else term
    if name == "error" and len(args) == 1:
        return "planning took too long" if args[0] == "timeout" else _say_term(args[0], kb)
    if name in _TERMS:
        try:
            return _TERMS[name]([_words(a, kb) for a in args], [_unparse(a) for a in args])
        except IndexError:
            pass
    return _words(term, kb)


def _unparse(term):
    if isinstance(term, str):
        return term
    name, args = term
    inner = ",".join(_unparse(a) for a in args)
    return f"[{inner}]" if name == "[]" else f"{name}({inner})"


_NOTE = re.compile(r"^(?:queued:|re-?planned after:|node \d+ left the graph|all \d+ actions done)")
_REPLAN_NOTE = re.compile(r"^(?:re-?planned after:|node \d+ left the graph)")


def _parts(reason):
    return [p.strip() for p in str(reason or "").split("; ") if p.strip()]


def readable_reason(reason, kb=None) -> str:
    """A plan's reason (the planner's notes and final reason joined by '; ') in plain English: the final
    reason only, e.g. "error(no_approach_node(car_1,back))" -> "I know no way to get behind the red car"."""
    parts = [p for p in _parts(reason) if not _NOTE.match(p)]
    replan_failed = [p for p in parts if p.startswith("re-planning failed")]
    main = [p for p in parts if not p.startswith("re-planning failed")]
    text = "; ".join(_part(p, kb) for p in main)
    if replan_failed:
        text = f"{text}, and I found no other way" if text else "I found no other way"
    return text


def done_sentence(task, arguments=(), kb=None) -> str:
    """What the robot says when a task succeeded: "I am behind the red car.", "I have reached region 4."."""
    args = [str(a) for a in arguments or ()]
    if task == "goto_node" and args:
        if kb is not None and kb.start_region is not None and args[0] == str(kb.start_region):
            return "I am back at the start."
        return f"I have reached region {args[0]}."
    if task == "visit_node" and args:
        return f"I have reached region {args[0]}."
    if task == "approach_object" and args:
        name, side = object_name(args[0], kb), (args[1].lower() if len(args) > 1 else "nearest")
        if side == "back":
            return f"I am behind {name}."
        if side in ("front", "left", "right"):
            return f"I am at the {side if side == 'front' else side + ' side'} of {name}."
        return f"I have reached {name}."
    if task == "go_here":
        return "I have reached the point you showed me."
    if task == "visit_graph":
        return "I have visited every region."
    if task == "explore":
        return "I have finished exploring."
    phrase = plan_phrase(task, args, kb)
    if task == "move" and phrase.startswith("move "):
        return f"I have moved {phrase[len('move '):]}."
    return f"Done: {phrase}."


# --- plans --------------------------------------------------------------------------------------------------
class PlanEvent(str):
    """A sentence of PlanNarrator (a str) with the event it tells in `kind`: accepted, replanned, done, failed,
    cancelled."""

    def __new__(cls, text, kind):
        event = super().__new__(cls, text)
        event.kind = kind
        return event

    @property
    def text(self):
        return str(self)


@dataclass
class _PlanSeen:
    accepted: bool = False
    finished: bool = False
    ran: bool = False
    replans: int = 0
    steps: tuple = ()


class PlanNarrator:
    """Tells each plan's events once: accepted, re-planned, done, failed, cancelled. `kb_getter()` gives the
    current Knowledge (or None) to name objects and the start. `update` returns PlanEvent sentences."""

    def __init__(self, kb_getter=None, memory=200):
        self.kb_getter = kb_getter or (lambda: None)
        self.memory = int(memory)
        self._plans: "OrderedDict[int, _PlanSeen]" = OrderedDict()

    def task_phrase(self, task, arguments=()) -> str:
        """describe.plan_phrase with the current knowledge: "go behind the red car"."""
        return plan_phrase(task, arguments, self.kb_getter())

    def update(self, plan) -> List[PlanEvent]:
        pid, status = int(plan.plan_id), int(plan.status)
        task, args = str(plan.task.task), [str(a) for a in plan.task.arguments]
        kb = self.kb_getter()
        seen = self._plans.get(pid)
        if seen is None:
            seen = self._plans[pid] = _PlanSeen()
            while len(self._plans) > self.memory:
                self._plans.popitem(last=False)
        if seen.finished:
            return []
        parts = _parts(plan.reason)
        replan_notes = [p for p in parts if _REPLAN_NOTE.match(p)]
        steps = tuple((str(s.action), tuple(str(a) for a in s.arguments)) for s in plan.steps)
        out = []
        phrase = plan_phrase(task, args, kb)
        if status in (PENDING, RUNNING):
            if not seen.accepted:
                queued = any(p.startswith("queued:") for p in parts) and status == PENDING
                out.append(PlanEvent(f"OK, I will {phrase}{' after the current task' if queued else ''}.",
                                     "accepted"))
                seen.accepted = True
            elif len(replan_notes) > seen.replans:
                out.append(PlanEvent(self._replan_sentence(replan_notes[seen.replans:], kb), "replanned"))
            elif seen.steps and steps and steps != seen.steps:
                failed = [s for s in plan.steps if int(s.status) == FAILED and s.reason]
                why = _part(failed[-1].reason, kb) if failed else ""
                out.append(PlanEvent(f"I had to re-plan: {why}." if why else "I had to re-plan.", "replanned"))
            seen.replans, seen.steps = len(replan_notes), steps
            seen.ran = seen.ran or status == RUNNING
        elif status == SUCCEEDED:
            out.append(PlanEvent(done_sentence(task, args, kb), "done"))
        elif status == FAILED:
            why = readable_reason(plan.reason, kb)
            out.append(PlanEvent(f"I could not {phrase}: {why}." if why else f"I could not {phrase}.", "failed"))
        elif status == CANCELLED:
            why = readable_reason(plan.reason, kb)
            if seen.accepted and not seen.ran:  # dropped from the queue before it started
                why = "you cancelled it" if why in ("you interrupted me", "you asked me to stop") else why
                out.append(PlanEvent(f"I will not {phrase}: {why}." if why else f"I will not {phrase}.", "cancelled"))
            else:
                out.append(PlanEvent(f"I stopped: {why}." if why else "I stopped.", "cancelled"))
        seen.finished = status in (SUCCEEDED, FAILED, CANCELLED)
        return out

    @staticmethod
    def _replan_sentence(new_notes, kb):
        remaps = [n for n in new_notes if n.startswith("node ")]
        why = _part(remaps[-1] if remaps else new_notes[-1], kb)
        return f"I had to re-plan: {why}." if why else "I had to re-plan."


# --- dialogue history ---------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Turn:
    """One turn, as nifti_msgs/DialogueTurn has it (stamp in seconds)."""
    stamp: float
    speaker: int           # SPEAKER_OPERATOR or SPEAKER_ROBOT
    text: str
    source: int = 0        # operator turns: OperatorTurn.SOURCE_TEXT (0) or SOURCE_SPEECH (1)
    kind: int = 0          # robot turns: RobotTurn.REPORT, ANSWER, CLARIFICATION, ERROR
    interpretation: str = ""


class DialogueHistory:
    """The last `size` turns of both speakers, oldest first."""

    def __init__(self, size=50, clock=time.time):
        if int(size) < 1:
            raise ValueError("a dialogue history keeps at least one turn")
        self.size = int(size)
        self.clock = clock
        self._turns = deque(maxlen=self.size)

    def append(self, speaker, text, stamp=None, source=0, kind=0, interpretation="") -> Turn:
        if speaker not in (SPEAKER_OPERATOR, SPEAKER_ROBOT):
            raise ValueError(f"speaker must be SPEAKER_OPERATOR or SPEAKER_ROBOT, got {speaker!r}")
        turn = Turn(float(self.clock() if stamp is None else stamp), int(speaker), str(text), int(source), int(kind),
                    str(interpretation or ""))
        self._turns.append(turn)
        return turn

    add = append

    def operator(self, text, stamp=None, source=0, interpretation="") -> Turn:
        return self.append(SPEAKER_OPERATOR, text, stamp, source=source, interpretation=interpretation)

    def robot(self, text, kind=0, stamp=None) -> Turn:
        return self.append(SPEAKER_ROBOT, text, stamp, kind=kind)

    def turns(self) -> List[Turn]:
        return list(self._turns)

    def __len__(self):
        return len(self._turns)
