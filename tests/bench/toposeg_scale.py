#!/usr/bin/env python3
"""Scaling and time consistency of nifti_toposeg's segmentation.

    .venv/bin/python tests/bench/toposeg_scale.py [--sizes 1000,2500,5000,10000,20000,40000] [--no-scaling]
                                                  [--maps lab_ipa,office_e] [--laser-maps lab_ipa,office_e]
                                                  [--json PATH]

1. Synthetic office blocks (square 4 m rooms with doors on corridors, 0.05 m cells, 0.5 m nodes) of
   about n free nodes: time of a full segmentation, of an incremental update (one room of about 20 m^2
   newly revealed in an already segmented map), peak Python memory of a full segmentation
   (tracemalloc), and the dense scikit-learn SpectralClustering baseline on the same graph (skipped
   above --dense-max nodes: its n x n matrix). Target: incremental update of a 10,000 node map < 0.5 s.
2. Time consistency: an ipa ground-truth map revealed progressively (a disc growing by --step m from
   the free pixel nearest the map centre, as exploration would): the fraction of already labelled
   nodes whose region id changes per update (every node labelled at the previous update and still
   free counts; updates that return the previous result, changed=False, are not counted). Target: under
   5 %. The final incremental segmentation is scored against the ground truth (precision/recall, as
   in toposeg_ipa.py) next to a one-off segment() of the same full map, so that stickiness cannot
   silently degrade the segmentation.
3. The same figure when the map is built as a robot would build it (--laser-maps): a robot of
   radius 0.3 m starts at the free point nearest the map centre, scans 360 degrees with a laser of
   --laser-range m (1440 beams, stopped by anything not free), and explores frontier-first: it
   drives --laser-step m along the shortest path to the nearest reachable frontier (known free cell
   next to space no beam reached), scans again, and so on until no frontier is left (a frontier it
   reaches without clearing is given up). Every scan is one map update (the segmenter's
   obs_threshold decides which ones re-segment); counted as in 2.
Flat JSON keys: full_seconds_<n>, incremental_seconds_<n>, peak_mb_<n>, dense_seconds_<n>,
nodes_<n>, id_change_fraction_mean, id_change_fraction_max, id_change_fraction_mean_<map>,
id_change_fraction_max_<map>, final_<score>_<map>, oneoff_<score>_<map>; for 3 the same with the
prefix laser_ (laser_id_change_fraction_mean, laser_final_<score>_<map>, laser_scans_<map>,
laser_coverage_<map>, ...).
"""
import argparse
import json
import math
import sys
import time
import tracemalloc
from pathlib import Path

import cv2
import numpy as np
import scipy.ndimage as ndi
import scipy.sparse as sp
import scipy.sparse.csgraph as csgraph
from PIL import Image

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT.parent / "shared" / "data" / "ipa_maps"
sys.path.insert(0, str(ROOT / "src" / "nifti_toposeg" / "src"))
from nifti_toposeg import IncrementalSegmenter, SegmentationParams, segment  # noqa: E402
from nifti_toposeg.baselines import dense_spectral_labels  # noqa: E402
from nifti_toposeg.mapimage import load_map_image  # noqa: E402
from nifti_toposeg.metrics import IdChanges, ground_truth_rooms, precision_recall  # noqa: E402
from nifti_toposeg.segmenter import MapContext  # noqa: E402
from nifti_toposeg.synthetic import UNKNOWN, office_block, reveal_disc, scan_seen  # noqa: E402

RES = 0.05
SCORES = ["precision_micro", "precision_macro", "recall_micro", "recall_macro"]
NODES_PER_ROOM = 100  # (4 x 4 room + its share of corridor) / 0.25 m^2, about


def block_for(n):
    rooms = max(2, n / NODES_PER_ROOM)
    rows = max(1, int(round(math.sqrt(rooms / 2.5))))
    cols = max(2, int(math.ceil(rooms / rows)))
    return office_block(rows, cols, resolution=RES), rows, cols


