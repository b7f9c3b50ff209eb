"""Baselines for the benchmarks: dense scikit-learn spectral clustering on the same node graph, and a
classic distance-transform room segmentation (threshold the clearance, take the separated blobs as
room seeds, grow them back over the free space)."""
import warnings

import cv2
import numpy as np
import scipy.ndimage as ndi

from .grid import validate_grid
from .params import SegmentationParams
from .regions import fine_labels, grow_into


def grow_labels(free, seeds):
    """Spread seed labels (int32, 0 = none) over free cells by repeated 3x3 dilation."""
    work = seeds.astype(np.uint16 if seeds.max() < 65535 else np.float32)
    grow_into(work, free & (work == 0))
    return work.astype(np.int32)


def dense_spectral_labels(ctx, k, random_state=0):
    """Node labels by sklearn SpectralClustering(affinity='precomputed') on the dense affinity matrix
    of ctx's node graph, then the fine label image (padded grid) grown from the node anchors."""
    from sklearn.cluster import SpectralClustering

    W = ctx.graph.weights.toarray()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        model = SpectralClustering(n_clusters=k, affinity="precomputed", random_state=random_state,
                                   assign_labels="kmeans")
        labels = model.fit_predict(W)
    return ctx.crop(fine_labels(ctx.free, ctx.graph, labels.astype(np.int64)))


def classic_distance_segmentation(grid, resolution, params=None, radii=None, min_room_area=1.0):
    """Distance-transform room segmentation: for each radius r, the free cells farther than r from any
    obstacle split into blobs; the radius giving the most blobs of at least min_room_area (m^2) wins,
    its blobs are the room seeds, and the seeds grow over all free cells. Returns int32 labels in the
    grid's row order (0 = not free)."""
    params = params or SegmentationParams()
    grid, resolution, _ = validate_grid(grid, resolution, (0.0, 0.0))
    free = (grid >= 0) & (grid < params.free_threshold)
    if not free.any():
        return np.zeros(grid.shape, np.int32)
    dist = cv2.distanceTransform(free.astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE) * resolution
    radii = np.arange(0.2, 2.01, 0.1) if radii is None else radii
    min_cells = min_room_area / resolution ** 2
    best, best_count = None, -1
    for r in radii:
        lab, n = ndi.label(dist > r, structure=np.ones((3, 3), dtype=bool))
        if n == 0:
            continue
        sizes = np.bincount(lab.ravel())[1:]
        count = int(np.sum(sizes >= min_cells))
        if count > best_count:
            keep = np.r_[False, sizes >= min_cells]
            seeds = np.where(keep[lab], lab, 0)
            best, best_count = seeds, count
    if best is None:
        return ndi.label(free)[0].astype(np.int32)
    return grow_labels(free, best)
