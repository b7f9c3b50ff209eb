"""The page's messages (PROTOCOL.md): binary framing, and validation of what the page sends.

Everything from the page is data. `parse_command` and `parse_binary_command` return a `Command` with checked
fields or raise `Rejected` with a reason the page is shown; nothing here evaluates or forwards raw text.
"""
import json
import math
import re
import struct
from dataclasses import dataclass, field

__all__ = ["Rejected", "Command", "pack", "unpack", "parse_command", "parse_binary_command", "TokenBucket",
           "BUTTONS", "DIRECTIONS", "MAX_TEXT_MESSAGE", "MAX_AUDIO_BYTES"]

MAX_TEXT_MESSAGE = 8 * 1024
MAX_AUDIO_BYTES = 2 * 1024 * 1024
MAX_HEADER = 4 * 1024
MAX_COORDINATE = 1.0e5
BUTTONS = ("explore", "stop", "resume")
DIRECTIONS = ("forward", "back", "left", "right")
_OBJECT_ID = re.compile(r"^[A-Za-z][A-Za-z0-9_]{0,63}$")
_ID = re.compile(r"^[A-Za-z0-9_.:-]{1,32}$")


class Rejected(ValueError):
    """A message from the page that is not taken; str() is the reason."""

    def __init__(self, reason, message_id=None):
        super().__init__(reason)
        self.message_id = message_id


@dataclass
class Command:
    type: str
    id: object = None
    text: str = ""
    point: tuple = None
    object_id: str = ""
    name: str = ""
    direction: str = ""
    audio: bytes = field(default=b"", repr=False)


def pack(header, payload=b""):
    """A binary frame: uint32 LE length, JSON header, payload."""
    head = json.dumps(header, separators=(",", ":")).encode("utf-8")
    return struct.pack("<I", len(head)) + head + payload


def unpack(frame):
    """(header dict, payload bytes) of a binary frame; Rejected when malformed."""
    if len(frame) < 4:
        raise Rejected("binary message shorter than its length field")
    (n,) = struct.unpack_from("<I", frame)
    if n > MAX_HEADER or 4 + n > len(frame):
        raise Rejected("binary message header of %d bytes does not fit (at most %d)" % (n, MAX_HEADER))
    try:
        header = json.loads(frame[4:4 + n].decode("utf-8"))
    except (UnicodeDecodeError, ValueError) as error:
        raise Rejected("binary message header is not JSON: %s" % error)
    if not isinstance(header, dict):
        raise Rejected("binary message header must be a JSON object")
    return header, bytes(frame[4 + n:])


def parse_command(text, max_text=300):
    """Command from a text message of the page."""
    if len(text) > MAX_TEXT_MESSAGE:
        raise Rejected("message of %d bytes is too large (at most %d)" % (len(text), MAX_TEXT_MESSAGE))
    try:
        message = json.loads(text)
    except ValueError as error:
        raise Rejected("message is not JSON: %s" % error)
    if not isinstance(message, dict):
        raise Rejected("message must be a JSON object")
    message_id = _message_id(message)
    kind = message.get("type")
    try:
        if kind == "say":
            return Command("say", message_id, text=_text(message, max_text), point=_optional_point(message),
                           object_id=_optional_object(message))
        if kind == "click":
            return Command("click", message_id, point=(_coordinate(message, "x"), _coordinate(message, "y")))
        if kind == "button":
            return Command("button", message_id, name=_choice(message, "name", BUTTONS))
        if kind == "direct":
            return Command("direct", message_id, direction=_choice(message, "direction", DIRECTIONS))
    except Rejected as rejected:
        raise Rejected(str(rejected), message_id)
    raise Rejected("unknown message type %s (expected say, click, button or direct)" % _show(kind), message_id)


def parse_binary_command(frame):
    """Command from a binary message of the page (only `recognize` with a WAV payload)."""
    if len(frame) > MAX_AUDIO_BYTES + MAX_HEADER + 4:
        raise Rejected("binary message of %d bytes is too large (at most %d of audio)" % (len(frame), MAX_AUDIO_BYTES))
    header, payload = unpack(frame)
    message_id = _message_id(header)
    if header.get("type") != "recognize":
        raise Rejected("unknown binary message type %s (expected recognize)" % _show(header.get("type")), message_id)
    try:
        if not payload:
            raise Rejected("recognize needs the recorded audio as a WAV payload")
        return Command("recognize", message_id, point=_optional_point(header), object_id=_optional_object(header),
                       audio=payload)
    except Rejected as rejected:
        raise Rejected(str(rejected), message_id)


class TokenBucket:
    """At most `rate` messages a second on average, bursts of `burst`; `take(now)` False when over."""

    def __init__(self, rate=20.0, burst=40.0):
        self.rate, self.burst = float(rate), float(burst)
        self.tokens, self.stamp = float(burst), None

    def take(self, now):
        if self.stamp is not None:
            self.tokens = min(self.burst, self.tokens + (now - self.stamp) * self.rate)
        self.stamp = now
        if self.tokens < 1.0:
            return False
        self.tokens -= 1.0
        return True


def _show(value):
    return repr(value)[:40]


def _message_id(message):
    value = message.get("id")
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, str)):
        raise Rejected("id must be an integer or a short string, not %s" % _show(value))
    if isinstance(value, int) and not 0 <= value < 2 ** 53:
        raise Rejected("id %s out of range" % value)
    if isinstance(value, str) and not _ID.match(value):
        raise Rejected("id must be 1..32 letters, digits or _.:-")
    return value


def _text(message, max_text):
    text = message.get("text")
    if not isinstance(text, str):
        raise Rejected("say needs a text string")
    text = text.strip()
    if not text:
        raise Rejected("say needs a non-empty text")
    if len(text) > max_text:
        raise Rejected("text of %d characters is too long (at most %d)" % (len(text), max_text))
    return text


def _number(value, what):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise Rejected("%s must be a finite number, not %s" % (what, _show(value)))
    if abs(value) > MAX_COORDINATE:
        raise Rejected("%s = %s is out of range (|value| <= %g m)" % (what, value, MAX_COORDINATE))
    return float(value)


def _coordinate(message, key):
    if key not in message:
        raise Rejected("%s missing" % key)
    return _number(message[key], key)


def _optional_point(message):
    point = message.get("point")
    if point is None:
        return None
    if not isinstance(point, list) or len(point) != 2:
        raise Rejected("point must be [x, y]")
    return (_number(point[0], "point x"), _number(point[1], "point y"))


def _optional_object(message):
    value = message.get("object_id")
    if value is None or value == "":
        return ""
    if not isinstance(value, str) or not _OBJECT_ID.match(value):
        raise Rejected("object_id must be an object's id such as car_1, not %s" % _show(value))
    return value


def _choice(message, key, allowed):
    value = message.get(key)
    if value not in allowed:
        raise Rejected("%s must be one of %s, not %s" % (key, ", ".join(allowed), _show(value)))
    return value
