"""Understanding: an utterance, an optional clicked point and an optional selected object, interpreted against
the knowledge base, give one task (or a sequence of tasks), a control (stop, resume), a query, a question
back (clarify) or a refusal with its reason.

ROS-free. Words and phrases are parsed, not whole sentences: fillers are dropped, the utterance is split
into clauses ("go to the car and then come back"), and each clause is read by its verb and the phrases
around it (object references in `referring.py`, regions by number, sides, directions, distances).
`Conversation` keeps what one operator's turns share: the last mentioned object ("it"), a pending
question back and the interrupted task (for "resume"). `interpret()` is a fresh conversation.
"""
import math
import re
from dataclasses import dataclass, field
from typing import List, Optional

from . import answers, describe
from .lexicon import (DEFAULT_SMALL_MOVE, DIRECTION_WORDS, FILLER_PHRASES, OTHER_THINGS, SIDE_WORDS, UNIT_WORDS,
                      normalize_words, parse_number)
from .referring import describe_candidates, find_region, parse_reference, resolve
from .text_input import InputRejected, check_text
from .vocabulary import is_english_word, KNOWN_WORDS

__all__ = ["Interpretation", "Conversation", "interpret", "DialogueParams", "KINDS"]

KINDS = ("task", "sequence", "control", "query", "clarify", "refuse")


@dataclass
class DialogueParams:
    """Tunables of the understanding, with their documented defaults."""

    small_move: float = DEFAULT_SMALL_MOVE
    """m, a move of "a bit", "a little" or without a distance."""
    max_move: float = 5.0
    """m, the longest move the planner's move primitive takes (eclipse/knowledge.pl max_move)."""
    click_radius: float = 2.0
    """m, a click this close to one of the candidates answers "which one?"."""


@dataclass
class Interpretation:
    utterance: str
    kind: str
    task: Optional[str] = None
    arguments: Optional[List[str]] = None
    tasks: Optional[List[dict]] = None
    control: Optional[str] = None
    query: Optional[str] = None
    say: str = ""
    reason: str = ""
    interrupt: bool = False
    """A task or sequence that replaces the running plan ("stop and go back"): interrupt it first."""
    mentioned: List[str] = field(default_factory=list)
    """Object ids the utterance or the answer referred to (the last one is "it" next time)."""

    def to_json(self):
        out = {"utterance": self.utterance, "kind": self.kind, "say": self.say}
        for key in ("task", "arguments", "tasks", "control", "query"):
            if getattr(self, key) is not None:
                out[key] = getattr(self, key)
        if self.reason:
            out["reason"] = self.reason
        if self.interrupt:
            out["interrupt"] = True
        if self.mentioned:
            out["objects"] = list(self.mentioned)
        return out

    def summary(self):
        """One line for the dialogue history: what was understood."""
        if self.kind == "task":
            return " ".join(["task", self.task] + list(self.arguments))
        if self.kind == "sequence":
            return "sequence " + "; ".join(" ".join([t["task"]] + t["arguments"]) for t in self.tasks)
        if self.kind == "control":
            return "control " + self.control
        if self.kind == "query":
            return "query " + self.query
        return self.kind + (": " + self.reason if self.reason else "")


# ---- clause-level results ------------------------------------------------------------------------------
@dataclass
class _Task:
    task: str
    arguments: List[str]
    say: str
    mentioned: List[str] = field(default_factory=list)


@dataclass
class _Refuse:
    reason: str


@dataclass
class _Clarify:
    question: str
    candidates: List[object] = field(default_factory=list)   # kb.Obj; empty: a point is missing
    clause: int = 0


@dataclass
class _Control:
    control: str


@dataclass
class _Query:
    query: str
    say: str
    mentioned: List[str] = field(default_factory=list)


class _NoOp:
    """A clause that asks for what the robot does anyway ("and tell me what you find")."""


_MOTION_VERBS = {"go", "drive", "move", "head", "navigate", "get", "travel", "proceed", "walk", "roll", "come",
                 "return", "approach", "reach", "visit", "find", "inspect", "check", "take", "bring", "steer",
                 "step", "turn", "back", "reverse", "explore", "search", "scout", "survey", "look", "map", "tour",
                 "patrol", "stop", "halt", "cancel", "abort", "resume", "continue", "tell", "report", "show", "let",
                 "pause", "wait", "freeze", "carry", "keep", "sweep", "advance", "retreat", "budge", "shift",
                 "slide", "cover", "pass"}
