"""Unit tests of the segmentation core on synthetic maps."""
import numpy as np
import pytest

from nifti_toposeg import IncrementalSegmenter, SegmentationParams, segment
from nifti_toposeg.synthetic import OCCUPIED, UNKNOWN, corridor_with_rooms, office_block, reveal_disc, two_rooms

RES = 0.05


def region_at(seg, x, y):
    """Region id of the cell containing map point (x, y) (origin 0, 0)."""
    return int(seg.labels[int(y / RES), int(x / RES)])


def test_two_rooms_joined_by_a_door():
    seg = segment(two_rooms(door=1.0), RES)
    assert len(seg.regions) == 2
    assert len(seg.edges) == 1
    edge = seg.edges[0]
    assert edge.capacity == pytest.approx(1.0, abs=RES)
    left, right = region_at(seg, 2.0, 2.0), region_at(seg, 8.0, 2.0)
    assert left != right and {left, right} == {edge.a, edge.b}
    # Distance between centroids (each ~2.6 m from the door) along free space.
    assert 5.0 <= edge.distance <= 6.5
    for r in seg.regions:
        assert r.area == pytest.approx(20.0, rel=0.05)
        assert 0.9 < r.convexity <= 1.0


@pytest.mark.parametrize("door", [0.8, 1.2])
def test_door_capacity_follows_door_width(door):
    seg = segment(two_rooms(door=door), RES)
    assert len(seg.edges) == 1
    assert seg.edges[0].capacity == pytest.approx(door, abs=RES)


def test_corridor_with_side_rooms():
    seg = segment(corridor_with_rooms(rooms_per_side=3, door=0.9), RES)
    assert len(seg.regions) == 7
    corridor = region_at(seg, 6.0, 5.3)
    rooms = {region_at(seg, 0.15 + i * 4.15 + 2.0, y) for i in range(3) for y in (2.0, 8.5)}
    assert len(rooms) == 6 and corridor not in rooms
    assert {(e.a, e.b) for e in seg.edges} == {tuple(sorted((corridor, r))) for r in rooms}
    for e in seg.edges:
        assert e.capacity == pytest.approx(0.9, abs=RES)


def test_fixed_k_and_eigengap_modes():
    grid = corridor_with_rooms(rooms_per_side=2)
    fixed = segment(grid, RES, params=SegmentationParams(k_mode="fixed", k=3))
    assert len(fixed.regions) == 3
    gap = segment(grid, RES, params=SegmentationParams(k_mode="eigengap"))
    assert 2 <= len(gap.regions) <= 8


def test_rw_laplacian_gives_the_same_rooms():
    seg = segment(two_rooms(), RES, params=SegmentationParams(laplacian="rw"))
    assert len(seg.regions) == 2 and len(seg.edges) == 1


