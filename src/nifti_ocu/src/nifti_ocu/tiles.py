"""Grid layers cut into PNG tiles, re-encoded only where the grid changed.

A layer is a 2-D image in grid order (row 0 = the grid's first row, at the map origin's y). Tiles are
flipped north up, so that the browser draws them without a transform (see PROTOCOL.md, `tile`).
"""
from dataclasses import dataclass

import cv2
import numpy as np

__all__ = ["GridGeometry", "Tile", "TileLayer", "occupancy_image"]

UNKNOWN_GREY = 205
FREE_GREY = 254


@dataclass(frozen=True)
class GridGeometry:
    width: int
    height: int
    resolution: float
    origin: tuple  # (x, y, yaw) of cell (0, 0)'s corner, m and rad

    def info(self, layer, tile, revision):
        return {"type": "map_info", "layer": layer, "width": self.width, "height": self.height,
                "resolution": self.resolution, "origin": list(self.origin), "tile": tile, "revision": revision}


@dataclass(frozen=True)
class Tile:
    layer: str
    x0: int
    y0: int
    w: int
    h: int
    revision: int
    png: bytes

    @property
    def key(self):
        return (self.x0, self.y0)

    def header(self):
        return {"type": "tile", "layer": self.layer, "x0": self.x0, "y0": self.y0, "w": self.w, "h": self.h,
                "revision": self.revision}


def occupancy_image(data, width, height):
    """OccupancyGrid data (-1 unknown, 0..100) -> uint8 grey image in grid order, as map_server draws it:
    unknown 205, free 254, occupied black, probabilities in between."""
    cells = np.asarray(data, dtype=np.int16).reshape(height, width)
    grey = (254 - cells * 254 // 100).astype(np.uint8)
    grey[cells < 0] = UNKNOWN_GREY
    grey[cells == 0] = FREE_GREY
    return grey


class TileLayer:
    """One layer (`map` or `regions`) of the page, with its current tiles.

    `update(image, geometry)` returns (geometry_changed, changed tiles). A tile is re-encoded only when its
    cells differ from the last update; a new geometry (size, resolution or origin) re-encodes everything.
    """

    def __init__(self, name, tile_size=128, png_level=1):
        if tile_size <= 0:
            raise ValueError("tile_size must be positive, got %r" % tile_size)
        self.name = name
        self.tile_size = int(tile_size)
        self.png_params = [cv2.IMWRITE_PNG_COMPRESSION, int(png_level)]
        self.geometry = None
        self.revision = 0
        self._image = None
        self._tiles = {}

    def update(self, image, geometry):
        image = np.ascontiguousarray(image)
        if image.shape[:2] != (geometry.height, geometry.width):
            raise ValueError("%s layer: image %s does not match the geometry %d x %d"
                             % (self.name, image.shape[:2], geometry.height, geometry.width))
        self.revision += 1
        reset = geometry != self.geometry or self._image is None or self._image.shape != image.shape
        if reset:
            self._tiles = {}
        changed = []
        t = self.tile_size
        for y0 in range(0, geometry.height, t):
            for x0 in range(0, geometry.width, t):
                block = image[y0:y0 + t, x0:x0 + t]
                if not reset and np.array_equal(block, self._image[y0:y0 + t, x0:x0 + t]):
                    continue
                tile = self._encode(block, x0, y0)
                self._tiles[tile.key] = tile
                changed.append(tile)
        self.geometry = geometry
        self._image = image.copy()
        return reset, changed

    def info(self):
        return None if self.geometry is None else self.geometry.info(self.name, self.tile_size, self.revision)

    def tiles(self):
        """Every current tile, for a page that connects now."""
        return list(self._tiles.values())

    def _encode(self, block, x0, y0):
        north_up = np.flipud(block)
        if north_up.ndim == 3 and north_up.shape[2] == 4:
            north_up = cv2.cvtColor(north_up, cv2.COLOR_RGBA2BGRA)
        ok, png = cv2.imencode(".png", np.ascontiguousarray(north_up), self.png_params)
        if not ok:
            raise RuntimeError("PNG encoding of a %s tile failed" % self.name)
        h, w = block.shape[:2]
        return Tile(self.name, x0, y0, w, h, self.revision, png.tobytes())
