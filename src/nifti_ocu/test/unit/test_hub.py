import asyncio
import json

import numpy as np

from nifti_ocu import GridGeometry, Hub, TileLayer, unpack


def run(coroutine):
    return asyncio.new_event_loop().run_until_complete(coroutine)


def kinds(items):
    out = []
    for data in items:
        out.append(json.loads(data)["type"] if isinstance(data, str) else unpack(data)[0]["type"])
    return out


def layer_update(hub, layer, image, geometry):
    reset, tiles = layer.update(image, geometry)
    hub.publish_layer(layer.name, layer.info(), tiles, reset)


async def _newest_state_replaces_older():
    hub = Hub()
    box = hub.connect()
    for i in range(5):
        hub.publish("pose", {"type": "pose", "x": i})
        hub.publish("camera", b"frame%d" % i)
    items = box.take()
    assert len(items) == 2 and json.loads(items[0])["x"] == 4 and items[1] == b"frame4"


def test_a_slow_page_gets_only_the_newest_state():
    run(_newest_state_replaces_older())


async def _connect_gets_geometry_then_tiles_then_state():
    hub = Hub()
    hub.publish("pose", {"type": "pose", "x": 1})
    layer = TileLayer("map", tile_size=64)
    geometry = GridGeometry(128, 64, 0.05, (0.0, 0.0, 0.0))
    layer_update(hub, layer, np.zeros((64, 128), np.uint8), geometry)
    hub.publish("hello", {"type": "hello"})
    box = hub.connect()
    assert kinds(box.take()) == ["hello", "map_info", "tile", "tile", "pose"]
    image = np.zeros((64, 128), np.uint8)
    image[0, 100] = 9
    layer_update(hub, layer, image, geometry)
    assert kinds(box.take()) == ["tile"]


def test_a_new_page_gets_the_map_geometry_before_its_tiles():
    run(_connect_gets_geometry_then_tiles_then_state())


async def _reset_drops_pending_tiles():
    hub = Hub()
    layer = TileLayer("map", tile_size=64)
    box = hub.connect()
    layer_update(hub, layer, np.zeros((64, 128), np.uint8), GridGeometry(128, 64, 0.05, (0.0, 0.0, 0.0)))
    layer_update(hub, layer, np.ones((64, 64), np.uint8), GridGeometry(64, 64, 0.05, (1.0, 0.0, 0.0)))
    items = box.take()
    assert kinds(items) == ["map_info", "tile"] and json.loads(items[0])["width"] == 64
    assert len([k for k in hub._state if k[0] == "tile"]) == 1


def test_a_new_map_geometry_replaces_the_old_tiles():
    run(_reset_drops_pending_tiles())


async def _overflow_marks_the_outbox():
    hub = Hub(max_pending_bytes=1000)
    box = hub.connect()
    for i in range(20):
        hub.publish(("tile", "map", i, 0), b"x" * 100)
    assert box.overflowed


def test_a_page_far_behind_is_marked_for_closing():
    run(_overflow_marks_the_outbox())