_APPROACH_VERBS = _MOTION_VERBS - {"stop", "halt", "cancel", "abort", "resume", "continue", "tell", "report", "show",
                                   "let", "pause", "wait", "freeze", "carry", "keep"}
_SEQUENCE_SPLIT = re.compile(r"\b(?:and then|and after that|after that|afterwards|and afterwards|then|and finally|"
                             r"finally|next|when you are done|when done|once you are done|once there|and when you "
                             r"are there|and once there)\b|,")
_STOP = re.compile(r"^(?:(?:stop|halt|freeze|abort|pause|cancel|wait|hold)\b.*|(?:emergency stop|stand still|"
                   r"do not move|dont move|stay where you are|stay there|stay put|hold on|hold it|that is enough|"
                   r"enough|never mind|forget it|belay that)\b.*)$")
_STOP_PREFIX = re.compile(r"^(?:stop|halt|cancel that|cancel|abort|forget that|forget it)(?: that| it| this| the task|"
                          r" the plan| what you are doing| everything| exploring| exploration| moving| now)?$")
_RESUME = re.compile(r"^(?:resume|continue|carry on|go on|keep going|keep on|proceed|pick up|restart|start again|"
                     r"get back to)\b(?: with)?(?: the| your| what you were doing| where you left off| it| that|"
                     r" task| plan| mission| work| job| what you were| doing| where| you| left| off| were)*$")
_EXPLORE = re.compile(r"\b(?:explore|explores|exploring|exploration|look around|search the|search around|"
                      r"search for|search everywhere|scout|survey|map the|map this|map everything|map it|"
                      r"discover|sweep|investigate the area|look for|hunt for)\b")
_VISIT_ALL = re.compile(r"\b(?:all|every|each|whole|entire|complete)\b.*\b(?:room|rooms|region|regions|area|areas|"
                        r"node|nodes|zone|zones|place|places|graph|map|part|parts)\b|\b(?:tour|patrol)\b")
_HOME = re.compile(r"\b(?:go|come|head|return|get|drive|navigate|travel|move|bring yourself|take yourself|"
                   r"run|walk)(?: \w+)? (?:back )?(?:to )?(?:the )?(?:start|starting point|starting position|"
                   r"start point|beginning|base|home|origin|entrance|where you started|where you began|"
                   r"your start|your starting point|the start position|your base|your origin)\b"
                   r"|\b(?:go|come|head|get|return|drive|fly|walk|run) (?:back )?home\b|^(?:go|come|head|get) back$"
                   r"|^return(?: back)?$|^(?:come|head|get|go) back (?:here|to me|to us)$|\bhome\b|\bstarting point\b"
                   r"|\bwhere you (?:started|began|came from)\b|\breturn to base\b|\bback to (?:the )?start\b")
_HERE = re.compile(r"\b(?:here|there|this point|that point|this place|that place|this spot|that spot|"
                   r"this location|that location|this position|that position|the point|the spot|the location|"
                   r"the waypoint|this waypoint|that waypoint|the marked point|the selected point|where i clicked|"
                   r"where i pointed|the point i clicked|the point i selected|the place i clicked|where i showed|"
                   r"the place i showed|this way|the marker|my click|the click)\b")
_COORDINATES = re.compile(r"\b(?:x\s*(?:=|is)?\s*)?(-?\d+(?:\.\d+)?)\s+(?:y\s*(?:=|is)?\s*)?(-?\d+(?:\.\d+)?)\b")
_CAPACITY = re.compile(r"\b(?:widest|wide|wider|broadest|broad|safest|safe|safer|roomiest|capacity|"
                       r"largest passages|biggest passages|spacious|most space|less narrow|avoid narrow|"
                       r"avoiding narrow|without narrow)\b")
_DISTANCE = re.compile(r"\b(?:shortest|fastest|quickest|direct|shorter|quicker)\b")
_SMALL = re.compile(r"\b(?:a bit|a little|a little bit|slightly|a few steps|a step|a tad|a touch|a notch|"
                    r"a few|a small amount|somewhat|little)\b")
