"""The segmentation pipeline: one-off segment() and the IncrementalSegmenter (Liu, Colas & Siegwart
2011) that keeps region ids stable while the map grows."""
import dataclasses
import math

import numpy as np
import scipy.ndimage as ndi
import scipy.sparse as sp
import scipy.sparse.csgraph as csgraph
from scipy.optimize import linear_sum_assignment

from .grid import validate_grid, downsample, pad_to_lattice, updated_nodes, cells_per_node
from .model import Edge, Region, Segmentation
from .nodegraph import build_node_graph, clearance_map, declutter
from .params import SegmentationParams
from .regions import (absorb_small, compact, fine_labels, hull_area_cells, merge_wide_passages,
                      passage_widths, refine_borders)
from .spectral import cluster_nodes


class MapContext:
    """Everything derived from one input grid: node statistics, fine free mask, clearance, graph."""

    def __init__(self, grid, resolution, origin, params, offset=(0, 0)):
        self.grid = grid
        self.resolution = resolution
        self.origin = origin
        self.params = params
        self.nodes = downsample(grid, resolution, origin, params, offset)
        s = self.nodes.block
        free = (grid >= 0) & (grid < params.free_threshold)
        self.free, self.pad, _ = pad_to_lattice(free, s, offset)
        self.open = declutter(self.free, params.clutter_area / (resolution * resolution))
        self.clearance = clearance_map(self.open)
        self.graph = build_node_graph(self.nodes, self.open, self.clearance, resolution, params)

    def crop(self, padded):
        """The part of a padded fine array that covers the input grid."""
        pr, pc = self.pad
        return padded[pr:pr + self.grid.shape[0], pc:pc + self.grid.shape[1]]


def stick_to_previous(labels, prev, mutable, graph, share, tolerance=0.1):
    """Keep old borders where the re-clustering only moved them. labels: clusters over all nodes
    (0..m-1); prev: region id of each node at the last output (0 = new node). Each old region of the
    mutable part has a home cluster (maximum-overlap matching); a group of its nodes that the
    re-clustering put into another cluster X goes back home when it touches the home cluster, is at
    most share of X, and the old border is no wider than the new one (passage after the move <= (1 +
    tolerance) * passage between X and home): a border moved along a corridor or inside a room
    returns, a border that moved to a door stays there (a region seen early through a door does not
    keep a wedge of the room). Returns labels."""
    old = mutable & (prev > 0)
    if share <= 0 or not old.any():
        return labels
    m = labels.max() + 1
    ids, ri, ci = overlap_assignment(labels, prev, m)
    home = np.full(len(ids), -1, dtype=np.int64)
    home[ci] = ri
    idx = np.nonzero(old)[0]
    col = np.searchsorted(ids, prev[idx])
    target = home[col]
    away = (target >= 0) & (target != labels[idx])
    if not away.any():
        return labels
    idx, target = idx[away], target[away]
    keys, inverse, size = np.unique(labels[idx] * m + target, return_inverse=True, return_counts=True)
    count = np.bincount(labels, minlength=m)
    coo = sp.triu(graph.bottleneck, k=1).tocoo()
    ei, ej, ev = coo.row, coo.col, coo.data
    li, lj = labels[ei], labels[ej]
    out = labels.copy()
    for k in np.argsort(size, kind="stable").tolist():
        x, h = divmod(int(keys[k]), m)
        if size[k] >= count[x] or size[k] > share * count[x]:
            continue
        members = idx[inverse == k]
        in_group = np.zeros(len(labels), dtype=bool)
        in_group[members] = True
        gi, gj = in_group[ei], in_group[ej]
        # Passage between X and home now, and between X without the group and home with it.
        now = ((li == x) & (lj == h)) | ((li == h) & (lj == x))
        if not np.any(now & (gi | gj)):
            continue  # the group does not touch home
        ax = (li == x) & ~gi
        bx = (lj == x) & ~gj
        after = (ax & ((lj == h) | gj)) | (bx & ((li == h) | gi))
        p_now = ev[now].max() if now.any() else 0.0
        p_after = ev[after].max() if after.any() else 0.0
        if p_after <= (1.0 + tolerance) * p_now + 1e-9:
            out[members] = h
            li = out[ei]
            lj = out[ej]
            count = np.bincount(out, minlength=m)
    return compact(out)


