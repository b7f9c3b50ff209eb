"""Camera frames for the page: raw image -> JPEG, with the detections matched to localized objects."""
import math

import cv2
import numpy as np

__all__ = ["image_array", "encode_jpeg", "match_object", "detection_boxes", "RateLimiter"]

_CHANNELS = {"rgb8": 3, "bgr8": 3, "rgba8": 4, "bgra8": 4, "mono8": 1, "8UC1": 1, "8UC3": 3}


def image_array(encoding, height, width, step, data):
    """sensor_msgs/Image fields -> BGR (or grey) uint8 array; ValueError for encodings it cannot show."""
    channels = _CHANNELS.get(encoding)
    if channels is None:
        raise ValueError("cannot show %r images (supported: %s)" % (encoding, ", ".join(sorted(_CHANNELS))))
    if height <= 0 or width <= 0 or step < width * channels or len(data) < step * height:
        raise ValueError("image of %d x %d, step %d holds %d bytes" % (width, height, step, len(data)))
    rows = np.frombuffer(bytes(data), dtype=np.uint8, count=step * height).reshape(height, step)
    pixels = rows[:, :width * channels].reshape(height, width, channels)
    if encoding.startswith("rgb"):
        return cv2.cvtColor(pixels, cv2.COLOR_RGB2BGR if channels == 3 else cv2.COLOR_RGBA2BGR)
    if encoding == "bgra8":
        return cv2.cvtColor(pixels, cv2.COLOR_BGRA2BGR)
    return pixels[:, :, 0] if channels == 1 else pixels


def encode_jpeg(image, max_width=1024, quality=75):
    """(JPEG bytes, scale) of the image, shrunk to at most max_width pixels wide."""
    scale = 1.0
    if image.shape[1] > max_width:
        scale = max_width / float(image.shape[1])
        image = cv2.resize(image, (max_width, max(1, int(round(image.shape[0] * scale)))),
                           interpolation=cv2.INTER_AREA)
    ok, jpeg = cv2.imencode(".jpg", image, [cv2.IMWRITE_JPEG_QUALITY, int(quality)])
    if not ok:
        raise RuntimeError("JPEG encoding failed")
    return jpeg.tobytes(), scale


def match_object(label, origin, direction, objects, max_distance=3.0):
    """Id of the localized object of this label closest to the detection's ray (origin + t direction,
    t > 0), if within max_distance metres of it; "" otherwise. objects: dicts with id, label, x, y."""
    dx, dy = direction[0], direction[1]
    norm = math.hypot(dx, dy)
    if norm < 1e-9:
        return ""
    dx, dy = dx / norm, dy / norm
    best, best_d = "", max_distance
    for obj in objects:
        if obj["label"] != label:
            continue
        ox, oy = obj["x"] - origin[0], obj["y"] - origin[1]
        along = ox * dx + oy * dy
        if along <= 0:
            continue
        across = abs(ox * dy - oy * dx)
        if across <= best_d:
            best, best_d = obj["id"], across
    return best


def detection_boxes(detections, objects, scale, max_distance=3.0):
    """Detections (dicts: label, detector, confidence, origin, direction, box [x, y, w, h] in source
    pixels) -> the page's boxes in JPEG pixels, each with the matching object's id."""
    out = []
    for d in detections:
        x, y, w, h = d["box"]
        out.append({"label": d["label"], "detector": d["detector"], "confidence": round(float(d["confidence"]), 3),
                    "box": [round(x * scale, 1), round(y * scale, 1), round(w * scale, 1), round(h * scale, 1)],
                    "object_id": match_object(d["label"], d["origin"], d["direction"], objects, max_distance)})
    return out


class RateLimiter:
    """True at most `rate` times a second of the clock passed in (rate <= 0: always)."""

    def __init__(self, rate):
        self.period = 1.0 / rate if rate > 0 else 0.0
        self._next = -math.inf

    def ready(self, now):
        if now < self._next:
            return False
        self._next = now + self.period if now - self._next > self.period else self._next + self.period
        return True
