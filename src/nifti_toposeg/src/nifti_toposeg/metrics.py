"""Room segmentation scores as computed by the ipa_room_segmentation evaluator (Bormann et al. 2016):
precision and recall from the pixel overlap of segments and ground-truth rooms."""
import numpy as np
import scipy.ndimage as ndi

MIN_PIXELS = 100  # segments and rooms of this many pixels or fewer are dropped


def ground_truth_rooms(gt_grey):
    """Room labels of a ground-truth image: pixels > 250 flood-filled with 8-connectivity, rooms of
    MIN_PIXELS or fewer dropped (label 0)."""
    lab, n = ndi.label(gt_grey > 250, structure=np.ones((3, 3), dtype=bool))
    return drop_small(lab)


def drop_small(labels):
    """Labels with segments of MIN_PIXELS or fewer set to 0, the rest renumbered 1..m."""
    labels = np.asarray(labels)
    ids, inv, size = np.unique(labels.ravel(), return_inverse=True, return_counts=True)
    keep = (ids > 0) & (size > MIN_PIXELS)
    new = np.zeros(len(ids), dtype=np.int64)
    new[keep] = np.arange(1, keep.sum() + 1)
    return new[inv].reshape(labels.shape)


def precision_recall(segments, rooms):
    """dict with precision/recall micro (mean over regions) and macro (pixel-weighted), and the counts.
    segments, rooms: label images of the same shape (0 = none); small segments are dropped here."""
    seg = drop_small(segments)
    gt = drop_small(rooms)
    ns, ng = int(seg.max()), int(gt.max())
    both = (seg > 0) & (gt > 0)
    overlap = np.zeros((ns + 1, ng + 1), dtype=np.int64)
    np.add.at(overlap, (seg[both], gt[both]), 1)
    seg_size = np.bincount(seg.ravel(), minlength=ns + 1)[1:]
    gt_size = np.bincount(gt.ravel(), minlength=ng + 1)[1:]
    best_for_seg = overlap[1:, 1:].max(axis=1) if ns and ng else np.zeros(ns)
    best_for_gt = overlap[1:, 1:].max(axis=0) if ns and ng else np.zeros(ng)
    out = {"segments": ns, "rooms": ng}
    out["precision_micro"] = float(np.mean(best_for_seg / seg_size)) if ns else 0.0
    out["precision_macro"] = float(best_for_seg.sum() / seg_size.sum()) if ns else 0.0
    out["recall_micro"] = float(np.mean(best_for_gt / gt_size)) if ng else 0.0
    out["recall_macro"] = float(best_for_gt.sum() / gt_size.sum()) if ng else 0.0
    return out


def id_changes(prev, cur):
    """Fraction of the nodes labelled in both node-id grids (prev may be smaller: the map grew) whose id
    differs; None when no node is labelled in both."""
    cur = cur[:prev.shape[0], :prev.shape[1]]
    both = (prev > 0) & (cur > 0)
    return float(np.mean(prev[both] != cur[both])) if both.any() else None


class IdChanges:
    """The id_changes of successive results of an IncrementalSegmenter: add() each result; `fractions` holds
    one figure per changed update that shares labelled nodes with the one before."""

    def __init__(self):
        self.fractions = []
        self._previous = None

    def add(self, result):
        if self._previous is not None and result.changed:
            fraction = id_changes(self._previous, result.node_labels)
            if fraction is not None:
                self.fractions.append(fraction)
        self._previous = result.node_labels
