"""Unit tests of what keeps region ids stable while the map grows: reproducible eigenvectors, id
registration over all old nodes, whole re-clustering of regions mostly inside the window, merge
hysteresis between regions of the last output; and the laser reveal used by the consistency bench."""
import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from nifti_toposeg import IncrementalSegmenter, SegmentationParams, segment
from nifti_toposeg.metrics import IdChanges
from nifti_toposeg.regions import merge_wide_passages
from nifti_toposeg.segmenter import MapContext, label_origin, match_ids, whole_regions
from nifti_toposeg.spectral import DENSE_MAX, smallest_eigenpairs
from nifti_toposeg.synthetic import FREE, OCCUPIED, UNKNOWN, Canvas, office_block, reveal_disc, scan_seen

RES = 0.05


def lattice_affinity(rows, cols):
    """4-connected grid graph with unit weights."""
    idx = np.arange(rows * cols).reshape(rows, cols)
    a = np.r_[idx[:, :-1].ravel(), idx[:-1, :].ravel()]
    b = np.r_[idx[:, 1:].ravel(), idx[1:, :].ravel()]
    n = rows * cols
    return sp.csr_matrix((np.ones(2 * len(a)), (np.r_[a, b], np.r_[b, a])), shape=(n, n))


def test_sparse_eigenvectors_do_not_depend_on_earlier_solves():
    W = lattice_affinity(12, 20)
    assert W.shape[0] > DENSE_MAX  # the ARPACK path
    vals1, vecs1 = smallest_eigenpairs(W, 6)
    # An unrelated solve with ARPACK's own random start advances its generator.
    sla.eigsh(lattice_affinity(15, 15).astype(float), k=3)
    vals2, vecs2 = smallest_eigenpairs(W, 6)
    assert np.array_equal(vals1, vals2) and np.array_equal(vecs1, vecs2)


def test_ids_go_to_the_part_holding_most_of_a_region():
    # Old region 5: 2 nodes in label 0 (a remnant), 50 in label 1 together with 30 nodes of region 7.
    prev = np.r_[np.full(2, 5), np.full(50, 5), np.full(30, 7), np.zeros(10, int)]
    labels = np.r_[np.zeros(2, int), np.ones(80, int), np.full(10, 2)]
    ids = match_ids(labels, prev, 3)
    assert ids.tolist() == [0, 5, 0]  # the bulk keeps 5; the remnant and the new label get new ids
    # Each old id at most once, and only where the label holds nodes of it.
    prev2 = np.r_[np.full(10, 3), np.full(10, 4)]
    labels2 = np.r_[np.zeros(10, int), np.ones(10, int)]
    assert match_ids(labels2, prev2, 2).tolist() == [3, 4]
    assert match_ids(labels2, np.zeros(20, int), 2).tolist() == [0, 0]


def test_regions_mostly_inside_the_window_are_reclustered_whole():
    prev = np.r_[np.full(10, 1), np.full(10, 2), np.zeros(5, int)]
    mutable = np.zeros(25, bool)
    mutable[:6] = True  # 6 of 10 nodes of region 1
    mutable[10:13] = True  # 3 of 10 nodes of region 2
    mutable[20:] = True  # new nodes
    out = whole_regions(prev, mutable)
    assert out[:10].all()  # region 1 whole
    assert out[10:13].all() and not out[13:20].any()  # region 2 keeps its part outside the window
    assert out[20:].all()


def test_label_origin_is_the_dominant_old_region_of_mostly_old_labels():
    prev = np.r_[np.full(6, 4), np.full(2, 9), np.zeros(2, int), np.zeros(8, int), np.full(2, 4)]
    labels = np.r_[np.zeros(10, int), np.ones(10, int)]
    origin_id, origin_n = label_origin(labels, prev)
    assert origin_id.tolist() == [4, 0]  # label 1 is mostly new
    assert origin_n.tolist()[0] == 6


def corridor_halves():
    c = Canvas(12.4, 2.4, RES)
    c.rect(0.2, 0.2, 12.2, 2.2)
    ctx = MapContext(c.grid, RES, (0.0, 0.0), SegmentationParams())
    return ctx, (ctx.graph.xy[:, 0] >= 6.2).astype(np.int64)


@pytest.mark.parametrize("origin_ids, merged", [
    ((1, 2), False),  # two regions of the last output: the passage must be clearly wide
    ((1, 1), True),  # two pieces of one old region
    ((1, 0), True),  # an old region and new space
    ((0, 0), True),
])
def test_merge_hysteresis_holds_apart_only_two_old_regions(origin_ids, merged):
    ctx, labels = corridor_halves()
    p = ctx.params
    args = (labels, ctx.graph, p.merge_ratio, np.ones(2, bool), None, p.local_merge_ratio, 1)
    assert merge_wide_passages(*args).max() == 0  # a corridor cut in two merges
    origin = (np.array(origin_ids), np.array([10.0, 10.0]))
    out = merge_wide_passages(*args, origin=origin, hysteresis=100.0)
    assert (out.max() == 0) == merged
    # Without hysteresis the origin does not matter.
    assert merge_wide_passages(*args, origin=origin, hysteresis=0.0).max() == 0


def test_hysteresis_keeps_a_growing_office_block_consistent_and_ends_like_a_one_off():
    full = office_block(3, 5)
    start = (int(4.2 / RES), int(9.0 / RES))
    fractions = {}
    for h in (0.0, 0.15):
        inc = IncrementalSegmenter(SegmentationParams(merge_hysteresis=h))
        changes = IdChanges()
        for radius_m in np.arange(2.0, 30.0, 2.0):
            out = inc.update(reveal_disc(full, start, radius_m / RES), RES)
            changes.add(out)
        fractions[h] = np.mean(changes.fractions)
        once = segment(reveal_disc(full, start, 28.0 / RES), RES)
        assert abs(len(out.regions) - len(once.regions)) <= 1
    assert fractions[0.15] <= fractions[0.0] + 1e-9


def test_merge_hysteresis_is_validated():
    with pytest.raises(ValueError, match="merge_hysteresis"):
        SegmentationParams(merge_hysteresis=-0.1).validate()


def test_laser_scan_stops_at_walls_and_range():
    grid = np.full((100, 200), FREE, dtype=np.int8)
    grid[:, 100] = OCCUPIED  # a wall at column 100
    grid[40:60, 150:160] = UNKNOWN
    seen = scan_seen(grid, (50, 50), 40)
    assert seen[50, 50] and seen[50, 89] and seen[50, 11]
    assert not seen[50, 95]  # beyond the range (45 cells)
    seen = scan_seen(grid, (50, 90), 80)
    assert seen[50, 100]  # the wall cell itself is seen
    assert not seen[50, 101:].any()  # nothing behind the wall
    seen = scan_seen(grid, (50, 130), 80)
    assert seen[50, 150] and not seen[50, 152]  # unknown space stops a beam too