def whole_regions(prev, mutable):
    """The mutable nodes of a windowed update, grown by every old region of which at least half of the
    nodes are mutable: such a region is re-clustered whole, since a remnant left outside the window
    would stay a region of its own beside its re-clustered bulk (and once kept the region's id while
    the bulk got a new one). prev: id per node at the last output (0 = new)."""
    total = np.bincount(prev)
    inside = np.bincount(prev[mutable], minlength=len(total))
    whole = 2 * inside >= total
    whole[0] = False
    return mutable | whole[prev]


def label_origin(labels, prev):
    """Per label 0..m-1: the region of the last output most of its already labelled nodes come from
    (0 when fewer than half of its nodes were labelled before) and how many of its nodes come from it."""
    m = labels.max() + 1 if len(labels) else 0
    origin_id = np.zeros(m, dtype=np.int64)
    origin_n = np.zeros(m)
    seen = prev > 0
    if m == 0 or not seen.any():
        return origin_id, origin_n
    ids, col = np.unique(prev[seen], return_inverse=True)
    key, count = np.unique(labels[seen] * len(ids) + col, return_counts=True)
    lab, which = np.divmod(key, len(ids))
    order = np.lexsort((-count, lab))
    first = np.r_[True, lab[order][1:] != lab[order][:-1]]
    best = order[first]
    size = np.bincount(labels, minlength=m)
    keep = 2 * count[best] >= size[lab[best]]
    origin_id[lab[best][keep]] = ids[which[best][keep]]
    origin_n[lab[best][keep]] = count[best][keep]
    return origin_id, origin_n


def match_ids(labels, prev, m):
    """Old id of each label 0..m-1 (0 = none): the assignment of the ids of the last output to labels
    that keeps the most already labelled nodes on their id (Hungarian on the overlap; every old node
    counts, re-clustered or not, so that a part left outside the window competes for its region's id
    like any other part). prev: id of each node at the last output (0 = new node)."""
    label_ids = np.zeros(m, dtype=np.int64)
    if m == 0 or not (prev > 0).any():
        return label_ids
    ids, ri, ci = overlap_assignment(labels, prev, m)
    label_ids[ri] = ids[ci]
    return label_ids


def overlap_assignment(labels, prev, m):
    """The one-to-one assignment of the ids of the last output (prev > 0) to labels 0..m-1 that keeps the
    most already labelled nodes together (Hungarian on the overlap): (old ids, label of each pair, index
    into the old ids of each pair), only pairs that share nodes."""
    seen = prev > 0
    ids, col = np.unique(prev[seen], return_inverse=True)
    overlap = np.zeros((m, len(ids)))
    np.add.at(overlap, (labels[seen], col), 1)
    ri, ci = linear_sum_assignment(-overlap)
    good = overlap[ri, ci] > 0
    return ids, ri[good], ci[good]


