#!/usr/bin/env python3
"""Regenerates the shipped worlds (map.png + world.yaml) from the layouts below, or writes a generated one.

    make_worlds.py [--out DIR]                  the shipped worlds (default: the package's worlds/ folder)
    make_worlds.py --world large_yard --out DIR  one world by name, shipped or generated (GENERATED: not
                                                 shipped: large_yard for benchmarks, one_car_yard for the
                                                 mission rostest, kept in nifti_mission/test/worlds)
"""
import argparse
from pathlib import Path

import numpy as np
import yaml
from PIL import Image

RESOLUTION = 0.05


class Plan:
    """A floor plan drawn in world metres; origin (0, 0) at the lower-left corner."""

    def __init__(self, width_m, height_m):
        self.rows = int(round(height_m / RESOLUTION))
        self.cols = int(round(width_m / RESOLUTION))
        self.wall = np.zeros((self.rows, self.cols), dtype=bool)

    def _span(self, lo, hi, limit):
        a, b = sorted((lo, hi))
        return max(0, int(round(a / RESOLUTION))), min(limit, int(round(b / RESOLUTION)))

    def box(self, x0, y0, x1, y1, solid=True):
        c0, c1 = self._span(x0, x1, self.cols)
        r0, r1 = self._span(y0, y1, self.rows)
        self.wall[self.rows - r1:self.rows - r0, c0:c1] = solid

    def hwall(self, y, x0, x1, thickness, doors=()):
        """Horizontal wall at y from x0 to x1 with door openings given as (centre x, width)."""
        self.box(x0, y - thickness / 2, x1, y + thickness / 2)
        for cx, w in doors:
            self.box(cx - w / 2, y - thickness, cx + w / 2, y + thickness, solid=False)

    def vwall(self, x, y0, y1, thickness, doors=()):
        self.box(x - thickness / 2, y0, x + thickness / 2, y1)
        for cy, w in doors:
            self.box(x - thickness, cy - w / 2, x + thickness, cy + w / 2, solid=False)

    def border(self, thickness):
        w, h = self.cols * RESOLUTION, self.rows * RESOLUTION
        self.hwall(thickness / 2, 0, w, thickness)
        self.hwall(h - thickness / 2, 0, w, thickness)
        self.vwall(thickness / 2, 0, h, thickness)
        self.vwall(w - thickness / 2, 0, h, thickness)

    def image(self):
        return Image.fromarray(np.where(self.wall, 0, 255).astype(np.uint8), mode="L")


def tunnel_accident():
    """A 60 x 40 m underground car park: a 10 m wide tunnel with pillars, four drive-in rooms to the north,
    a workshop, an open parking bay and a storage hall to the south; crashed cars along the way."""
    t = 0.3
    p = Plan(60.0, 40.0)
    p.border(t)
    p.hwall(24.0, 0, 60, t, doors=[(7.5, 3.0), (22.5, 3.0), (37.5, 3.5), (52.5, 3.0)])
    for x in (15.0, 30.0, 45.0):
        p.vwall(x, 24.0, 40.0, t)
    p.hwall(14.0, 0, 60, t, doors=[(9.0, 2.0), (29.0, 10.0), (48.5, 3.0)])
    p.vwall(20.0, 0.0, 14.0, t)
    p.vwall(40.0, 0.0, 14.0, t)
    for x in (12.0, 24.0, 36.0, 48.0):
        p.box(x - 0.3, 18.7, x + 0.3, 19.3)
    p.box(2.0, 2.0, 6.0, 3.0)  # workbench in the workshop
    p.box(16.0, 36.0, 18.5, 39.7)  # shelves in the second room
    objects = [
        ("car_1", "car", 14.0, 16.5, 0.0, "red"),
        ("car_2", "car", 26.0, 21.5, 0.3, "blue"),
        ("car_3", "car", 40.0, 17.0, 2.6, "white"),
        ("car_4", "car", 22.5, 32.0, 1.57, "yellow"),
        ("car_5", "car", 28.0, 6.0, 1.57, "black"),
        ("container_1", "container", 50.0, 7.0, 0.0, "blue"),
        ("container_2", "container", 52.5, 33.0, 1.57, "orange"),
        ("container_3", "container", 55.0, 21.5, 0.0, "green"),
    ]
    return p, (3.0, 17.0, 0.0), objects


