"""Parameters of the OCU node (each is the private ROS parameter ~<name>), with their documented defaults."""
from dataclasses import dataclass, field, fields

__all__ = ["OcuParams"]


def _default_sizes():
    return {"car": [4.3, 1.8], "container": [6.1, 2.4]}


@dataclass
class OcuParams:
    host: str = "127.0.0.1"
    """Address the server binds. 127.0.0.1 keeps the OCU on this machine; 0.0.0.0 serves every interface."""
    port: int = 8080
    """TCP port of the page and the websocket."""
    token: str = ""
    """Access token every request needs; "" = a random one per start, logged as the URL to open."""
    web_dir: str = ""
    """Folder of the page; "" = the package's web/ folder."""
    map_frame: str = "map"
    """Frame of the map, the robot pose and the clicked points."""
    base_frame: str = "base_link"
    """The robot's frame; its pose is looked up in map_frame through tf."""
    pose_rate: float = 10.0
    """Hz of robot pose updates sent to the page."""
    trail_step: float = 0.2
    """m between the trail's points."""
    trail_max: int = 2000
    """Points the trail keeps (oldest dropped)."""
    tile_size: int = 128
    """Cells per side of a map tile; only changed tiles are sent."""
    region_alpha: int = 110
    """Opacity (0..255) of the region colours over the map."""
    camera_rate: float = 5.0
    """Hz of camera frames sent to the page (newer frames replace older ones a slow page has not read)."""
    camera_max_width: int = 1024
    """Frames wider than this are shrunk before JPEG encoding (pixels)."""
    jpeg_quality: int = 75
    """JPEG quality of the camera frames (1..100)."""
    detection_max_age: float = 1.0
    """s: detections older than this are not drawn on a frame."""
    match_distance: float = 3.0
    """m: a detection's ray passing this close to a localized object of its label selects that object."""
    object_sizes: dict = field(default_factory=_default_sizes)
    """{label: [length, width]} of the boxes drawn for localized objects (m); 1 x 1 m for other labels."""
    click_grace_s: float = 2.0
    """A map click alone becomes "go here" after this many seconds unless the operator types or talks."""
    direct_step_m: float = 0.5
    """Length of one direct-control move (m)."""
    max_text: int = 300
    """Longest utterance the page may send (characters); the dialogue has the same limit."""
    status_period: float = 1.0
    """s between polls of /planner/status for components and queued tasks."""
    rate_limit: float = 20.0
    """Messages a second a page may send on average."""
    rate_burst: float = 40.0
    """Messages a page may send in a burst."""
    send_timeout: float = 5.0
    """s a page may take to read a message before it is disconnected."""
    service_timeout: float = 10.0
    """s the node waits for the planner's direct control or the recognizer."""

    def validate(self):
        if not 0 < self.port < 65536:
            raise ValueError("port must be in 1..65535, got %r" % self.port)
        for name in ("pose_rate", "camera_rate", "trail_step", "status_period", "rate_limit", "rate_burst",
                     "send_timeout", "service_timeout", "direct_step_m", "match_distance", "detection_max_age"):
            if not getattr(self, name) > 0:
                raise ValueError("%s must be positive, got %r" % (name, getattr(self, name)))
        if not 1 <= self.jpeg_quality <= 100:
            raise ValueError("jpeg_quality must be in 1..100, got %r" % self.jpeg_quality)
        if not 0 <= self.region_alpha <= 255:
            raise ValueError("region_alpha must be in 0..255, got %r" % self.region_alpha)
        if self.tile_size < 16 or self.trail_max < 2 or self.camera_max_width < 64 or self.max_text < 1:
            raise ValueError("tile_size >= 16, trail_max >= 2, camera_max_width >= 64 and max_text >= 1 needed")
        if self.click_grace_s < 0:
            raise ValueError("click_grace_s must be >= 0, got %r" % self.click_grace_s)
        for label, size in self.object_sizes.items():
            if not (isinstance(size, (list, tuple)) and len(size) == 2 and all(float(v) > 0 for v in size)):
                raise ValueError("object_sizes[%r] must be [length, width] in m, got %r" % (label, size))
        return self

    @classmethod
    def from_getter(cls, get):
        """Parameters read with get(name, default) (e.g. rospy.get_param('~' + name, default)), checked."""
        values = {}
        for f in fields(cls):
            default = f.default_factory() if callable(f.default_factory) else f.default
            value = get(f.name, default)
            values[f.name] = value if isinstance(default, dict) else type(default)(value)
        return cls(**values).validate()
