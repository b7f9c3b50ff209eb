"""Loading and validating simulator worlds (``worlds/<name>/world.yaml``).

Format (kept exactly; see the package README):

    map: map.png              # image; grey < 50 % = wall, lighter = free (map_server convention)
    resolution: 0.05          # metres per pixel
    origin: [0.0, 0.0, 0.0]   # x, y, yaw of the lower-left pixel in the world frame
    robot: {x: 2.0, y: 3.0, yaw: 0.0}
    objects:                  # optional; each is a solid obstacle
      - {id: car_1, class: car, x: 12.0, y: 4.5, yaw: 1.57, color: red}
"""
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml
from PIL import Image

# Object classes: (length along the object's x = the way a car's front faces, width, height) in metres.
OBJECT_DIMENSIONS = {
    "car": (4.3, 1.8, 1.5),
    "container": (6.1, 2.4, 2.6),
}
COLORS = {
    "red": (175, 28, 30),
    "blue": (30, 62, 165),
    "green": (38, 135, 52),
    "yellow": (225, 190, 35),
    "white": (228, 228, 224),
    "black": (34, 34, 38),
    "grey": (128, 130, 132),
    "orange": (232, 118, 24),
}
TOP_LEVEL_FIELDS = ("map", "resolution", "origin", "robot", "objects")
OBJECT_FIELDS = ("id", "class", "x", "y", "yaw", "color")


class WorldError(ValueError):
    """A world file that cannot be used; the message names the file, the field and what was expected."""

    def __init__(self, path, field_name, expected):
        super().__init__("%s: field '%s': %s" % (path, field_name, expected))
        self.path = str(path)
        self.field = field_name


@dataclass(frozen=True)
class WorldObject:
    id: str
    object_class: str
    x: float
    y: float
    yaw: float
    color: str

    @property
    def dimensions(self):
        return OBJECT_DIMENSIONS[self.object_class]

    @property
    def rgb(self):
        return COLORS[self.color]


@dataclass
class World:
    path: Path
    occupied: np.ndarray  # bool, row 0 = top image row
    resolution: float
    origin: tuple  # (x, y, yaw) of the lower-left pixel
    robot_start: tuple  # (x, y, yaw)
    objects: list = field(default_factory=list)

    @property
    def name(self):
        return self.path.parent.name

    @property
    def size_m(self):
        rows, cols = self.occupied.shape
        return cols * self.resolution, rows * self.resolution

    def world_to_cell(self, x, y):
        """(row, col) of the map pixel under world point (x, y); may be outside the image."""
        ox, oy, oyaw = self.origin
        c, s = math.cos(oyaw), math.sin(oyaw)
        gx = c * (x - ox) + s * (y - oy)
        gy = -s * (x - ox) + c * (y - oy)
        rows = self.occupied.shape[0]
        return rows - 1 - int(math.floor(gy / self.resolution)), int(math.floor(gx / self.resolution))

    def contains(self, x, y):
        row, col = self.world_to_cell(x, y)
        rows, cols = self.occupied.shape
        return 0 <= row < rows and 0 <= col < cols

    def is_wall(self, x, y):
        row, col = self.world_to_cell(x, y)
        return self.contains(x, y) and bool(self.occupied[row, col])


def worlds_dir():
    """The folder of shipped worlds (source tree or installed share folder)."""
    here = Path(__file__).resolve().parents[2] / "worlds"
    if here.is_dir():
        return here
    import rospkg  # installed layout only

    return Path(rospkg.RosPack().get_path("nifti_sim")) / "worlds"


def shipped_worlds():
    return sorted(p.parent.name for p in worlds_dir().glob("*/world.yaml"))


def resolve_world(name_or_path):
    """Path of a shipped world's yaml given its name, or of any world.yaml given a path."""
    candidate = Path(os.path.expanduser(str(name_or_path)))
    if candidate.suffix in (".yaml", ".yml") or os.sep in str(name_or_path):
        if not candidate.is_file():
            raise FileNotFoundError("world file %s does not exist" % candidate)
        return candidate.resolve()
    shipped = worlds_dir() / str(name_or_path) / "world.yaml"
    if not shipped.is_file():
        raise FileNotFoundError("unknown world '%s'; shipped worlds: %s (or give a path to a world.yaml)"
                                % (name_or_path, ", ".join(shipped_worlds())))
    return shipped


def _number(path, name, value):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise WorldError(path, name, "expected a finite number, got %r" % (value,))
    return float(value)


def _mapping(path, name, value, allowed, required):
    if not isinstance(value, dict):
        raise WorldError(path, name, "expected a mapping with keys %s, got %r" % (", ".join(allowed), value))
    unknown = [k for k in value if k not in allowed]
    if unknown:
        raise WorldError(path, "%s.%s" % (name, unknown[0]) if name else unknown[0],
                         "unknown field; allowed: %s" % ", ".join(allowed))
    for key in required:
        if key not in value:
            raise WorldError(path, "%s.%s" % (name, key) if name else key, "missing (required)")
    return value


