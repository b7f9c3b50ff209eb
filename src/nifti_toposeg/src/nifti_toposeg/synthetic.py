"""Synthetic occupancy grids (ROS row order, int8) for tests and benchmarks: rooms, doors, corridors.
Everything is carved as free rectangles out of an occupied canvas; coordinates in metres from the
grid origin (x along columns, y along rows)."""
import numpy as np

FREE, OCCUPIED, UNKNOWN = 0, 100, -1


class Canvas:
    """An occupied grid of width x height metres into which free rectangles are carved."""

    def __init__(self, width, height, resolution=0.05, fill=OCCUPIED):
        self.resolution = resolution
        self.grid = np.full((int(round(height / resolution)), int(round(width / resolution))), fill, dtype=np.int8)

    def cells(self, v):
        return int(round(v / self.resolution))

    def rect(self, x0, y0, x1, y1, value=FREE):
        """Set the cells of [x0, x1) x [y0, y1) (m) to value."""
        r0, r1 = sorted((self.cells(y0), self.cells(y1)))
        c0, c1 = sorted((self.cells(x0), self.cells(x1)))
        self.grid[max(r0, 0):r1, max(c0, 0):c1] = value
        return self


def two_rooms(room_w=5.0, room_h=4.0, wall=0.15, door=1.0, resolution=0.05):
    """Two rooms side by side, joined by a door of width door in the wall between them (centred)."""
    w = 2 * room_w + 3 * wall
    h = room_h + 2 * wall
    c = Canvas(w, h, resolution)
    c.rect(wall, wall, wall + room_w, wall + room_h)
    c.rect(2 * wall + room_w, wall, 2 * wall + 2 * room_w, wall + room_h)
    y0 = wall + room_h / 2 - door / 2
    c.rect(wall + room_w, y0, 2 * wall + room_w, y0 + door)
    return c.grid


def corridor_with_rooms(rooms_per_side=3, room=4.0, corridor=2.0, door=0.9, wall=0.15, resolution=0.05):
    """A horizontal corridor with rooms_per_side square rooms above and below it, each opening on the
    corridor through a door in its middle."""
    length = rooms_per_side * (room + wall) + wall
    h = 2 * room + corridor + 4 * wall
    c = Canvas(length, h, resolution)
    cy0 = room + 2 * wall
    c.rect(wall, cy0, length - wall, cy0 + corridor)
    for i in range(rooms_per_side):
        x0 = wall + i * (room + wall)
        xm = x0 + room / 2
        c.rect(x0, wall, x0 + room, wall + room)  # below
        c.rect(xm - door / 2, wall + room, xm + door / 2, cy0)
        c.rect(x0, cy0 + corridor + wall, x0 + room, cy0 + corridor + wall + room)  # above
        c.rect(xm - door / 2, cy0 + corridor, xm + door / 2, cy0 + corridor + wall)
    return c.grid


def office_block(rows, cols, room=4.0, corridor=2.0, door=1.0, wall=0.2, resolution=0.05):
    """rows x cols square rooms; a corridor runs above each row of rooms, a vertical corridor on the
    left joins them all; every room has a door to the corridor above it. About
    (room^2 + room * corridor) / node_size^2 free nodes per room."""
    pitch_y = room + corridor + 2 * wall
    width = corridor + 2 * wall + cols * (room + wall)
    height = rows * pitch_y + wall
    c = Canvas(width, height, resolution)
    c.rect(wall, wall, wall + corridor, height - wall)  # left corridor
    x_rooms = corridor + 2 * wall
    for i in range(rows):
        y0 = wall + i * pitch_y
        c.rect(wall, y0 + room + wall, width - wall, y0 + room + wall + corridor)
        for j in range(cols):
            x0 = x_rooms + j * (room + wall)
            c.rect(x0, y0, x0 + room, y0 + room)
            xm = x0 + room / 2
            c.rect(xm - door / 2, y0 + room, xm + door / 2, y0 + room + wall)
    return c.grid


def reveal_disc(grid, centre_rc, radius_cells):
    """Copy of grid in which every cell farther than radius_cells from centre_rc (row, col) is
    unknown: what exploration from a start point has seen."""
    rr, cc = np.ogrid[:grid.shape[0], :grid.shape[1]]
    seen = (rr - centre_rc[0]) ** 2 + (cc - centre_rc[1]) ** 2 <= radius_cells ** 2
    out = np.full(grid.shape, UNKNOWN, dtype=np.int8)
    out[seen] = grid[seen]
    return out


def scan_seen(grid, centre_rc, range_cells, beams=720):
    """bool mask of the cells a 360 degree laser at centre_rc (row, col) sees in grid: along each of
    beams rays, every cell up to and including the first one that is not free (value outside
    0..49, unknown included), at most range_cells away."""
    seen = np.zeros(grid.shape, dtype=bool)
    r0, c0 = float(centre_rc[0]), float(centre_rc[1])
    angles = np.linspace(0.0, 2.0 * np.pi, beams, endpoint=False)
    t = np.arange(0.0, float(range_cells) + 0.5, 0.5)
    rows = np.rint(r0 + np.sin(angles)[:, None] * t[None, :]).astype(np.int64)
    cols = np.rint(c0 + np.cos(angles)[:, None] * t[None, :]).astype(np.int64)
    inside = (rows >= 0) & (rows < grid.shape[0]) & (cols >= 0) & (cols < grid.shape[1])
    value = np.where(inside, grid[np.clip(rows, 0, grid.shape[0] - 1), np.clip(cols, 0, grid.shape[1] - 1)], 100)
    blocked = (value < 0) | (value >= 50)
    # Samples up to the first blocked one (inclusive) are seen.
    first = np.where(blocked.any(axis=1), blocked.argmax(axis=1), blocked.shape[1] - 1)
    keep = (np.arange(blocked.shape[1])[None, :] <= first[:, None]) & inside
    seen[rows[keep], cols[keep]] = True
    return seen


def reveal_scans(grid, known, centre_rc, range_cells, beams=720):
    """Copy of known (UNKNOWN where not seen yet) with the cells of a laser scan of grid from
    centre_rc added: a map built by a robot that scanned at each of its poses."""
    seen = scan_seen(grid, centre_rc, range_cells, beams)
    out = known.copy()
    out[seen] = grid[seen]
    return out