def cluster_mutable(ctx, base_labels, mutable, prev=None):
    """Labels over all free nodes: nodes not mutable keep base_labels (>= 0); mutable nodes are
    re-clustered, cleaned, refined and merged (with prev, the ids at the last output, old borders
    that moved only a little are kept: stick_to_previous, and pieces of two old regions merge only
    across a clearly wide passage: merge_hysteresis). Returns (labels 0..m-1, fixed_label bool per
    label telling which labels hold non-mutable nodes)."""
    g, p = ctx.graph, ctx.params
    n = g.n
    labels = np.full(n, -1, dtype=np.int64)
    fixed_nodes = ~mutable
    labels[fixed_nodes] = base_labels[fixed_nodes]
    offset = labels.max() + 1 if fixed_nodes.any() else 0
    idx = np.nonzero(mutable)[0]
    if len(idx):
        sub = g.weights[idx][:, idx]
        labels[idx] = cluster_nodes(sub, g.node_area, p) + offset
    labels = compact(labels)

    # Free area of each node: regions are measured by their free cells, so that a sliver of partly
    # free nodes along a wall counts as what it is.
    free_area = (ctx.nodes.free_fraction[g.rc[:, 0], g.rc[:, 1]] * g.node_area) if n else np.zeros(0)

    def fixed_flags(lab):
        flags = np.zeros(lab.max() + 1 if len(lab) else 0, dtype=bool)
        flags[lab[fixed_nodes]] = True
        return flags

    labels = absorb_small(labels, g.weights, free_area, p.min_region_area, frozen=fixed_flags(labels))
    if prev is not None and p.stick_share > 0 and n:
        labels = stick_to_previous(labels, prev, mutable, g, p.stick_share, p.stick_tolerance)
        labels = absorb_small(labels, g.weights, free_area, p.min_region_area, frozen=fixed_flags(labels))
    if p.k_mode != "fixed":
        if p.refine_boundaries:
            labels = refine_borders(labels, g.weights, g.clearance, mutable)
            if prev is not None and p.stick_share > 0:
                labels = stick_to_previous(labels, prev, mutable, g, p.stick_share, p.stick_tolerance)
        flags = fixed_flags(labels)
        mutable_label = np.zeros(len(flags), dtype=bool)
        mutable_label[labels[mutable]] = True
        hops = int(math.ceil(p.local_merge_radius / p.edge_radius - 1e-9))
        origin = label_origin(labels, prev) if prev is not None and p.merge_hysteresis > 0 else None
        labels = merge_wide_passages(labels, g, p.merge_ratio, mutable_label, flags, p.local_merge_ratio, hops,
                                     origin=origin, hysteresis=p.merge_hysteresis)
        labels = absorb_small(labels, g.weights, free_area, p.min_region_area, frozen=fixed_flags(labels))
    return labels, fixed_flags(labels) if n else np.zeros(0, bool)


