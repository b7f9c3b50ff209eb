#!/usr/bin/env python3
"""Room segmentation benchmark on the 10 ipa_room_segmentation maps (Bormann et al., ICRA 2016).

    .venv/bin/python tests/bench/toposeg_ipa.py [--maps a,b] [--no-dense] [--no-classic] [--json PATH]
                                                [--param name=value ...]

Segments every map, plain and furnished, with nifti_toposeg's core (the same segment() the ROS node
calls), labels every free pixel with its node's region and scores precision and recall against the
ground truth exactly as shared/README.md (data/ipa_maps) defines them: micro = mean over regions,
macro = pixel-weighted, segments and rooms of <= 100 px dropped. Furnished maps are scored against the
plain map's ground truth, so furniture pixels (never labelled) cap recall (the cap is printed).
Baselines in the same run on the same node graph: dense scikit-learn SpectralClustering
(affinity='precomputed', k = the ground-truth room count, i.e. an oracle k; skipped above --dense-max
nodes) and a classic distance-transform segmentation. Targets (issue 5): mean precision and recall
>= 0.90 on the furnished maps; the largest map (office_g, ~2,900 m^2) segmented in under 1 s.
Flat JSON keys: precision_micro, precision_macro, recall_micro, recall_macro, max_seconds, ... for our
method on the furnished maps; suffix _plain for the plain maps; prefixes dense_ and classic_.
"""
import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT.parent / "shared" / "data" / "ipa_maps"
sys.path.insert(0, str(ROOT / "src" / "nifti_toposeg" / "src"))
from nifti_toposeg import SegmentationParams, segment  # noqa: E402
from nifti_toposeg.baselines import classic_distance_segmentation, dense_spectral_labels  # noqa: E402
from nifti_toposeg.mapimage import load_map_image  # noqa: E402
from nifti_toposeg.metrics import ground_truth_rooms, precision_recall  # noqa: E402
from nifti_toposeg.segmenter import MapContext  # noqa: E402

MAPS = ["lab_ipa", "lab_a_scan", "lab_c_scan", "lab_intel", "Freiburg52_scan", "Freiburg101_scan",
        "office_a", "office_c", "office_e", "office_g"]
RESOLUTION = 0.05
SCORES = ["precision_micro", "precision_macro", "recall_micro", "recall_macro"]


def parse_params(items):
    kwargs = {}
    for item in items:
        name, _, value = item.partition("=")
        default = getattr(SegmentationParams(), name)
        kwargs[name] = type(default)(value) if not isinstance(default, bool) else value.lower() in ("1", "true")
    return SegmentationParams(**kwargs)


def to_image_order(labels):
    return np.flipud(labels)


