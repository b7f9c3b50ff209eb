"""Node-level region post-processing (fragment clean-up, border refinement, merging across wide
passages) and the fine-grid outputs (label image, region statistics, region graph)."""
import heapq

import cv2
import numpy as np
import scipy.ndimage as ndi
import scipy.sparse as sp
import scipy.sparse.csgraph as csgraph


def compact(labels):
    """Relabel non-negative labels to 0..m-1 in order of first appearance; -1 stays -1."""
    out = np.full(len(labels), -1, dtype=np.int64)
    valid = labels >= 0
    if valid.any():
        _, first, inv = np.unique(labels[valid], return_index=True, return_inverse=True)
        rank = np.empty(len(first), dtype=np.int64)
        rank[np.argsort(first)] = np.arange(len(first))
        out[valid] = rank[inv]
    return out


def edge_list(W):
    """Upper-triangle (i, j) pairs of the graph W."""
    coo = sp.triu(W, k=1).tocoo()
    return coo.row.astype(np.int64), coo.col.astype(np.int64)


def label_fragments(labels, W):
    """Connected pieces of each label: (piece id per node, number of pieces)."""
    i, j = edge_list(W)
    same = labels[i] == labels[j]
    n = len(labels)
    A = sp.csr_matrix((np.ones(same.sum()), (i[same], j[same])), shape=(n, n))
    return csgraph.connected_components(A, directed=False)[::-1]


def absorb_small(labels, W, node_area, min_area, frozen=None):
    """Pieces that are not the largest piece of their label, or smaller than min_area, join the
    neighbouring piece they share the most graph edges with (smallest first). node_area: m^2 of a
    node, or an array of the free area of each node. frozen: bool per label,
    labels whose pieces are never moved. Returns compact labels."""
    labels = compact(labels)
    n = len(labels)
    if n == 0:
        return labels
    piece, count = label_fragments(labels, W)
    size = np.bincount(piece, minlength=count)
    piece_label = np.zeros(count, dtype=np.int64)
    piece_label[piece] = labels
    # Largest piece of each label.
    order = np.lexsort((-size, piece_label))
    main = np.zeros(count, dtype=bool)
    first_of_label = np.ones(len(order), dtype=bool)
    first_of_label[1:] = piece_label[order][1:] != piece_label[order][:-1]
    main[order[first_of_label]] = True
    if np.ndim(node_area):
        piece_area = np.bincount(piece, weights=np.asarray(node_area, dtype=np.float64), minlength=count)
    else:
        piece_area = size * node_area
    loose = (~main) | (piece_area < min_area)
    if frozen is not None:
        loose &= ~frozen[piece_label]
    if not loose.any():
        return labels
    i, j = edge_list(W)
    a, b = piece[i], piece[j]
    cross = a != b
    border = sp.coo_matrix((np.ones(cross.sum()), (a[cross], b[cross])), shape=(count, count)).tocsr()
    border = (border + border.T).tocsr()
    neighbours = [dict() for _ in range(count)]
    bc = border.tocoo()
    for p, q, v in zip(bc.row.tolist(), bc.col.tolist(), bc.data.tolist()):
        neighbours[p][q] = v
    owner = np.arange(count)  # piece -> piece it was absorbed into

    def find(p):
        while owner[p] != p:
            owner[p] = owner[owner[p]]
            p = owner[p]
        return p

    for p in sorted(np.nonzero(loose)[0].tolist(), key=lambda q: size[q]):
        p = find(p)
        nb = {find(q): 0.0 for q in neighbours[p]}
        for q, v in neighbours[p].items():
            nb[find(q)] += v
        nb.pop(p, None)
        if not nb:
            continue
        target = max(nb, key=nb.get)
        owner[p] = target
        for q, v in neighbours[p].items():
            neighbours[target][q] = neighbours[target].get(q, 0.0) + v
        size[target] += size[p]
    root = np.array([find(p) for p in range(count)])
    return compact(piece_label[root][piece])


