"""Spectral clustering of the node graph (Ng-Jordan-Weiss / Brunskill et al. 2007) with sparse
eigensolvers only: fixed k, eigengap k, and hierarchical over-segmentation."""
import math
import warnings

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.csgraph as csgraph
import scipy.sparse.linalg as sla

SHIFT = -1e-3  # shift-invert target just below 0, so that L - SHIFT*I is positive definite
EIG_TOL = 1e-5  # clustering needs the eigenvectors' shape, not machine precision
DENSE_MAX = 160  # up to this many nodes a dense eigensolver beats shift-invert ARPACK's set-up cost


def shift_inverse(A):
    """x -> A^-1 x for the symmetric positive definite sparse A by a sparse LU with a minimum-degree
    ordering of A + A^T (about half the fill-in and time of the default column ordering on these
    planar graphs)."""
    lu = sla.splu(A.tocsc(), permc_spec="MMD_AT_PLUS_A", options=dict(SymmetricMode=True))
    return sla.LinearOperator(A.shape, matvec=lu.solve, dtype=np.float64)


def smallest_eigenpairs(W, k, laplacian="sym"):
    """The k smallest eigenvalues and eigenvectors of the normalized Laplacian of affinity W (sparse,
    connected). 'sym': L_sym = I - D^-1/2 W D^-1/2; 'rw': L_rw = I - D^-1 W, i.e. (D - W) v = lambda D v."""
    n = W.shape[0]
    k = min(k, n - 1)
    d = np.asarray(W.sum(axis=1)).ravel()
    d = np.maximum(d, 1e-12)
    if n <= DENSE_MAX:
        dense = W.toarray()
        if laplacian == "sym":
            dis = 1.0 / np.sqrt(d)
            L = np.eye(n) - dis[:, None] * dense * dis[None, :]
            vals, vecs = la.eigh(L, subset_by_index=[0, k - 1])
        else:
            vals, vecs = la.eigh(np.diag(d) - dense, np.diag(d), subset_by_index=[0, k - 1])
        order = np.argsort(vals)
        return vals[order], vecs[:, order]
    # ARPACK draws its default starting vector from a generator whose state persists between calls:
    # results (to EIG_TOL, and so the k-means clusters) would depend on what was solved before, e.g.
    # which map a benchmark segmented first. A fixed starting vector makes every call reproducible.
    v0 = np.random.RandomState(0).uniform(-1.0, 1.0, n)
    if laplacian == "sym":
        dis = sp.diags(1.0 / np.sqrt(d))
        L = (sp.identity(n, format="csc") - dis @ W @ dis).tocsc()
        vals, vecs = sla.eigsh(L, k=k, sigma=SHIFT, which="LM", tol=EIG_TOL, v0=v0,
                               OPinv=shift_inverse(L - SHIFT * sp.identity(n, format="csc")))
    else:
        L = (sp.diags(d) - W).tocsc()
        M = sp.diags(d).tocsc()
        vals, vecs = sla.eigsh(L, k=k, M=M, sigma=SHIFT, which="LM", tol=EIG_TOL, v0=v0,
                               OPinv=shift_inverse(L - SHIFT * M))
    order = np.argsort(vals)
    return vals[order], vecs[:, order]


def row_normalized(U):
    """Rows of U scaled to unit length."""
    norms = np.linalg.norm(U, axis=1, keepdims=True)
    return U / np.maximum(norms, 1e-12)


def kmeans_rows(U, k, random_state, n_init=2, max_iter=40):
    """k-means labels of the rows of U (k-means++ seeding, Lloyd iterations, best of n_init runs)."""
    n = len(U)
    if k <= 1:
        return np.zeros(n, dtype=np.int64)
    if n <= k:
        return np.arange(n, dtype=np.int64)
    rng = np.random.RandomState(random_state)
    sq = np.einsum("ij,ij->i", U, U)
    dims = U.shape[1]
    flat_u = U.ravel()
    dim_index = np.arange(dims)
    best_labels, best_cost = None, np.inf
    for _ in range(n_init):
        centres = np.empty((k, U.shape[1]))
        centres[0] = U[rng.randint(n)]
        d2 = np.maximum(sq - 2 * U @ centres[0] + centres[0] @ centres[0], 0)
        for c in range(1, k):
            total = d2.sum()
            if total > 0:
                pick = min(int(np.searchsorted(np.cumsum(d2), rng.rand() * total)), n - 1)
            else:
                pick = rng.randint(n)
            centres[c] = U[pick]
            d2 = np.minimum(d2, np.maximum(sq - 2 * U @ centres[c] + centres[c] @ centres[c], 0))
        labels = None
        for _ in range(max_iter):
            dist = np.einsum("ij,ij->i", centres, centres)[None, :] - 2 * U @ centres.T
            new = np.argmin(dist, axis=1)
            if labels is not None and np.array_equal(new, labels):
                break
            labels = new
            counts = np.bincount(labels, minlength=k)
            # Per-cluster sums of every column at once (the same summation order as column by column).
            sums = np.bincount((labels[:, None] * dims + dim_index).ravel(), weights=flat_u,
                               minlength=k * dims).reshape(k, dims)
            empty = counts == 0
            centres[~empty] = sums[~empty] / counts[~empty, None]
            if empty.any():
                # Re-seed empty clusters at the rows farthest from their centre.
                far = np.argsort(-dist[np.arange(n), labels])[:empty.sum()]
                centres[empty] = U[far]
        cost = float(np.sum(dist[np.arange(n), labels] + sq))
        if cost < best_cost:
            best_cost, best_labels = cost, labels
    return best_labels.astype(np.int64)


