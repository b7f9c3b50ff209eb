"""What every page is sent: the retained state, and one bounded outbox per page.

Used on the asyncio loop only. A new state under a key replaces the older one still waiting in an outbox, so
a slow page skips stale camera frames and states and always gets the newest; map tiles are keyed by their
place, so none is lost. A page whose outbox grows past `max_pending_bytes` anyway is closed (it reconnects
and gets the whole state again): a slow or dead browser never holds the node back.
"""
import asyncio
import json
from collections import OrderedDict

from .protocol import pack

__all__ = ["Outbox", "Hub", "encode_text"]

# The order a connecting page gets the retained state in: geometry before tiles, the map under the rest.
_FIRST = ("hello", ("map_info", "map"), ("map_info", "regions"))


def encode_text(message):
    return json.dumps(message, separators=(",", ":"))


def _tile_layer(key):
    """The layer of a tile's key ("tile", layer, x0, y0); None for other keys."""
    return key[1] if isinstance(key, tuple) and key[0] == "tile" else None


class Outbox:
    def __init__(self, max_pending_bytes=16 << 20):
        self.max_pending_bytes = max_pending_bytes
        self._pending = OrderedDict()
        self._bytes = 0
        self.event = asyncio.Event()
        self.overflowed = False

    def put(self, key, data):
        old = self._pending.pop(key, None)
        if old is not None:
            self._bytes -= len(old)
        self._pending[key] = data
        self._bytes += len(data)
        if self._bytes > self.max_pending_bytes:
            self.overflowed = True
        self.event.set()

    def drop_layer(self, layer):
        for key in [k for k in self._pending if _tile_layer(k) == layer]:
            self._bytes -= len(self._pending.pop(key))

    def take(self):
        items = list(self._pending.values())
        self._pending.clear()
        self._bytes = 0
        self.event.clear()
        return items


class Hub:
    def __init__(self, max_pending_bytes=16 << 20):
        self.max_pending_bytes = max_pending_bytes
        self._state = OrderedDict()
        self.clients = set()

    # --- state in ---------------------------------------------------------------------------------
    def publish(self, key, message):
        """A JSON message (dict) or an encoded frame (str / bytes) under key, to every page; kept for pages
        that connect later."""
        data = encode_text(message) if isinstance(message, dict) else message
        if self._state.get(key) == data:
            return                            # unchanged: nothing to send
        self._state.pop(key, None)
        self._state[key] = data
        for box in self.clients:
            box.put(key, data)

    def publish_layer(self, layer, info, tiles, reset):
        """Tiles of a layer (tiles.Tile, with .header() and .png); reset: the geometry changed, so the
        page drops the layer first (a fresh map_info, then every tile)."""
        info_key = ("map_info", layer)
        if reset:
            for key in [k for k in self._state if _tile_layer(k) == layer]:
                del self._state[key]
            for box in self.clients:
                box.drop_layer(layer)
        if reset or info_key not in self._state:
            self.publish(info_key, info)
        for tile in tiles:
            self.publish(("tile", layer) + tile.key, pack(tile.header(), tile.png))

    # --- pages ------------------------------------------------------------------------------------
    def connect(self, greeting=None):
        """A new page's outbox, holding the greeting (a message for this page first) and the retained state."""
        box = Outbox(self.max_pending_bytes)
        if greeting is not None:
            box.put(("greeting",), encode_text(greeting))
        for key in _FIRST:
            if key in self._state:
                box.put(key, self._state[key])
        for layer in ("map", "regions"):
            for key, data in self._state.items():
                if _tile_layer(key) == layer:
                    box.put(key, data)
        for key, data in self._state.items():
            if key not in _FIRST and _tile_layer(key) is None:
                box.put(key, data)
        self.clients.add(box)
        return box

    def disconnect(self, box):
        self.clients.discard(box)
