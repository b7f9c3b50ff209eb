"""The neighbourhood graph of free nodes: anchors, clearance, line-of-sight edges and their weights."""
from dataclasses import dataclass

import cv2
import numpy as np
import scipy.sparse as sp


@dataclass
class NodeGraph:
    """Free nodes of a padded fine grid and the weighted graph between them."""

    index: np.ndarray
    """int32 (node rows, cols): index of the free node, -1 for non-free nodes."""
    rc: np.ndarray
    """(n, 2) node-grid (row, col) of each free node."""
    anchor: np.ndarray
    """(n, 2) padded fine-grid (row, col) of each node's anchor: its free cell of largest clearance."""
    clearance: np.ndarray
    """(n,) m, distance from the anchor to the nearest non-free cell."""
    xy: np.ndarray
    """(n, 2) m, node centres in the map frame."""
    weights: sp.csr_matrix
    """Symmetric affinity matrix W."""
    lengths: sp.csr_matrix
    """Same pattern as W: distance between node centres (m)."""
    bottleneck: sp.csr_matrix
    """Same pattern as W: smallest clearance (m) along the segment between the two anchors."""
    node_area: float
    """m^2 of one node."""

    @property
    def n(self):
        return self.rc.shape[0]


def clearance_map(free_padded):
    """float32 Euclidean distance (cells) from every free cell to the nearest non-free cell."""
    if free_padded.size == 0:
        return np.zeros(free_padded.shape, np.float32)
    src = np.ascontiguousarray(free_padded, dtype=np.uint8)
    # Treat the outside of the array as free: the grid edge is not a wall.
    return cv2.distanceTransform(src, cv2.DIST_L2, cv2.DIST_MASK_PRECISE)


def declutter(free_padded, max_blob_cells):
    """Free mask with non-free 8-connected blobs of fewer than max_blob_cells cells counted as free."""
    if max_blob_cells <= 0 or free_padded.size == 0:
        return free_padded
    blocked = np.ascontiguousarray(~free_padded, dtype=np.uint8)
    count, lab, stats, _ = cv2.connectedComponentsWithStats(blocked, connectivity=8)
    small = stats[:, cv2.CC_STAT_AREA] < max_blob_cells
    small[0] = False  # background (the free cells)
    return free_padded | small[lab]


def line_of_sight(free_padded, a, b, clearance_cells=None):
    """For pairs of fine cells a, b (m, 2): bool (m,) whether every cell on the segment is free, and
    (when clearance_cells is given) the smallest clearance (cells) along the segment."""
    if len(a) == 0:
        return np.zeros(0, dtype=bool), np.zeros(0)
    steps = int(np.abs(b - a).max()) + 1
    t = np.linspace(0.0, 1.0, steps + 1)
    rows = np.rint(a[:, 0, None] + (b[:, 0] - a[:, 0])[:, None] * t[None, :]).astype(np.int64)
    cols = np.rint(a[:, 1, None] + (b[:, 1] - a[:, 1])[:, None] * t[None, :]).astype(np.int64)
    visible = free_padded[rows, cols].all(axis=1)
    low = clearance_cells[rows, cols].min(axis=1) if clearance_cells is not None else None
    return visible, low


def neighbour_offsets(radius_nodes):
    """Half of the lattice offsets (di, dj) with 0 < |d| <= radius_nodes (the other half is symmetric)."""
    r = int(np.floor(radius_nodes + 1e-9))
    out = []
    for di in range(0, r + 1):
        for dj in range(-r, r + 1):
            if (di == 0 and dj <= 0) or di * di + dj * dj > radius_nodes ** 2 + 1e-9:
                continue
            out.append((di, dj))
    return out


def build_node_graph(node_grid, free_padded, clearance_cells, resolution, params):
    """Free nodes with anchors and the line-of-sight graph between them."""
    s = node_grid.block
    nr, nc = node_grid.shape
    free_nodes = node_grid.free
    index = np.full((nr, nc), -1, dtype=np.int32)
    rc = np.argwhere(free_nodes)
    index[rc[:, 0], rc[:, 1]] = np.arange(len(rc), dtype=np.int32)
    # Anchor: the cell of largest clearance inside each free node.
    tiles = clearance_cells.reshape(nr, s, nc, s).transpose(0, 2, 1, 3).reshape(nr, nc, s * s)
    best = tiles[rc[:, 0], rc[:, 1]].argmax(axis=1) if len(rc) else np.zeros(0, np.int64)
    anchor = np.stack([rc[:, 0] * s + best // s, rc[:, 1] * s + best % s], axis=1) if len(rc) else np.zeros((0, 2), np.int64)
    clearance = clearance_cells[anchor[:, 0], anchor[:, 1]].astype(np.float64) * resolution if len(rc) else np.zeros(0)
    xy = np.stack([node_grid.centre_x[rc[:, 0], rc[:, 1]], node_grid.centre_y[rc[:, 0], rc[:, 1]]], axis=1) if len(rc) else np.zeros((0, 2))

    rows, cols, weights, lengths, lows = [], [], [], [], []
    node_size = s * resolution
    for di, dj in neighbour_offsets(params.edge_radius / node_size):
        r0 = rc[:, 0] + di
        c0 = rc[:, 1] + dj
        ok = (r0 >= 0) & (r0 < nr) & (c0 >= 0) & (c0 < nc)
        src = np.nonzero(ok)[0]
        dst = index[r0[ok], c0[ok]]
        keep = dst >= 0
        src, dst = src[keep], dst[keep]
        visible, low = line_of_sight(free_padded, anchor[src], anchor[dst], clearance_cells)
        src, dst, low = src[visible], dst[visible], low[visible] * resolution
        length = np.hypot(di, dj) * node_size
        w = np.full(len(src), np.exp(-length / params.sigma ** 2))
        if params.clearance_weighting > 0:
            w = w * np.clip(low, 0.05, 1.0) ** params.clearance_weighting
        lows.append(low)
        rows.append(src)
        cols.append(dst)
        weights.append(w)
        lengths.append(np.full(len(src), length))
    n = len(rc)
    if rows:
        r = np.concatenate(rows + cols)
        c = np.concatenate(cols + rows)
        w = np.concatenate(weights + weights)
        le = np.concatenate(lengths + lengths)
        lo = np.concatenate(lows + lows)
    else:
        r = c = np.zeros(0, np.int64)
        w = le = lo = np.zeros(0)
    W = sp.csr_matrix((w, (r, c)), shape=(n, n))
    Lm = sp.csr_matrix((le, (r, c)), shape=(n, n))
    B = sp.csr_matrix((lo, (r, c)), shape=(n, n))
    return NodeGraph(index, rc, anchor, clearance, xy, W, Lm, B, node_size * node_size)
