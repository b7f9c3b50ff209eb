"""Input checking and the down-sampling of an occupancy grid into nodes.

Down-sampling spec (the C++ nodelet implements the same):
  s = max(1, round(node_size / resolution)) cells per node side.
  Node (i, j) covers grid rows [i*s, (i+1)*s) and columns [j*s, (j+1)*s), clipped to the grid; the node
  grid has ceil(height/s) x ceil(width/s) nodes. Its centre is the centre of the covered cells:
  x = origin_x + (j*s + n_cols/2) * resolution, y = origin_y + (i*s + n_rows/2) * resolution, with
  n_rows, n_cols the covered cell counts. Counts per node: free (0 <= v < free_threshold), occupied
  (v >= occupied_threshold), unknown (v < 0), cells (covered cells). free_fraction = free / cells; the
  node is free when free_fraction >= min_free_fraction. A node is "updated since the last output" when
  any of its four counts differs from the counts at the last output (a node absent then counts as
  updated).
When the map grows (origin moves by whole cells), the nodes stay attached to a fixed lattice: the grid
is padded at its low side by (offset mod s) cells so that node borders stay where they were.
"""
from dataclasses import dataclass
import math

import numpy as np


def validate_grid(grid, resolution, origin):
    """Check the inputs of a segmentation; return (grid, resolution, (ox, oy)) or raise ValueError."""
    if not isinstance(grid, np.ndarray):
        raise ValueError("grid must be a numpy array, got %s" % type(grid).__name__)
    if grid.dtype != np.int8:
        raise ValueError("grid must have dtype int8 (ROS occupancy -1..100), got %s" % grid.dtype)
    if grid.ndim != 2:
        raise ValueError("grid must be 2-D (rows, cols), got shape %s" % (grid.shape,))
    try:
        resolution = float(resolution)
    except (TypeError, ValueError):
        raise ValueError("resolution must be a number, got %r" % (resolution,))
    if not math.isfinite(resolution) or resolution <= 0:
        raise ValueError("resolution must be finite and > 0, got %r" % resolution)
    try:
        ox, oy = (float(v) for v in origin)
    except (TypeError, ValueError):
        raise ValueError("origin must be a pair (x, y) of numbers, got %r" % (origin,))
    if not (math.isfinite(ox) and math.isfinite(oy)):
        raise ValueError("origin must be finite, got %r" % (origin,))
    if grid.size and (grid.min() < -1 or grid.max() > 100):
        raise ValueError("grid values must be -1 (unknown) or 0..100, got %d..%d" % (grid.min(), grid.max()))
    return grid, resolution, (ox, oy)


def cells_per_node(node_size, resolution):
    """Side of a node in cells."""
    return max(1, int(round(node_size / resolution)))


@dataclass
class NodeGrid:
    """Per-node statistics of a (padded) grid; arrays are (node rows, node cols)."""

    block: int
    """s, cells per node side."""
    first_node: tuple
    """Lattice index (i, j) of node (0, 0) (0, 0 unless the lattice is anchored elsewhere)."""
    pad: tuple
    """Cells added before the grid's row 0 and column 0 to align it with the lattice."""
    free_count: np.ndarray
    occupied_count: np.ndarray
    unknown_count: np.ndarray
    cell_count: np.ndarray
    free: np.ndarray
    """bool: free node."""
    centre_x: np.ndarray
    centre_y: np.ndarray

    @property
    def shape(self):
        return self.free.shape

    @property
    def free_fraction(self):
        return self.free_count / np.maximum(self.cell_count, 1)

    def counts(self):
        """Stacked counts (4, rows, cols) for change detection."""
        return np.stack([self.free_count, self.occupied_count, self.unknown_count, self.cell_count])


def pad_to_lattice(mask, block, offset=(0, 0), fill=False):
    """Pad a 2-D array so that its cell (0, 0) sits at lattice cell offset, and both sides are
    multiples of block. Returns (padded, (pad_rows, pad_cols), first_node)."""
    pr = offset[0] % block
    pc = offset[1] % block
    rows = pr + mask.shape[0]
    cols = pc + mask.shape[1]
    er = (-rows) % block
    ec = (-cols) % block
    padded = np.pad(mask, ((pr, er), (pc, ec)), constant_values=fill)
    first = ((offset[0] - pr) // block, (offset[1] - pc) // block)
    return padded, (pr, pc), first


def block_sum(mask, block):
    """Sum of a (R*block, C*block) array over block x block tiles -> (R, C) int32."""
    r, c = mask.shape[0] // block, mask.shape[1] // block
    return mask.reshape(r, block, c, block).sum(axis=(1, 3), dtype=np.int32)


def downsample(grid, resolution, origin, params, offset=(0, 0)):
    """Node statistics of an int8 occupancy grid (see the module docstring for the exact spec).
    offset: lattice cell of the grid's cell (0, 0) (leave (0, 0) for a one-off run)."""
    s = cells_per_node(params.node_size, resolution)
    free = (grid >= 0) & (grid < params.free_threshold)
    occupied = grid >= params.occupied_threshold
    unknown = grid < 0
    present = np.ones(grid.shape, dtype=bool)
    counts = []
    for m in (free, occupied, unknown, present):
        padded, pad, first = pad_to_lattice(m, s, offset)
        counts.append(block_sum(padded, s))
    free_count, occupied_count, unknown_count, cell_count = counts
    nr, nc = free_count.shape
    # Centre of the covered cells, in the grid's own cell coordinates.
    row_lo = np.clip(np.arange(nr) * s - pad[0], 0, grid.shape[0])
    row_hi = np.clip((np.arange(nr) + 1) * s - pad[0], 0, grid.shape[0])
    col_lo = np.clip(np.arange(nc) * s - pad[1], 0, grid.shape[1])
    col_hi = np.clip((np.arange(nc) + 1) * s - pad[1], 0, grid.shape[1])
    cy = origin[1] + (row_lo + row_hi) / 2.0 * resolution
    cx = origin[0] + (col_lo + col_hi) / 2.0 * resolution
    centre_x, centre_y = np.meshgrid(cx, cy)
    is_free = (cell_count > 0) & (free_count >= params.min_free_fraction * np.maximum(cell_count, 1))
    return NodeGrid(s, first, pad, free_count, occupied_count, unknown_count, cell_count, is_free,
                    centre_x, centre_y)


def updated_nodes(current, previous):
    """bool (rows, cols) over current: nodes whose counts differ from those of the previous NodeGrid
    (both on the same lattice); all True when previous is None."""
    if previous is None:
        return np.ones(current.shape, dtype=bool)
    cur = current.counts()
    out = np.ones(current.shape, dtype=bool)
    di = previous.first_node[0] - current.first_node[0]
    dj = previous.first_node[1] - current.first_node[1]
    pr, pc = previous.shape
    r0, c0 = max(di, 0), max(dj, 0)
    r1, c1 = min(di + pr, current.shape[0]), min(dj + pc, current.shape[1])
    if r1 > r0 and c1 > c0:
        prev = previous.counts()[:, r0 - di:r1 - di, c0 - dj:c1 - dj]
        out[r0:r1, c0:c1] = np.any(cur[:, r0:r1, c0:c1] != prev, axis=0)
    return out