def refine_borders(labels, W, clearance, mutable):
    """Move borders of mutable nodes to the narrowest passages: nodes next to another label lose their
    label and are flooded back from the region cores by a priority flood that follows the path of
    largest minimum clearance (a watershed of the clearance)."""
    n = len(labels)
    if n == 0:
        return labels
    i, j = edge_list(W)
    diff = labels[i] != labels[j]
    border = np.zeros(n, dtype=bool)
    border[i[diff]] = True
    border[j[diff]] = True
    border &= mutable
    out = labels.copy()
    # A label whose nodes are all border keeps its node of largest clearance as marker.
    lab_b = labels[border]
    has_core = np.zeros(labels.max() + 1, dtype=bool)
    has_core[labels[~border]] = True
    for lab in np.unique(lab_b[~has_core[lab_b]]):
        members = np.nonzero(labels == lab)[0]
        border[members[np.argmax(clearance[members])]] = False
    out[border] = -1
    # Seeds: labelled nodes next to an unlabelled one, pushed in node order (ties in push order).
    cand = np.unique(W[np.nonzero(border)[0]].indices)
    seeds = cand[out[cand] >= 0]
    rows = W[seeds].tocoo()
    u, v = seeds[rows.row], rows.col
    open_ = out[v] < 0
    u, v = u[open_], v[open_]
    prio = -np.minimum(clearance[v], clearance[u])
    heap = list(zip(prio.tolist(), range(1, len(v) + 1), v.tolist(), out[u].tolist()))
    counter = len(v)
    heapq.heapify(heap)
    # Only border nodes are flooded: their neighbour lists, and the flood on Python lists.
    flooded = np.nonzero(border)[0]
    sub = W[flooded]
    neigh = dict(zip(flooded.tolist(), np.split(sub.indices, sub.indptr[1:-1])))
    c = clearance.tolist()
    lab_of = out.tolist()
    while heap:
        prio_, _, node, lab = heapq.heappop(heap)
        if lab_of[node] >= 0:
            continue
        lab_of[node] = lab
        level = -prio_
        for w in neigh[node].tolist():
            if lab_of[w] < 0:
                counter += 1
                cw = c[w]
                heapq.heappush(heap, (-(cw if cw < level else level), counter, w, lab))
    out = np.asarray(lab_of, dtype=labels.dtype)
    out[out < 0] = labels[out < 0]
    return out


def local_width(graph, hops):
    """Per node: the largest free-space diameter (2 * anchor clearance, m) among the nodes at most
    hops graph edges away: how wide the space around a node is."""
    lw = 2.0 * np.asarray(graph.clearance, dtype=np.float64)
    W = graph.weights
    if len(lw) == 0 or W.nnz == 0:
        return lw
    indptr, indices = W.indptr, W.indices
    rows = np.nonzero(np.diff(indptr) > 0)[0]
    for _ in range(int(hops)):
        best = np.maximum.reduceat(lw[indices], indptr[rows])
        lw = lw.copy()
        lw[rows] = np.maximum(lw[rows], best)
    return lw


