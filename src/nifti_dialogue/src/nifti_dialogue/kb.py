"""The knowledge the dialogue is grounded in: the robot, the regions, the objects found and the plan.

ROS-free. `Knowledge.from_json` reads the KB.json format of the `interpret` tool (package README);
`Knowledge.from_snapshot` reads a nifti_msgs/KnowledgeSnapshot (and optionally a GetPlannerStatus response)
by attribute name only, so this module needs no ROS.
"""
import math
import re
from dataclasses import dataclass, field
from typing import List, Optional, Tuple

__all__ = ["Robot", "Region", "Obj", "PlanState", "Knowledge", "KnowledgeError", "objects_from_msgs", "plan_state"]


class KnowledgeError(ValueError):
    """A knowledge base that cannot be read (missing or malformed fields)."""


def _num(value, what):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise KnowledgeError(f"{what} must be a number, got {value!r}") from None
    if not math.isfinite(x):
        raise KnowledgeError(f"{what} must be finite, got {value!r}")
    return x


def _int(value, what):
    x = _num(value, what)
    if not x.is_integer():
        raise KnowledgeError(f"{what} must be an integer, got {value!r}")
    return int(x)


def _opt_int(value, what):
    return None if value is None or value == -1 else _int(value, what)


@dataclass(frozen=True)
class Robot:
    x: float = 0.0
    y: float = 0.0
    yaw: float = 0.0
    region: Optional[int] = None

    def local(self, x, y) -> Tuple[float, float]:
        """(ahead, left) of a map point in the robot's frame (REP 103: x forward, y left)."""
        dx, dy = x - self.x, y - self.y
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return c * dx + s * dy, -s * dx + c * dy

    def distance(self, x, y) -> float:
        return math.hypot(x - self.x, y - self.y)


@dataclass(frozen=True)
class Region:
    id: int
    x: float
    y: float
    area: float = 0.0


@dataclass(frozen=True)
class Obj:
    id: str
    type: str
    color: str = ""
    x: float = 0.0
    y: float = 0.0
    yaw: float = 0.0
    region: Optional[int] = None
    order: int = 0
    """Rank in the order found (0 = first); `Knowledge` sets it from the id's number, else the list order."""


@dataclass(frozen=True)
class PlanState:
    task: str = ""
    arguments: Tuple[str, ...] = ()
    state: str = ""
    """running, pending, done, failed, cancelled (interrupted), or empty when there is no plan."""
    step: str = ""
    """The action running now, e.g. 'goto_node 4'; empty when unknown."""


_ID_NUMBER = re.compile(r"(\d+)$")


