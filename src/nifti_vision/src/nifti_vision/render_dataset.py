"""Labelled car-rear training data rendered by the simulator kernels alone (no ROS, no real images).

Random scenes (rooms, tunnels with pillars, or a shipped world's map) are filled with cars of random
colour, size and yaw plus containers; a panorama is rendered from a jittered camera. Each car's rear face
(local x = -length / 2) is projected through the camera model into a box; a ray cast per sample point on
the face tells how much of it is visible. Rears seen within 45 deg of head-on, 2-15 m away and mostly
visible are positives; other visible rears are "ignore" (neither a hit nor a false alarm). Everything is
deterministic from the seed.

A detector window is square, centred on the rear box, side = WINDOW_MARGIN * box height (1.15: the car fills
the window's width and most of its height, the framing of real road-camera car crops such as GTI's; 1.3 left
a border of floor and wall that real crops do not have).

Domain randomisation towards real road cameras (generate): cars of more varied proportions, mostly in
common real paints (the renderer gives each car its own body style from its seed), oblique rears (up to
60 deg), squeezed/stretched views and whole-car views (the car with a small border squeezed into the
square, as road-camera crops frame it) as extra positives; optionally composites on procedural
road-side backgrounds, video degradation and procedural road-side negatives (these did not help on real
crops, see the README).
"""
import math
from dataclasses import dataclass, field

import cv2
import numpy as np
from scipy import ndimage

import nifti_sim
from nifti_sim.camera_model import EquirectangularCamera
from nifti_sim.world import COLORS, OBJECT_DIMENSIONS, load_world, shipped_worlds

WINDOW = 64  # crop size, pixels
WINDOW_MARGIN = 1.15  # window side / rear box height: the car fills the window, as in real road crops
BOX_ASPECT = 1.2  # typical rear box width / height (a head-on rear)
REAR_MAX_ANGLE = math.radians(45.0)
IGNORE_MAX_ANGLE = math.radians(70.0)
DISTANCE_RANGE = (2.0, 15.0)  # metres, camera to rear-face centre
MIN_VISIBLE = 0.8  # fraction of the rear face's sample rays that must reach it
IGNORE_VISIBLE = 0.25
IGNORE_MAX_DISTANCE = 22.0
CAR_PAINT_SHARE = 0.6  # car_variety: the share of cars in common real paints (see _random_color)



def kernels():
    """nifti_sim._kernels (built in the devel space), imported on first use so that detection alone needs
    no build. Also found when nifti_sim's source folder comes before the devel space on the path."""
    try:
        from nifti_sim import _kernels
    except ImportError:
        import pkgutil

        nifti_sim.__path__ = pkgutil.extend_path(nifti_sim.__path__, "nifti_sim")
        try:
            from nifti_sim import _kernels
        except ImportError as exc:
            raise ImportError("nifti_sim._kernels is not built or not on the path (source devel/setup.bash "
                              "after building the workspace): %s" % exc)
    return _kernels


@dataclass
class SceneObject:
    object_class: str  # "car" or "container"
    x: float
    y: float
    yaw: float
    length: float
    width: float
    height: float
    rgb: tuple
    seed: int = 0


@dataclass
class Scene:
    occupied: np.ndarray  # uint8, row 0 = top row (largest y), nonzero = wall
    resolution: float
    origin: tuple  # (x, y, yaw) of the lower-left cell
    camera: tuple  # (x, y, yaw) of the camera in the world
    camera_height: float = 0.8
    wall_height: float = 3.0
    light_gain: float = 1.0
    pixel_noise: float = 3.0
    frame_seed: int = 0
    objects: list = field(default_factory=list)

    def kernel(self):
        k = kernels()
        classes = {"car": k.ObjectClass.CAR, "container": k.ObjectClass.CONTAINER}
        world = k.WorldModel(self.occupied, self.resolution, *self.origin)
        for o in self.objects:
            world.add_object(classes[o.object_class], o.x, o.y, o.yaw, o.length, o.width, o.height, o.rgb, o.seed)
        return world


@dataclass
class Rear:
    """Ground truth of one car's rear face in a panorama."""
    index: int  # into Scene.objects
    box: tuple  # (x, y, w, h) pixels; x in [0, width), the box may run over the right edge (seam)
    angle: float  # rad between the rear's normal and the direction to the camera
    visible: float  # fraction of the face seen
    distance: float  # metres
    positive: bool  # a car the detector must find; False: ignore

    @property
    def window(self):
        return box_window(self.box)


@dataclass
class Frame:
    image: np.ndarray  # height x width x 3 uint8 RGB
    rears: list  # Rear of every car whose rear is positive or ignored
    others: list  # (x, y, w, h) boxes of car sides/fronts and containers (hard negatives)


# --- geometry -----------------------------------------------------------------------------------------
def box_window(box, margin=None):
    """(centre x, centre y, side) of the square detector window around a rear box."""
    margin = WINDOW_MARGIN if margin is None else margin
    x, y, w, h = box
    return x + 0.5 * w, y + 0.5 * h, margin * h


def window_box(cx, cy, side, margin=None, aspect=BOX_ASPECT):
    """The rear box a window stands for (inverse of box_window for a head-on rear)."""
    margin = WINDOW_MARGIN if margin is None else margin
    h = side / margin
    w = aspect * h
    return cx - 0.5 * w, cy - 0.5 * h, w, h


def _to_camera(scene, points):
    """World points (N, 3) to the omnicam frame (x forward, z up, origin at the lens)."""
    cx, cy, yaw = scene.camera
    c, s = math.cos(yaw), math.sin(yaw)
    dx, dy = points[:, 0] - cx, points[:, 1] - cy
    return np.stack([c * dx + s * dy, -s * dx + c * dy, points[:, 2] - scene.camera_height], axis=1)


