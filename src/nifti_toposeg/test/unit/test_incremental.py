"""Unit tests of the corridor merge, the windowed incremental re-clustering, border stickiness and the
caches of the incremental segmenter."""
import numpy as np

from nifti_toposeg import IncrementalSegmenter, SegmentationParams, segment
from nifti_toposeg.metrics import IdChanges
from nifti_toposeg.segmenter import MapContext, stick_to_previous
from nifti_toposeg.synthetic import UNKNOWN, Canvas, corridor_with_rooms, office_block, reveal_disc, two_rooms

RES = 0.05


def ring_corridor(width=1.6, outer_w=16.0, outer_h=12.0):
    """A closed rectangular corridor of constant width around a solid block."""
    c = Canvas(outer_w, outer_h, RES)
    c.rect(0.2, 0.2, outer_w - 0.2, 0.2 + width)
    c.rect(0.2, outer_h - 0.2 - width, outer_w - 0.2, outer_h - 0.2)
    c.rect(0.2, 0.2, 0.2 + width, outer_h - 0.2)
    c.rect(outer_w - 0.2 - width, 0.2, outer_w - 0.2, outer_h - 0.2)
    return c.grid


def partition(seg):
    """The regions as a set of frozensets of node (row, col): comparable whatever the ids."""
    return {frozenset(r.nodes) for r in seg.regions}


def test_ring_corridor_is_one_region():
    grid = ring_corridor()
    assert len(segment(grid, RES).regions) == 1
    # Without the local criterion the pieces of the ring stay apart (their minor-axis widths are large).
    assert len(segment(grid, RES, params=SegmentationParams(local_merge_ratio=0.0)).regions) >= 3


def test_local_merge_keeps_rooms_behind_doors_apart():
    grid = corridor_with_rooms(rooms_per_side=4)
    plain = segment(grid, RES, params=SegmentationParams(local_merge_ratio=0.0))
    seg = segment(grid, RES)
    assert len(seg.regions) == len(plain.regions) >= 8  # 8 rooms and the corridor (a room may join it)


def corridor_context(length=12.0, width=2.0):
    c = Canvas(length + 0.4, width + 0.4, RES)
    c.rect(0.2, 0.2, 0.2 + length, 0.2 + width)
    ctx = MapContext(c.grid, RES, (0.0, 0.0), SegmentationParams())
    return ctx


def test_moved_border_in_a_corridor_returns_to_its_old_place():
    ctx = corridor_context()
    x = ctx.graph.xy[:, 0]
    prev = np.where(x < 6.0, 1, 2)
    labels = np.where(x < 7.0, 0, 1)  # the re-clustering moved the border by 1 m
    out = stick_to_previous(labels, prev, np.ones(len(x), bool), ctx.graph, share=1.0)
    assert np.array_equal(out == out[np.argmin(x)], prev == 1)


def test_border_that_moved_to_a_door_stays_there():
    grid = two_rooms()
    ctx = MapContext(grid, RES, (0.0, 0.0), SegmentationParams())
    x = ctx.graph.xy[:, 0]
    door = 0.15 + 5.0 + 0.075
    prev = np.where(x < door - 1.5, 1, 2)  # old border inside the left room
    labels = np.where(x < door, 0, 1)  # new border at the door
    out = stick_to_previous(labels, prev, np.ones(len(x), bool), ctx.graph, share=1.0)
    assert np.array_equal(out, labels)


def test_room_seen_through_a_door_becomes_whole():
    """The right room is first seen in part (6.5 m^2 of 20), then entirely: the result must be the
    one-off segmentation (no fragment of the first view left)."""
    full = two_rooms()
    inc = IncrementalSegmenter(SegmentationParams(obs_threshold=1.0))
    start = (int(2.15 / RES), int(2.5 / RES))  # middle of the left room
    first = inc.update(reveal_disc(full, start, 4.5 / RES), RES)
    assert len(first.regions) == 2
    out = inc.update(full, RES)
    assert partition(out) == partition(segment(full, RES))
    assert len(out.regions) == 2


def test_unchanged_update_returns_the_last_result_flagged_without_touching_it():
    full = two_rooms()
    inc = IncrementalSegmenter(SegmentationParams())
    first = inc.update(full, RES)
    again = inc.update(full, RES)  # nothing new: below obs_threshold
    assert first.changed and not again.changed
    assert again.revision == first.revision and np.array_equal(again.labels, first.labels)


def test_window_keeps_far_regions_and_their_ids():
    full = office_block(2, 6)
    cols = 6
    hidden = full.copy()
    x0 = int(round((2.0 + 0.4 + (cols - 1) * 4.2) / RES))
    hidden[:int(round(4.6 / RES)), x0 - 2:] = UNKNOWN  # last room of the first row unknown
    inc = IncrementalSegmenter(SegmentationParams(window_radius=6.0))
    first = inc.update(hidden, RES)
    second = inc.update(full, RES)
    assert second.changed
    before = {r.id: frozenset(r.nodes) for r in first.regions}
    after = {r.id: frozenset(r.nodes) for r in second.regions}
    # Rooms far (> 12 m) from the revealed one keep their nodes and ids exactly.
    far = [rid for rid, r in ((r.id, r) for r in first.regions) if r.centroid[0] < x0 * RES - 12.0 and r.area < 25.0]
    assert len(far) >= 2
    for rid in far:
        assert after.get(rid) == before[rid]
    # The revealed room is a region of its own, as in a one-off segmentation.
    assert len(second.regions) == len(segment(full, RES).regions)


def test_cached_description_equals_a_fresh_one():
    from nifti_toposeg.segmenter import cluster_mutable, describe_regions

    full = office_block(2, 4)
    start = (int(5.2 / RES), int(1.2 / RES))
    params = SegmentationParams()
    cache = {}
    for radius_m in (12.0, 16.0, 30.0):
        ctx = MapContext(reveal_disc(full, start, radius_m / RES), RES, (0.0, 0.0), params)
        n = ctx.graph.n
        labels, _ = cluster_mutable(ctx, np.zeros(n, np.int64), np.ones(n, bool))
        ids = list(range(1, labels.max() + 2))
        cached = describe_regions(ctx, labels, ids, cache)
        fresh = describe_regions(ctx, labels, ids)
        assert np.array_equal(cached[0], fresh[0]) and cached[2] == fresh[2]
        assert len(cached[1]) == len(fresh[1])
        for a, b in zip(cached[1], fresh[1]):
            assert a.id == b.id and a.nodes == b.nodes and a.area == b.area and a.convexity == b.convexity
            assert np.allclose(a.centroid, b.centroid, atol=1e-9)
    assert cache["regions"] and cache["pairs"]


def test_growing_map_changes_few_ids_and_ends_like_a_one_off_segmentation():
    full = office_block(3, 5)
    start = (int(4.2 / RES), int(9.0 / RES))
    inc = IncrementalSegmenter(SegmentationParams())
    changes = IdChanges()
    for radius_m in np.arange(2.0, 30.0, 2.0):
        out = inc.update(reveal_disc(full, start, radius_m / RES), RES)
        changes.add(out)
    once = segment(reveal_disc(full, start, 28.0 / RES), RES)
    assert np.mean(changes.fractions) < 0.08
    assert abs(len(out.regions) - len(once.regions)) <= 1