def describe_regions(ctx, node_labels, label_ids, cache=None):
    """Fine labels, Regions and Edges from node labels (0..m-1) and the id of each label. cache: a
    dict kept between calls (IncrementalSegmenter): convexity and passage widths of regions whose
    fine cells did not change are reused."""
    g, res = ctx.graph, ctx.resolution
    m = len(label_ids)
    full = ctx.nodes.free & (ctx.nodes.free_count == ctx.nodes.block ** 2)
    fine = fine_labels(ctx.free, g, node_labels, full, ctx.nodes.block) if g.n else np.zeros(ctx.free.shape, np.int32)
    ids = np.r_[0, np.asarray(label_ids, dtype=np.int64)].astype(np.int32)
    pr, pc = ctx.pad
    ox = ctx.origin[0] - pc * res
    oy = ctx.origin[1] - pr * res
    regions = []
    centroid_node = np.zeros(m, dtype=np.int64)
    objects = ndi.find_objects(fine, max_label=m) if fine.size else []
    flat = fine.ravel()
    counts = np.bincount(flat, minlength=m + 1)
    # Sums of the row and column of the labelled cells, per label (only the labelled cells visited).
    # (One-off runs take them from each region's mask instead.)
    if cache is not None:
        cells = np.flatnonzero(flat)
        cell_label = flat[cells]
        cell_row, cell_col = np.divmod(cells, max(fine.shape[1], 1))
        row_sum = np.bincount(cell_label, weights=cell_row, minlength=m + 1)
        col_sum = np.bincount(cell_label, weights=cell_col, minlength=m + 1)
    old_regions = cache.get("regions", {}) if cache is not None else {}
    new_regions = {}
    # Lattice cell of the padded grid's cell (0, 0): signatures do not depend on the map's origin.
    base = (int(round(oy / res)), int(round(ox / res)))
    by_label = np.argsort(node_labels, kind="stable")
    members = np.split(by_label, np.cumsum(np.bincount(node_labels, minlength=m))[:-1]) if m else []
    for lab in range(m):
        sl = objects[lab]
        nodes_of = members[lab]
        if sl is None or counts[lab + 1] == 0:
            # No fine cell reached (cannot happen for a node with an anchor); use node centres.
            cx, cy = g.xy[nodes_of].mean(axis=0)
            area, convexity = len(nodes_of) * g.node_area, 1.0
        else:
            n_cells = counts[lab + 1]
            mask = None
            if cache is not None:
                mr, mc = row_sum[lab + 1] / n_cells, col_sum[lab + 1] / n_cells
            else:
                mask = fine[sl] == lab + 1
                per_row = np.count_nonzero(mask, axis=1)
                per_col = np.count_nonzero(mask, axis=0)
                mr = float(per_row @ np.arange(len(per_row))) / n_cells + sl[0].start
                mc = float(per_col @ np.arange(len(per_col))) / n_cells + sl[1].start
            sig = (int(n_cells), sl[0].start + base[0], sl[0].stop + base[0], sl[1].start + base[1],
                   sl[1].stop + base[1], round(mr + base[0], 6), round(mc + base[1], 6))
            cached = old_regions.get(sig)
            cx = ox + (mc + 0.5) * res
            cy = oy + (mr + 0.5) * res
            if cached is not None:
                cr, cc_, convexity = cached
                cx, cy = ox + (cc_ - base[1] + 0.5) * res, oy + (cr - base[0] + 0.5) * res
            else:
                if mask is None:
                    mask = fine[sl] == lab + 1
                ir, ic = int(round(mr)), int(round(mc))
                if not (0 <= ir < fine.shape[0] and 0 <= ic < fine.shape[1] and fine[ir, ic] == lab + 1):
                    rr, cc = np.nonzero(mask)
                    rr = rr + sl[0].start
                    cc = cc + sl[1].start
                    k = np.argmin((rr - mr) ** 2 + (cc - mc) ** 2)
                    ir, ic = int(rr[k]), int(cc[k])
                else:
                    ir, ic = mr, mc
                cx = ox + (ic + 0.5) * res
                cy = oy + (ir + 0.5) * res
                hull = hull_area_cells(mask)
                convexity = min(1.0, n_cells / hull) if hull > 0 else 1.0
                cached = (ir + base[0], ic + base[1], convexity)
            new_regions[sig] = cached
            area = n_cells * res * res
        d = (g.xy[nodes_of, 0] - cx) ** 2 + (g.xy[nodes_of, 1] - cy) ** 2
        centroid_node[lab] = nodes_of[np.argmin(d)]
        rc = [(int(a), int(b)) for a, b in g.rc[nodes_of]]
        regions.append(Region(int(label_ids[lab]), (float(cx), float(cy)), float(area), float(convexity), rc))
    memo = None
    if cache is not None:
        cache["regions"] = new_regions
        memo = (cache.get("pairs", {}), {})
        cache["pairs"] = memo[1]
    edges = []
    if m > 1:
        depth = int(round(1.5 * ctx.nodes.block))
        margin = depth + max(2 * ctx.nodes.block, int(round(1.0 / res)))
        widths = passage_widths(fine, ctx.clearance, res, margin, depth, memo, base)
        if widths:
            touching = sorted(widths)
            lengths = g.lengths
            # Paths longer than 4 x the straight line + 2 m count as none. Sources are searched in
            # groups of similar limit, so that one long pair does not make every search map-wide.
            source_limit = {}
            for a, b in touching:
                pa, pb = regions[a - 1].centroid, regions[b - 1].centroid
                pair_limit = 4.0 * math.hypot(pa[0] - pb[0], pa[1] - pb[1]) + 2.0
                source_limit[a - 1] = max(source_limit.get(a - 1, 0.0), pair_limit)
            sources = sorted(source_limit, key=source_limit.get)
            group_of = np.floor(np.log2(np.array([source_limit[q] for q in sources]))).astype(int)
            targets = {}
            for a, b in touching:
                targets.setdefault(a - 1, []).append(b - 1)
            path_length = {}
            for group in np.unique(group_of):
                group_sources = [sources[i] for i in np.nonzero(group_of == group)[0]]
                limit = max(source_limit[q] for q in group_sources)
                dist = csgraph.dijkstra(lengths, directed=False, indices=centroid_node[group_sources], limit=limit)
                for row, q in enumerate(group_sources):
                    for t in targets[q]:
                        path_length[(q, t)] = dist[row, centroid_node[t]]
            for a, b in touching:
                ra, rb = regions[a - 1], regions[b - 1]
                dd = path_length[(a - 1, b - 1)]
                straight = math.hypot(ra.centroid[0] - rb.centroid[0], ra.centroid[1] - rb.centroid[1])
                distance = float(dd) if np.isfinite(dd) else straight
                # Graph paths run between node centres; never report less than the straight line.
                distance = max(distance, straight)
                lo, hi = sorted((ra.id, rb.id))
                edges.append(Edge(int(lo), int(hi), distance, float(widths[(a, b)][0])))
    edges.sort(key=lambda e: (e.a, e.b))
    labels_out = ids[ctx.crop(fine)]
    node_ids = np.zeros(ctx.nodes.shape, dtype=np.int32)
    if g.n:
        node_ids[g.rc[:, 0], g.rc[:, 1]] = ids[node_labels + 1]
    return labels_out, regions, edges, node_ids


