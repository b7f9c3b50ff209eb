"""Answers to the operator's questions, in one short sentence each, from the knowledge base alone.

ROS-free. The words for distances, directions and objects come from `describe.py`, shared with the reports.
"""
from collections import Counter

from . import describe

__all__ = ["the", "objects", "count", "count_regions", "where", "where_all", "where_region", "where_start",
           "robot_position", "status", "plan_text"]

def the(obj):
    """'the red car', 'the container'."""
    return describe.object_phrase(obj, "the")


def _matching(kb, ref):
    objs = list(kb.objects)
    if ref is not None and ref.type:
        objs = [o for o in objs if o.type == ref.type]
    if ref is not None and ref.color:
        objs = [o for o in objs if o.color == ref.color]
    return objs


def _what(ref):
    noun = ref.type if ref is not None and ref.type else "object"
    return f"{ref.color} {noun}" if ref is not None and ref.color else noun


def objects(kb, ref=None):
    """'I have seen two cars and a container: a red car in region 4, ...'."""
    objs = sorted(_matching(kb, ref), key=lambda o: o.order)
    if not objs:
        return f"I have not seen any {_what(ref)} yet." if ref is not None and (ref.type or ref.color) \
            else "I have not found anything yet."
    counts = Counter(o.type for o in objs)
    summary = describe.join_words([describe.count_phrase(n, t) for t, n in sorted(counts.items())])
    items = [describe.object_phrase(o) + (f" in region {o.region}" if o.region is not None else "") for o in objs]
    if len(items) > 5:
        return f"I have seen {summary}."
    return f"I have seen {summary}: {describe.join_words(items)}."


def count(kb, ref=None):
    objs = _matching(kb, ref)
    what = _what(ref)
    if not objs:
        return f"I have not seen any {what}."
    return f"I have seen {describe.count_phrase(len(objs), what)}."


def count_regions(kb):
    n = len(kb.regions)
    return "I have no map regions yet." if n == 0 else f"My map has {describe.count_phrase(n, 'region')}."


def where(kb, obj):
    return describe.where_sentence(obj, kb)


def where_all(kb, objs):
    """Where each of several objects of a type is: 'The red car is in region 4 and the blue car in region 6.'"""
    parts = [f"{describe.object_name(o, kb, objs)}" + (f" is in region {o.region}" if o.region is not None else
                                                         " is on the map") for o in objs]
    text = describe.join_words(parts)
    return text[:1].upper() + text[1:] + "."


def where_region(kb, region):
    if kb.robot is None:
        return f"Region {region.id} is at x {region.x:.0f}, y {region.y:.0f} on the map."
    if kb.robot.region == region.id:
        return f"I am in region {region.id}."
    dx, dy = region.x - kb.robot.x, region.y - kb.robot.y
    distance = (dx * dx + dy * dy) ** 0.5
    return f"Region {region.id} is {describe.spoken_distance(distance)} {describe.compass(dx, dy)} of me."


def where_start(kb):
    if kb.start_region is None:
        return "I do not know where I started."
    region = kb.region(kb.start_region)
    if region is None:
        return f"I started in region {kb.start_region}."
    return f"I started in region {kb.start_region}; " + where_region(kb, region)[0].lower() + \
        where_region(kb, region)[1:]


def robot_position(kb):
    return describe.robot_sentence(kb)


def status(kb):
    plan = kb.plan
    if not plan.task or plan.state in ("", "none"):
        return "I am waiting for your instructions."
    what = plan_text(plan.task, plan.arguments, kb)
    if plan.state == "running":
        step = f", now {plan.step.replace('_', ' ')}" if plan.step else ""
        return f"I am working on my task: {what}{step}."
    if plan.state == "pending":
        return f"I am about to {what}."
    if plan.state == "done":
        return f"I have finished my last task ({what}) and I am waiting for your instructions."
    if plan.state == "failed":
        return f"My last task ({what}) failed; I am waiting for your instructions."
    if plan.state in ("cancelled", "interrupted"):
        return f"You stopped my last task ({what}); say resume to continue it."
    return f"My task is to {what} ({plan.state})."


def plan_text(task, arguments, kb):
    return describe.plan_phrase(task, list(arguments), kb)