def merge_wide_passages(labels, graph, ratio, mutable_label, fixed_label=None, local_ratio=0.0, local_hops=1,
                        fixed_merge=False, origin=None, hysteresis=0.0):
    """Greedily merge touching regions across passages that do not separate them. passage = 2 * the
    largest bottleneck clearance of a graph edge across the border (m). Two criteria, either merges:
    global, passage >= ratio * the smaller minor-axis width of the two regions (a room cut in two);
    local, passage >= local_ratio * the widest free-space diameter found within local_hops edges of
    the border (no narrowing at the border: a corridor or a hall cut in pieces, whatever its shape).
    Pairs need a mutable label; two fixed labels merge only when fixed_merge. Best-scoring pair first.
    origin: optional (old id, node count) per label (label_origin; id 0 = mostly new nodes): two labels
    of different old ids merge only when a criterion holds with the passage divided by
    1 + hysteresis. Returns compact labels."""
    if (ratio <= 0 and local_ratio <= 0) or len(labels) == 0:
        return labels
    m = labels.max() + 1
    xy = graph.xy
    s = np.sqrt(graph.node_area)
    mom = np.zeros((m, 6))
    for col, vals in enumerate([np.ones(len(xy)), xy[:, 0], xy[:, 1], xy[:, 0] ** 2, xy[:, 1] ** 2, xy[:, 0] * xy[:, 1]]):
        mom[:, col] = np.bincount(labels, weights=vals, minlength=m)
    # Passage: twice the largest bottleneck clearance of an edge across the border.
    coo = sp.triu(graph.bottleneck, k=1).tocoo()
    i, j = coo.row.astype(np.int64), coo.col.astype(np.int64)
    la, lb = labels[i], labels[j]
    d = la != lb
    lo, hi = np.minimum(la[d], lb[d]), np.maximum(la[d], lb[d])
    value = 2.0 * coo.data[d]
    border, around = {}, {}
    if len(lo):
        key = lo * m + hi
        order = np.lexsort((value, key))
        key_s, value_s = key[order], value[order]
        last = np.r_[np.nonzero(np.diff(key_s))[0], len(key_s) - 1]
        border = dict(zip(key_s[last].tolist(), value_s[last].tolist()))
        if local_ratio > 0:
            lw = local_width(graph, local_hops)
            near = np.maximum(lw[i[d]], lw[j[d]])
            order = np.lexsort((near, key))
            key_s, near_s = key[order], near[order]
            around = dict(zip(key_s[last].tolist(), near_s[last].tolist()))
    mutable = np.asarray(mutable_label, dtype=bool).copy()
    fixed = np.zeros(m, dtype=bool) if fixed_label is None else np.asarray(fixed_label, dtype=bool).copy()
    neighbours = [dict() for _ in range(m)]  # b -> [passage, widest space near the border]
    for key, v in border.items():
        a, b = divmod(key, m)
        neighbours[a][b] = [v, around.get(key, np.inf)]
        neighbours[b][a] = neighbours[a][b]

    def width(mo):
        n = mo[0]
        mx, my = mo[1] / n, mo[2] / n
        cxx = mo[3] / n - mx * mx
        cyy = mo[4] / n - my * my
        cxy = mo[5] / n - mx * my
        lam = 0.5 * (cxx + cyy) - np.sqrt(max(0.25 * (cxx - cyy) ** 2 + cxy * cxy, 0.0))
        return float(np.sqrt(max(12.0 * lam, 0.0) + s * s))

    widths = [width(mom[a]) for a in range(m)]
    if origin is None or hysteresis <= 0:
        origin_id, origin_n = np.zeros(m, dtype=np.int64), np.zeros(m)
    else:
        origin_id, origin_n = np.asarray(origin[0]).copy(), np.asarray(origin[1], dtype=np.float64).copy()
    owner = np.arange(m)
    version = np.zeros(m, dtype=np.int64)
    def score(a, b):
        if not (mutable[a] or mutable[b] or fixed_merge) or (fixed[a] and fixed[b] and not fixed_merge):
            return 0.0
        length, space = neighbours[a][b]
        value = length / min(widths[a], widths[b]) / ratio if ratio > 0 else 0.0
        if local_ratio > 0 and space > 0:
            value = max(value, length / space / local_ratio)
        if origin_id[a] > 0 and origin_id[b] > 0 and origin_id[a] != origin_id[b]:
            value /= 1.0 + hysteresis  # two regions of the last output: only a clearly wide passage
        return value

    # Best pair first from a heap; entries of regions changed since they were pushed are stale.
    heap = []
    for a in range(m):
        for b in neighbours[a]:
            if b > a:
                v = score(a, b)
                if v >= 1.0:
                    heap.append((-round(v, 9), mom[a][0] + mom[b][0], a, b, 0, 0))
    heapq.heapify(heap)
    while heap:
        _, _, a, b, va, vb = heapq.heappop(heap)
        if owner[a] != a or owner[b] != b or version[a] != va or version[b] != vb:
            continue
        if fixed[b] and not fixed[a]:
            a, b = b, a
        owner[b] = a
        mom[a] += mom[b]
        widths[a] = width(mom[a])
        mutable[a] = mutable[a] or mutable[b]
        if origin_id[a] == origin_id[b]:
            origin_n[a] += origin_n[b]
        elif origin_n[b] > origin_n[a]:
            origin_id[a], origin_n[a] = origin_id[b], origin_n[b]
        fixed[a] = fixed[a] or fixed[b]
        for q, v in neighbours[b].items():
            if q == a:
                continue
            mine = neighbours[a].get(q)
            merged = [max(mine[0], v[0]), max(mine[1], v[1])] if mine else list(v)
            neighbours[a][q] = merged
            neighbours[q][a] = merged
            neighbours[q].pop(b, None)
        neighbours[a].pop(b, None)
        neighbours[b] = {}
        version[a] += 1
        version[b] += 1
        for q in neighbours[a]:
            v = score(a, q)
            if v >= 1.0:
                lo_, hi_ = (a, q) if a < q else (q, a)
                heapq.heappush(heap, (-round(v, 9), mom[lo_][0] + mom[hi_][0], lo_, hi_, version[lo_], version[hi_]))
    # Resolve chains of absorbed regions.
    for a in range(m):
        r = a
        while owner[r] != r:
            r = owner[r]
        owner[a] = r
    return compact(owner[labels])