def segment(grid, resolution, origin=(0.0, 0.0), params=None):
    """Segment an int8 occupancy grid (ROS convention) into regions; ids 1..m. Raises ValueError on
    bad input."""
    params = params or SegmentationParams()
    params.validate()
    grid, resolution, origin = validate_grid(grid, resolution, origin)
    ctx = MapContext(grid, resolution, origin, params)
    n = ctx.graph.n
    labels, _ = cluster_mutable(ctx, np.zeros(n, np.int64), np.ones(n, dtype=bool))
    m = labels.max() + 1 if n else 0
    fine, regions, edges, node_ids = describe_regions(ctx, labels, list(range(1, m + 1)))
    return Segmentation(fine, regions, edges, 0, True, node_ids, resolution, origin)


def sticky_node_ids(labels, label_ids, prev, switch_share, switch_budget):
    """Region id of every node after a re-clustering, keeping ids of already labelled nodes.
    labels: new cluster per node (0..m-1); label_ids: old id matched to each cluster (0 = none);
    prev: id of each node at the last output (0 = new node). Nodes labelled before keep their id
    (so re-clustering never moves an old border and a merge of old regions is not applied),
    except those in unmatched clusters made mostly of new nodes, when their old region keeps more
    than 1 - switch_share of its nodes and the update moves at most switch_budget of all old nodes
    (smallest groups first): the remains of a room seen through a door join the
    room when it is revealed. New nodes take their cluster's id; in an unmatched cluster made mostly
    of old nodes they take its most common old id. Returns ids per node, 0 where a new region is
    needed."""
    m = len(label_ids)
    node_ids = label_ids[labels].copy()
    if m == 0:
        return node_ids
    old = prev > 0
    old_count = np.bincount(labels[old], minlength=m)
    new_count = np.bincount(labels[~old], minlength=m)
    unmatched = label_ids == 0
    # (cluster, old id) pairs: nodes of each old region in each cluster.
    pair, pair_count = np.unique(labels[old] * (prev.max() + 1) + prev[old], return_counts=True)
    pair_label, pair_id = np.divmod(pair, prev.max() + 1)
    dominant = np.zeros(m, dtype=np.int64)
    best = np.zeros(m, dtype=np.int64)
    for lab, ident, count in zip(pair_label.tolist(), pair_id.tolist(), pair_count.tolist()):
        if count > best[lab]:
            best[lab], dominant[lab] = count, ident
    mostly_old = unmatched & (old_count > new_count)
    node_ids[~old & mostly_old[labels]] = dominant[labels[~old & mostly_old[labels]]]
    # Old nodes that may move: in unmatched clusters made mostly of new nodes. Smallest groups first,
    # a group (cluster, old region) moves while its region has lost less than switch_share of its
    # nodes and the update has moved less than switch_budget of all old nodes.
    region_total = np.bincount(prev[old])
    region_left = np.zeros(len(region_total))
    budget = switch_budget * np.count_nonzero(old)
    moving = set()
    for k in np.argsort(pair_count, kind="stable").tolist():
        lab, ident, count = int(pair_label[k]), int(pair_id[k]), int(pair_count[k])
        if not unmatched[lab] or mostly_old[lab]:
            continue
        if region_left[ident] + count >= switch_share * region_total[ident] or count > budget:
            continue
        region_left[ident] += count
        budget -= count
        moving.add(lab * (prev.max() + 1) + ident)
    switch = np.zeros(len(labels), dtype=bool)
    switch[old] = np.isin(labels[old] * (prev.max() + 1) + prev[old], list(moving))
    keep = old & ~switch
    node_ids[keep] = prev[keep]
    return node_ids


