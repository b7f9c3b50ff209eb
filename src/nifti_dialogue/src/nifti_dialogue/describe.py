"""Short English phrases for what the robot says: distances, directions, objects, places and tasks.

ROS-free. Everything here is spoken, so numbers of metres are words ("two and a half metres"); region ids
stay digits ("region 4"), which espeak-ng reads as words. Objects are named so that the operator can tell
them apart among the objects the knowledge holds: "the container" when it is the only one, else "the red
car", else "the second red car" (in the order found, as `referring` resolves it).
"""
import math
import re
from dataclasses import replace

from .lexicon import number_words

__all__ = ["spoken_distance", "compass", "object_phrase", "object_name", "spoken_id", "relative_phrase",
           "location_phrase", "where_sentence", "robot_sentence", "plan_phrase", "side_phrase",
           "plural", "count_phrase", "join_words", "sentence", "RELATE_WITHIN", "NEXT_TO"]

RELATE_WITHIN = 15.0
"""m: an object is placed relative to the nearest other object within this distance, else to the start."""
NEXT_TO = 0.75
"""m: closer than this, a place is "next to" its anchor rather than some metres in some direction."""

_COMPASS = ("east", "north-east", "north", "north-west", "west", "south-west", "south", "south-east")
_ORDINALS = ("first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth", "ninth", "tenth")
_SIDES = {"back": "behind", "front": "to the front of", "left": "to the left side of",
          "right": "to the right side of"}
_MOVES = {"forward": "forward", "back": "back", "left": "to the left", "right": "to the right"}
_CRITERIA = {"capacity": "along the widest passages", "distance": "by the shortest way"}


# --- numbers and directions ---------------------------------------------------------------------------------
def spoken_distance(metres) -> str:
    """A distance in words: to the half metre under 10 m, to the metre above (kilometres from 1000 m);
    under a quarter of a metre in centimetres."""
    d = abs(float(metres))
    if not math.isfinite(d):
        raise ValueError(f"a distance must be finite, got {metres!r}")
    if d < 0.05:
        return "a few centimetres"
    if d < 0.25:
        return f"{number_words(_round_half_up(d * 10) * 10)} centimetres"
    if d < 9.75:
        halves = _round_half_up(d * 2)
        whole, half = divmod(halves, 2)
        if whole == 0:
            return "half a metre"
        if half:
            return f"{number_words(whole)} and a half metres"
        return "one metre" if whole == 1 else f"{number_words(whole)} metres"
    whole = _round_half_up(d)
    if whole < 1000:
        return f"{number_words(whole)} metres"
    km = _round_half_up(d / 1000.0)
    return "one kilometre" if km == 1 else f"{number_words(min(km, 999))} kilometres"


def compass(dx, dy) -> str:
    """8-point compass word of a map-frame vector (x east, y north); empty for a zero vector."""
    if math.hypot(dx, dy) < 1e-9:
        return ""
    sector = _round_half_up(math.degrees(math.atan2(dy, dx)) / 45.0) % 8
    return _COMPASS[sector]


def _round_half_up(x):
    return int(math.floor(x + 0.5))


# --- objects ------------------------------------------------------------------------------------------------
def object_phrase(obj, article="a") -> str:
    """"a red car", "an orange car", "the blue container", "a container" (no colour); article "" for none."""
    words = " ".join(w for w in (obj.color, obj.type.replace("_", " ")) if w)
    if article in ("a", "an"):
        article = "an" if words[:1].lower() in "aeiou" and words else "a"
    return f"{article} {words}" if article else words


def spoken_id(object_id) -> str:
    """An object id as words: "car_1" -> "car one"."""
    parts = [p for p in re.split(r"[_\s]+|(?<=[a-zA-Z])(?=\d)", str(object_id)) if p]
    return " ".join(number_words(int(p)) if p.isdigit() and int(p) < 1000 else p for p in parts)


