"""Referring expressions: parse the words that name an object ("the second red car near the container",
"the closest one", "it") and resolve them against the knowledge base.

ROS-free. `parse_reference(words)` gives a `Reference` (or None when the words name no object); `resolve`
gives one object, several candidates (ambiguous: the dialogue asks back), or a refusal the operator
understands.
"""
import math
import re
from dataclasses import dataclass, field
from typing import List, Optional

from . import describe
from .lexicon import (COLOR_SYNONYMS, COLORS, NUMBER_WORDS, OBJECT_TYPES, ORDINAL_WORDS, OTHER_THINGS, REGION_WORDS,
                      TYPE_WORDS, UNIT_WORDS, parse_number)

__all__ = ["Reference", "Resolution", "parse_reference", "resolve", "find_region", "describe_candidates",
           "ANCHOR_WORDS"]

PRONOUNS = ("it", "that", "this", "them", "one", "ones")
SELECTED_PHRASES = ("the selected one", "the selected object", "the one i selected", "the one i clicked",
                    "the object i selected", "the marked object", "the highlighted object", "what i selected")
ANCHOR_WORDS = ("near", "beside", "by", "next to", "close to", "closest to", "nearest to", "nearest", "closest",
                "nearby", "around", "besides", "alongside", "beyond", "past")
_ROBOT_WORDS = ("you", "me", "yourself", "the robot", "us")
_SUPERLATIVES = {"closest": "closest", "nearest": "closest", "farthest": "farthest", "furthest": "farthest"}
_ROBOT_SIDE = [(re.compile(r"\b(?:on|to|at) (?:your|my|the|our) (left|right)(?: hand side| side)?\b(?! of)"), None),
               (re.compile(r"\b(?:in front of|ahead of) (?:you|me|us)\b"), "ahead"),
               (re.compile(r"\bbehind (?:you|me|us)\b"), "behind"),
               (re.compile(r"\bthat is ahead\b|\bahead\b$"), "ahead")]
_NUMBER_START = re.compile(r"^\d")


@dataclass
class Reference:
    """What an expression says of the object it names; empty fields say nothing."""

    type: Optional[str] = None        # canonical type (car, container); None: any type
    type_word: str = ""               # the word said: "vehicle", "one", ...
    unknown_type: str = ""            # a thing the robot does not detect ("tree")
    color: str = ""
    ordinal: Optional[int] = None     # 1-based; -1 = last
    superlative: str = ""             # closest / farthest (to the robot, or to the anchor)
    robot_side: str = ""              # left / right / ahead / behind, in the robot's frame
    region: Optional[int] = None      # "in room 5"
    region_word: str = ""
    anchor: Optional["Reference"] = None   # "near the container"
    anchor_robot: bool = False        # "near you"
    anchor_region: Optional[int] = None
    pronoun: bool = False             # it, that one: the last mentioned or the selected object
    selected: bool = False            # "the selected one"
    object_id: str = ""               # said by id: "car_2", "car number two"

    @property
    def narrowing(self):
        """True when the expression says more than the type."""
        return bool(self.color or self.ordinal or self.superlative or self.robot_side or self.region is not None
                    or self.anchor or self.anchor_robot or self.anchor_region is not None or self.object_id)


@dataclass
class Resolution:
    object: Optional[object] = None            # kb.Obj when resolved
    candidates: List[object] = field(default_factory=list)  # ambiguous: the dialogue asks which one
    refusal: str = ""                          # why nothing can be meant


def find_region(words, kb=None):
    """A region named by number ("room 5", "area twelve", "region number 3"): (id or None, word, span)."""
    for i, w in enumerate(words):
        if w in REGION_WORDS:
            j = i + 1
            if j < len(words) and words[j] in ("number", "no", "nr"):
                j += 1
            value, n = parse_number(words, j)
            if value is not None and n and value.is_integer() and words[j] not in ("a", "an"):
                return int(value), w, (i, j + n)
    return None, "", None


