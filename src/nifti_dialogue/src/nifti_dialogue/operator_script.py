"""An operator script (ROS-free): the operator's part of a mission, turn by turn, each sent when its trigger holds.

A script is YAML: a list `turns`, each with `say` (what the operator says) and one trigger:

- `at: S`: at S seconds of mission time (from the script's start);
- `after_report: TYPE`: once the robot has reported a new object of TYPE (the first such turn waits for the
  first report of TYPE, the second for the second, ...);
- `when_idle: true`: once the robot is idle (no plan running or queued) after the previous turn was answered.

Optional: `delay: S` (seconds more after the trigger holds), `point: [x, y]` (a click in the map frame),
`selected: ID` (an object selected in the interface), `skip_when_idle: true` (with `at` or `after_report`: the
turn is left out when the robot falls idle before its trigger holds, as an operator waiting for a car report
that never comes moves on once the robot has finished). Turns are played in order: a turn's trigger is looked at
only once the previous turn has been sent and answered. The script is done when its last turn is sent and
answered and the robot is idle.
"""
import math
from dataclasses import dataclass, field
from typing import List, Optional, Sequence

import yaml

__all__ = ["ScriptError", "ScriptPlayer", "ScriptTurn", "load_script", "parse_script"]

MAX_TURN_TEXT = 300   # the dialogue's own limit for one utterance


class ScriptError(ValueError):
    """A malformed operator script; the message names the turn and what is wrong."""


@dataclass(frozen=True)
class ScriptTurn:
    say: str
    at: Optional[float] = None
    after_report: Optional[str] = None
    when_idle: bool = False
    delay: float = 0.0
    point: Optional[tuple] = None
    selected: str = ""
    skip_when_idle: bool = False

    @property
    def trigger(self) -> str:
        if self.at is not None:
            return "at %.1f s" % self.at
        if self.after_report:
            return "after a %s report" % self.after_report
        return "when idle"


def _number(value, what):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value < 0:
        raise ScriptError("%s must be a number >= 0, got %r" % (what, value))
    return float(value)


def _turn(index, entry) -> ScriptTurn:
    where = "turn %d" % (index + 1)
    if not isinstance(entry, dict):
        raise ScriptError("%s: a mapping with `say` and a trigger expected, got %r" % (where, entry))
    unknown = set(entry) - {"say", "at", "after_report", "when_idle", "delay", "point", "selected", "skip_when_idle"}
    if unknown:
        raise ScriptError("%s: unknown keys %s" % (where, ", ".join(sorted(map(str, unknown)))))
    say = entry.get("say")
    if not isinstance(say, str) or not say.strip() or len(say) > MAX_TURN_TEXT:
        raise ScriptError("%s: `say` must be a non-empty text of at most %d characters" % (where, MAX_TURN_TEXT))
    triggers = [k for k in ("at", "after_report", "when_idle") if entry.get(k) is not None and entry[k] is not False]
    if len(triggers) != 1:
        raise ScriptError("%s: exactly one trigger (at, after_report, when_idle) expected, got %s"
                          % (where, ", ".join(triggers) or "none"))
    at = _number(entry["at"], where + ": `at`") if "at" in triggers else None
    after = entry.get("after_report")
    if "after_report" in triggers and (not isinstance(after, str) or not after.strip().isidentifier()):
        raise ScriptError("%s: `after_report` must be an object type such as car, got %r" % (where, after))
    if "when_idle" in triggers and entry["when_idle"] is not True:
        raise ScriptError("%s: `when_idle` must be true, got %r" % (where, entry["when_idle"]))
    point = entry.get("point")
    if point is not None:
        if (not isinstance(point, (list, tuple)) or len(point) != 2
                or not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in point)):
            raise ScriptError("%s: `point` must be [x, y] in metres, got %r" % (where, point))
        point = (float(point[0]), float(point[1]))
    selected = entry.get("selected", "")
    if not isinstance(selected, str):
        raise ScriptError("%s: `selected` must be an object id, got %r" % (where, selected))
    skip = entry.get("skip_when_idle", False)
    if not isinstance(skip, bool) or (skip and "when_idle" in triggers):
        raise ScriptError("%s: `skip_when_idle` must be true or false, and goes with `at` or `after_report`, got %r"
                          % (where, skip))
    return ScriptTurn(say=say.strip(), at=at, after_report=after.strip() if "after_report" in triggers else None,
                      when_idle="when_idle" in triggers, delay=_number(entry.get("delay", 0.0), where + ": `delay`"),
                      point=point, selected=selected, skip_when_idle=skip)


