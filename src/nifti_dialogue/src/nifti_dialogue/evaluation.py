"""Scoring the understanding on a labelled set (test/data/dialogue_cases.yaml, dialogue_heldout.yaml).

ROS-free. A set is YAML: `kbs` (name -> KB in the interpret tool's JSON format) and `cases`, each with `kb`,
`utterance` (+ `point`, `selected`) or `turns` (a conversation; the last turn is scored) and `expect`
(kind, and task + arguments, tasks, control or query). Intent is right when the kind and the task, control
or query name match; grounding is right when, with the intent right, the arguments (objects, regions,
points, distances; numbers compared within 0.01) match too. Clarifications and refusals have no grounding.
"""
import time
from dataclasses import dataclass, field
from typing import List

import yaml

from .kb import Knowledge
from .understanding import Conversation

__all__ = ["load_set", "score_set", "Score"]


def load_set(path):
    with open(path, encoding="utf-8") as f:
        data = yaml.safe_load(f)
    kbs = {name: Knowledge.from_json(kb) for name, kb in data["kbs"].items()}
    return kbs, data["cases"]


@dataclass
class Score:
    cases: int = 0
    intent_right: int = 0
    grounded: int = 0          # cases with something to ground whose intent was right
    grounding_right: int = 0
    ms: List[float] = field(default_factory=list)
    failures: List[dict] = field(default_factory=list)

    @property
    def intent_accuracy(self):
        return self.intent_right / self.cases if self.cases else 0.0

    @property
    def grounding_accuracy(self):
        return self.grounding_right / self.grounded if self.grounded else 1.0


def _turns(case):
    if "turns" in case:
        return case["turns"]
    return [{"utterance": case.get("utterance", ""), "point": case.get("point"), "selected": case.get("selected")}]


def _intent(result):
    kind = result.get("kind")
    name = {"task": result.get("task"), "control": result.get("control"), "query": result.get("query")}.get(kind)
    if kind == "sequence":
        name = tuple(t["task"] for t in result.get("tasks") or [])
    return kind, name


def _same_argument(a, b):
    a, b = str(a), str(b)
    try:
        return abs(float(a) - float(b)) <= 0.01
    except ValueError:
        return a.strip().lower() == b.strip().lower()


def _same_arguments(got, want):
    return got is not None and len(got) == len(want) and all(_same_argument(a, b) for a, b in zip(got, want))


def _grounding(result, expect):
    """None when the case has nothing to ground, else whether the grounding is right."""
    if expect["kind"] == "task" and "arguments" in expect and expect["arguments"]:
        return _same_arguments(result.get("arguments"), expect["arguments"])
    if expect["kind"] == "sequence" and any(t.get("arguments") for t in expect.get("tasks", [])):
        got = result.get("tasks") or []
        return len(got) == len(expect["tasks"]) and all(
            _same_arguments(g.get("arguments"), w.get("arguments", [])) for g, w in zip(got, expect["tasks"]))
    return None


def score_set(kbs, cases, params=None):
    score = Score()
    for case in cases:
        kb = kbs[case["kb"]]
        conversation = Conversation(params)
        result = None
        for turn in _turns(case):
            point = turn.get("point")
            start = time.perf_counter()
            result = conversation.interpret(turn.get("utterance", ""), kb, tuple(point) if point else None,
                                            turn.get("selected")).to_json()
            score.ms.append((time.perf_counter() - start) * 1000.0)
        expect = case["expect"]
        want = _intent(dict(expect, tasks=expect.get("tasks")))
        score.cases += 1
        intent_ok = _intent(result) == want
        grounding = _grounding(result, expect) if intent_ok else None
        score.intent_right += intent_ok
        if grounding is not None:
            score.grounded += 1
            score.grounding_right += grounding
        if not intent_ok or grounding is False:
            score.failures.append({"case": case, "got": result})
    return score