_SIDE_PATTERNS = [
    (re.compile(r"\b(?:in front of|front of|front side of|the front of|at the front of|from the front of)\b"
                r"(?! (?:you|me|us)\b)"), "front"),
    (re.compile(r"\bbehind\b(?! (?:you|me|us)\b)|\b(?:back of|rear of|back side of|rear side of|round the back of|around the back of|"
                r"backside of|tail of)\b"), "back"),
    (re.compile(r"\b(?:left of|left side of|left hand side of|lefthand side of)\b"), "left"),
    (re.compile(r"\b(?:right of|right side of|right hand side of|righthand side of)\b"), "right"),
    (re.compile(r"\bfrom (?:the |its |their )?(front|back|rear|behind|left|right)(?: side)?\b"), None),
    (re.compile(r"\b(?:its|the|their) (front|back|rear|left|right)(?: side| end| hand side)?$"), None),
    (re.compile(r"\bat (?:the|its) (front|back|rear)\b"), None),
    (re.compile(r"\bon (?:its|the|their) (left|right|front|back|rear)(?: side)\b"), None),
]
_IMPOSSIBLE_SIDE = re.compile(r"\b(?:under|underneath|beneath|below|above|over|on top of|top of|onto|inside|into|"
                              r"in|through|on|bottom of|within|on the roof of|roof of|up on)\b")
_QUERY_START = re.compile(r"^(?:what|where|how|which|who|did|have|has|do|does|is|are|tell me|list|show me|"
                          r"describe|report|any|status|give me|say|name|count|whats|wheres)\b")
_SELF = re.compile(r"\bwhere (?:are|r) (?:you|u)\b|\byour (?:position|location|pose|whereabouts)\b|"
                   r"\bwhere is the robot\b|\bwhere you are\b|\bwhich (?:room|region|area) are you\b|"
                   r"\bwhat (?:room|region|area) are you\b")
_STATUS = re.compile(r"\bwhat (?:are|r) (?:you|u) (?:doing|up to|working on)\b|\byour (?:plan|task|status|"
                     r"mission|current task|goal|job)\b|\bthe (?:plan|current plan|current task)\b|^status\b|"
                     r"\bare you (?:busy|idle|done|finished|working|moving)\b|\bwhat is happening\b|"
                     r"\bwhat do you do\b|\bwhat you are doing\b|\bhow is it going\b|\bwhat is going on\b")
_FUTURE_REPORT = re.compile(r"^(?:tell me|let me know|report|inform me|say|shout|call out|announce)\b.*\b(?:find|see|"
                            r"spot|discover|notice|meet|detect|encounter|come across|you get|anything)\b(?!.*\b(?:found|"
                            r"seen|saw|discovered|detected|spotted)\b)")
_OBJECTS_QUERY = re.compile(r"\b(?:seen|found|saw|find|see|discovered|detected|spotted|noticed|located|objects|"
                            r"things|items|list|everything|anything|know about|there)\b")