def _local_to_world(obj, lx, ly, z):
    c, s = math.cos(obj.yaw), math.sin(obj.yaw)
    lx, ly, z = np.broadcast_arrays(np.asarray(lx, float), np.asarray(ly, float), np.asarray(z, float))
    return np.stack([obj.x + c * lx - s * ly, obj.y + s * lx + c * ly, z], axis=-1).reshape(-1, 3)


def project_box(camera_model, scene, points):
    """Bounding box (x, y, w, h) of world points in the panorama, unwrapped across the seam."""
    u, v = camera_model.bearing_to_pixel(_to_camera(scene, points))
    width = camera_model.width
    u = u[0] + np.mod(u - u[0] + 0.5 * width, width) - 0.5 * width
    x0 = float(np.min(u))
    return x0 % width, float(np.min(v)), float(np.max(u) - x0), float(np.max(v) - np.min(v))


def rear_outline(obj, samples=9):
    """World points on the outline of a car's rear face (its edges are curves in the panorama)."""
    half_l, half_w = 0.5 * obj.length, 0.5 * obj.width
    across = np.linspace(-half_w, half_w, samples)
    up = np.linspace(0.0, obj.height, samples)
    return np.concatenate([_local_to_world(obj, -half_l, across, 0.0),
                           _local_to_world(obj, -half_l, across, obj.height),
                           _local_to_world(obj, -half_l, -half_w, up),
                           _local_to_world(obj, -half_l, half_w, up)])


def object_outline(obj, samples=7):
    """World points on the outline of a whole box (its 12 edges)."""
    hl, hw, t = 0.5 * obj.length, 0.5 * obj.width, np.linspace(-1.0, 1.0, samples)
    parts = []
    for z in (0.0, obj.height):
        for sx in (-1.0, 1.0):
            parts.append(_local_to_world(obj, sx * hl, t * hw, z))
            parts.append(_local_to_world(obj, t * hl, sx * hw, z))
    for sx in (-1.0, 1.0):
        for sy in (-1.0, 1.0):
            parts.append(_local_to_world(obj, sx * hl, sy * hw, np.linspace(0.0, obj.height, samples)))
    return np.concatenate(parts)


def rear_angle(scene, obj):
    """Angle (rad) between the rear face's outward normal and the direction from it to the camera."""
    c, s = math.cos(obj.yaw), math.sin(obj.yaw)
    rx, ry = obj.x - 0.5 * obj.length * c, obj.y - 0.5 * obj.length * s
    to_cam = math.atan2(scene.camera[1] - ry, scene.camera[0] - rx)
    normal = obj.yaw + math.pi
    return abs(math.atan2(math.sin(to_cam - normal), math.cos(to_cam - normal)))


def rear_visibility(kernel, scene, obj, index, samples=11):
    """Fraction of points across the rear face that a ray from the camera reaches first (2D casting;
    exact here because every object is taller than the camera and walls taller than objects)."""
    points = _local_to_world(obj, -0.5 * obj.length + 1e-3, np.linspace(-0.45, 0.45, samples) * obj.width, 0.0)
    cx, cy = scene.camera[:2]
    seen = 0
    for px, py, _ in points:
        d = math.hypot(px - cx, py - cy)
        hit, hit_index = kernel.cast_ray(cx, cy, math.atan2(py - cy, px - cx), d + 1.0)
        seen += hit_index == index and abs(hit - d) < 0.05
    return seen / samples


def ground_truth(scene, camera_model, kernel=None):
    """(rears, others): Rear records of cars and outline boxes of everything else that is visible."""
    kernel = kernel or scene.kernel()
    rears, others = [], []
    cx, cy = scene.camera[:2]
    for i, obj in enumerate(scene.objects):
        if obj.object_class == "car":
            angle = rear_angle(scene, obj)
            rx = obj.x - 0.5 * obj.length * math.cos(obj.yaw)
            ry = obj.y - 0.5 * obj.length * math.sin(obj.yaw)
            distance = math.hypot(rx - cx, ry - cy)
            visible = rear_visibility(kernel, scene, obj, i) if angle < math.pi / 2 else 0.0
            positive = (angle <= REAR_MAX_ANGLE and visible >= MIN_VISIBLE
                        and DISTANCE_RANGE[0] <= distance <= DISTANCE_RANGE[1])
            if positive or (angle <= IGNORE_MAX_ANGLE and visible >= IGNORE_VISIBLE
                            and distance <= IGNORE_MAX_DISTANCE):
                box = project_box(camera_model, scene, rear_outline(obj))
                rears.append(Rear(i, box, angle, visible, distance, positive))
                continue
        d = math.hypot(obj.x - cx, obj.y - cy)
        hit, hit_index = kernel.cast_ray(cx, cy, math.atan2(obj.y - cy, obj.x - cx), d + 1.0)
        if hit_index == i and d < IGNORE_MAX_DISTANCE:
            others.append(project_box(camera_model, scene, object_outline(obj)))
    return rears, others


def render_image(scene, camera_model, kernel=None):
    """The panorama (height x width x 3 uint8 RGB) of one scene."""
    kernel = kernel or scene.kernel()
    image = kernel.render_panorama(scene.camera[0], scene.camera[1], scene.camera[2],
                                   camera_model.column_azimuths(), camera_model.row_elevations(),
                                   camera_height=scene.camera_height, wall_height=scene.wall_height,
                                   light_gain=scene.light_gain, pixel_noise=scene.pixel_noise,
                                   frame_seed=scene.frame_seed)
    return np.ascontiguousarray(image)