def test_disconnected_components_are_segmented_separately():
    grid = two_rooms(door=1.0)
    grid[:, grid.shape[1] // 2 - 5: grid.shape[1] // 2 + 5] = OCCUPIED  # close the door
    seg = segment(grid, RES)
    assert len(seg.regions) == 2 and seg.edges == []


def test_empty_and_unknown_maps_give_an_empty_graph():
    for grid in (np.zeros((0, 0), np.int8), np.full((40, 60), UNKNOWN, np.int8), np.full((40, 60), OCCUPIED, np.int8)):
        seg = segment(grid, RES)
        assert seg.regions == [] and seg.edges == []
        assert seg.labels.shape == grid.shape and not seg.labels.any()
        assert seg.to_dict()["nodes"] == []


def test_one_row_map():
    grid = np.zeros((1, 300), np.int8)
    seg = segment(grid, RES, params=SegmentationParams(min_free_fraction=0.05))
    assert len(seg.regions) >= 1
    assert (seg.labels > 0).all()


def test_labels_cover_free_cells_only():
    grid = corridor_with_rooms()
    seg = segment(grid, RES)
    assert seg.labels.dtype == np.int32
    assert not seg.labels[grid != 0].any()
    assert (seg.labels[grid == 0] > 0).mean() > 0.999


@pytest.mark.parametrize("bad, reason", [
    (lambda: segment(np.zeros((10, 10), np.float32), RES), "dtype"),
    (lambda: segment(np.zeros((2, 10, 10), np.int8), RES), "2-D"),
    (lambda: segment(np.zeros((10, 10), np.int8), float("nan")), "resolution"),
    (lambda: segment(np.zeros((10, 10), np.int8), -0.1), "resolution"),
    (lambda: segment(np.zeros((10, 10), np.int8), RES, (0.0, float("inf"))), "origin"),
    (lambda: segment(np.full((10, 10), 101, np.int8), RES), "values"),
    (lambda: segment([[0, 0]], RES), "numpy"),
    (lambda: segment(np.zeros((10, 10), np.int8), RES, params=SegmentationParams(node_size=0)), "node_size"),
])
def test_bad_input_raises_value_error(bad, reason):
    with pytest.raises(ValueError, match=reason):
        bad()


def test_ids_stay_stable_while_the_map_grows():
    full = office_block(2, 4)
    seg = IncrementalSegmenter(SegmentationParams(obs_threshold=2.0))
    start = (int(5.2 / RES), int(1.2 / RES))  # in the left corridor
    seen_ids = set()
    room_ids = {}
    radius = 0
    for radius_m in np.arange(4.0, 30.0, 2.0):
        out = seg.update(reveal_disc(full, start, radius_m / RES), RES)
        ids = {r.id for r in out.regions}
        fresh = ids - seen_ids
        assert not fresh or min(fresh) > max(seen_ids, default=0)  # retired ids are never reused
        seen_ids |= ids
        # Record each room once it is completely revealed; its id must not change afterwards.
        for j in range(4):
            x = 2.2 + 0.2 + j * 4.2 + 2.0
            rid = int(out.labels[int(2.0 / RES), int(x / RES)])
            if rid and (x + 2.5) ** 2 + (5.2 - 0.0) ** 2 < radius_m ** 2 and j not in room_ids:
                room_ids[j] = rid
            if j in room_ids:
                assert rid == room_ids[j]
        radius = radius_m
    assert len(room_ids) == 4 and radius > 20


def test_small_change_is_ignored_and_flagged_unchanged():
    full = two_rooms()
    seg = IncrementalSegmenter(SegmentationParams(obs_threshold=4.0))
    first = seg.update(full, RES)
    grid = full.copy()
    grid[20:30, 20:30] = OCCUPIED  # 0.25 m^2 changed
    second = seg.update(grid, RES)
    assert second.changed is False and second.revision == first.revision
    grid[10:60, 10:60] = OCCUPIED  # 6.25 m^2 changed
    third = seg.update(grid, RES)
    assert third.changed is True and third.revision == first.revision + 1


def test_growing_origin_keeps_ids():
    """The map grows to the low side (origin moves): ids must stay."""
    full = two_rooms()
    seg = IncrementalSegmenter()
    first = seg.update(full, RES, (0.0, 0.0))
    pad = 40
    grown = np.pad(full, ((pad, 0), (pad, 0)), constant_values=UNKNOWN)
    grown[:pad, pad:pad + 100] = 0  # a new free strip below the left room... separated by its wall
    second = seg.update(grown, RES, (-pad * RES, -pad * RES))
    a = first.labels[40, 40]
    b = second.labels[40 + pad, 40 + pad]
    assert a == b and a > 0


def test_to_json_round_trip():
    import json

    seg = segment(two_rooms(), RES)
    data = json.loads(seg.to_json())
    assert len(data["nodes"]) == 2 and len(data["edges"]) == 1
    assert {"id", "centroid", "area", "convexity"} <= set(data["nodes"][0])
    assert {"from_id", "to_id", "distance", "capacity"} <= set(data["edges"][0])


def id_change_fractions(full, start, radii_m, params):
    """Reveal full by a growing disc; per changed update, the share of the nodes labelled at the
    previous update (and still labelled) whose region id differs."""
    seg = IncrementalSegmenter(params)
    fractions, prev, out = [], None, None
    for radius_m in radii_m:
        out = seg.update(reveal_disc(full, start, radius_m / RES), RES)
        cur = out.node_labels
        if prev is not None and out.changed:
            both = (prev > 0) & (cur > 0)
            fractions.append(float(np.mean(prev[both] != cur[both])) if both.any() else 0.0)
        prev = cur
    return fractions, out


STICKY = dict(recluster="affected", sticky_ids=True)


def test_growing_map_keeps_most_ids_per_update():
    full = office_block(3, 5)
    start = (int(4.2 / RES), int(9.0 / RES))  # inside a room of the first row
    fractions, out = id_change_fractions(full, start, np.arange(2.0, 30.0, 2.0), SegmentationParams(**STICKY))
    assert len(fractions) >= 8
    assert max(fractions) <= SegmentationParams().switch_budget + 0.02
    assert np.mean(fractions) < 0.05
    # The final segmentation still separates the rooms: about one region per room plus corridors.
    assert 12 <= len(out.regions) <= 24


def test_sticky_ids_change_fewer_nodes_than_plain_matching():
    full = office_block(3, 5)
    start = (int(4.2 / RES), int(9.0 / RES))
    radii = np.arange(2.0, 30.0, 2.0)
    sticky, _ = id_change_fractions(full, start, radii, SegmentationParams(**STICKY))
    plain, _ = id_change_fractions(full, start, radii, SegmentationParams(recluster="affected"))
    assert np.mean(sticky) <= np.mean(plain)


def test_full_reclustering_ends_like_a_one_off_segmentation():
    # The default incremental mode re-clusters everything and matches ids: its final graph is the one-off one.
    full = office_block(3, 5)
    start = (int(4.2 / RES), int(9.0 / RES))
    fractions, out = id_change_fractions(full, start, np.arange(2.0, 30.0, 2.0), SegmentationParams())
    once = segment(reveal_disc(full, start, 28.0 / RES), RES)
    assert abs(len(out.regions) - len(once.regions)) <= 1
    assert np.mean(fractions) < 0.25


def test_switch_share_zero_never_moves_labelled_nodes():
    full = office_block(2, 4)
    start = (int(5.2 / RES), int(1.2 / RES))
    fractions, _ = id_change_fractions(full, start, np.arange(2.0, 24.0, 2.0), SegmentationParams(switch_share=0.0, **STICKY))
    assert max(fractions) == 0.0


def test_dense_and_sparse_eigensolvers_agree():
    import scipy.sparse as sp
    from nifti_toposeg import spectral
    from nifti_toposeg.segmenter import MapContext

    ctx = MapContext(two_rooms(), RES, (0.0, 0.0), SegmentationParams())
    W = ctx.graph.weights
    assert W.shape[0] > spectral.DENSE_MAX  # the sparse path
    comps = spectral.components(W)
    piece = comps[0][:spectral.DENSE_MAX]
    sub = sp.csr_matrix(W[piece][:, piece])
    keep = spectral.components(sub)[0]
    sub = sub[keep][:, keep]
    for laplacian in ("sym", "rw"):
        dense_vals, _ = spectral.smallest_eigenpairs(sub, 4, laplacian)
        saved = spectral.DENSE_MAX
        spectral.DENSE_MAX = 0
        try:
            sparse_vals, _ = spectral.smallest_eigenpairs(sub, 4, laplacian)
        finally:
            spectral.DENSE_MAX = saved
        assert np.allclose(dense_vals, sparse_vals, atol=1e-6)
