"""The colour name of a detected object from the pixels of its image box (ROS-free).

The box's inner part (`INNER`: the box's border holds floor, wall and sky) votes pixel by pixel in HSV:
pixels bright and saturated enough (`DARK`, `PALE`) vote for one of the hue names. A hue wins when such
pixels are at least `CHROMATIC_SHARE` of the patch (windows, tyres and shadow are dark or grey on a car of
any paint); otherwise the patch is white, grey or black by the upper quartile of its brightness
(`WHITE_LEVEL`, `GREY_LEVEL`: set on the simulator's renders, where a white car's rear, in its own shade,
reads 0.43-0.53, a grey one 0.25-0.31 and a black one 0.09-0.15). Names are the
simulator's world colours (red, orange, yellow, green, blue, white, grey, black), so that a report can be
checked against ground truth, and the words an operator uses.
"""
import numpy as np

__all__ = ["COLOR_NAMES", "box_color", "dominant_color"]

COLOR_NAMES = ("red", "orange", "yellow", "green", "blue", "white", "grey", "black")
# Hue names by upper bound of the hue (degrees); red wraps around 360.
_HUES = ((15.0, "red"), (40.0, "orange"), (70.0, "yellow"), (170.0, "green"), (265.0, "blue"), (361.0, "red"))
INNER = (0.2, 0.8, 0.25, 0.85)    # x from, x to, y from, y to: fractions of the box
CHROMATIC_SHARE = 0.25
DARK, PALE = 0.15, 0.22            # hue votes need a value (max of R, G, B) and a saturation above these
WHITE_LEVEL, GREY_LEVEL = 0.38, 0.19


def dominant_color(rgb):
    """The colour name of an (H, W, 3) uint8 RGB patch (every pixel votes), or "" for an empty one."""
    pixels = np.asarray(rgb, dtype=np.float32).reshape(-1, 3) / 255.0
    if pixels.size == 0:
        return ""
    top, low = pixels.max(axis=1), pixels.min(axis=1)
    span = top - low
    saturation = np.where(top > 0, span / np.maximum(top, 1e-6), 0.0)
    r, g, b = pixels[:, 0], pixels[:, 1], pixels[:, 2]
    safe = np.maximum(span, 1e-6)
    hue = np.where(top == r, (g - b) / safe % 6.0, np.where(top == g, (b - r) / safe + 2.0, (r - g) / safe + 4.0))
    hue = hue * 60.0
    chromatic = (top >= DARK) & (saturation >= PALE)
    if np.count_nonzero(chromatic) >= CHROMATIC_SHARE * len(pixels):
        names = np.full(len(pixels), "", dtype=object)
        lower = 0.0
        for upper, name in _HUES:
            names[chromatic & (hue >= lower) & (hue < upper)] = name
            lower = upper
        values, counts = np.unique(names[chromatic].astype(str), return_counts=True)
        return str(values[np.argmax(counts)])
    level = float(np.percentile(top[~chromatic], 75))
    return "white" if level >= WHITE_LEVEL else "grey" if level >= GREY_LEVEL else "black"


def box_color(image, box):
    """The colour name of box (x, y, w, h) of an RGB panorama (boxes may run over its right edge: the
    columns wrap), from the box's inner part."""
    h, w = image.shape[:2]
    x, y, bw, bh = (float(v) for v in box)
    x0, x1 = int(round(x + INNER[0] * bw)), int(round(x + INNER[1] * bw))
    y0, y1 = int(round(y + INNER[2] * bh)), int(round(y + INNER[3] * bh))
    y0, y1 = max(0, y0), min(h, max(y1, y0 + 1))
    if x1 <= x0 or y1 <= y0:
        return ""
    cols = np.mod(np.arange(x0, x1), w)
    return dominant_color(image[y0:y1][:, cols])