def office_rescue():
    """A 40 x 30 m office floor: a 3 m corridor with six rooms on each side, some with desks."""
    t = 0.2
    p = Plan(40.0, 30.0)
    p.border(t)
    xs = [0.0, 6.9, 13.5, 20.1, 26.7, 33.3, 40.0]
    centres = [(a + b) / 2 for a, b in zip(xs, xs[1:])]
    p.hwall(13.5, 0, 40, t, doors=[(c, 1.2) for c in centres])
    p.hwall(16.5, 0, 40, t, doors=[(c, 1.2) for c in centres])
    for x in xs[1:-1]:
        p.vwall(x, 0.0, 13.5, t)
        p.vwall(x, 16.5, 30.0, t)
    for c in (centres[0], centres[3]):  # desks in two southern rooms
        for y in (4.0, 8.0):
            p.box(c - 1.6, y, c + 1.6, y + 0.8)
    for c in (centres[1], centres[5]):  # desks in two northern rooms
        p.box(c - 0.8, 22.0, c + 0.8, 26.0)
    objects = [
        ("car_1", "car", centres[2], 7.0, 1.57, "red"),
        ("car_2", "car", centres[4], 23.5, -1.57, "grey"),
        ("container_1", "container", centres[3], 24.5, 1.57, "green"),
    ]
    return p, (2.0, 15.0, 0.0), objects


def large_yard():
    """A 100 x 100 m container yard: a 100 m boulevard, rows of container stacks with 8 m lanes (one closed at
    its east end), two warehouses with doors, an open lot and a long quay; cars and containers about."""
    t = 0.3
    p = Plan(100.0, 100.0)
    p.border(t)
    # South-west: four rows of container stacks (12 x 2.6 m) along x, 8 m lanes between them.
    for y in (10.0, 20.6, 31.2, 41.8):
        for x in (8.0, 24.0, 40.0):
            p.box(x, y, x + 12.0, y + 2.6)
    p.box(52.0, 20.6, 54.0, 31.2)  # closes the east end of the lane between the second and third rows
    # North-west: a warehouse with two doors and a shelf row inside.
    p.hwall(62.0, 6.0, 40.0, t, doors=[(15.0, 4.0)])
    p.hwall(86.0, 6.0, 40.0, t)
    p.vwall(6.0, 62.0, 86.0, t)
    p.vwall(40.0, 62.0, 86.0, t, doors=[(74.0, 4.0)])
    p.box(12.0, 72.0, 34.0, 73.0)
    # North-east: a second warehouse, one door to the boulevard.
    p.hwall(60.0, 58.0, 92.0, t, doors=[(75.0, 5.0)])
    p.hwall(90.0, 58.0, 92.0, t)
    p.vwall(58.0, 60.0, 90.0, t)
    p.vwall(92.0, 60.0, 90.0, t)
    p.vwall(75.0, 60.0, 82.0, t)  # a partition with the way round behind it
    # South-east: an open lot with a few scattered stacks, and a quay wall with bollards along the east.
    for x, y in ((66.0, 8.0), (80.0, 16.0), (68.0, 30.0), (84.0, 36.0)):
        p.box(x, y, x + 6.0, y + 2.6)
    for y in range(6, 46, 8):
        p.box(95.0, y, 95.6, y + 0.6)
    objects = [
        ("car_1", "car", 30.0, 50.0, 0.0, "red"),
        ("car_2", "car", 70.0, 52.0, 3.1, "blue"),
        ("car_3", "car", 20.0, 16.0, 0.0, "white"),
        ("car_4", "car", 74.0, 24.0, 1.2, "yellow"),
        ("car_5", "car", 80.0, 70.0, 1.57, "black"),
        ("container_1", "container", 25.0, 80.0, 0.0, "orange"),
        ("container_2", "container", 64.0, 84.0, 1.57, "green"),
        ("container_3", "container", 88.0, 26.0, 1.57, "blue"),
    ]
    return p, (4.0, 52.0, 0.0), objects


