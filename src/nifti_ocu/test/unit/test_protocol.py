import json

import pytest

from nifti_ocu import Rejected, pack, parse_binary_command, parse_command, unpack
from nifti_ocu.protocol import MAX_AUDIO_BYTES, TokenBucket


def command(**fields):
    return parse_command(json.dumps(fields))


def test_say_with_point_and_object():
    c = command(type="say", id=7, text="  go behind it ", point=[1.5, -2], object_id="car_1")
    assert (c.type, c.id, c.text, c.point, c.object_id) == ("say", 7, "go behind it", (1.5, -2.0), "car_1")


def test_click_button_direct():
    assert command(type="click", x=3, y=4.5).point == (3.0, 4.5)
    assert command(type="button", name="stop").name == "stop"
    assert command(type="direct", direction="left").direction == "left"


@pytest.mark.parametrize("raw, reason", [
    ("not json", "not JSON"),
    ("[1, 2]", "JSON object"),
    (json.dumps({"type": "launch"}), "unknown message type"),
    (json.dumps({"type": "say"}), "text string"),
    (json.dumps({"type": "say", "text": "   "}), "non-empty"),
    (json.dumps({"type": "say", "text": "go " * 200}), "too long"),
    (json.dumps({"type": "say", "text": "go", "point": [1]}), "point must be"),
    (json.dumps({"type": "say", "text": "go", "point": ["a", 2]}), "finite number"),
    (json.dumps({"type": "say", "text": "go", "object_id": "car_1; halt"}), "object_id"),
    (json.dumps({"type": "click", "x": 1}), "y missing"),
    (json.dumps({"type": "click", "x": 1e9, "y": 0}), "out of range"),
    (json.dumps({"type": "click", "x": True, "y": 0}), "finite number"),
    ('{"type": "click", "x": NaN, "y": 0}', "finite number"),
    (json.dumps({"type": "button", "name": "shutdown"}), "name must be one of"),
    (json.dumps({"type": "direct", "direction": "up"}), "direction must be one of"),
    (json.dumps({"type": "direct", "direction": ["left"]}), "direction must be one of"),
    (json.dumps({"type": "say", "id": {"a": 1}, "text": "go"}), "id must be"),
    (json.dumps({"type": "say", "id": "../../etc", "text": "go"}), "id must be"),
    ("x" * 9000, "too large"),
])
def test_bad_messages_are_rejected_with_a_reason(raw, reason):
    with pytest.raises(Rejected, match=reason):
        parse_command(raw)


def test_rejection_keeps_the_message_id_for_the_ack():
    with pytest.raises(Rejected) as info:
        command(type="direct", id=12, direction="up")
    assert info.value.message_id == 12


def test_binary_frames_round_trip():
    header, payload = unpack(pack({"type": "tile", "x0": 128}, b"\x89PNG"))
    assert header == {"type": "tile", "x0": 128} and payload == b"\x89PNG"


def test_recognize_frame():
    c = parse_binary_command(pack({"type": "recognize", "id": 3, "point": [1, 2]}, b"RIFF...."))
    assert (c.type, c.id, c.point, c.audio) == ("recognize", 3, (1.0, 2.0), b"RIFF....")


@pytest.mark.parametrize("frame, reason", [
    (b"\x01\x02", "shorter"),
    (b"\xff\xff\xff\x7f{}", "does not fit"),
    (b"\x02\x00\x00\x00\xff\xfe", "not JSON"),
    (pack({"type": "tile"}, b"x"), "unknown binary message type"),
    (pack({"type": "recognize"}), "WAV payload"),
    (pack({"type": "recognize"}, b"x" * (MAX_AUDIO_BYTES + 5000)), "too large"),
])
def test_bad_binary_frames_are_rejected(frame, reason):
    with pytest.raises(Rejected, match=reason):
        parse_binary_command(frame)


def test_token_bucket_limits_bursts_and_refills():
    bucket = TokenBucket(rate=10, burst=3)
    assert [bucket.take(0.0) for _ in range(4)] == [True, True, True, False]
    assert bucket.take(0.1) and not bucket.take(0.1)