def summarize(rows, prefix, suffix):
    out = {}
    for key in SCORES:
        out[prefix + key + suffix] = float(np.mean([r[key] for r in rows]))
    out[prefix + "max_seconds" + suffix] = float(np.max([r["seconds"] for r in rows]))
    out[prefix + "mean_seconds" + suffix] = float(np.mean([r["seconds"] for r in rows]))
    out[prefix + "region_count_error_mean" + suffix] = float(np.mean([abs(r["segments"] - r["rooms"]) for r in rows]))
    out[prefix + "maps" + suffix] = len(rows)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--maps", default=",".join(MAPS))
    ap.add_argument("--no-dense", action="store_true")
    ap.add_argument("--no-classic", action="store_true")
    ap.add_argument("--no-plain", action="store_true", help="only the furnished maps")
    ap.add_argument("--dense-max", type=int, default=8000, help="skip the dense baseline above this many nodes")
    ap.add_argument("--param", action="append", default=[], help="SegmentationParams field=value")
    ap.add_argument("--json", help="write flat figures here")
    args = ap.parse_args()
    params = parse_params(args.param)
    variants = [("_furnitures", "")] + ([] if args.no_plain else [("", "_plain")])
    results = {}
    figures = {}
    for file_suffix, key_suffix in variants:
        ours, dense, classic, caps = [], [], [], []
        for name in args.maps.split(","):
            grid = load_map_image(str(DATA / (name + file_suffix + ".png")))
            gt = ground_truth_rooms(np.asarray(Image.open(DATA / (name + "_gt_segmentation.png")).convert("L")))
            free_img = to_image_order((grid == 0))
            caps.append(precision_recall(np.where(free_img, gt, 0), gt)["recall_micro"])
            t = time.perf_counter()
            seg = segment(grid, RESOLUTION, (0.0, 0.0), params)
            seconds = time.perf_counter() - t
            row = precision_recall(to_image_order(seg.labels), gt)
            row.update(seconds=seconds, edges=len(seg.edges))
            ours.append(row)
            line = "%-28s ours    %5.2f s  regions %3d / gt %3d  P %.3f/%.3f  R %.3f/%.3f" % (
                name + file_suffix, seconds, row["segments"], row["rooms"], row["precision_micro"],
                row["precision_macro"], row["recall_micro"], row["recall_macro"])
            print(line, flush=True)
            figures["%s%s_precision_micro" % (name, key_suffix)] = row["precision_micro"]
            figures["%s%s_recall_micro" % (name, key_suffix)] = row["recall_micro"]
            figures["%s%s_seconds" % (name, key_suffix)] = seconds
            if not args.no_dense:
                ctx = MapContext(grid, RESOLUTION, (0.0, 0.0), params)
                if ctx.graph.n <= args.dense_max:
                    t = time.perf_counter()
                    lab = dense_spectral_labels(ctx, int(gt.max()), params.random_state)
                    d = precision_recall(to_image_order(lab), gt)
                    d.update(seconds=time.perf_counter() - t)
                    dense.append(d)
                    print("%-28s dense   %5.2f s  regions %3d / gt %3d  P %.3f/%.3f  R %.3f/%.3f  (%d nodes)" % (
                        "", d["seconds"], d["segments"], d["rooms"], d["precision_micro"], d["precision_macro"],
                        d["recall_micro"], d["recall_macro"], ctx.graph.n), flush=True)
                else:
                    print("%-28s dense   skipped: %d nodes > --dense-max %d" % ("", ctx.graph.n, args.dense_max))
            if not args.no_classic:
                t = time.perf_counter()
                lab = classic_distance_segmentation(grid, RESOLUTION, params)
                c = precision_recall(to_image_order(lab), gt)
                c.update(seconds=time.perf_counter() - t)
                classic.append(c)
                print("%-28s classic %5.2f s  regions %3d / gt %3d  P %.3f/%.3f  R %.3f/%.3f" % (
                    "", c["seconds"], c["segments"], c["rooms"], c["precision_micro"], c["precision_macro"],
                    c["recall_micro"], c["recall_macro"]), flush=True)
        figures.update(summarize(ours, "", key_suffix))
        figures["recall_micro_cap" + key_suffix] = float(np.mean(caps))
        if dense:
            figures.update(summarize(dense, "dense_", key_suffix))
            figures["dense_skipped_maps" + key_suffix] = len(ours) - len(dense)
        if classic:
            figures.update(summarize(classic, "classic_", key_suffix))
        results[key_suffix] = (ours, dense, classic)
        label = "furnished" if file_suffix else "plain"
        print("MEAN %-9s ours    P %.3f/%.3f  R %.3f/%.3f  max %.2f s  (recall cap from unlabelled furniture %.3f)" % (
            label, *(figures[k + key_suffix] for k in SCORES), figures["max_seconds" + key_suffix],
            figures["recall_micro_cap" + key_suffix]))
        for prefix, rows in (("dense_", dense), ("classic_", classic)):
            if rows:
                print("MEAN %-9s %-7s P %.3f/%.3f  R %.3f/%.3f  max %.2f s  (%d maps)" % (
                    label, prefix[:-1], *(figures[prefix + k + key_suffix] for k in SCORES),
                    figures[prefix + "max_seconds" + key_suffix], len(rows)))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(figures, f, indent=1, sort_keys=True)


if __name__ == "__main__":
    main()
