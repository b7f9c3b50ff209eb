"""nifti_ocu: the Operator Control Unit, a web page served by the robot's workspace (ROS-free core: map tiles,
camera frames, the page's protocol and its validation, the websocket hub and the aiohttp server)."""
from .camera import RateLimiter, encode_jpeg, image_array, match_object, detection_boxes
from .hub import Hub, Outbox
from .params import OcuParams
from .protocol import Command, Rejected, pack, unpack, parse_command, parse_binary_command
from .server import OcuServer, new_token
from .tiles import GridGeometry, TileLayer, occupancy_image
from .trail import Trail

__all__ = ["RateLimiter", "encode_jpeg", "image_array", "match_object", "detection_boxes", "Hub", "Outbox",
           "OcuParams", "Command", "Rejected", "pack", "unpack", "parse_command", "parse_binary_command",
           "OcuServer", "new_token", "GridGeometry", "TileLayer", "occupancy_image", "Trail"]