def spectral_labels(W, k, params):
    """NJW spectral clustering of a connected graph into k clusters (labels 0..k-1)."""
    n = W.shape[0]
    k = min(k, max(1, n // 3))
    if k <= 1:
        return np.zeros(n, dtype=np.int64)
    _, U = smallest_eigenpairs(W, k, params.laplacian)
    return kmeans_rows(row_normalized(U), k, params.random_state)


def eigengap_labels(W, params):
    """Spectral clustering with k at the largest gap among the first max_k eigenvalues."""
    n = W.shape[0]
    m = min(params.max_k, max(1, n // 3))
    if m < 2:
        return np.zeros(n, dtype=np.int64), 1
    vals, U = smallest_eigenpairs(W, m, params.laplacian)
    gaps = np.diff(vals)
    k = int(np.argmax(gaps)) + 1
    return kmeans_rows(row_normalized(U[:, :k]), k, params.random_state), k


def components(W):
    """List of index arrays, one per connected component of graph W."""
    if W.shape[0] == 0:
        return []
    count, lab = csgraph.connected_components(W, directed=False)
    order = np.argsort(lab, kind="stable")
    splits = np.cumsum(np.bincount(lab, minlength=count))[:-1]
    return np.split(order, splits)


def hierarchical_labels(W, node_area, params):
    """Recursive spectral k-means: a piece larger than leaf_area is split into
    min(branching, ceil(area / leaf_area)) clusters, each cluster's connected parts are split again.
    Returns labels 0..m-1 over the nodes of W."""
    n = W.shape[0]
    labels = np.full(n, -1, dtype=np.int64)
    stack = components(W)
    next_label = 0
    while stack:
        piece = stack.pop()
        area = len(piece) * node_area
        if area <= params.leaf_area or len(piece) < 6:
            labels[piece] = next_label
            next_label += 1
            continue
        k = int(min(params.branching, math.ceil(area / params.leaf_area)))
        sub = W[piece][:, piece]
        lab = spectral_labels(sub, k, params)
        if lab.max() == 0:
            labels[piece] = next_label
            next_label += 1
            continue
        # Connected parts of every cluster at once: drop the edges between clusters.
        coo = sub.tocoo()
        inside = lab[coo.row] == lab[coo.col]
        within = sp.csr_matrix((coo.data[inside], (coo.row[inside], coo.col[inside])), shape=sub.shape)
        for part in components(within):
            stack.append(piece[part])
    return labels


def fixed_k_labels(W, node_area, params):
    """k clusters over the whole graph: each connected component gets a share of k by area (at least
    one), then NJW spectral clustering inside it."""
    comps = components(W)
    n = W.shape[0]
    labels = np.full(n, -1, dtype=np.int64)
    if not comps:
        return labels
    sizes = np.array([len(c) for c in comps], dtype=float)
    share = np.ones(len(comps), dtype=int)
    extra = params.k - len(comps)
    if extra > 0:
        quota = sizes / sizes.sum() * params.k
        share = np.maximum(1, np.floor(quota).astype(int))
        rest = params.k - share.sum()
        for i in np.argsort(-(quota - np.floor(quota)))[:max(rest, 0)]:
            share[i] += 1
    next_label = 0
    for comp, k in zip(comps, share):
        lab = spectral_labels(W[comp][:, comp], int(k), params) if len(comp) > 1 else np.zeros(1, int)
        labels[comp] = lab + next_label
        next_label += lab.max() + 1
    return labels


def eigengap_component_labels(W, params):
    """Eigengap spectral clustering applied to each connected component."""
    n = W.shape[0]
    labels = np.full(n, -1, dtype=np.int64)
    next_label = 0
    for comp in components(W):
        if len(comp) > 6:
            lab, _ = eigengap_labels(W[comp][:, comp], params)
        else:
            lab = np.zeros(len(comp), dtype=np.int64)
        labels[comp] = lab + next_label
        next_label += lab.max() + 1
    return labels


def cluster_nodes(W, node_area, params):
    """Labels 0..m-1 over the nodes of W according to params.k_mode."""
    if W.shape[0] == 0:
        return np.zeros(0, dtype=np.int64)
    if params.k_mode == "fixed":
        return fixed_k_labels(W, node_area, params)
    if params.k_mode == "eigengap":
        return eigengap_component_labels(W, params)
    return hierarchical_labels(W, node_area, params)
