#!/usr/bin/env python3
"""Scaling and time consistency of nifti_toposeg's segmentation.

    .venv/bin/python tests/bench/toposeg_scale.py [--sizes 1000,2500,5000,10000,20000,40000]
                                                  [--maps lab_ipa,office_e] [--json PATH]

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
Flat JSON keys: full_seconds_<n>, incremental_seconds_<n>, peak_mb_<n>, dense_seconds_<n>,
nodes_<n>, id_change_fraction_mean, id_change_fraction_max, id_change_fraction_mean_<map>,
id_change_fraction_max_<map>, final_<score>_<map>, oneoff_<score>_<map>.
"""
import argparse
import json
import math
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT.parent / "shared" / "data" / "ipa_maps"
sys.path.insert(0, str(ROOT / "src" / "nifti_toposeg" / "src"))
from nifti_toposeg import IncrementalSegmenter, SegmentationParams, segment  # noqa: E402
from nifti_toposeg.baselines import dense_spectral_labels  # noqa: E402
from nifti_toposeg.mapimage import load_map_image  # noqa: E402
from nifti_toposeg.metrics import ground_truth_rooms, precision_recall  # noqa: E402
from nifti_toposeg.segmenter import MapContext  # noqa: E402
from nifti_toposeg.synthetic import UNKNOWN, office_block, reveal_disc  # noqa: E402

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
    fractions, times = [], []
    prev = None
    r = step / RES
    while True:
        t = time.perf_counter()
        out = inc.update(reveal_disc(grid, start, r), RES)
        times.append(time.perf_counter() - t)
        cur = out.node_labels
        if prev is not None and out.changed:
            both = (prev > 0) & (cur[:prev.shape[0], :prev.shape[1]] > 0)
            if both.any():
                fractions.append(float(np.mean(prev[both] != cur[:prev.shape[0], :prev.shape[1]][both])))
        prev = cur
        if r > reach:
            break
        r += step / RES
    gt = ground_truth_rooms(np.asarray(Image.open(DATA / (name + "_gt_segmentation.png")).convert("L")))
    final = precision_recall(np.flipud(out.labels), gt)
    oneoff = precision_recall(np.flipud(segment(grid, RES, (0.0, 0.0), params).labels), gt)
    return fractions, times, final, oneoff


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", default="1000,2500,5000,10000,20000,40000")
    ap.add_argument("--dense-max", type=int, default=5000)
    ap.add_argument("--maps", default="lab_ipa,office_e")
    ap.add_argument("--step", type=float, default=2.0, help="m the disc grows per update")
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
    figures = scaling([int(s) for s in args.sizes.split(",") if s], args.dense_max, params)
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
    if args.json:
        with open(args.json, "w") as f:
            json.dump(figures, f, indent=1, sort_keys=True)


if __name__ == "__main__":
    main()