@dataclass
class Knowledge:
    robot: Optional[Robot] = None
    start_region: Optional[int] = None
    regions: List[Region] = field(default_factory=list)
    objects: List[Obj] = field(default_factory=list)
    plan: PlanState = field(default_factory=PlanState)

    def __post_init__(self):
        self.objects = _ranked(self.objects)

    # --- lookups -----------------------------------------------------------------------------------------
    def region(self, rid) -> Optional[Region]:
        return next((r for r in self.regions if r.id == rid), None)

    def object(self, oid) -> Optional[Obj]:
        return next((o for o in self.objects if o.id == oid), None)

    def types(self) -> List[str]:
        return sorted({o.type for o in self.objects})

    def colors(self) -> List[str]:
        return sorted({o.color for o in self.objects if o.color})

    def region_of(self, x, y) -> Optional[int]:
        """The region whose centroid is nearest (x, y); None without regions."""
        if not self.regions:
            return None
        return min(self.regions, key=lambda r: math.hypot(r.x - x, r.y - y)).id

    # --- readers -----------------------------------------------------------------------------------------
    @classmethod
    def from_json(cls, data) -> "Knowledge":
        if not isinstance(data, dict):
            raise KnowledgeError("the knowledge base must be a JSON object")
        robot = None
        if data.get("robot") is not None:
            r = data["robot"]
            if not isinstance(r, dict):
                raise KnowledgeError("robot must be an object")
            robot = Robot(_num(r.get("x", 0.0), "robot x"), _num(r.get("y", 0.0), "robot y"),
                          _num(r.get("yaw", 0.0), "robot yaw"), _opt_int(r.get("region"), "robot region"))
        regions = []
        for i, r in enumerate(_list(data, "regions")):
            regions.append(Region(_int(_field(r, "id", f"regions[{i}]"), f"regions[{i}] id"),
                                  _num(r.get("x", 0.0), f"regions[{i}] x"), _num(r.get("y", 0.0), f"regions[{i}] y"),
                                  _num(r.get("area", 0.0), f"regions[{i}] area")))
        objects = []
        for i, o in enumerate(_list(data, "objects")):
            oid = str(_field(o, "id", f"objects[{i}]"))
            objects.append(Obj(oid, str(_field(o, "type", f"objects[{i}]")).lower(), str(o.get("color") or "").lower(),
                               _num(o.get("x", 0.0), f"{oid} x"), _num(o.get("y", 0.0), f"{oid} y"),
                               _num(o.get("yaw", 0.0), f"{oid} yaw"), _opt_int(o.get("region"), f"{oid} region")))
        plan = PlanState()
        if isinstance(data.get("plan"), dict):
            p = data["plan"]
            plan = PlanState(str(p.get("task") or ""), tuple(str(a) for a in p.get("arguments") or ()),
                             str(p.get("state") or ""), str(p.get("step") or ""))
        return cls(robot, _opt_int(data.get("start_region"), "start_region"), regions, objects, plan)

    def to_json(self) -> dict:
        out = {"start_region": self.start_region,
               "regions": [{"id": r.id, "x": r.x, "y": r.y, "area": r.area} for r in self.regions],
               "objects": [{"id": o.id, "type": o.type, "color": o.color, "x": o.x, "y": o.y, "yaw": o.yaw,
                            "region": o.region} for o in self.objects],
               "plan": {"task": self.plan.task, "arguments": list(self.plan.arguments), "state": self.plan.state,
                        "step": self.plan.step}}
        if self.robot is not None:
            out["robot"] = {"x": self.robot.x, "y": self.robot.y, "yaw": self.robot.yaw, "region": self.robot.region}
        return out

    @classmethod
    def from_snapshot(cls, snapshot, plan=None, start_region=None) -> "Knowledge":
        """From a nifti_msgs/KnowledgeSnapshot; `plan` a PlanState (see `plan_state`)."""
        regions = [Region(int(n.id), float(n.centroid.x), float(n.centroid.y), float(n.area))
                   for n in snapshot.graph.nodes if int(n.kind) == 0]
        robot = None
        if snapshot.robot_pose_known:
            p, q = snapshot.robot_pose.position, snapshot.robot_pose.orientation
            robot = Robot(float(p.x), float(p.y), _yaw(q), int(snapshot.robot_node) if snapshot.robot_node >= 0 else None)
        kb = cls(robot, start_region, regions, [], plan or PlanState())
        kb.objects = objects_from_msgs(snapshot.objects, kb)
        return kb


def objects_from_msgs(objects, kb):
    """nifti_msgs/LocalizedObject list (by attribute name) as Obj, each in the region of `kb` nearest it."""
    out = []
    for o in objects:
        attributes = {kv.key: kv.value for kv in o.attributes}
        x, y = float(o.pose.position.x), float(o.pose.position.y)
        out.append(Obj(o.id, o.label.lower(), attributes.get("color", "").lower(), x, y, _yaw(o.pose.orientation),
                       kb.region_of(x, y)))
    return _ranked(out)


PLAN_STATES = {0: "pending", 1: "running", 2: "done", 3: "failed", 4: "cancelled"}  # nifti_msgs/Plan status


def plan_state(plan_msg) -> PlanState:
    """A nifti_msgs/Plan (by attribute name) as a PlanState; the running step named when there is one."""
    step = next((f"{s.action} {' '.join(s.arguments)}".strip() for s in plan_msg.steps if int(s.status) == 1), "")
    return PlanState(plan_msg.task.task, tuple(plan_msg.task.arguments), PLAN_STATES.get(int(plan_msg.status), ""),
                     step)


def _ranked(objects):
    """Objects with `order` set: by the number ending their id (car_1 before car_2) where all have one."""
    numbers = [_ID_NUMBER.search(o.id) for o in objects]
    if objects and all(numbers):
        keys = [(int(m.group(1)), i) for i, m in enumerate(numbers)]
    else:
        keys = [(i, i) for i in range(len(objects))]
    rank = {i: r for r, (_, i) in enumerate(sorted(keys))}
    return [Obj(o.id, o.type, o.color, o.x, o.y, o.yaw, o.region, rank[i]) for i, o in enumerate(objects)]


def _yaw(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def _list(data, key):
    value = data.get(key) or []
    if not isinstance(value, list) or not all(isinstance(v, dict) for v in value):
        raise KnowledgeError(f"{key} must be a list of objects")
    return value


def _field(item, key, where):
    if key not in item or item[key] in (None, ""):
        raise KnowledgeError(f"{where} has no {key}")
    return item[key]