class Conversation:
    """One operator's dialogue with the robot: interpret() turn after turn."""

    def __init__(self, params=None):
        self.params = params or DialogueParams()
        self.last_object = None      # id of the last object mentioned, for "it"
        self.pending = None          # a question back: dict(words, point, selected, clarify)
        self.interrupted = None      # (task, arguments) stopped by the operator, for "resume"
        self.last_task = None        # (task, arguments) of the last task the operator gave

    def interpret(self, text, kb, point=None, selected=None):
        """The Interpretation of one operator turn. Never raises on the operator's input."""
        utterance = text if isinstance(text, str) else ""
        try:
            clean = check_text(text)
        except InputRejected as rejected:
            return self._refuse(utterance, str(rejected))
        words = _strip_fillers(normalize_words(clean, breaks=True))
        while words and words[-1] == ",":
            words.pop()
        while words and words[0] == ",":
            words.pop(0)
        if self.pending is not None:
            answer = self._answer_pending(utterance, words, kb, point, selected)
            if answer is not None:
                return self._remember(answer)
        if not words:
            if point is not None:
                return self._remember(self._combine(utterance, [_go_here(point)], kb))
            if selected and kb.object(selected) is not None:
                obj = kb.object(selected)
                self.last_object = obj.id
                return Interpretation(utterance, "clarify", say=f"What should I do with {answers.the(obj)}?",
                                      reason="an object was selected without a command", mentioned=[obj.id])
            return self._refuse(utterance, "I did not hear a command" if not clean else
                                "I did not find any words I know in that")
        clauses = _split_clauses(words)
        results = [self._clause(c, kb, point, selected, i) for i, c in enumerate(clauses)]
        out = self._combine(utterance, results, kb)
        if out.kind == "clarify":
            clarify = next(r for r in results if isinstance(r, _Clarify))
            self.pending = {"words": words, "point": point, "selected": selected, "clarify": clarify}
        return self._remember(out)

    # --- one clause -------------------------------------------------------------------------------------
    def _clause(self, w, kb, point, selected, index, forced=None):
        text = " ".join(w)
        if not w:
            return _NoOp()
        if _STOP.match(text) and not _has_task_after_stop(text):
            return _Control("stop")
        if _RESUME.match(text) and not _EXPLORE.search(text):
            return _Control("resume")
        if _FUTURE_REPORT.match(text):
            return _NoOp()
        if re.match(r"^(?:do not|dont|never|stop) (?:go|drive|move|head|approach)\b", text):
            return _Control("stop")
        if _QUERY_START.match(text) and not _imperative_after_query_word(text):
            return self._query(w, text, kb, selected)
        return self._command(w, text, kb, point, selected, index, forced)

    def _command(self, w, text, kb, point, selected, index, forced):
        p = self.params
        if _EXPLORE.search(text) and not _direction_of(w):
            return _Task("explore", [], "I will explore the area and tell you what I find.")
        if _VISIT_ALL.search(text) and not parse_reference(w):
            if not kb.regions:
                return _Refuse("I do not know any region yet: let me explore first")
            return _Task("visit_graph", [], "I will visit every region.")
        ref = parse_reference(_without_side_words(w))
        if forced is not None and forced[0] == index:
            return self._approach(w, text, kb.object(forced[1]), kb)
        region, region_word, _ = find_region(w)
        if region is not None and (ref is None or ref.region != region and not ref.type_word and not ref.pronoun):
            return self._region_task(w, text, region, region_word, kb)
        if _HOME.search(text) and ref is None and not _has_distance(w):
            if kb.start_region is None:
                return _Refuse("I do not know where I started")
            return _Task("goto_node", [str(kb.start_region)], "I will go back to the start.")
        if ref is not None and not (ref.pronoun and _HERE.search(text) and point is not None):
            if ref.unknown_type or ref.type_word or ref.object_id or ref.selected or ref.pronoun or ref.color \
                    or ref.ordinal or ref.superlative:
                res = resolve(ref, kb, self.last_object, selected)
                if res.refusal:
                    return _Refuse(res.refusal)
                if res.candidates:
                    kind = ref.type or "object"
                    return _Clarify(f"Which {kind} do you mean: {describe_candidates(res.candidates)}?",
                                    res.candidates, index)
                if not any(x in _MOTION_VERBS for x in w) and _side_of(text) is None:
                    return _Clarify(f"What should I do with {answers.the(res.object)}?", [res.object], index)
                return self._approach(w, text, res.object, kb)
        coordinates = _COORDINATES.search(text)
        if coordinates and re.search(r"\b(?:coordinates?|position|point|x|location|to)\b", text) \
                and not _direction_of(w) and not any(u in w for u in UNIT_WORDS):
            return _go_here((float(coordinates.group(1)), float(coordinates.group(2))))
        if _HERE.search(text):
            if point is not None:
                return _go_here(point)
            if re.search(r"\bthere\b", text) and self.last_object and kb.object(self.last_object):
                return self._approach(w, text, kb.object(self.last_object), kb)
            return _Clarify("Where should I go? Click on the map to show me the point.", [], index)
        direction = _direction_of(w)
        if direction is not None:
            return self._move(w, direction, p)
        unknown = _unknown_noun(w)
        if unknown:
            return _Refuse(f"I do not know what {_a(unknown)} {unknown} is; I can find cars and containers")
        verbs = [x for x in w if x in _MOTION_VERBS]
        if verbs and point is not None:
            return _go_here(point)
        if not verbs:
            if ref is not None:
                return _Refuse("you named something but not what I should do with it")
            return _Refuse(_not_understood(w))
        return _Refuse(f"I do not know how to {' '.join(w[:6])}; " + _CAN_DO)

    def _region_task(self, w, text, region, region_word, kb):
        if kb.region(region) is None:
            known = sorted(r.id for r in kb.regions)
            shown = (", ".join(str(k) for k in known[:12]) + (" ..." if len(known) > 12 else "")) if known else ""
            return _Refuse(f"there is no {region_word} {region}" + (f"; I know regions {shown}" if shown else
                                                                     "; I have no map regions yet"))
        capacity = _CAPACITY.search(text) and not re.search(r"\bnot (?:the )?(?:widest|safest)\b", text)
        if capacity or _DISTANCE.search(text) or re.search(r"\b(?:visit|inspect|check|pass|cover|survey|"
                                                            r"search|tour)\b", text):
            criterion = "capacity" if capacity else "distance"
            how = " along the widest passages" if capacity else ""
            return _Task("visit_node", [str(region), criterion], f"I will visit region {region}{how}.")
        return _Task("goto_node", [str(region)], f"I will go to region {region}.")

    def _approach(self, w, text, obj, kb):
        side = _side_of(text)
        if side is None and _impossible_side(text, w):
            return _Refuse(f"I cannot go {_impossible_side(text, w)} {answers.the(obj)}: I can approach an "
                           "object from its front, back, left or right")
        if side is None:
            return _Task("approach_object", [obj.id], f"I will go to {answers.the(obj)}.", [obj.id])
        phrase = {"front": "to the front of", "back": "behind", "left": "to the left side of",
                  "right": "to the right side of"}[side]
        return _Task("approach_object", [obj.id, side], f"I will go {phrase} {answers.the(obj)}.", [obj.id])

    def _move(self, w, direction, p):
        metres, said = _distance_of(w, p.small_move)
        if metres is None:
            return _Refuse(said)
        if metres <= 0:
            return _Refuse("the distance to move must be more than zero")
        if metres > p.max_move:
            return _Refuse(f"I move at most {_num(p.max_move)} metres at a time; for longer drives tell me where "
                           "to go")
        where = {"forward": "forward", "back": "back", "left": "to the left", "right": "to the right"}[direction]
        return _Task("move", [direction, _num(metres)], f"I will move {_num(metres)} m {where}.")

    def _query(self, w, text, kb, selected):
        if _SELF.search(text):
            return _Query("self", answers.robot_position(kb))
        if _STATUS.search(text):
            return _Query("status", answers.status(kb))
        if re.match(r"^(?:how many|count|number of)\b", text) or re.search(r"\bhow many\b", text):
            if re.search(r"\b(?:room|rooms|region|regions|area|areas|node|nodes|zone|zones|places)\b", text):
                return _Query("count", answers.count_regions(kb))
            ref = parse_reference(w) or None
            if ref is not None and ref.unknown_type:
                return _Refuse(resolve(ref, kb).refusal)
            return _Query("count", answers.count(kb, ref))
        if re.match(r"^(?:where|show me where|tell me where|wheres)\b", text):
            region, region_word, _ = find_region(w)
            ref = parse_reference(w)
            if region is not None and (ref is None or not ref.type_word):
                if kb.region(region) is None:
                    return _Refuse(f"there is no {region_word} {region}")
                return _Query("where", answers.where_region(kb, kb.region(region)))
            if re.search(r"\b(?:start|starting point|home|base|beginning)\b", text):
                return _Query("where", answers.where_start(kb))
            if ref is None:
                return _Refuse("where is what? Name an object, for example the red car")
            res = resolve(ref, kb, self.last_object, selected)
            if res.refusal:
                return _Refuse(res.refusal)
            if res.candidates:
                if ref.type_word and not ref.narrowing and not ref.pronoun:
                    return _Query("where", answers.where_all(kb, res.candidates), [o.id for o in res.candidates])
                return _Clarify(f"Which {ref.type or 'object'} do you mean: {describe_candidates(res.candidates)}?",
                                res.candidates)
            return _Query("where", answers.where(kb, res.object), [res.object.id])
        if re.search(r"\b(?:what|which|tell me|list|describe|any|anything|report|give me)\b", text) \
                and _OBJECTS_QUERY.search(text) or re.match(r"^(?:did|have|has|do|are|is) (?:you|there)\b", text):
            ref = parse_reference(w)
            if ref is not None and ref.unknown_type:
                return _Refuse(resolve(ref, kb).refusal)
            if ref is not None and (ref.type or ref.color) and re.match(r"^(?:did|have|has|do|are|is)\b", text):
                return _Query("count", answers.count(kb, ref))
            return _Query("objects", answers.objects(kb, ref), [o.id for o in kb.objects])
        unknown = _unknown_noun(w)
        if unknown:
            return _Refuse(f"I do not know what {_a(unknown)} {unknown} is")
        return _Refuse("I cannot answer that: " + _CAN_ANSWER)

    # --- combining clauses ------------------------------------------------------------------------------
    def _combine(self, utterance, results, kb):
        results = [r for r in results if not isinstance(r, _NoOp)]
        if not results:
            return Interpretation(utterance, "query", query="objects", say=answers.objects(kb, None))
        refusal = next((r for r in results if isinstance(r, _Refuse)), None)
        if refusal is not None:
            return Interpretation(utterance, "refuse", say=describe.sentence("Sorry, " + refusal.reason), reason=refusal.reason)
        clarify = next((r for r in results if isinstance(r, _Clarify)), None)
        if clarify is not None:
            return Interpretation(utterance, "clarify", say=clarify.question, reason="ambiguous reference"
                                  if clarify.candidates else "a point is missing",
                                  mentioned=[o.id for o in clarify.candidates])
        controls = [r for r in results if isinstance(r, _Control)]
        tasks = [r for r in results if isinstance(r, _Task)]
        queries = [r for r in results if isinstance(r, _Query)]
        if tasks:
            interrupt = any(c.control == "stop" for c in controls)
            if len(tasks) == 1:
                t = tasks[0]
                return Interpretation(utterance, "task", task=t.task, arguments=t.arguments, say=t.say,
                                      interrupt=interrupt, mentioned=t.mentioned)
            say = "I will " + describe.join_words([t.say[len("I will "):].rstrip(".") for t in tasks],
                                                  "and then") + "."
            return Interpretation(utterance, "sequence", tasks=[{"task": t.task, "arguments": t.arguments}
                                                                 for t in tasks], say=say, interrupt=interrupt,
                                  mentioned=[m for t in tasks for m in t.mentioned])
        if controls:
            control = controls[-1].control
            if control == "resume":
                return self._resume(utterance, kb)
            return Interpretation(utterance, "control", control="stop", say="Stopping.")
        q = queries[0]
        return Interpretation(utterance, "query", query=q.query, say=" ".join(x.say for x in queries),
                              mentioned=[m for x in queries for m in x.mentioned])

    def _resume(self, utterance, kb):
        task = self.interrupted
        if task is None and kb.plan.task and kb.plan.state in ("cancelled", "interrupted", "failed"):
            task = (kb.plan.task, list(kb.plan.arguments))
        if task is None:
            return Interpretation(utterance, "refuse", say="Sorry, there is nothing to resume.",
                                  reason="no task was interrupted")
        return Interpretation(utterance, "control", control="resume", task=task[0], arguments=list(task[1]),
                              say="I will resume: " + answers.plan_text(task[0], task[1], kb) + ".")

    # --- questions back ---------------------------------------------------------------------------------
    def _answer_pending(self, utterance, words, kb, point, selected):
        """The pending question answered by this turn, or None when the turn is something else."""
        pending, self.pending = self.pending, None
        clarify = pending["clarify"]
        if not clarify.candidates:  # a point was missing
            if point is None:
                if _is_complete(words):
                    return None
                self.pending = pending
                return Interpretation(utterance, "clarify", say="Please click on the map where I should go.",
                                      reason="a point is missing")
            results = [self._clause(c, kb, point, pending["selected"], i)
                       for i, c in enumerate(_split_clauses(pending["words"]))]
            return self._combine(utterance, results, kb)
        if _is_complete(words) and not _is_bare_reference(words):
            return None
        chosen = None
        if selected and any(o.id == selected for o in clarify.candidates):
            chosen = kb.object(selected)
        elif point is not None:
            near = min(clarify.candidates, key=lambda o: math.hypot(o.x - point[0], o.y - point[1]))
            if math.hypot(near.x - point[0], near.y - point[1]) <= self.params.click_radius:
                chosen = near
        if chosen is None:
            ref = parse_reference(words)
            if ref is None:
                if re.search(r"\b(?:any|either|whichever|you choose|does not matter|doesnt matter|any one)\b",
                             " ".join(words)):
                    chosen = min(clarify.candidates, key=lambda o: kb.robot.distance(o.x, o.y)) if kb.robot \
                        else clarify.candidates[0]
                elif not words:
                    self.pending = pending
                    return Interpretation(utterance, "clarify", say=clarify.question, reason="ambiguous reference",
                                          mentioned=[o.id for o in clarify.candidates])
                else:
                    return None
            else:
                res = resolve(ref, kb, None, selected, among=clarify.candidates)
                if res.refusal:
                    self.pending = pending
                    return Interpretation(utterance, "clarify", say=describe.sentence(res.refusal) + " " + clarify.question,
                                          reason="ambiguous reference", mentioned=[o.id for o in clarify.candidates])
                if res.candidates:
                    self.pending = {**pending, "clarify": _Clarify(
                        f"Which one: {describe_candidates(res.candidates)}?", res.candidates, clarify.clause)}
                    return Interpretation(utterance, "clarify", say=self.pending["clarify"].question,
                                          reason="ambiguous reference", mentioned=[o.id for o in res.candidates])
                chosen = res.object
        clauses = _split_clauses(pending["words"])
        if _QUERY_START.match(" ".join(clauses[clarify.clause])):
            return Interpretation(utterance, "query", query="where", say=answers.where(kb, chosen),
                                  mentioned=[chosen.id])
        results = [self._clause(c, kb, pending["point"], pending["selected"], i, forced=(clarify.clause, chosen.id))
                   for i, c in enumerate(clauses)]
        return self._combine(utterance, results, kb)

    # --- bookkeeping ------------------------------------------------------------------------------------
    def _remember(self, out):
        if out.mentioned:
            self.last_object = out.mentioned[-1]
        if out.kind == "task":
            self.last_task = (out.task, list(out.arguments))
        elif out.kind == "sequence":
            self.last_task = (out.tasks[-1]["task"], list(out.tasks[-1]["arguments"]))
        elif out.kind == "control" and out.control == "stop":
            self.interrupted = self.last_task or self.interrupted
        elif out.kind == "control" and out.control == "resume":
            self.interrupted = None
        return out

    def note_interrupted(self, task, arguments):
        """The node tells which task was running when the operator stopped it."""
        self.interrupted = (task, list(arguments))

    def _refuse(self, utterance, reason):
        return Interpretation(utterance, "refuse", say=describe.sentence("Sorry, " + reason), reason=reason)