def scaling(sizes, dense_max, params):
    figures = {}
    for n in sizes:
        grid, rows, cols = block_for(n)
        t = time.perf_counter()
        seg = segment(grid, RES, (0.0, 0.0), params)
        full = time.perf_counter() - t
        nodes = int(np.count_nonzero(seg.node_labels))
        tracemalloc.start()
        segment(grid, RES, (0.0, 0.0), params)
        peak = tracemalloc.get_traced_memory()[1] / 2 ** 20
        tracemalloc.stop()
        # Incremental: the last room of the first row (and its door) unknown, then revealed.
        hidden = grid.copy()
        x0 = int(round((2.0 + 0.4 + (cols - 1) * 4.2) / RES))
        hidden[:int(round(4.6 / RES)), x0 - 2:] = UNKNOWN
        inc = IncrementalSegmenter(params)
        inc.update(hidden, RES)
        t = time.perf_counter()
        out = inc.update(grid, RES)
        incremental = time.perf_counter() - t
        assert out.changed
        line = "n=%6d nodes (%2d x %2d rooms): full %.3f s  incremental %.3f s  peak %.0f MB  regions %d" % (
            nodes, rows, cols, full, incremental, peak, len(seg.regions))
        figures.update({"nodes_%d" % n: nodes, "full_seconds_%d" % n: full, "incremental_seconds_%d" % n: incremental,
                        "peak_mb_%d" % n: peak, "regions_%d" % n: len(seg.regions)})
        if nodes <= dense_max:
            ctx = MapContext(grid, RES, (0.0, 0.0), params)
            t = time.perf_counter()
            dense_spectral_labels(ctx, rows * cols + 1, params.random_state)
            figures["dense_seconds_%d" % n] = time.perf_counter() - t
            line += "  dense %.2f s" % figures["dense_seconds_%d" % n]
        else:
            line += "  dense skipped (> %d nodes)" % dense_max
        print(line, flush=True)
    return figures


def consistency(name, step, params):
    """Reveal an ipa map by a growing disc; per update, the fraction of nodes labelled before whose id
    changed."""
    grid = load_map_image(str(DATA / (name + ".png")))
    free = np.argwhere(grid == 0)
    centre = np.array(grid.shape) / 2.0
    start = free[np.argmin(((free - centre) ** 2).sum(axis=1))]
    reach = np.sqrt(((free - start) ** 2).sum(axis=1)).max()
    inc = IncrementalSegmenter(params)
    changes, times = IdChanges(), []
    r = step / RES
    while True:
        t = time.perf_counter()
        out = inc.update(reveal_disc(grid, start, r), RES)
        times.append(time.perf_counter() - t)
        changes.add(out)
        if r > reach:
            break
        r += step / RES
    gt = ground_truth_rooms(np.asarray(Image.open(DATA / (name + "_gt_segmentation.png")).convert("L")))
    final = precision_recall(np.flipud(out.labels), gt)
    oneoff = precision_recall(np.flipud(segment(grid, RES, (0.0, 0.0), params).labels), gt)
    return changes.fractions, times, final, oneoff


def lattice_graph(mask):
    """8-connected graph (edge lengths in cells) over the True cells of mask: (csr, index grid, cells)."""
    h, w = mask.shape
    index = np.full(mask.shape, -1, dtype=np.int64)
    cells = np.argwhere(mask)
    index[cells[:, 0], cells[:, 1]] = np.arange(len(cells))
    rows, cols, lengths = [], [], []
    for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
        c0, c1 = max(0, -dc), w - max(0, dc)
        a, b = index[0:h - dr, c0:c1], index[dr:h, c0 + dc:c1 + dc]
        ok = (a >= 0) & (b >= 0)
        rows.append(a[ok])
        cols.append(b[ok])
        lengths.append(np.full(int(ok.sum()), math.hypot(dr, dc)))
    r, c, le = np.concatenate(rows), np.concatenate(cols), np.concatenate(lengths)
    n = len(cells)
    return sp.csr_matrix((np.r_[le, le], (np.r_[r, c], np.r_[c, r])), shape=(n, n)), index, cells


