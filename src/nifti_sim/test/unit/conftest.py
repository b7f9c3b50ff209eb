import textwrap

import numpy as np
import pytest
from PIL import Image


@pytest.fixture
def make_world(tmp_path):
    """Writes a world.yaml (+ a 20 x 10 m walled room map) and returns its path."""

    def write(body=None, map_pixels=None):
        pixels = map_pixels
        if pixels is None:
            pixels = np.full((200, 400), 255, np.uint8)
            pixels[:10] = pixels[-10:] = 0
            pixels[:, :10] = pixels[:, -10:] = 0
        Image.fromarray(pixels).save(tmp_path / "map.png")
        if body is None:
            body = """
                map: map.png
                resolution: 0.05
                origin: [0.0, 0.0, 0.0]
                robot: {x: 2.0, y: 5.0, yaw: 0.0}
                objects:
                  - {id: car_1, class: car, x: 10.0, y: 5.0, yaw: 0.0, color: red}
            """
        path = tmp_path / "world.yaml"
        path.write_text(textwrap.dedent(body))
        return path

    return write