def interpret(text, kb, point=None, selected=None, params=None):
    """One utterance in a fresh conversation (see Conversation.interpret)."""
    return Conversation(params).interpret(text, kb, point, selected)


# ---- word-level helpers ------------------------------------------------------------------------------------
_CAN_DO = ("I can explore, go to regions, objects and points you click, move a few metres, visit every region, "
           "stop and resume")
_CAN_ANSWER = "ask me what I have seen, how many cars I found, where something is, where I am or what I am doing"


def _strip_fillers(words):
    text = " " + " ".join(words) + " "
    for phrase in FILLER_PHRASES:
        while " " + phrase + " " in text:  # "please please": each occurrence
            text = text.replace(" " + phrase + " ", " ")
    return text.split()


def _split_clauses(words):
    text = " ".join(words)
    parts = []
    for chunk in _SEQUENCE_SPLIT.split(text):
        # "and" starts a new clause when a verb follows it: "explore and tell me what you find".
        sub = re.split(r"\band (?=(?:%s)\b)" % "|".join(sorted(_MOTION_VERBS | {"what", "where", "how"})), chunk)
        parts.extend(s.split() for s in sub)
    parts = [_drop_lead(p) for p in parts]
    return [p for p in parts if p] or [[]]


def _drop_lead(words):
    while words and words[0] in ("and", "first", "firstly", "also", "then", "but"):
        if words[0] == "first" and len(words) > 1 and words[1] not in _MOTION_VERBS:
            break
        words = words[1:]
    return words