def container_yard():
    """A 50 x 40 m open container yard: scattered cars and containers, two 20 m dead-end lanes between stacks
    in the north, a 1.0 m slot between two stacks in the middle (the wide way goes round them), a fenced
    compound in the south-east entered through one gate."""
    t = 0.3
    p = Plan(50.0, 40.0)
    p.border(t)
    # North: three stack rows along x with 3.5 m lanes between them, closed at their east end.
    for y in (27.0, 32.5):
        p.box(12.0, y, 34.0, y + 2.0)
    p.box(12.0, 37.0, 34.0, 38.5)
    p.box(34.0, 27.0, 35.0, 38.5)
    # Middle: two stacks with a 1.0 m slot between them.
    p.box(16.0, 16.0, 24.0, 19.0)
    p.box(25.0, 16.0, 33.0, 19.0)
    # South-east: a fenced compound with one 3 m gate in its west fence.
    p.hwall(14.0, 38.0, 49.7, t)
    p.vwall(38.0, 0.3, 14.0, t, doors=[(7.0, 3.0)])
    # Scattered single stacks in the open south-west.
    for x, y in ((6.0, 6.0), (20.0, 4.0), (28.0, 9.0)):
        p.box(x, y, x + 6.0, y + 2.4)
    objects = [
        ("car_1", "car", 8.0, 20.0, 0.0, "red"),
        ("car_2", "car", 30.0, 30.75, 0.0, "blue"),
        ("car_3", "car", 44.0, 7.0, 1.57, "white"),
        ("car_4", "car", 42.0, 24.0, -0.6, "yellow"),
        ("container_1", "container", 22.0, 12.5, 0.0, "green"),
        ("container_2", "container", 45.0, 33.0, 1.57, "orange"),
    ]
    return p, (3.0, 30.0, 0.0), objects


def one_car_yard():
    """A 20 x 12 m walled yard, a wall closing off a bay in its south-west, one car with its rear to the start:
    the mission rostest's world."""
    t = 0.3
    p = Plan(20.0, 12.0)
    p.border(t)
    p.vwall(7.0, 0.0, 5.0, t)
    objects = [("car_1", "car", 13.0, 8.5, 0.0, "red")]
    return p, (2.5, 8.0, 0.0), objects


WORLDS = {"tunnel_accident": tunnel_accident, "office_rescue": office_rescue, "container_yard": container_yard}
GENERATED = {"large_yard": large_yard, "one_car_yard": one_car_yard}


def write_world(out_dir, name, builder):
    plan, robot, objects = builder()
    folder = out_dir / name
    folder.mkdir(parents=True, exist_ok=True)
    plan.image().save(folder / "map.png", optimize=True)
    doc = {
        "map": "map.png",
        "resolution": RESOLUTION,
        "origin": [0.0, 0.0, 0.0],
        "robot": {"x": robot[0], "y": robot[1], "yaw": robot[2]},
        "objects": [{"id": i, "class": c, "x": x, "y": y, "yaw": yaw, "color": col}
                    for i, c, x, y, yaw, col in objects],
    }
    header = "# %s: generated by scripts/make_worlds.py; %s\n" % (name, " ".join(builder.__doc__.split()))
    with open(folder / "world.yaml", "w") as f:
        f.write(header)
        yaml.safe_dump(doc, f, sort_keys=False, default_flow_style=None, width=120)
    return folder


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parents[1] / "worlds")
    parser.add_argument("--world", choices=sorted({**WORLDS, **GENERATED}), help="only this world")
    args = parser.parse_args()
    chosen = {args.world: {**WORLDS, **GENERATED}[args.world]} if args.world else WORLDS
    for name, builder in chosen.items():
        print("wrote", write_world(args.out, name, builder))


if __name__ == "__main__":
    main()