def object_name(obj, kb=None, among=None, brief=False) -> str:
    """The definite phrase that tells `obj` (an Obj or an object id) apart from the other objects known
    (`among`, default kb.objects): "the red car", "the second red car" when two red cars are known; brief:
    "the container" when it is the only container. An id the knowledge lacks is spoken ("car one")."""
    if isinstance(obj, str):
        known = kb.object(obj) if kb is not None else None
        if known is None:
            return spoken_id(obj)
        obj = known
    pool = list(among if among is not None else (kb.objects if kb is not None else []))
    known = next((o for o in pool if o.id == obj.id), None)
    if known is not None and known.order != obj.order:
        obj = replace(obj, order=known.order)  # the rank in the order found, as the knowledge has it
    objects = [o for o in pool if o.id != obj.id] + [obj]
    same_type = [o for o in objects if o.type == obj.type]
    if len(same_type) == 1 and brief:
        return f"the {obj.type.replace('_', ' ')}"
    same = sorted((o for o in same_type if o.color == obj.color), key=lambda o: (o.order, o.id))
    if len(same) == 1:
        return object_phrase(obj, "the")
    rank = [o.id for o in same].index(obj.id)
    if rank < len(_ORDINALS):
        return f"the {_ORDINALS[rank]} {object_phrase(obj, '')}"
    return spoken_id(obj.id)


# --- places -------------------------------------------------------------------------------------------------
def _anchor(obj, kb):
    """(phrase, anchor kind) placing obj relative to the nearest other object within RELATE_WITHIN, else the
    start region's centre, else the robot; ("", "") with nothing to relate to."""
    others = [o for o in kb.objects if o.id != obj.id]
    if others:
        nearest = min(others, key=lambda o: math.hypot(o.x - obj.x, o.y - obj.y))
        d = math.hypot(nearest.x - obj.x, nearest.y - obj.y)
        if d <= RELATE_WITHIN:
            return _offset(obj.x - nearest.x, obj.y - nearest.y, object_name(nearest, kb, brief=True)), "object"
    start = kb.region(kb.start_region) if kb.start_region is not None else None
    if start is not None:
        dx, dy = obj.x - start.x, obj.y - start.y
        if math.hypot(dx, dy) < NEXT_TO:
            return "at the start", "start"
        return _offset(dx, dy, "the start"), "start"
    if kb.robot is not None:
        return _robot_offset(obj, kb.robot), "robot"
    return "", ""


def _offset(dx, dy, anchor):
    d = math.hypot(dx, dy)
    if d < NEXT_TO:
        return f"next to {anchor}"
    return f"{spoken_distance(d)} {compass(dx, dy)} of {anchor}"


def _robot_offset(obj, robot):
    """"eight metres ahead of me on the left", "three metres to my right", "right next to me"."""
    ahead, left = robot.local(obj.x, obj.y)
    d = math.hypot(ahead, left)
    if d < NEXT_TO:
        return "right next to me"
    bearing = math.degrees(math.atan2(left, ahead))
    side = "left" if bearing > 0 else "right"
    b = abs(bearing)
    if b <= 22.5:
        where = "ahead of me"
    elif b <= 67.5:
        where = f"ahead of me on the {side}"
    elif b <= 112.5:
        where = f"to my {side}"
    elif b <= 157.5:
        where = f"behind me on the {side}"
    else:
        where = "behind me"
    return f"{spoken_distance(d)} {where}"


def relative_phrase(obj, kb) -> str:
    """Where obj is relative to the nearest other object ("two metres east of the container"), or, with none
    within RELATE_WITHIN, to the start ("twenty metres north of the start") or to the robot ("eight metres
    ahead of me"); empty when there is nothing to relate to."""
    return _anchor(obj, kb)[0]


def _region_id(obj, kb):
    if obj.region is not None:
        return obj.region
    return kb.region_of(obj.x, obj.y)


def location_phrase(obj, kb) -> str:
    """"in region 4, two metres east of the container"; either part alone when the other is unknown."""
    region = _region_id(obj, kb)
    parts = ([f"in region {region}"] if region is not None else []) + [p for p in [relative_phrase(obj, kb)] if p]
    return ", ".join(parts)


def where_sentence(obj, kb) -> str:
    """"The red car is in region 4, two metres east of the container, and eight metres ahead of me on the
    left." (the robot clause when the pose is known and the place is not already told relative to the robot)."""
    subject = _capital(object_name(obj, kb))
    region = _region_id(obj, kb)
    relation, anchor = _anchor(obj, kb)
    parts = ([f"in region {region}"] if region is not None else []) + ([relation] if relation else [])
    if not parts:
        return f"{subject} is {_offset(obj.x, obj.y, 'the map origin')}."
    sentence = f"{subject} is {', '.join(parts)}"
    if kb.robot is not None and anchor != "robot" and not (anchor == "start" and _near_start(kb.robot, kb)):
        sentence += f", and {_robot_offset(obj, kb.robot)}"
    return sentence + "."