def render(scene, camera_model):
    """(image, rears, others) of one scene."""
    kernel = scene.kernel()
    image = render_image(scene, camera_model, kernel)
    rears, others = ground_truth(scene, camera_model, kernel)
    return Frame(image, rears, others)


# --- random scenes ------------------------------------------------------------------------------------
def _room(rng, resolution):
    w, h = rng.uniform(14.0, 40.0), rng.uniform(10.0, 30.0)
    cols, rows = int(w / resolution), int(h / resolution)
    grid = np.zeros((rows, cols), np.uint8)
    t = 3
    grid[:t], grid[-t:], grid[:, :t], grid[:, -t:] = 1, 1, 1, 1
    for _ in range(rng.integers(0, 7)):  # pillars
        side = int(rng.uniform(0.4, 1.0) / resolution)
        r, c = rng.integers(t, rows - side - t), rng.integers(t, cols - side - t)
        grid[r:r + side, c:c + side] = 1
    for _ in range(rng.integers(0, 3)):  # partial interior walls
        if rng.random() < 0.5:
            r = rng.integers(t, rows - t)
            c0 = rng.integers(t, cols // 2)
            grid[r:r + 2, c0:c0 + int(rng.uniform(0.2, 0.6) * cols)] = 1
        else:
            c = rng.integers(t, cols - t)
            r0 = rng.integers(t, rows // 2)
            grid[r0:r0 + int(rng.uniform(0.2, 0.6) * rows), c:c + 2] = 1
    return grid


def _tunnel(rng, resolution):
    length, width = rng.uniform(40.0, 80.0), rng.uniform(7.0, 14.0)
    cols, rows = int(length / resolution), int(width / resolution)
    grid = np.zeros((rows, cols), np.uint8)
    grid[:3], grid[-3:], grid[:, :3], grid[:, -3:] = 1, 1, 1, 1
    spacing = int(rng.uniform(5.0, 10.0) / resolution)
    side = int(rng.uniform(0.4, 0.8) / resolution)
    for c in range(int(rng.integers(3, spacing)), cols - side, spacing):
        if rng.random() < 0.7:
            grid[3:3 + side, c:c + side] = 1
        if rng.random() < 0.7:
            grid[rows - 3 - side:rows - 3, c:c + side] = 1
    return grid


_SHIPPED = {}


def _shipped(name):
    if name not in _SHIPPED:
        _SHIPPED[name] = load_world(name)
    return _SHIPPED[name]


# Common car paints (RGB): white, silver, grey, dark grey, black, dark blue, dark red, beige; real traffic is
# mostly these, while the simulator's worlds use the saturated COLORS.
CAR_PAINTS = ((226, 226, 222), (180, 182, 186), (120, 122, 126), (68, 70, 74), (30, 30, 34), (35, 45, 85),
              (110, 25, 30), (190, 175, 145))
CAR_PAINT_WEIGHTS = (0.2, 0.2, 0.15, 0.12, 0.15, 0.07, 0.06, 0.05)


def _random_color(rng, paints=0.0):
    """A random object colour: with probability `paints` a common car paint, else one of the simulator's
    COLORS or (half of the rest) any hue."""
    u = rng.random()
    if u < paints:  # neutral paints stay nearly neutral: a brightness change and a slight tint
        base = np.array(CAR_PAINTS[rng.choice(len(CAR_PAINTS), p=CAR_PAINT_WEIGHTS)], float)
        return tuple(float(v) for v in np.clip(base * rng.uniform(0.85, 1.15) * rng.uniform(0.96, 1.04, 3), 0, 255))
    if u < paints + 0.5 * (1.0 - paints):
        names = sorted(COLORS)
        base = np.array(COLORS[names[rng.integers(len(names))]], float)
    else:
        hsv = np.uint8([[[rng.integers(0, 180), rng.integers(0, 256), rng.integers(25, 256)]]])
        base = cv2.cvtColor(hsv, cv2.COLOR_HSV2RGB)[0, 0].astype(float)
    return tuple(float(v) for v in np.clip(base * rng.uniform(0.85, 1.15, 3), 0, 255))


class _Occupancy:
    """World point queries on a scene's grid: walls and already placed objects."""

    def __init__(self, scene):
        self.scene = scene
        self.taken = scene.occupied.astype(bool).copy()

    def cells(self, points):
        ox, oy, oyaw = self.scene.origin
        c, s = math.cos(oyaw), math.sin(oyaw)
        gx = c * (points[:, 0] - ox) + s * (points[:, 1] - oy)
        gy = -s * (points[:, 0] - ox) + c * (points[:, 1] - oy)
        rows = self.taken.shape[0]
        return (rows - 1 - np.floor(gy / self.scene.resolution).astype(int),
                np.floor(gx / self.scene.resolution).astype(int))

    def free(self, points):
        r, c = self.cells(points)
        rows, cols = self.taken.shape
        inside = (r >= 0) & (r < rows) & (c >= 0) & (c < cols)
        return bool(inside.all()) and not self.taken[r, c].any()

    def take(self, points):
        r, c = self.cells(points)
        self.taken[r, c] = True


def _footprint(obj, margin, step=0.1):
    lx = np.arange(-0.5 * obj.length - margin, 0.5 * obj.length + margin + 1e-9, step)
    ly = np.arange(-0.5 * obj.width - margin, 0.5 * obj.width + margin + 1e-9, step)
    gx, gy = np.meshgrid(lx, ly)
    return _local_to_world(obj, gx.ravel(), gy.ravel(), 0.0)


def _place(rng, scene, occupancy, obj_class, distance_range, rear_bias, car_variety=False):
    """Add one object at a random free place; False when 40 tries found none. car_variety: cars vary
    more in width and height (hatchbacks to vans: the body profile scales with the height) and cars are
    mostly in common real paints (CAR_PAINT_SHARE)."""
    base = OBJECT_DIMENSIONS[obj_class]
    cx, cy = scene.camera[:2]
    for _ in range(40):
        d, bearing = rng.uniform(*distance_range), rng.uniform(-math.pi, math.pi)
        x, y = cx + d * math.cos(bearing), cy + d * math.sin(bearing)
        if obj_class == "car" and rng.random() < rear_bias:
            yaw = bearing + rng.normal(0.0, math.radians(35.0))  # heading away: rear towards the camera
        else:
            yaw = rng.uniform(-math.pi, math.pi)
        if obj_class != "car":
            size = np.array(base)
        elif car_variety:
            size = base * np.array([rng.uniform(0.9, 1.1), rng.uniform(0.85, 1.12), rng.uniform(0.85, 1.2)])
        else:
            size = base * rng.uniform(0.92, 1.08, 3)
        paints = CAR_PAINT_SHARE if obj_class == "car" and car_variety else 0.0
        obj = SceneObject(obj_class, x, y, yaw, *map(float, size), _random_color(rng, paints),
                          int(rng.integers(1 << 31)))
        # The camera must stay well outside the box.
        lx = math.cos(yaw) * (cx - x) + math.sin(yaw) * (cy - y)
        ly = -math.sin(yaw) * (cx - x) + math.cos(yaw) * (cy - y)
        if abs(lx) < 0.5 * obj.length + 0.8 and abs(ly) < 0.5 * obj.width + 0.8:
            continue
        if occupancy.free(_footprint(obj, 0.2)):
            occupancy.take(_footprint(obj, 0.25))
            scene.objects.append(obj)
            return True
    return False


def random_scene(rng, kind=None, car_variety=False):
    """A random room, tunnel or shipped map with cars and containers around a jittered camera
    (car_variety: see _place)."""
    kind = kind or rng.choice(["room", "room", "tunnel", "tunnel", "shipped"])
    keep = []
    if kind == "shipped":
        names = shipped_worlds()
        world = _shipped(names[rng.integers(len(names))])
        occupied, resolution, origin = world.occupied.astype(np.uint8), world.resolution, world.origin
        keep = [SceneObject(o.object_class, o.x, o.y, o.yaw, *o.dimensions, o.rgb, int(rng.integers(1 << 31)))
                for o in world.objects]
    else:
        resolution = 0.1
        occupied = _room(rng, resolution) if kind == "room" else _tunnel(rng, resolution)
        origin = (0.0, 0.0, 0.0)
    scene = Scene(occupied, resolution, origin, (0.0, 0.0, 0.0),
                  camera_height=rng.uniform(0.7, 0.9), wall_height=rng.uniform(2.5, 4.0),
                  light_gain=rng.uniform(0.6, 1.3), pixel_noise=rng.uniform(1.0, 6.0),
                  frame_seed=int(rng.integers(1 << 31)))
    occupancy = _Occupancy(scene)
    for obj in keep:
        occupancy.take(_footprint(obj, 0.25))
    # Camera: a free cell at least 1 m from walls and objects.
    clearance = ndimage.distance_transform_edt(~occupancy.taken) * resolution
    free = np.argwhere(clearance >= 1.0)
    if len(free) == 0:
        raise RuntimeError("random %s scene has no free space for the camera" % kind)
    r, c = free[rng.integers(len(free))]
    rows = occupied.shape[0]
    gx, gy = (c + 0.5) * resolution, (rows - 1 - r + 0.5) * resolution
    co, so = math.cos(origin[2]), math.sin(origin[2])
    scene.camera = (origin[0] + co * gx - so * gy, origin[1] + so * gx + co * gy, rng.uniform(-math.pi, math.pi))
    scene.objects = keep
    for _ in range(rng.integers(2, 8)):
        _place(rng, scene, occupancy, "car", (3.0, 17.0), rear_bias=0.6, car_variety=car_variety)
    for _ in range(rng.integers(0, 3)):
        _place(rng, scene, occupancy, "container", (4.0, 20.0), rear_bias=0.0)
    return scene


def scene_with_car(distance, bearing=0.0, yaw_offset=0.0, color="red", camera_height=0.8, seed=0):
    """An empty 60 x 60 m hall with one car `distance` m away at `bearing` (camera frame, camera at yaw 0),
    its rear facing the camera when yaw_offset = 0."""
    resolution = 0.1
    grid = np.zeros((600, 600), np.uint8)
    grid[:3], grid[-3:], grid[:, :3], grid[:, -3:] = 1, 1, 1, 1
    length, width, height = OBJECT_DIMENSIONS["car"]
    cam = (30.0, 30.0, 0.0)
    rx, ry = cam[0] + distance * math.cos(bearing), cam[1] + distance * math.sin(bearing)
    yaw = bearing + yaw_offset
    car = SceneObject("car", rx + 0.5 * length * math.cos(yaw), ry + 0.5 * length * math.sin(yaw), yaw,
                      length, width, height, COLORS[color], seed)
    return Scene(grid, resolution, (0.0, 0.0, 0.0), cam, camera_height=camera_height, frame_seed=seed,
                 objects=[car])


# --- crops --------------------------------------------------------------------------------------------
def crop_window(image, cx, cy, side, size=WINDOW, aspect=1.0):
    """size x size crop of the square window (centre, side) in pixels; wraps around horizontally (the
    panorama's seam) and repeats the border rows above and below the image. aspect != 1 cuts a
    side * aspect wide, side / aspect high rectangle instead (a squeezed or stretched view)."""
    h, w = image.shape[:2]
    n = max(1, int(round(side * aspect)))
    m = max(1, int(round(side / aspect)))
    x0, y0 = int(round(cx - 0.5 * n)), int(round(cy - 0.5 * m))
    cols = np.mod(np.arange(x0, x0 + n), w)
    rows = np.clip(np.arange(y0, y0 + m), 0, h - 1)
    patch = image[rows[:, None], cols[None, :]]
    interpolation = cv2.INTER_AREA if max(n, m) > size else cv2.INTER_LINEAR
    return cv2.resize(patch, (size, size), interpolation=interpolation)


def wrap_iou(a, b, width):
    """IoU of boxes (x, y, w, h) on a cylinder of the given width (None: a plain image)."""
    ix = 0.0
    shifts = (0.0,) if width is None else (-width, 0.0, width)
    for s in shifts:
        ix = max(ix, min(a[0] + a[2], b[0] + s + b[2]) - max(a[0], b[0] + s))
    iy = min(a[1] + a[3], b[1] + b[3]) - max(a[1], b[1])
    if ix <= 0 or iy <= 0:
        return 0.0
    inter = ix * iy
    return inter / (a[2] * a[3] + b[2] * b[3] - inter)


def augment(crop, rng, strong=False):
    """Photometric jitter of one RGB crop: channel gains, gamma, contrast, blur, noise; strong also loses
    resolution (down- and up-sampling) and blurs more, as far-away or moving cars do on a real camera."""
    img = crop.astype(np.float32) / 255.0
    img = img * rng.uniform(0.75, 1.25, 3)[None, None, :]
    img = np.clip(img, 0.0, 1.0) ** rng.uniform(0.7, 1.4)
    mean = img.mean()
    img = mean + (img - mean) * rng.uniform(0.6, 1.3)
    if strong and rng.random() < 0.5:
        small = int(rng.integers(16, 40))
        img = cv2.resize(cv2.resize(img, (small, small), interpolation=cv2.INTER_AREA), (WINDOW, WINDOW),
                         interpolation=cv2.INTER_LINEAR)
    if rng.random() < 0.5:
        img = cv2.GaussianBlur(img, (0, 0), rng.uniform(0.4, 2.0 if strong else 1.3))
    img = img + rng.normal(0.0, rng.uniform(0.0, 0.03), img.shape).astype(np.float32)
    return np.clip(img * 255.0 + 0.5, 0, 255).astype(np.uint8)


def clutter(crop, rng):
    """Straight bright or dark stripes across a negative crop (lane markings, rails, kerbs the simulated
    floors and walls lack)."""
    img = crop.copy()
    for _ in range(rng.integers(1, 4)):
        angle = rng.uniform(-0.6, 0.6) if rng.random() < 0.7 else rng.uniform(-math.pi / 2, math.pi / 2)
        cx, cy = rng.uniform(0, WINDOW, 2)
        dx, dy = 80 * math.cos(angle), 80 * math.sin(angle)
        level = float(rng.choice([rng.uniform(150, 255), rng.uniform(0, 60)]))
        cv2.line(img, (int(cx - dx), int(cy - dy)), (int(cx + dx), int(cy + dy)), (level,) * 3,
                 int(rng.integers(1, 5)), cv2.LINE_AA)
    return img


# --- domain randomisation: from crisp renders towards a real road camera -------------------------------
def _smooth_noise(rng, shape, scale):
    """Low-frequency noise in [-1, 1] of the given (rows, cols) shape, features about `scale` pixels."""
    rows, cols = shape
    small = rng.uniform(-1.0, 1.0, (max(2, int(rows / scale) + 2), max(2, int(cols / scale) + 2)))
    return cv2.resize(small.astype(np.float32), (cols, rows), interpolation=cv2.INTER_CUBIC).clip(-1.0, 1.0)


def _grey_tint(rng, level, spread=0.06):
    return np.clip(level * (1.0 + rng.uniform(-spread, spread, 3)), 0, 255).astype(np.float32)


def _line(img, p, q, colour, thickness):
    cv2.line(img, (int(round(p[0] * 4)), int(round(p[1] * 4))), (int(round(q[0] * 4)), int(round(q[1] * 4))),
             tuple(float(c) for c in colour), max(1, int(round(thickness))), cv2.LINE_AA, shift=2)


def outdoor_patch(rng, size=WINDOW, horizon=None):
    """A procedural road-side scene (size x size RGB uint8, no car): asphalt with lane markings below a
    horizon line, and above it sky, trees, a guard rail, a concrete barrier or a wall, with the slants a
    road camera sees. Backgrounds for rendered cars and outdoor-like negatives; all from `rng`."""
    s = float(size)
    img = np.empty((size, size, 3), np.float32)
    h0 = (horizon if horizon is not None else rng.uniform(-0.1, 0.9)) * s
    slope = math.tan(rng.uniform(-0.5, 0.5)) if rng.random() < 0.6 else math.tan(rng.uniform(-0.12, 0.12))
    ys, xs = np.mgrid[0:size, 0:size].astype(np.float32)
    edge = h0 + slope * (xs - 0.5 * s)  # the ground line
    ground = ys >= edge
    # Above: sky, vegetation or a wall (a band of it may be cut by the sky).
    kind = rng.choice(["sky", "trees", "trees", "wall"])
    if kind == "sky":
        top = _grey_tint(rng, rng.uniform(150, 250), 0.1) * (1.0 + 0.15 * (ys / s - 0.5))[..., None]
    elif kind == "trees":
        tex = 0.6 * _smooth_noise(rng, (size, size), rng.uniform(2, 6)) + 0.4 * _smooth_noise(rng, (size, size), 12)
        base = np.array([rng.uniform(30, 110), rng.uniform(45, 130), rng.uniform(25, 90)], np.float32)
        top = base[None, None, :] * (1.0 + 0.45 * tex[..., None])
        if rng.random() < 0.5:  # sky above the tree line
            line = h0 - rng.uniform(0.1, 0.6) * s + 6.0 * _smooth_noise(rng, (1, size), 8)[0]
            sky = ys < line[None, :]
            top[sky] = _grey_tint(rng, rng.uniform(150, 245), 0.1)
    else:
        top = _grey_tint(rng, rng.uniform(70, 200)) * (1.0 + 0.1 * _smooth_noise(rng, (size, size), 10))[..., None]
    img[:] = top
    # Below: asphalt, darker or lighter, with fine grain and a distance gradient.
    asphalt = _grey_tint(rng, rng.uniform(55, 165), 0.05)
    grain = 0.05 * rng.standard_normal((size, size)).astype(np.float32) + 0.08 * _smooth_noise(rng, (size, size), 16)
    road = asphalt[None, None, :] * (1.0 + grain[..., None])
    img[ground] = road[ground]
    # Lane markings: straight lines towards a vanishing point, some dashed.
    for _ in range(rng.integers(0, 4)):
        vx = rng.uniform(-1.0, 2.0) * s
        x1 = rng.uniform(-0.5, 1.5) * s
        colour = _grey_tint(rng, rng.uniform(170, 250), 0.08) if rng.random() < 0.85 else np.array(
            [230, 200, 60], np.float32)
        p, q = (vx, h0 + slope * (vx - 0.5 * s)), (x1, 1.6 * s)
        mark = np.zeros((size, size), np.float32)
        _line(mark, p, q, (1.0,), rng.uniform(1.0, 5.0))
        if rng.random() < 0.4:  # dashes
            period = rng.uniform(10, 30)
            mark *= (np.mod(ys, period) < rng.uniform(0.4, 0.7) * period)
        mark *= ground
        img = img * (1 - mark[..., None]) + colour[None, None, :] * mark[..., None]
    # Road furniture along the horizon: guard rail (bright bands, dark posts) or a concrete barrier.
    furniture = rng.choice(["none", "rail", "rail", "barrier"])
    if furniture != "none":
        base = h0 + rng.uniform(-0.05, 0.25) * s
        rail_slope = slope + math.tan(rng.uniform(-0.35, 0.35))
        line = base + rail_slope * (xs[0] - 0.5 * s)
        if furniture == "rail":
            band = rng.uniform(2.0, 8.0)
            metal = _grey_tint(rng, rng.uniform(120, 230), 0.05)
            for k, lo in enumerate((line - 2.5 * band, line - band)):
                if k == 0 and rng.random() < 0.5:
                    continue
                inside = (ys >= lo[None, :]) & (ys < lo[None, :] + band)
                shade = 1.0 - 0.35 * (ys - lo[None, :]) / band
                img[inside] = (metal[None, None, :] * shade[..., None])[inside]
            period = rng.uniform(8, 24)
            phase = rng.uniform(0, period)
            posts = (np.mod(xs - phase, period) < rng.uniform(1.0, 3.0)) & (ys >= line[None, :]) & \
                    (ys < line[None, :] + rng.uniform(3.0, 10.0))
            img[posts] = _grey_tint(rng, rng.uniform(20, 80))
        else:
            height = rng.uniform(6.0, 20.0)
            inside = (ys >= line[None, :] - height) & (ys < line[None, :])
            concrete = _grey_tint(rng, rng.uniform(120, 220), 0.04)
            shade = 1.0 - 0.25 * (ys - line[None, :] + height) / height
            img[inside] = (concrete[None, None, :] * shade[..., None])[inside]
    return np.clip(img + 0.5, 0, 255).astype(np.uint8)


def object_mask(scene, camera_model, image):
    """uint8 mask (255 = an object's pixel) of a rendered frame: it differs from the same frame rendered
    without objects (walls, floor and the per-pixel sensor noise do not depend on the objects)."""
    empty = Scene(**{**scene.__dict__, "objects": []})
    background = render_image(empty, camera_model)
    return np.where(np.any(image != background, axis=2), 255, 0).astype(np.uint8)


def composite(crop, mask, background, rng):
    """The objects of a crop (mask 255) in front of another background, with a soft contact shadow
    below them."""
    alpha = cv2.GaussianBlur(mask.astype(np.float32) / 255.0, (0, 0), rng.uniform(0.4, 0.9))[..., None]
    bg = background.astype(np.float32)
    rows = np.flatnonzero(mask.max(axis=1) > 0)
    if len(rows):  # the road darkens under a car
        bottom = rows[-1]
        ys = np.arange(WINDOW, dtype=np.float32)[:, None, None]
        shadow = np.clip(1.0 - (ys - bottom) / rng.uniform(2.0, 6.0), 0.0, 1.0) * (ys >= bottom - 2)
        bg *= 1.0 - rng.uniform(0.3, 0.7) * shadow
    out = alpha * crop.astype(np.float32) + (1.0 - alpha) * bg
    return np.clip(out + 0.5, 0, 255).astype(np.uint8)


def camera_degrade(crop, rng):
    """Make a crisp render look like a crop of road video: soft shading over the body, colour cast, low
    contrast, gamma, resolution loss (down- and up-sampling), defocus or motion blur, sensor noise and
    JPEG artefacts, each with a random strength."""
    img = crop.astype(np.float32) / 255.0
    n = img.shape[0]
    if rng.random() < 0.7:  # shading gradient and vignetting
        ys, xs = np.mgrid[-1:1:n * 1j, -1:1:n * 1j].astype(np.float32)
        gain = 1.0 + rng.uniform(-0.25, 0.25) * xs + rng.uniform(-0.25, 0.25) * ys
        gain -= rng.uniform(0.0, 0.3) * (xs ** 2 + ys ** 2) * 0.5
        gain += 0.15 * _smooth_noise(rng, (n, n), n / 3.0)
        img *= gain[..., None]
    img *= (rng.uniform(0.85, 1.15, 3) * rng.uniform(0.6, 1.3))[None, None, :]
    img = np.clip(img, 0.0, 1.0) ** rng.uniform(0.6, 1.6)
    mean = img.mean()
    img = mean + (img - mean) * rng.uniform(0.4, 1.05)
    if rng.random() < 0.7:  # resolution loss
        small = int(rng.integers(14, 48))
        up = cv2.INTER_LINEAR if rng.random() < 0.5 else cv2.INTER_CUBIC
        img = cv2.resize(cv2.resize(img, (small, small), interpolation=cv2.INTER_AREA), (n, n), interpolation=up)
    if rng.random() < 0.6:
        img = cv2.GaussianBlur(img, (0, 0), rng.uniform(0.4, 1.8))
    if rng.random() < 0.25:  # motion blur, mostly sideways or along the view
        length = int(rng.integers(3, 8))
        kernel = np.zeros((length, length), np.float32)
        kernel[length // 2] = 1.0 / length
        rot = cv2.getRotationMatrix2D(((length - 1) / 2.0, (length - 1) / 2.0), rng.uniform(-90, 90), 1.0)
        kernel = cv2.warpAffine(kernel, rot, (length, length))
        img = cv2.filter2D(img, -1, kernel / max(kernel.sum(), 1e-6))
    img = img + rng.normal(0.0, rng.uniform(0.0, 0.035), img.shape).astype(np.float32)
    out = np.clip(img * 255.0 + 0.5, 0, 255).astype(np.uint8)
    if rng.random() < 0.5:
        ok, buf = cv2.imencode(".jpg", out, [cv2.IMWRITE_JPEG_QUALITY, int(rng.integers(25, 90))])
        out = cv2.imdecode(buf, cv2.IMREAD_UNCHANGED)
    return np.ascontiguousarray(out)


def degrade_frame(image, rng):
    """Camera degradation of a whole panorama (for held-out calibration renders): blur or resolution
    loss, contrast, gamma, noise and JPEG, with one random strength per frame."""
    img = image.astype(np.float32) / 255.0
    h, w = img.shape[:2]
    img *= (rng.uniform(0.9, 1.1, 3) * rng.uniform(0.7, 1.2))[None, None, :]
    img = np.clip(img, 0.0, 1.0) ** rng.uniform(0.7, 1.4)
    mean = img.mean()
    img = mean + (img - mean) * rng.uniform(0.55, 1.0)
    if rng.random() < 0.5:
        f = rng.uniform(0.5, 0.8)
        small = cv2.resize(img, (int(w * f), int(h * f)), interpolation=cv2.INTER_AREA)
        img = cv2.resize(small, (w, h), interpolation=cv2.INTER_LINEAR)
    else:
        img = cv2.GaussianBlur(img, (0, 0), rng.uniform(0.5, 1.2))
    img = img + rng.normal(0.0, rng.uniform(0.0, 0.025), img.shape).astype(np.float32)
    out = np.clip(img * 255.0 + 0.5, 0, 255).astype(np.uint8)
    ok, buf = cv2.imencode(".jpg", out, [cv2.IMWRITE_JPEG_QUALITY, int(rng.integers(40, 90))])
    return np.ascontiguousarray(cv2.imdecode(buf, cv2.IMREAD_UNCHANGED))


@dataclass
class Dataset:
    positives: np.ndarray  # (N, 64, 64, 3) uint8 RGB
    negatives: np.ndarray
    frames: list  # Frame of every scene, for hard-negative mining and evaluation


def _random_negative(rng, frame, camera_model, min_side, max_side, avoid):
    h = camera_model.height
    v0 = float(camera_model.angles_to_pixel(0.0, 0.0)[1])
    for _ in range(20):
        side = math.exp(rng.uniform(math.log(min_side), math.log(max_side)))
        box_h = side / WINDOW_MARGIN
        if rng.random() < 0.8:  # where the detector searches
            cy = v0 + rng.uniform(-0.35, 0.35) * box_h + rng.uniform(-6, 6)
        else:
            cy = rng.uniform(0.5 * side, max(0.5 * side, h - 0.5 * side))
        cx = rng.uniform(0, camera_model.width)
        box = window_box(cx, cy, side)
        if all(wrap_iou(box, a, camera_model.width) < 0.3 for a in avoid):
            return cx, cy, side
    return None


def generate(seed, scenes=200, camera_model=None, negatives_per_scene=12, positive_jitter=2,
             augment_crops=True, min_side=20.0, max_side=160.0, domain=0.0, outdoor_negatives_per_scene=0,
             degrade_frames=0.0, car_variety=False, positive_max_angle=REAR_MAX_ANGLE, warp=0.0, whole_views=0):
    """Render `scenes` random scenes and cut positive and negative crops from them (deterministic).
    augment_crops: False, True (photometric jitter) or "strong" (also low resolution, blur, stripes).
    domain: the fraction of crops turned into road-camera look-alikes: the rendered objects composited in
    front of a procedural road-side background (outdoor_patch) and degraded like video (camera_degrade);
    these skip augment_crops. outdoor_negatives_per_scene: procedural road-side negatives per scene.
    degrade_frames: the fraction of whole panoramas degraded (degrade_frame) before anything is cut.
    car_variety: cars of more varied proportions (random_scene). positive_max_angle: rears seen up to this
    angle (rad; otherwise as a positive: near enough, visible) also give positive crops, though evaluation
    ignores them beyond REAR_MAX_ANGLE. warp: positive views are also squeezed or stretched by up to
    exp(+-warp) in aspect and scaled by up to exp(+-warp). whole_views: views per positive rear of its whole
    box with a 2-15% border each way, squeezed into the square (the framing of real road-camera car crops,
    which show the car's sides; the detector's square window is narrower than a rear)."""
    if augment_crops not in (False, True, "strong"):
        raise ValueError("augment_crops must be False, True or 'strong', got %r" % (augment_crops,))
    if not (0.0 <= domain <= 1.0 and 0.0 <= degrade_frames <= 1.0) or outdoor_negatives_per_scene < 0:
        raise ValueError("domain and degrade_frames must be fractions in [0, 1] and "
                         "outdoor_negatives_per_scene >= 0")
    rng = np.random.default_rng(seed)
    camera_model = camera_model or EquirectangularCamera()
    pos, neg, frames = [], [], []
    pos_done, neg_done = [], []  # crops already made road-like (no further jitter)
    width = camera_model.width

    def cut(frame, mask, window, horizons, is_pos, aspect=1.0):
        # Random draws only where domain > 0: the plain data set stays the same.
        crop = crop_window(frame.image, *window, aspect=aspect)
        if domain <= 0.0 or rng.random() >= domain:
            return crop, False
        if rng.random() < 0.75:
            m = crop_window(mask, *window, aspect=aspect) if mask is not None else np.zeros(crop.shape[:2], np.uint8)
            if is_pos or m.any() or rng.random() < 0.5:
                horizon = None if horizons is None else rng.uniform(*horizons)
                crop = composite(crop, m, outdoor_patch(rng, WINDOW, horizon), rng)
        return camera_degrade(crop, rng), True

    for _ in range(scenes):
        scene = random_scene(rng, car_variety=car_variety)
        frame = render(scene, camera_model)
        mask = object_mask(scene, camera_model, frame.image) if domain > 0.0 else None
        if degrade_frames > 0.0 and rng.random() < degrade_frames:
            frame = Frame(degrade_frame(frame.image, rng), frame.rears, frame.others)
        frames.append(frame)
        avoid = [r.box for r in frame.rears]
        for rear in frame.rears:
            if not (rear.positive or (rear.angle <= positive_max_angle and rear.visible >= MIN_VISIBLE
                                      and DISTANCE_RANGE[0] <= rear.distance <= DISTANCE_RANGE[1])):
                continue
            cx, cy, side = rear.window
            views = [(cx, cy, side, 1.0)]
            for _ in range(positive_jitter):
                x, y = cx + rng.uniform(-0.06, 0.06) * side, cy + rng.uniform(-0.06, 0.06) * side
                scale = math.exp(rng.uniform(-0.08, 0.08))
                if warp:
                    scale *= math.exp(rng.uniform(-warp, warp))
                views.append((x, y, side * scale, math.exp(rng.uniform(-warp, warp)) if warp else 1.0))
            bx, by, bw, bh = rear.box
            for _ in range(whole_views):
                mw, mh = rng.uniform(1.04, 1.3), rng.uniform(1.04, 1.3)
                x = bx + 0.5 * bw + rng.uniform(-0.03, 0.03) * bw
                y = by + 0.5 * bh + rng.uniform(-0.03, 0.03) * bh
                views.append((x, y, math.sqrt(mw * bw * mh * bh), math.sqrt(mw * bw / (mh * bh))))
            for v in views:
                crop, done = cut(frame, mask, v[:3], (0.35, 0.75), True, aspect=v[3])
                pos += [crop, crop[:, ::-1]]
                pos_done += [done, done]
        for box in frame.others:  # car sides and fronts, containers: hard negatives
            x, y, w, h = box
            side = WINDOW_MARGIN * h * rng.uniform(0.5, 1.0)
            for _ in range(2):
                cx, cy = x + rng.uniform(0.2, 0.8) * w, y + 0.5 * h + rng.uniform(-0.1, 0.1) * h
                if all(wrap_iou(window_box(cx, cy, side), a, width) < 0.3 for a in avoid):
                    crop, done = cut(frame, mask, (cx, cy, side), (0.2, 0.8), False)
                    neg.append(crop)
                    neg_done.append(done)
        for _ in range(negatives_per_scene):
            window = _random_negative(rng, frame, camera_model, min_side, max_side, avoid)
            if window is not None:
                crop, done = cut(frame, mask, window, None, False)
                neg.append(crop)
                neg_done.append(done)
        for _ in range(outdoor_negatives_per_scene):
            crop = outdoor_patch(rng)
            neg.append(camera_degrade(crop, rng) if rng.random() < 0.8 else crop)
            neg_done.append(True)
    strong = augment_crops == "strong"
    if augment_crops:
        pos = [augment(c, rng, strong) if not d and rng.random() < 0.5 else c for c, d in zip(pos, pos_done)]
        neg = [augment(c, rng, strong) if not d and rng.random() < 0.5 else c for c, d in zip(neg, neg_done)]
    if strong:
        neg += [clutter(neg[i], rng) for i in rng.integers(0, len(neg), len(neg) // 3)] if neg else []
    shape = (-1, WINDOW, WINDOW, 3)
    return Dataset(np.array(pos, np.uint8).reshape(shape), np.array(neg, np.uint8).reshape(shape), frames)