def load_map_image(path, image_path):
    """Boolean wall mask of a map image: grey below 50 % is a wall (alpha ignored)."""
    try:
        with Image.open(image_path) as img:
            grey = np.asarray(img.convert("L"), dtype=np.uint8)
    except (OSError, ValueError) as exc:
        raise WorldError(path, "map", "expected a readable image file, could not read %s (%s)" % (image_path, exc))
    return grey < 128


def load_world(name_or_path):
    """Load and validate a world; raises WorldError (or FileNotFoundError) and never returns half a world."""
    path = resolve_world(name_or_path)
    try:
        with open(path) as f:
            data = yaml.safe_load(f)
    except yaml.YAMLError as exc:
        raise WorldError(path, "(file)", "expected valid YAML: %s" % exc)
    data = _mapping(path, "", data, TOP_LEVEL_FIELDS, ("map", "resolution", "origin", "robot"))

    if not isinstance(data["map"], str) or not data["map"]:
        raise WorldError(path, "map", "expected an image file name, got %r" % (data["map"],))
    resolution = _number(path, "resolution", data["resolution"])
    if resolution <= 0:
        raise WorldError(path, "resolution", "expected metres per pixel > 0, got %r" % resolution)
    origin = data["origin"]
    if not isinstance(origin, list) or len(origin) != 3:
        raise WorldError(path, "origin", "expected [x, y, yaw], got %r" % (origin,))
    origin = tuple(_number(path, "origin[%d]" % i, v) for i, v in enumerate(origin))
    robot = _mapping(path, "robot", data["robot"], ("x", "y", "yaw"), ("x", "y", "yaw"))
    robot_start = tuple(_number(path, "robot." + k, robot[k]) for k in ("x", "y", "yaw"))

    image_path = (path.parent / data["map"]).resolve()
    occupied = load_map_image(path, image_path)
    world = World(path=path, occupied=occupied, resolution=resolution, origin=origin, robot_start=robot_start)
    if not world.contains(*robot_start[:2]) or world.is_wall(*robot_start[:2]):
        raise WorldError(path, "robot", "expected a start position in free space of the map, got (%g, %g)"
                         % robot_start[:2])

    objects = data.get("objects") or []
    if not isinstance(objects, list):
        raise WorldError(path, "objects", "expected a list of objects, got %r" % (objects,))
    seen = set()
    for i, entry in enumerate(objects):
        name = "objects[%d]" % i
        entry = _mapping(path, name, entry, OBJECT_FIELDS, ("id", "class", "x", "y", "yaw"))
        oid = entry["id"]
        if not isinstance(oid, str) or not oid:
            raise WorldError(path, name + ".id", "expected a non-empty string, got %r" % (oid,))
        if oid in seen:
            raise WorldError(path, name + ".id", "expected a unique id, '%s' is used twice" % oid)
        seen.add(oid)
        cls = entry["class"]
        if cls not in OBJECT_DIMENSIONS:
            raise WorldError(path, name + ".class", "expected one of %s, got %r" % (", ".join(OBJECT_DIMENSIONS), cls))
        color = entry.get("color", "grey")
        if color not in COLORS:
            raise WorldError(path, name + ".color", "expected one of %s, got %r" % (", ".join(COLORS), color))
        x, y, yaw = (_number(path, "%s.%s" % (name, k), entry[k]) for k in ("x", "y", "yaw"))
        if not world.contains(x, y) or world.is_wall(x, y):
            raise WorldError(path, name, "expected '%s' to stand in free space of the map, got (%g, %g)" % (oid, x, y))
        world.objects.append(WorldObject(oid, cls, x, y, yaw, color))
    return world


def cell_center(world, row, col):
    """World (x, y) of the centre of map pixel (row, col)."""
    ox, oy, oyaw = world.origin
    rows = world.occupied.shape[0]
    gx = (col + 0.5) * world.resolution
    gy = (rows - 1 - row + 0.5) * world.resolution
    c, s = math.cos(oyaw), math.sin(oyaw)
    return ox + c * gx - s * gy, oy + s * gx + c * gy


def occupancy_with_objects(world):
    """Walls and object boxes as a bool image in the world's pixel grid (row 0 = top): ground truth."""
    rows, cols = world.occupied.shape
    ox, oy, oyaw = world.origin
    ys, xs = np.mgrid[0:rows, 0:cols]
    gx, gy = (xs + 0.5) * world.resolution, (rows - 1 - ys + 0.5) * world.resolution
    px = ox + math.cos(oyaw) * gx - math.sin(oyaw) * gy
    py = oy + math.sin(oyaw) * gx + math.cos(oyaw) * gy
    occupied = world.occupied.copy()
    for obj in world.objects:
        length, width, _ = obj.dimensions
        c, s = math.cos(obj.yaw), math.sin(obj.yaw)
        lx, ly = c * (px - obj.x) + s * (py - obj.y), -s * (px - obj.x) + c * (py - obj.y)
        occupied |= (np.abs(lx) <= length / 2) & (np.abs(ly) <= width / 2)
    return occupied


def reachable_free_area(world):
    """m^2 of free cells (objects count as obstacles) connected to the robot's start: what exploring can map."""
    from scipy import ndimage

    labels, _ = ndimage.label(~occupancy_with_objects(world))
    row, col = world.world_to_cell(*world.robot_start[:2])
    return float(np.count_nonzero(labels == labels[row, col])) * world.resolution ** 2
