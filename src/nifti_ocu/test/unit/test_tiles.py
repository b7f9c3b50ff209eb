import cv2
import numpy as np
import pytest

from nifti_ocu import GridGeometry, TileLayer, occupancy_image
from nifti_toposeg.colors import label_image_rgba

GEOMETRY = GridGeometry(300, 200, 0.05, (-5.0, -3.0, 0.0))


def decode(tile, flags=cv2.IMREAD_UNCHANGED):
    return cv2.imdecode(np.frombuffer(tile.png, np.uint8), flags)


def test_occupancy_image_uses_map_server_greys():
    grey = occupancy_image([-1, 0, 100, 50], 2, 2)
    assert grey.tolist() == [[205, 254], [0, 127]]


def test_first_update_sends_every_tile_north_up():
    grid = np.full((200, 300), 254, np.uint8)
    grid[0, 0] = 0                                  # the grid's first row is the map's south edge
    layer = TileLayer("map", tile_size=128)
    reset, tiles = layer.update(grid, GEOMETRY)
    assert reset and len(tiles) == 3 * 2
    corner = next(t for t in tiles if t.key == (0, 0))
    image = decode(corner)
    assert image.shape == (128, 128)
    assert image[127, 0] == 0 and image[0, 0] == 254  # south-west cell is the PNG's bottom-left pixel
    edge = next(t for t in tiles if t.key == (256, 128))
    assert (edge.w, edge.h) == (44, 72) and decode(edge).shape == (72, 44)


def test_only_changed_tiles_are_encoded_again():
    grid = np.full((200, 300), 205, np.uint8)
    layer = TileLayer("map", tile_size=128)
    layer.update(grid, GEOMETRY)
    grid = grid.copy()
    grid[150, 10] = 0
    reset, tiles = layer.update(grid, GEOMETRY)
    assert not reset and [t.key for t in tiles] == [(0, 128)]
    assert tiles[0].revision == 2 and len(layer.tiles()) == 6
    reset, tiles = layer.update(grid, GEOMETRY)
    assert not reset and tiles == []


def test_new_geometry_resets_the_layer():
    layer = TileLayer("map", tile_size=128)
    layer.update(np.zeros((200, 300), np.uint8), GEOMETRY)
    bigger = GridGeometry(400, 200, 0.05, (-10.0, -3.0, 0.0))
    reset, tiles = layer.update(np.zeros((200, 400), np.uint8), bigger)
    assert reset and len(tiles) == 4 * 2 and layer.info()["width"] == 400


def test_mismatched_image_is_refused():
    with pytest.raises(ValueError, match="does not match"):
        TileLayer("map").update(np.zeros((10, 10), np.uint8), GEOMETRY)


def test_region_tiles_are_rgba_with_transparent_background():
    labels = np.zeros((200, 300), np.int32)
    labels[:100, :150] = 3
    rgba = label_image_rgba(labels, alpha=110)
    assert rgba.shape == (200, 300, 4) and rgba[0, 0, 3] == 110 and rgba[150, 200, 3] == 0
    _, tiles = TileLayer("regions", tile_size=128).update(rgba, GEOMETRY)
    image = decode(next(t for t in tiles if t.key == (0, 0)))
    assert image.shape == (128, 128, 4)
    assert tuple(image[127, 0][[2, 1, 0, 3]]) == tuple(rgba[0, 0])   # decoded BGRA, same colour