def laser_consistency(name, params, laser_range=8.0, step=1.0, robot_radius=0.3, max_scans=3000):
    """Build an ipa map by frontier-first exploration with a laser; per update, the fraction of nodes
    labelled before whose id changed (see the module docstring)."""
    grid = load_map_image(str(DATA / (name + ".png")))
    coarse = 5  # planning cells of 0.25 m
    clear = cv2.distanceTransform((grid == 0).astype(np.uint8), cv2.DIST_L2, 3) * RES
    ok = np.argwhere(clear >= robot_radius + 0.05)
    pos = ok[np.argmin(((ok - np.array(grid.shape) / 2.0) ** 2).sum(axis=1))]
    known = np.full(grid.shape, UNKNOWN, dtype=np.int8)
    seen = np.zeros(grid.shape, dtype=bool)
    hc, wc = grid.shape[0] // coarse, grid.shape[1] // coarse
    given_up = np.zeros((hc, wc), dtype=bool)
    rr, cc = np.ogrid[:hc, :wc]
    inc = IncrementalSegmenter(params)
    changes, times, scans, travelled = IdChanges(), [], 0, 0.0
    need_scan = True
    while scans < max_scans:
        if need_scan:
            hit = scan_seen(grid, pos, laser_range / RES, beams=1440)
            seen |= hit
            known[hit] = grid[hit]
            t = time.perf_counter()
            out = inc.update(known, RES)
            times.append(time.perf_counter() - t)
            scans += 1
            changes.add(out)
        # Plan on known free space with room for the robot; frontier: known free next to unseen space
        # (beam gaps of single cells ignored).
        free = known == 0
        drivable = cv2.distanceTransform(free.astype(np.uint8), cv2.DIST_L2, 3) * RES >= robot_radius
        unseen = ndi.binary_opening(~seen, structure=np.ones((3, 3), dtype=bool))
        frontier = free & ndi.binary_dilation(unseen, structure=np.ones((3, 3), dtype=bool))
        crop = (slice(0, hc * coarse), slice(0, wc * coarse))
        drive_c = drivable[crop].reshape(hc, coarse, wc, coarse).any(axis=(1, 3))
        front_c = frontier[crop].reshape(hc, coarse, wc, coarse).sum(axis=(1, 3)) >= 2
        front_c &= ndi.binary_dilation(drive_c, structure=np.ones((5, 5), dtype=bool)) & ~given_up
        graph, index, cells = lattice_graph(drive_c | front_c)
        src = index[pos[0] // coarse, pos[1] // coarse]
        if src < 0:
            src = int(np.argmin(((cells - pos // coarse) ** 2).sum(axis=1)))
        dist, pred = csgraph.dijkstra(graph, indices=src, return_predecessors=True)
        goals = index[front_c]
        goals = goals[np.isfinite(dist[goals])]
        if len(goals) == 0:
            break
        goal = goals[np.argmin(dist[goals])]
        if dist[goal] * coarse * RES < 0.5:
            # Reached a frontier the scans do not clear (a gap too narrow to see through): give it up.
            gr, gc = cells[goal]
            given_up |= (rr - gr) ** 2 + (cc - gc) ** 2 <= (1.0 / (coarse * RES)) ** 2
            need_scan = False
            continue
        path = [goal]
        while path[-1] != src:
            path.append(pred[path[-1]])
        path = path[::-1]
        k = 1
        while k + 1 < len(path) and dist[path[k + 1]] * coarse * RES <= step:
            k += 1
        travelled += dist[path[k]] * coarse * RES
        pos = cells[path[k]] * coarse + coarse // 2
        need_scan = True
    gt = ground_truth_rooms(np.asarray(Image.open(DATA / (name + "_gt_segmentation.png")).convert("L")))
    final = precision_recall(np.flipud(out.labels), gt)
    oneoff = precision_recall(np.flipud(segment(known, RES, (0.0, 0.0), params).labels), gt)
    coverage = float(np.count_nonzero(known == 0)) / max(np.count_nonzero(grid == 0), 1)
    return changes.fractions, times, final, oneoff, dict(scans=scans, travelled=travelled, coverage=coverage)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", default="1000,2500,5000,10000,20000,40000")
    ap.add_argument("--no-scaling", action="store_true", help="skip part 1 (the synthetic scaling runs)")
    ap.add_argument("--dense-max", type=int, default=5000)
    ap.add_argument("--maps", default="lab_ipa,office_e")
    ap.add_argument("--step", type=float, default=2.0, help="m the disc grows per update")
    ap.add_argument("--laser-maps", default="lab_ipa,office_e", help="maps explored with a laser (part 3); empty skips")
    ap.add_argument("--laser-range", type=float, default=8.0, help="m")
    ap.add_argument("--laser-step", type=float, default=1.0, help="m driven between scans")
    ap.add_argument("--json")
    ap.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                    help="override a SegmentationParams field (repeatable), e.g. recluster=affected")
    args = ap.parse_args()
    params = SegmentationParams()
    for item in args.param:
        name, _, value = item.partition("=")
        if not hasattr(params, name):
            ap.error("unknown parameter %s" % name)
        current = getattr(params, name)
        setattr(params, name, value.lower() in ("1", "true") if isinstance(current, bool) else type(current)(value))
    params.validate()
    sizes = [] if args.no_scaling else [int(s) for s in args.sizes.split(",") if s]
    figures = scaling(sizes, args.dense_max, params)
    all_fractions = []
    for name in [m for m in args.maps.split(",") if m]:
        fractions, times, final, oneoff = consistency(name, args.step, params)
        for key in SCORES:
            figures["final_%s_%s" % (key, name)] = final[key]
            figures["oneoff_%s_%s" % (key, name)] = oneoff[key]
        all_fractions += fractions
        figures["id_change_fraction_mean_" + name] = float(np.mean(fractions)) if fractions else 0.0
        figures["id_change_fraction_max_" + name] = float(np.max(fractions)) if fractions else 0.0
        figures["update_seconds_max_" + name] = float(np.max(times))
        print("%-10s %2d updates: id change fraction mean %.3f max %.3f, update time max %.2f s" % (
            name, len(fractions), figures["id_change_fraction_mean_" + name],
            figures["id_change_fraction_max_" + name], figures["update_seconds_max_" + name]), flush=True)
        print("%-10s final incremental P %.3f/%.3f R %.3f/%.3f (%d regions); one-off P %.3f/%.3f R %.3f/%.3f (%d)" % (
            name, *(final[k] for k in SCORES), final["segments"], *(oneoff[k] for k in SCORES),
            oneoff["segments"]), flush=True)
    if all_fractions:
        figures["id_change_fraction_mean"] = float(np.mean(all_fractions))
        figures["id_change_fraction_max"] = float(np.max(all_fractions))
        print("ALL id change fraction mean %.3f max %.3f" % (figures["id_change_fraction_mean"], figures["id_change_fraction_max"]))
    laser_fractions = []
    for name in [m for m in args.laser_maps.split(",") if m]:
        fractions, times, final, oneoff, info = laser_consistency(name, params, args.laser_range, args.laser_step)
        laser_fractions += fractions
        for key in SCORES:
            figures["laser_final_%s_%s" % (key, name)] = final[key]
            figures["laser_oneoff_%s_%s" % (key, name)] = oneoff[key]
        figures["laser_id_change_fraction_mean_" + name] = float(np.mean(fractions)) if fractions else 0.0
        figures["laser_id_change_fraction_max_" + name] = float(np.max(fractions)) if fractions else 0.0
        figures["laser_updates_" + name] = len(fractions)
        figures["laser_update_seconds_max_" + name] = float(np.max(times))
        figures["laser_scans_" + name] = info["scans"]
        figures["laser_coverage_" + name] = info["coverage"]
        print("%-10s laser %d scans, %.0f m driven, %.3f of the free space seen, %d updates: id change fraction "
              "mean %.3f max %.3f, update time max %.2f s" % (
                  name, info["scans"], info["travelled"], info["coverage"], len(fractions),
                  figures["laser_id_change_fraction_mean_" + name], figures["laser_id_change_fraction_max_" + name],
                  figures["laser_update_seconds_max_" + name]), flush=True)
        print("%-10s laser final incremental P %.3f/%.3f R %.3f/%.3f (%d regions); one-off of the explored map "
              "P %.3f/%.3f R %.3f/%.3f (%d)" % (name, *(final[k] for k in SCORES), final["segments"],
                                                *(oneoff[k] for k in SCORES), oneoff["segments"]), flush=True)
    if laser_fractions:
        figures["laser_id_change_fraction_mean"] = float(np.mean(laser_fractions))
        figures["laser_id_change_fraction_max"] = float(np.max(laser_fractions))
        print("ALL laser id change fraction mean %.3f max %.3f" % (figures["laser_id_change_fraction_mean"],
                                                                  figures["laser_id_change_fraction_max"]))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(figures, f, indent=1, sort_keys=True)


if __name__ == "__main__":
    main()