def _has_task_after_stop(text):
    return not _STOP_PREFIX.match(text) and bool(re.match(r"^(?:stop|halt|cancel|abort|wait) (?:and )?(?:go|drive|"
                                                          r"move|head|come|return|explore|visit|approach)\b", text))


def _imperative_after_query_word(text):
    """'show me the way to room 5' is not a question; 'what' etc. always are."""
    return bool(re.match(r"^(?:do|report) (?:go|drive|move|explore)\b", text))


def _is_complete(words):
    text = " ".join(words)
    return bool(words) and (bool(_STOP.match(text) or _RESUME.match(text) or _QUERY_START.match(text))
                            or any(x in _MOTION_VERBS for x in words))


def _is_bare_reference(words):
    """'the red one', 'the one near the container': an answer, not a command."""
    return not any(x in _MOTION_VERBS for x in words) and parse_reference(words) is not None


def _without_side_words(w):
    """Words for the object reference: side phrases ("the left side of") are not robot-relative filters."""
    text = " ".join(w)
    for pattern, _ in _SIDE_PATTERNS:
        text = pattern.sub(" ", text)
    return text.split()


def _side_of(text):
    for pattern, side in _SIDE_PATTERNS:
        m = pattern.search(text)
        if m:
            if side is None:
                return SIDE_WORDS.get(m.group(1), m.group(1))
            if side == "back" and re.search(r"\bbehind (?:you|me|us)\b", text) and \
                    not re.search(r"\bbehind (?:the|it|that|this|a)\b", text):
                continue
            if side == "front" and re.search(r"\bin front of (?:you|me|us)\b", text) and \
                    not re.search(r"\bfront of (?:the|it|that|this|a)\b", text):
                continue
            return side
    return None


