"""The planner's knowledge as plain data (graph nodes and edges, objects, robot state) and its Prolog text.

ROS-free: `Node.from_msg`, `Edge.from_msg` and `ObjectInfo.from_msg` read nifti_msgs GraphNode, GraphEdge
and LocalizedObject by attribute name only. Values are checked here for type and finiteness (so the
Prolog text is always well formed); the Prolog side checks the rest (unknown nodes, duplicates).
"""
import math
import operator
from dataclasses import dataclass
from typing import Optional

KINDS = ("region", "approach")  # GraphNode.KIND_REGION = 0, KIND_APPROACH = 1
SIDES = ("front", "back", "left", "right")


def _int(v, what):
    if not isinstance(v, bool):
        try:
            return operator.index(v)  # int, numpy integers
        except TypeError:
            if isinstance(v, float) and v.is_integer():
                return int(v)
    raise ValueError(f"{what} must be an integer, got {v!r}")


def _num(v, what):
    try:
        x = float(v)
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be a number, got {v!r}") from None
    if not math.isfinite(x):
        raise ValueError(f"{what} must be finite, got {v!r}")
    return x


def atom(text) -> str:
    """A quoted Prolog atom for any string."""
    s = str(text)
    out = []
    for ch in s:
        if ch == "\\":
            out.append("\\\\")
        elif ch == "'":
            out.append("\\'")
        elif ch == "\n":
            out.append("\\n")
        elif ord(ch) < 32 or ord(ch) == 127:
            out.append(f"\\x{ord(ch):x}\\")
        else:
            out.append(ch)
    return "'" + "".join(out) + "'"


def num(x) -> str:
    """A Prolog number for a finite float (or int)."""
    return repr(_num(x, "value"))


def opt_atom(text) -> str:
    """An atom, or none for an empty / missing string."""
    return "none" if not text else atom(text)


@dataclass(frozen=True)
class Node:
    id: int
    kind: str = "region"
    x: float = 0.0
    y: float = 0.0
    area: float = 0.0
    convexity: float = 0.0
    object_id: str = ""
    side: str = ""

    def __post_init__(self):
        object.__setattr__(self, "id", _int(self.id, "node id"))
        if self.kind not in KINDS:
            raise ValueError(f"node {self.id}: kind must be one of {KINDS}, got {self.kind!r}")
        for f in ("x", "y", "area", "convexity"):
            object.__setattr__(self, f, _num(getattr(self, f), f"node {self.id} {f}"))
        if self.kind == "approach" and (not self.object_id or self.side not in SIDES):
            raise ValueError(f"approach node {self.id} needs an object id and a side in {SIDES}")

    def prolog(self) -> str:
        return (f"node({self.id},{self.kind},{num(self.x)},{num(self.y)},{num(self.area)},"
                f"{num(self.convexity)},{opt_atom(self.object_id)},{opt_atom(self.side)})")

    @classmethod
    def from_msg(cls, m):
        kind = KINDS[int(m.kind)] if int(m.kind) in (0, 1) else str(m.kind)
        return cls(m.id, kind, m.centroid.x, m.centroid.y, m.area, m.convexity, m.object_id, m.side)


@dataclass(frozen=True)
class Edge:
    a: int
    b: int
    distance: float
    capacity: float

    def __post_init__(self):
        object.__setattr__(self, "a", _int(self.a, "edge end"))
        object.__setattr__(self, "b", _int(self.b, "edge end"))
        object.__setattr__(self, "distance", _num(self.distance, f"edge {self.a}-{self.b} distance"))
        object.__setattr__(self, "capacity", _num(self.capacity, f"edge {self.a}-{self.b} capacity"))

    @property
    def key(self):
        return (min(self.a, self.b), max(self.a, self.b))

    def prolog(self) -> str:
        return f"edge({self.a},{self.b},{num(self.distance)},{num(self.capacity)})"

    @classmethod
    def from_msg(cls, m):
        return cls(m.from_id, m.to_id, m.distance, m.capacity)


@dataclass(frozen=True)
class ObjectInfo:
    id: str
    label: str
    x: float
    y: float
    yaw: float = 0.0
    colour: str = ""

    def __post_init__(self):
        if not isinstance(self.id, str) or not self.id:
            raise ValueError(f"object id must be a non-empty string, got {self.id!r}")
        if not isinstance(self.label, str):
            raise ValueError(f"object {self.id}: label must be a string")
        for f in ("x", "y", "yaw"):
            object.__setattr__(self, f, _num(getattr(self, f), f"object {self.id} {f}"))

    def prolog(self) -> str:
        return (f"object({atom(self.id)},{opt_atom(self.label)},{opt_atom(self.colour)},"
                f"{num(self.x)},{num(self.y)},{num(self.yaw)})")

    @classmethod
    def from_msg(cls, m):
        q = m.pose.orientation
        yaw = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
        colour = ""
        for kv in getattr(m, "attributes", []):
            if kv.key in ("color", "colour"):
                colour = kv.value
        return cls(m.id, m.label, m.pose.position.x, m.pose.position.y, yaw, colour)


@dataclass(frozen=True)
class RobotState:
    """Pose in the map frame (all None when unknown) and the graph node the robot is in (None: unknown)."""
    x: Optional[float] = None
    y: Optional[float] = None
    yaw: Optional[float] = None
    node: Optional[int] = None

    def __post_init__(self):
        pose = (self.x, self.y, self.yaw)
        if any(v is None for v in pose) and not all(v is None for v in pose):
            raise ValueError("robot pose: give x, y and yaw, or none of them")
        if self.x is not None:
            for f in ("x", "y", "yaw"):
                object.__setattr__(self, f, _num(getattr(self, f), f"robot {f}"))
        if self.node is not None:
            object.__setattr__(self, "node", _int(self.node, "robot node"))

    def prolog_args(self) -> str:
        if self.x is None:
            pose = "none,none,none"
        else:
            pose = f"{num(self.x)},{num(self.y)},{num(self.yaw)}"
        return pose + "," + ("none" if self.node is None else str(self.node))


def region_at(labels, width, height, resolution, origin, x, y, search_cells=0):
    """Region id of a row-major label map (nifti_msgs/RegionLabelMap fields; 0 = not free) at the map point
    (x, y); 0 when off the map or not free. With search_cells > 0, a point just off the free cells (on a
    region boundary, or in a wall's thickness) takes the most common region within that many cells."""
    col = int(math.floor((x - origin[0]) / resolution))
    row = int(math.floor((y - origin[1]) / resolution))
    if not (0 <= row < height and 0 <= col < width):
        return 0
    value = int(labels[row * width + col])
    if value > 0 or search_cells <= 0:
        return max(value, 0)
    counts = {}
    for r in range(max(0, row - search_cells), min(height, row + search_cells + 1)):
        for label in labels[r * width + max(0, col - search_cells):r * width + min(width, col + search_cells + 1)]:
            if label > 0:
                counts[int(label)] = counts.get(int(label), 0) + 1
    # Most common; ties to the smallest id, as numpy.unique + argmax gave.
    return min(counts, key=lambda label: (-counts[label], label)) if counts else 0