def parse_script(text) -> List[ScriptTurn]:
    """The turns of a script given as YAML text; ScriptError when it is malformed."""
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as error:
        raise ScriptError("not YAML: %s" % error) from None
    if not isinstance(data, dict) or not isinstance(data.get("turns"), list) or not data["turns"]:
        raise ScriptError("a script is a mapping with a non-empty list `turns`")
    return [_turn(i, entry) for i, entry in enumerate(data["turns"])]


def load_script(path) -> List[ScriptTurn]:
    with open(path, encoding="utf-8") as f:
        return parse_script(f.read())


@dataclass
class ScriptPlayer:
    """Plays the turns: tell it what happens (`answered`, `reported`), ask `next_turn(now, idle)`.

    `idle_settle` s: how long the robot must have been idle, after the previous turn was answered, before a
    `when_idle` turn (or the end) counts it as idle; a task just posted may take a moment to show as running."""
    turns: Sequence[ScriptTurn]
    idle_settle: float = 2.0
    sent: int = 0
    awaiting_answer: bool = False
    reports: dict = field(default_factory=dict)       # type -> reports so far
    skipped: list = field(default_factory=list)       # indices of turns left out (skip_when_idle)
    start: Optional[float] = None
    _ready_since: Optional[float] = None   # when the current turn's trigger first held
    _idle_since: Optional[float] = None

    def reported(self, object_type):
        self.reports[object_type] = self.reports.get(object_type, 0) + 1

    def answered(self):
        """The robot answered the last turn sent (any reply: an answer, a question back, a refusal)."""
        if self.awaiting_answer:
            self.awaiting_answer, self._idle_since = False, None

    def _idle(self, now, idle):
        """Idle for idle_settle s, counted from the answer to the last turn at the earliest."""
        if not idle or self.awaiting_answer:
            self._idle_since = None
            return False
        if self._idle_since is None:
            self._idle_since = now
        return now - self._idle_since >= self.idle_settle

    def _holds(self, turn, now, idle_now):
        if turn.at is not None:
            return now - self.start >= turn.at
        if turn.after_report:
            needed = sum(1 for t in self.turns[:self.sent + 1] if t.after_report == turn.after_report)
            return self.reports.get(turn.after_report, 0) >= needed
        return idle_now

    def next_turn(self, now, idle) -> Optional[ScriptTurn]:
        """The turn to send now, or None. `idle`: no plan running or queued."""
        if self.start is None:
            self.start = now
        idle_now = self._idle(now, idle)
        if self.sent >= len(self.turns) or self.awaiting_answer:
            return None
        turn = self.turns[self.sent]
        while not self._holds(turn, now, idle_now) and turn.skip_when_idle and idle_now:
            self.skipped.append(self.sent)
            self.sent += 1
            if self.sent >= len(self.turns):
                return None
            turn = self.turns[self.sent]
        if not self._holds(turn, now, idle_now):
            self._ready_since = None
            return None
        if self._ready_since is None:
            self._ready_since = now
        if now - self._ready_since < turn.delay:
            return None
        self.sent += 1
        self.awaiting_answer, self._ready_since, self._idle_since = True, None, None
        return turn

    def done(self, now, idle) -> bool:
        """Every turn sent and answered, and the robot idle since (idle_settle)."""
        return self.sent >= len(self.turns) and self._idle(now, idle)

    @property
    def waiting_for(self) -> str:
        if self.awaiting_answer:
            return "the robot's answer to turn %d" % self.sent
        if self.sent >= len(self.turns):
            return "the robot to finish"
        turn = self.turns[self.sent]
        return "turn %d (%s): %r" % (self.sent + 1, turn.trigger, turn.say)