def _impossible_side(text, w):
    m = re.search(r"\b(under|underneath|beneath|below|above|over|on top of|top of|onto|inside|into|through|"
                  r"bottom of|on the roof of|roof of|up on|in|on)\b (?:the|it|that|this|a|its)\b", text)
    if m and not re.search(r"\bin (?:front|room|region|area)\b", text[m.start():m.start() + 12]):
        return m.group(1)
    return None


def _direction_of(w):
    text = " ".join(w)
    if re.search(r"\bback up\b|\bbackup\b|\breverse\b|\bbackwards?\b", text):
        return "back"
    if re.search(r"\b(?:of|side)\b", text) and re.search(r"\b(?:left|right|front)\b", text) and parse_reference(w):
        return None
    for x in w:
        if x in DIRECTION_WORDS and not (x == "back" and not _has_distance(w) and not re.search(
                r"\b(?:move|drive|step|roll|reverse|go back a|back off)\b", text)):
            return DIRECTION_WORDS[x]
    return None


def _has_distance(w):
    return _distance_of(w, None)[0] is not None or bool(_SMALL.search(" ".join(w)))


def _distance_of(w, default):
    """(metres, said) from the words: "2 m", "two metres", "1.5", "half a metre", "a bit" (default); when no
    distance is said, the default; (None, reason) for a distance that cannot be read."""
    for i in range(len(w)):
        value, n = parse_number(w, i)
        if value is None:
            continue
        if w[i] in ("a", "an") and (i + 1 >= len(w) or w[i + 1] not in UNIT_WORDS):
            continue
        unit = w[i + n] if i + n < len(w) else ""
        if unit in UNIT_WORDS:
            return value * UNIT_WORDS[unit], ""
        if re.fullmatch(r"\d+(?:\.\d+)?", w[i]) or unit in ("", "and", "then", "please"):
            return value, ""
    if _SMALL.search(" ".join(w)):
        return default, "a bit"
    return default, "" if default is not None else "no distance"


def _go_here(point):
    x, y = float(point[0]), float(point[1])
    if not (math.isfinite(x) and math.isfinite(y)):
        return _Refuse("the point you showed me is not on the map")
    return _Task("go_here", [_num(x), _num(y)], "I will go to the point you showed me.")


def _unknown_noun(w):
    """A noun the robot does not know in a command ("go to the gazebo"): after an article or 'to'."""
    for i, x in enumerate(w[1:], 1):
        if w[i - 1] in ("the", "a", "an", "that", "this", "to") and x not in KNOWN_WORDS:
            return x
        if x in OTHER_THINGS:
            return x
    return ""


def _not_understood(w):
    unknown = [x for x in w if x not in KNOWN_WORDS and not is_english_word(x)]
    if unknown and len(unknown) * 2 >= len(w):
        return f"I did not understand '{' '.join(w[:8])}'"
    return "that is not something I can do: " + _CAN_DO


def _num(x):
    """Metres and coordinates as task arguments: '2.0', '12.5', '-3.25'."""
    return repr(round(float(x), 2))


def _a(word):
    return "an" if word[:1] in "aeiou" else "a"
