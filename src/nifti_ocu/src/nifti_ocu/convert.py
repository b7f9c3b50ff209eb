"""ROS messages -> the page's JSON (PROTOCOL.md). Duck-typed: any object with the message's fields will do."""
import math

__all__ = ["PLAN_STATUS", "plan_dict", "plans_message", "dialogue_message", "graph_message", "object_dicts",
           "path_points", "frontier_points", "detection_dicts", "status_message", "yaw_of"]

PLAN_STATUS = ("pending", "running", "succeeded", "failed", "cancelled")
_SPEAKERS = ("operator", "robot")
_SOURCES = ("text", "speech")
_KINDS = ("report", "answer", "clarification", "error")


def _name(table, index):
    return table[index] if 0 <= index < len(table) else ""


def yaw_of(q):
    """Yaw (rad) of a geometry_msgs/Quaternion."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def plan_dict(plan):
    return {"id": int(plan.plan_id), "task": plan.task.task, "arguments": list(plan.task.arguments),
            "status": _name(PLAN_STATUS, plan.status), "reason": plan.reason, "stamp": plan.header.stamp.to_sec(),
            "steps": [{"index": int(s.index), "action": s.action, "arguments": list(s.arguments),
                       "status": _name(PLAN_STATUS, s.status), "reason": s.reason} for s in plan.steps]}


def plans_message(current, queued, history, keep=20):
    """The `plan` message: current (plan dict or None), queued, the last `keep` of history."""
    return {"type": "plan", "current": current, "queued": list(queued), "history": list(history)[-keep:]}


def dialogue_message(history, keep=200):
    turns = [{"time": t.stamp.to_sec(), "speaker": _name(_SPEAKERS, t.speaker), "text": t.text,
              "source": _name(_SOURCES, t.source) if t.speaker == 0 else "",
              "kind": _name(_KINDS, t.kind) if t.speaker == 1 else "", "interpretation": t.interpretation}
             for t in history.turns[-keep:]]
    return {"type": "dialogue", "turns": turns}


def graph_message(graph):
    nodes = [{"id": int(n.id), "kind": "approach" if n.kind == 1 else "region", "x": round(n.centroid.x, 3),
              "y": round(n.centroid.y, 3), "area": round(n.area, 2), "object_id": n.object_id, "side": n.side}
             for n in graph.nodes]
    return {"type": "graph", "revision": int(graph.revision), "nodes": nodes,
            "edges": [[int(e.from_id), int(e.to_id)] for e in graph.edges]}


def object_dicts(objects, sizes):
    """LocalizedObject list -> dicts; sizes: {label: [length, width]} (m), 1 x 1 m for other labels."""
    out = []
    for o in objects:
        attributes = {kv.key: kv.value for kv in o.attributes}
        length, width = sizes.get(o.label, (1.0, 1.0))
        out.append({"id": o.id, "label": o.label, "x": round(o.pose.position.x, 3), "y": round(o.pose.position.y, 3),
                    "yaw": round(yaw_of(o.pose.orientation), 4), "color": attributes.get("color", ""),
                    "confidence": round(float(o.confidence), 3), "support": int(o.support),
                    "length": float(length), "width": float(width)})
    return out


def path_points(poses, min_step=0.1):
    """PoseStamped list -> [[x, y], ...], points closer than min_step to the previous one dropped (the last kept)."""
    points = []
    for i, p in enumerate(poses):
        x, y = p.pose.position.x, p.pose.position.y
        if points and i < len(poses) - 1 and math.hypot(x - points[-1][0], y - points[-1][1]) < min_step:
            continue
        points.append([round(x, 3), round(y, 3)])
    return points


def frontier_points(markers):
    """visualization_msgs/MarkerArray of frontiers -> [[x, y, size], ...] (DELETE/DELETEALL markers skipped)."""
    return [[round(m.pose.position.x, 3), round(m.pose.position.y, 3), round(m.scale.x, 3)]
            for m in markers if m.action == 0]


def detection_dicts(detections):
    return [{"label": d.label, "detector": d.detector, "confidence": float(d.confidence),
             "origin": (d.origin.x, d.origin.y), "direction": (d.direction.x, d.direction.y),
             "box": (d.box.x_offset, d.box.y_offset, d.box.width, d.box.height)} for d in detections]


def status_message(components, planner_up, speed=None):
    """The `status` message: components {name: processes}, planner reachable, one summary line."""
    parts = ["planner %s" % ("up" if planner_up else "not answering")]
    for name in ("slam", "navigation", "vision"):
        if name in components:
            parts.append("%s: %s" % (name, components[name] or "idle"))
    for name in sorted(set(components) - {"slam", "navigation", "vision"}):
        parts.append("%s: %s" % (name, components[name] or "idle"))
    if speed is not None:
        parts.append("%.2f m/s" % speed)
    return {"type": "status", "components": dict(components), "planner": bool(planner_up), "line": " | ".join(parts)}