def parse_reference(words):
    """The object reference in a clause's words, or None when they name no object."""
    text = " ".join(words)
    ref = Reference()
    found = False
    for phrase in SELECTED_PHRASES:
        if re.search(r"\b%s\b" % phrase, text):
            ref.selected = ref.pronoun = found = True
            text = text.replace(phrase, " ")
    for pattern, side in _ROBOT_SIDE:
        m = pattern.search(text)
        if m:
            ref.robot_side = side or m.group(1)
            text = text[:m.start()] + " " + text[m.end():]
    words = text.split()

    # "near / next to / closest to X": X is the anchor; the words before it name the object.
    anchor_at = None
    for i, w in enumerate(words):
        two = " ".join(words[i:i + 2])
        if two in ANCHOR_WORDS or (w in ANCHOR_WORDS and w not in ("closest", "nearest")):
            head_before = any(_type_of(x)[0] or x in ("one", "ones") for x in words[:i])
            if w in ("closest", "nearest") and not (head_before and i + 1 < len(words) and words[i + 1] == "to"):
                continue
            if w == "by" and not head_before:
                continue
            anchor_at = (i, i + (2 if two in ANCHOR_WORDS and " " in two else 1))
            break
    if anchor_at is not None:
        rest = words[anchor_at[1]:]
        head, tail = words[:anchor_at[0]], " ".join(rest)
        if words[anchor_at[0]] in ("closest", "nearest"):
            ref.superlative = "closest"
        if any(re.search(r"\b%s\b" % r, tail) for r in _ROBOT_WORDS) and not parse_reference(rest):
            ref.anchor_robot = True
        else:
            region, _, _ = find_region(rest)
            if region is not None and not any(_type_of(x)[0] for x in rest):
                ref.anchor_region = region
            else:
                ref.anchor = parse_reference(rest)
        words = head
        found = found or ref.anchor is not None

    region, region_word, span = find_region(words)
    if span is not None and span[0] > 0 and words[span[0] - 1] in ("in", "inside", "within", "from", "of", "at"):
        ref.region, ref.region_word = region, region_word
        words = words[:span[0] - 1] + words[span[1]:]

    for i, w in enumerate(words):
        canonical, known = _type_of(w)
        if known and not ref.type_word:
            ref.type, ref.type_word = canonical, w
            found = True
            value, n = parse_number(words, i + 1 + (1 if i + 1 < len(words) and words[i + 1] == "number" else 0))
            if value is not None and n and canonical and value.is_integer() and words[i + 1] not in ("a", "an"):
                ref.object_id = f"{canonical}_{int(value)}"
        elif re.fullmatch(r"[a-z]+_\d+", w):
            ref.object_id, found = w, True
        elif w in OTHER_THINGS and not ref.type_word:
            ref.unknown_type, found = w, True
        elif w in COLORS or w in COLOR_SYNONYMS:
            ref.color = COLOR_SYNONYMS.get(w, w)
        elif w in ORDINAL_WORDS and not (i + 1 < len(words) and words[i + 1] in ("of", "time")):
            ref.ordinal = ORDINAL_WORDS[w]
        elif w in _SUPERLATIVES:
            ref.superlative = _SUPERLATIVES[w]
        elif w in PRONOUNS and not ref.type_word:
            if w in ("that", "this") and i + 1 < len(words) and words[i + 1] not in ("one", "object", "thing"):
                continue  # "that point", "this place": not an object
            if w == "one" and (i + 1 < len(words) and (words[i + 1] in UNIT_WORDS or words[i + 1:i + 3] == ["and", "a"]
                                                       or words[i + 1] == "point")
                               or i > 0 and (words[i - 1] in NUMBER_WORDS or words[i - 1].isdigit()
                                             or words[i - 1] in REGION_WORDS)):
                continue  # "one metre", "thirty one", "room one": a number
            ref.pronoun, ref.type_word = w not in ("one", "ones") or not (ref.color or ref.ordinal or
                                                                          ref.superlative), w
            found = True
    if ref.type_word in ("one", "ones") and (ref.color or ref.ordinal or ref.superlative or ref.robot_side
                                             or ref.region is not None or ref.anchor):
        ref.pronoun = False
    if (ref.color or ref.ordinal or ref.superlative or ref.robot_side) and not found:
        found = bool(ref.color or ref.ordinal or ref.superlative)
    return ref if found else None


def _type_of(word):
    """(canonical type or None, is a type word)."""
    if word in TYPE_WORDS:
        return TYPE_WORDS[word], True
    return None, False