def _near_start(robot, kb):
    start = kb.region(kb.start_region)
    return start is not None and robot.distance(start.x, start.y) < 1.0  # "of the start" says it already


def robot_sentence(kb) -> str:
    """"I am in region 3, about two metres from its centre, facing north."; says so when the pose is unknown."""
    robot = kb.robot
    if robot is None:
        return "I do not know where I am right now."
    facing = f"facing {compass(math.cos(robot.yaw), math.sin(robot.yaw))}"
    region = kb.region(robot.region) if robot.region is not None else None
    if region is None and kb.regions:
        region = kb.region(kb.region_of(robot.x, robot.y))
    if region is not None:
        d = robot.distance(region.x, region.y)
        centre = "near its centre" if d < NEXT_TO else f"about {spoken_distance(d)} from its centre"
        return f"I am in region {region.id}, {centre}, {facing}."
    if robot.region is not None:
        return f"I am in region {robot.region}, {facing}."
    start = kb.region(kb.start_region) if kb.start_region is not None else None
    if start is not None:
        dx, dy = robot.x - start.x, robot.y - start.y
        place = "at the start" if math.hypot(dx, dy) < NEXT_TO else _offset(dx, dy, "the start")
        return f"I am {place}, {facing}."
    return f"I do not know which region I am in yet; I am {facing}."


def _capital(text):
    return text[:1].upper() + text[1:]


# --- words ------------------------------------------------------------------------------------------------
_IRREGULAR = {"person": "people", "man": "men", "woman": "women", "box": "boxes", "bus": "buses", "people": "people"}


def plural(noun) -> str:
    """"cars", "boxes", "people"; a word already plural stays."""
    if noun in _IRREGULAR:
        return _IRREGULAR[noun]
    return noun if noun.endswith("s") else noun + ("es" if noun.endswith(("x", "ch", "sh")) else "s")


def count_phrase(n, noun) -> str:
    """"no cars", "one car", "two cars", "13 cars"."""
    word = "no" if n == 0 else (number_words(n) if n < 13 else str(n))
    return f"{word} {noun if n == 1 else plural(noun)}"


def join_words(items, last="and") -> str:
    """"a, b and c" (or "a, b or c")."""
    items = list(items)
    if len(items) <= 1:
        return "".join(items)
    return ", ".join(items[:-1]) + f" {last} " + items[-1]


def sentence(text) -> str:
    """Capitalized, ending with a full stop unless it ends with ., ? or !."""
    text = _capital(str(text).strip())
    return text if text.endswith((".", "?", "!")) else text + "."


# --- tasks --------------------------------------------------------------------------------------------------
def side_phrase(side) -> str:
    """The words before an object for an approach side: "behind", "to the front of", ...; "to" otherwise."""
    return _SIDES.get(str(side).lower(), "to")


def plan_phrase(task, arguments=(), kb=None) -> str:
    """What a planner task does, as the rest of "I will ...": "go behind the red car", "go to region 4"."""
    args = [str(a) for a in arguments or ()]
    task = str(task)
    if task == "explore":
        return "explore the area"
    if task == "visit_graph":
        return "visit every region"
    if task == "goto_node" and args:
        if kb is not None and kb.start_region is not None and args[0] == str(kb.start_region):
            return "go back to the start"
        return f"go to region {args[0]}"
    if task == "visit_node" and args:
        how = _CRITERIA.get(args[1].lower(), f"by {args[1].replace('_', ' ')}") if len(args) > 1 else ""
        return f"visit region {args[0]} {how}".strip()
    if task == "approach_object" and args:
        side = args[1].lower() if len(args) > 1 else "nearest"
        target = object_name(args[0], kb)
        if side == "back":
            return f"go behind {target}"
        if side in ("front", "left", "right"):
            return f"go {side_phrase(side)} {target}"
        return f"go to {target}"
    if task == "go_here":
        return "go to the point you showed me"
    if task == "move" and len(args) == 2:
        try:
            distance = spoken_distance(float(args[1]))
        except ValueError:
            distance = args[1]
        direction = _MOVES.get(args[0].lower(), args[0].replace("_", " "))
        return f"move {distance} {direction}"
    words = task.replace("_", " ")
    return " ".join([words] + [spoken_id(a) for a in args]).strip()