def grow_into(work, todo):
    """In place: spread the labels of work (0 = none) into the cells of todo by rounds of 3x3
    dilation (a cell takes the largest label around it) until nothing changes; todo keeps the cells
    never reached. Each round visits only the cells still to do."""
    if work.size == 0 or not todo.any():
        return
    rows, cols = work.shape
    stride = cols + 2
    grid = np.zeros((rows + 2, stride), dtype=work.dtype)
    grid[1:-1, 1:-1] = work
    flat = grid.ravel()
    r, c = np.nonzero(todo)
    idx = (r + 1) * stride + (c + 1)
    offsets = [-stride - 1, -stride, -stride + 1, -1, 1, stride - 1, stride, stride + 1]
    while len(idx):
        best = flat[idx + offsets[0]]
        for o in offsets[1:]:
            np.maximum(best, flat[idx + o], out=best)
        fill = best > 0
        if not fill.any():
            break
        flat[idx[fill]] = best[fill]
        idx = idx[~fill]
    work[...] = grid[1:-1, 1:-1]
    todo[...] = False
    todo[idx // stride - 1, idx % stride - 1] = True


def fine_labels(free_padded, graph, node_labels, full_nodes=None, block=1):
    """Label every free cell of the padded grid: anchors (and every cell of the nodes flagged in
    full_nodes, nodes whose cells are all free) take their node's label (+1), then labels spread through free cells by repeated 3x3 dilation (ties: larger label). Returns int32, 0 = none."""
    lab = np.zeros(free_padded.shape, dtype=np.int32)
    if graph.n == 0 or free_padded.size == 0:
        return lab
    rows = np.nonzero(free_padded.any(axis=1))[0]
    cols = np.nonzero(free_padded.any(axis=0))[0]
    r0, r1, c0, c1 = rows[0], rows[-1] + 1, cols[0], cols[-1] + 1
    free = free_padded[r0:r1, c0:c1]
    work = np.zeros(free.shape, dtype=np.uint16 if node_labels.max() < 65534 else np.float32)
    work[graph.anchor[:, 0] - r0, graph.anchor[:, 1] - c0] = node_labels + 1
    if full_nodes is not None and full_nodes.any():
        # Nodes without a non-free cell seed all their cells: fewer dilation rounds.
        s = block
        node_lab = np.zeros(full_nodes.shape, dtype=work.dtype)
        node_lab[graph.rc[:, 0], graph.rc[:, 1]] = node_labels + 1
        node_lab[~full_nodes] = 0
        seeded = np.repeat(np.repeat(node_lab, s, axis=0), s, axis=1)[r0:r1, c0:c1]
        work = np.maximum(work, seeded)
    grow_into(work, free & (work == 0))
    lab[r0:r1, c0:c1] = work.astype(np.int32)
    return lab


def passage_widths(lab, clearance_cells, resolution, margin, depth, memo=None, base=(0, 0)):
    """For each pair of labels touching through 4-neighbour free cells: the width (m) of the widest
    passage between them near their border, i.e. 2 * t - 0.5 cells where t is the largest clearance
    such that cells of clearance >= t still connect the two labels inside a window around the border
    (the saddle of the clearance), between cells at least depth cells away from the border. Returns {(a, b): (width_m, border_cells)} with a < b.
    memo: optional (old, new) dicts: widths of windows seen before (same cells of the two labels
    and the same clearance at the same lattice place, base = lattice cell of lab[0, 0]) are taken
    from old; every width goes into new."""
    pairs = []
    for sa, sb in (((slice(None), slice(0, -1)), (slice(None), slice(1, None))),
                   ((slice(0, -1), slice(None)), (slice(1, None), slice(None)))):
        la, lb = lab[sa], lab[sb]
        hit = (la != lb) & (la > 0) & (lb > 0)
        r, c = np.nonzero(hit)
        pairs.append((la[r, c], lb[r, c], r, c))
    a = np.concatenate([p[0] for p in pairs])
    b = np.concatenate([p[1] for p in pairs])
    r = np.concatenate([p[2] for p in pairs])
    c = np.concatenate([p[3] for p in pairs])
    out = {}
    if len(a) == 0:
        return out
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    key = lo.astype(np.int64) * (int(lab.max()) + 1) + hi
    order = np.argsort(key, kind="stable")
    key, lo, hi, r, c = key[order], lo[order], hi[order], r[order], c[order]
    starts = np.r_[0, np.nonzero(np.diff(key))[0] + 1]
    ends = np.r_[starts[1:], len(key)]
    four = ndi.generate_binary_structure(2, 1)
    for s0, s1 in zip(starts, ends):
        pa, pb = int(lo[s0]), int(hi[s0])
        rr0 = max(int(r[s0:s1].min()) - margin, 0)
        rr1 = min(int(r[s0:s1].max()) + margin + 2, lab.shape[0])
        cc0 = max(int(c[s0:s1].min()) - margin, 0)
        cc1 = min(int(c[s0:s1].max()) + margin + 2, lab.shape[1])
        win = lab[rr0:rr1, cc0:cc1]
        in_a, in_b = win == pa, win == pb
        if memo is not None:
            key = (rr0 + base[0], cc0 + base[1], win.shape, hash(np.packbits(in_a).tobytes()),
                   hash(np.packbits(in_b).tobytes()), hash(clearance_cells[rr0:rr1, cc0:cc1].tobytes()))
            value = memo[0].get(key)
            if value is not None:
                out[(pa, pb)] = value
                memo[1][key] = value
                continue
        # Paths start and end at least `depth` cells from the border (when the regions reach that
        # far), so that a region's stray tip across a door does not hide the door.
        near = np.ones(win.shape, dtype=np.uint8)
        near[r[s0:s1] - rr0, c[s0:s1] - cc0] = 0
        from_border = cv2.distanceTransform(near, cv2.DIST_L2, 3)
        deep_a, deep_b = in_a & (from_border > depth), in_b & (from_border > depth)
        start_a = deep_a if deep_a.any() else in_a
        start_b = deep_b if deep_b.any() else in_b
        mask = in_a | in_b
        dist = clearance_cells[rr0:rr1, cc0:cc1]
        # Candidate saddle levels in quarter-cell steps; the lowest always connects (border pairs).
        levels = np.arange(0.0, float(dist[mask].max()) + 0.25, 0.25)
        lo_i, hi_i = 0, len(levels) - 1

        def connects(t):
            comp, count = ndi.label(mask & (dist >= t), structure=four)
            seen_a = np.zeros(count + 1, dtype=bool)
            seen_a[comp[start_a]] = True
            seen_b = np.zeros(count + 1, dtype=bool)
            seen_b[comp[start_b]] = True
            return bool(np.any(seen_a[1:] & seen_b[1:]))

        while lo_i < hi_i:
            mid = (lo_i + hi_i + 1) // 2
            if connects(levels[mid]):
                lo_i = mid
            else:
                hi_i = mid - 1
        t = float(levels[lo_i])
        out[(pa, pb)] = (max(2.0 * t - 0.5, 1.0) * resolution, int(s1 - s0))
        if memo is not None:
            memo[1][key] = out[(pa, pb)]
    return out


def hull_area_cells(mask):
    """Area (cells) of the convex hull of the cells of mask (cells as unit squares)."""
    img = mask.view(np.uint8) if mask.dtype == bool and mask.flags.c_contiguous else mask.astype(np.uint8)
    contours, _ = cv2.findContours(img, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    if not contours:
        return 0.0
    pts = np.concatenate(contours).reshape(-1, 2).astype(np.float64)
    hull = cv2.convexHull(pts.astype(np.float32)).reshape(-1, 2).astype(np.float64)
    if len(hull) < 3:
        # Hull of cell centres is a segment or a point: the squares around it.
        span = np.abs(pts.max(axis=0) - pts.min(axis=0))
        return float(span.sum() + 1.0)
    x, y = hull[:, 0], hull[:, 1]
    area = 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
    dx, dy = np.abs(np.diff(np.r_[x, x[0]])), np.abs(np.diff(np.r_[y, y[0]]))
    # Hull of the cell centres grown by the unit square around each centre.
    return float(area + 0.5 * (dx.sum() + dy.sum()) + 1.0)