def resolve(ref, kb, last=None, selected=None, among=None):
    """The object `ref` names in `kb`. `last`: id of the last mentioned object (for "it"); `selected`: id of
    the object selected in the interface; `among`: restrict to these candidates (answering a clarification)."""
    if ref.unknown_type:
        return Resolution(refusal=f"I cannot recognise {describe.plural(ref.unknown_type)}: I detect only "
                                  f"{' and '.join(t + 's' for t in OBJECT_TYPES)}")
    if ref.object_id:
        obj = kb.object(ref.object_id)
        if obj is not None:
            return Resolution(object=obj)
        if not ref.type:
            return Resolution(refusal=f"I know no object called {ref.object_id}")
    if ref.pronoun and not ref.narrowing:
        for oid in (selected, last):  # the object selected in the interface first, then the last mentioned
            obj = kb.object(oid) if oid else None
            if obj is not None and (ref.type is None or obj.type == ref.type):
                return Resolution(object=obj)
        if among:
            return Resolution(candidates=list(among)) if len(among) > 1 else Resolution(object=among[0])
        if not kb.objects:
            return Resolution(refusal="I have not found any object yet")
        if len(kb.objects) == 1:
            return Resolution(object=kb.objects[0])
        return Resolution(candidates=list(kb.objects))

    pool = list(among) if among else list(kb.objects)
    what = ref.type or "object"
    if ref.type:
        pool = [o for o in pool if o.type == ref.type]
        if not pool:
            return Resolution(refusal=f"I have not seen any {ref.type} yet" if not among else
                              f"none of them is a {ref.type}")
    elif not pool:
        return Resolution(refusal="I have not found any object yet")
    if ref.color:
        coloured = [o for o in pool if o.color == ref.color]
        if not coloured:
            seen = sorted({o.color for o in pool if o.color})
            if not seen:
                return Resolution(refusal=f"I cannot tell the colour of the {describe.plural(what)} I have seen; "
                                          "say which one by its place or the order I found it")
            have = f"; the {describe.plural(what)} I have seen are {_or_words(seen)}" if seen else ""
            return Resolution(refusal=f"I have not seen a {ref.color} {what}{have}")
        pool = coloured
    if ref.region is not None:
        if kb.region(ref.region) is None:
            return Resolution(refusal=f"there is no {ref.region_word or 'region'} {ref.region}")
        inside = [o for o in pool if o.region == ref.region]
        if not inside:
            return Resolution(refusal=f"I have not seen a {what} in {ref.region_word or 'region'} {ref.region}")
        pool = inside
    if ref.robot_side:
        if kb.robot is None:
            return Resolution(refusal="I do not know where I am, so I cannot tell what is on my "
                                      f"{ref.robot_side}")
        pool_side = [o for o in pool if _on_robot_side(kb.robot, o, ref.robot_side)]
        if not pool_side:
            return Resolution(refusal=f"I see no {what} {_side_words(ref.robot_side)}")
        pool = pool_side
    if ref.ordinal is not None:
        ordered = sorted(pool, key=lambda o: o.order)
        if ref.ordinal == -1:
            return Resolution(object=ordered[-1])
        if ref.ordinal > len(ordered):
            return Resolution(refusal=f"I have seen only {describe.count_phrase(len(ordered), what)}")
        return Resolution(object=ordered[ref.ordinal - 1])

    anchor_xy, anchor_obj = None, None
    if ref.anchor is not None:
        anchored = resolve(ref.anchor, kb, last, selected)
        if anchored.refusal:
            return anchored
        if anchored.object is None:
            anchor_obj = None
            near = [o for o in pool if o not in anchored.candidates]
            if near:
                pairs = [(min(math.hypot(o.x - a.x, o.y - a.y) for a in anchored.candidates), o) for o in near]
                return Resolution(object=min(pairs, key=lambda p: p[0])[1])
        else:
            anchor_obj = anchored.object
            anchor_xy = (anchor_obj.x, anchor_obj.y)
    elif ref.anchor_region is not None:
        region = kb.region(ref.anchor_region)
        if region is None:
            return Resolution(refusal=f"there is no region {ref.anchor_region}")
        anchor_xy = (region.x, region.y)
    elif ref.anchor_robot or ref.superlative:
        if kb.robot is None:
            return Resolution(refusal="I do not know where I am, so I cannot tell which one is closest")
        anchor_xy = (kb.robot.x, kb.robot.y)
    if anchor_xy is not None:
        pool = [o for o in pool if o is not anchor_obj] or pool
        key = lambda o: math.hypot(o.x - anchor_xy[0], o.y - anchor_xy[1])  # noqa: E731
        return Resolution(object=max(pool, key=key) if ref.superlative == "farthest" else min(pool, key=key))

    if len(pool) == 1:
        return Resolution(object=pool[0])
    chosen = next((o for o in pool if o.id == selected), None)
    if chosen is None and ref.pronoun:
        chosen = next((o for o in pool if o.id == last), None)
    if chosen is not None:
        return Resolution(object=chosen)
    return Resolution(candidates=sorted(pool, key=lambda o: o.order))


def describe_candidates(candidates):
    """How to tell the candidates apart, for the question back: "the red one or the blue one"."""
    colors = [o.color for o in candidates]
    if all(colors) and len(set(colors)) == len(colors):
        options = [f"the {c} one" for c in colors]
    else:
        ordinal = {1: "first", 2: "second", 3: "third", 4: "fourth", 5: "fifth", 6: "sixth"}
        options = []
        for i, o in enumerate(candidates):
            where = f" in region {o.region}" if o.region is not None else ""
            options.append(f"the {ordinal.get(i + 1, str(i + 1) + 'th')} one{where}")
    return _or_words(options)


def _on_robot_side(robot, obj, side):
    ahead, left = robot.local(obj.x, obj.y)
    return {"left": left > 0.0, "right": left < 0.0, "ahead": ahead > 0.0, "behind": ahead < 0.0}[side]


def _side_words(side):
    return {"left": "on my left", "right": "on my right", "ahead": "ahead of me", "behind": "behind me"}[side]


def _or_words(options):
    return describe.join_words(options, "or")