class IncrementalSegmenter:
    """Segments a growing map, re-clustering only when enough new free area appeared and only the
    regions touched by the change; region ids are kept by maximum-overlap matching."""

    def __init__(self, params=None):
        self.params = params or SegmentationParams()
        self.params.validate()
        self.reset()

    def reset(self):
        """Forget all history (next update segments from scratch, ids continue to grow)."""
        self._lattice = None  # (x0, y0, resolution)
        self._last_nodes = None
        self._last_ids = None  # node grid of region ids at the last output
        self._last = None
        self._describe_cache = {}
        if not hasattr(self, "_next_id"):
            self._next_id = 1
            self._revision = 0

    def _offset(self, resolution, origin):
        if self._lattice is not None:
            x0, y0, r0 = self._lattice
            if abs(r0 - resolution) <= 1e-9 * r0:
                fr = (origin[1] - y0) / resolution
                fc = (origin[0] - x0) / resolution
                if abs(fr - round(fr)) < 1e-3 and abs(fc - round(fc)) < 1e-3:
                    return (int(round(fr)), int(round(fc)))
            # Resolution change or origin off the lattice: start over (ids are not reused).
            self.reset()
        self._lattice = (origin[0], origin[1], resolution)
        return (0, 0)

    def _previous_ids(self, ctx):
        """Id at the last output of each current free node (0 = none)."""
        g = ctx.graph
        out = np.zeros(g.n, dtype=np.int64)
        if self._last_ids is None or g.n == 0:
            return out
        di = ctx.nodes.first_node[0] - self._last_nodes.first_node[0]
        dj = ctx.nodes.first_node[1] - self._last_nodes.first_node[1]
        r, c = g.rc[:, 0] + di, g.rc[:, 1] + dj
        ok = (r >= 0) & (r < self._last_ids.shape[0]) & (c >= 0) & (c < self._last_ids.shape[1])
        out[ok] = self._last_ids[r[ok], c[ok]]
        return out

    def update(self, grid, resolution, origin=(0.0, 0.0)):
        """Segment the current map; returns a Segmentation (changed=False and the previous result when
        the newly updated free area is below obs_threshold)."""
        grid, resolution, origin = validate_grid(grid, resolution, origin)
        p = self.params
        offset = self._offset(resolution, origin)
        ctx = MapContext(grid, resolution, origin, p, offset)
        g = ctx.graph
        upd = updated_nodes(ctx.nodes, self._last_nodes)
        # Area of nodes whose free space changed: free now, or free at the last output.
        changed_free = upd & (ctx.nodes.free | self._was_free(ctx))
        new_area = float(np.count_nonzero(changed_free)) * g.node_area
        if self._last is not None and new_area < p.obs_threshold:
            # A copy flagged unchanged: a result handed out before keeps its own flag.
            return dataclasses.replace(self._last, changed=False)
        prev = self._previous_ids(ctx)
        upd_free = upd[g.rc[:, 0], g.rc[:, 1]] if g.n else np.zeros(0, bool)
        # Regions touched by the change: holding an updated node or next to one; also regions that
        # lost nodes (their node became non-free or changed).
        touched = upd_free.copy()
        if g.n:
            touched |= np.asarray(g.weights @ upd_free.astype(float)).ravel() > 0
        affected_ids = set(np.unique(prev[touched]).tolist())
        if self._last_ids is not None:
            lost = self._lost_ids(ctx, upd)
            affected_ids |= lost
        affected_ids.discard(0)
        if p.recluster == "all":
            affected_ids = set(np.unique(prev).tolist()) - {0}
        mutable = (prev == 0) | np.isin(prev, list(affected_ids))
        if p.recluster == "window" and g.n and self._last_ids is not None:
            # Only the part of the affected regions near the change: free nodes within window_radius
            # (along the graph) of an updated node or of a node next to one.
            near = ndi.binary_dilation(upd, structure=np.ones((5, 5), dtype=bool))
            sources = np.nonzero(near[g.rc[:, 0], g.rc[:, 1]])[0]
            if len(sources):
                dist = csgraph.dijkstra(g.lengths, directed=False, indices=sources, min_only=True,
                                        limit=p.window_radius)
                mutable = (prev == 0) | (mutable & np.isfinite(dist))
            else:
                mutable = prev == 0
            mutable = whole_regions(prev, mutable)
        labels, _ = cluster_mutable(ctx, prev, mutable, prev)
        m = labels.max() + 1 if g.n else 0
        label_ids = match_ids(labels, prev, m)
        if p.sticky_ids:
            node_ids = sticky_node_ids(labels, label_ids, prev, p.switch_share, p.switch_budget)
        else:
            node_ids = label_ids[labels] if g.n else np.zeros(0, np.int64)
        # Labels left without an old id become new regions (ids are never reused).
        unnamed = np.unique(labels[node_ids == 0])
        fresh_ids = np.arange(self._next_id, self._next_id + len(unnamed))
        lookup = np.zeros(m, dtype=np.int64)
        lookup[unnamed] = fresh_ids
        node_ids = np.where(node_ids == 0, lookup[labels] if g.n else 0, node_ids)
        self._next_id += len(unnamed)
        region_ids, labels = np.unique(node_ids, return_inverse=True)
        label_ids = region_ids
        fine, regions, edges, node_ids = describe_regions(ctx, labels, label_ids.tolist(), self._describe_cache)
        self._revision += 1
        self._last_nodes = ctx.nodes
        self._last_ids = node_ids
        self._last = Segmentation(fine, regions, edges, self._revision, True, node_ids, resolution, origin)
        return self._last

    def _was_free(self, ctx):
        """bool over the current node grid: node free at the last output."""
        out = np.zeros(ctx.nodes.shape, dtype=bool)
        if self._last_nodes is None:
            return out
        last = self._last_nodes
        di = last.first_node[0] - ctx.nodes.first_node[0]
        dj = last.first_node[1] - ctx.nodes.first_node[1]
        rr, cc = np.nonzero(last.free)
        r, c = rr + di, cc + dj
        ok = (r >= 0) & (r < out.shape[0]) & (c >= 0) & (c < out.shape[1])
        out[r[ok], c[ok]] = True
        return out

    def _lost_ids(self, ctx, upd):
        """Ids of the last output whose node is no longer free or was updated."""
        last = self._last_ids
        di = self._last_nodes.first_node[0] - ctx.nodes.first_node[0]
        dj = self._last_nodes.first_node[1] - ctx.nodes.first_node[1]
        rr, cc = np.nonzero(last)
        r, c = rr + di, cc + dj
        ok = (r >= 0) & (r < upd.shape[0]) & (c >= 0) & (c < upd.shape[1])
        lost = np.zeros(len(rr), dtype=bool)
        lost[~ok] = True
        lost[ok] = upd[r[ok], c[ok]] | ~ctx.nodes.free[r[ok], c[ok]]
        return set(np.unique(last[rr[lost], cc[lost]]).tolist())
