#!/usr/bin/env python3
"""Runtime and accuracy of nifti_vision's greedy RANSAC localizer: C++ core (nifti_vision._localizer)
against the numpy implementation (nifti_vision.localizer_numpy), on the same detections in the same run.

    export PATH=/usr/bin:$PATH && source devel/setup.bash
    .venv/bin/python tests/bench/localizer_bench.py [--detections 10000] [--objects 20] [--outliers 0.3]
                                                    [--noise-deg 1.0] [--d-min 25] [--seed 1] [--repeat 5]
                                                    [--json PATH]

Scene (seeded): 20 objects (60 % cars, centre 0.75 m high; 40 % containers, 1.3 m) scattered over a
60 x 40 m area, at least 7 m apart and 3 m off the robot's path; the robot drives a lawnmower path (lanes
y = 5, 15, 25, 35 m) with the camera at 0.8 m, one position every 0.2 m. Inlier detections: (camera, object)
pairs 3..25 m apart, drawn with probability proportional to 1 / range (near objects are detected more
often), bearing noise N(0, noise) on azimuth and elevation. Outliers (30 % of all detections): random
camera positions, uniform azimuth, elevation uniform in +-10 deg, labels in the same proportions as the
inliers. Localizer options: the defaults (as the nodelet's) except --d-min, 25 here: among 3,000
outliers over the area, chance consensus sets of up to ~17 rays occur (phantoms with the default 10).
Target: C++ under 50 ms. Flat JSON keys: cpp_ms, numpy_ms, objects_true, objects_found, max_error_m.
"""
import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "src" / "nifti_vision" / "src"))
from nifti_vision.localizer_numpy import LocalizerOptions, cpp_module, localize  # noqa: E402

HEIGHT = {"car": 0.75, "container": 1.3}


def load_cpp():
    module = cpp_module()
    if module is None:
        sys.exit("nifti_vision._localizer not found: build the workspace and `source devel/setup.bash` first")
    return module


def lawnmower(step=0.2):
    corners = [(0, 5), (60, 5), (60, 15), (0, 15), (0, 25), (60, 25), (60, 35), (0, 35)]
    points = []
    for (x0, y0), (x1, y1) in zip(corners[:-1], corners[1:]):
        n = max(1, int(round(math.hypot(x1 - x0, y1 - y0) / step)))
        s = np.arange(n) / n
        points.append(np.stack([x0 + s * (x1 - x0), y0 + s * (y1 - y0), np.full(n, 0.8)], 1))
    return np.concatenate(points)


def make_scene(n_det, n_obj, outliers, noise, seed):
    rng = np.random.default_rng(seed)
    cams = lawnmower()
    objects = []
    while len(objects) < n_obj:
        x, y = rng.uniform(2, 58), rng.uniform(0, 40)
        if min(abs(y - lane) for lane in (5, 15, 25, 35)) < 3.0:
            continue
        if any(math.hypot(x - p[0], y - p[1]) < 7.0 for _, p in objects):
            continue
        label = "car" if len(objects) < round(0.6 * n_obj) else "container"
        objects.append((label, np.array([x, y, HEIGHT[label]])))
    pairs = []
    for k, (_, p) in enumerate(objects):
        r = np.linalg.norm(cams - p, axis=1)
        for c in np.flatnonzero((r >= 3.0) & (r <= 25.0)):
            pairs.append((c, k, 1.0 / r[c]))
    pairs = np.array(pairs)
    n_in = int(round(n_det * (1.0 - outliers)))
    pick = rng.choice(len(pairs), size=n_in, replace=True, p=pairs[:, 2] / pairs[:, 2].sum())
    cam_i, obj_i = pairs[pick, 0].astype(int), pairs[pick, 1].astype(int)
    v = np.array([objects[k][1] for k in obj_i]) - cams[cam_i]
    az = np.arctan2(v[:, 1], v[:, 0]) + rng.normal(0, noise, n_in)
    el = np.arctan2(v[:, 2], np.hypot(v[:, 0], v[:, 1])) + rng.normal(0, noise, n_in)
    labels = [objects[k][0] for k in obj_i]
    n_out = n_det - n_in
    az_o = rng.uniform(-math.pi, math.pi, n_out)
    el_o = rng.uniform(-10, 10, n_out) * math.pi / 180
    labels += [labels[k] for k in rng.integers(0, n_in, n_out)]
    az, el = np.concatenate([az, az_o]), np.concatenate([el, el_o])
    origins = np.concatenate([cams[cam_i], cams[rng.integers(0, len(cams), n_out)]])
    dirs = np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], 1)
    perm = rng.permutation(n_det)
    return origins[perm], dirs[perm], [labels[k] for k in perm], objects


def score(objects, found):
    errors, matched = [], set()
    for label, p in objects:
        cand = [(np.linalg.norm(np.asarray(f.position) - p), k) for k, f in enumerate(found) if f.label == label]
        e, k = min(cand) if cand else (math.inf, None)
        errors.append(e)
        if e < 1.0:
            matched.add(k)
    phantoms = [f for k, f in enumerate(found) if k not in matched]
    return errors, phantoms


def timed(fn, repeat):
    times, out = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        times.append(1000.0 * (time.perf_counter() - t))
    return float(np.median(times)), out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--detections", type=int, default=10000)
    ap.add_argument("--objects", type=int, default=20)
    ap.add_argument("--outliers", type=float, default=0.3)
    ap.add_argument("--noise-deg", type=float, default=1.0)
    ap.add_argument("--d-min", type=int, default=25)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--repeat", type=int, default=5, help="C++ runs (median); numpy runs min(2, repeat)")
    ap.add_argument("--json", type=Path)
    args = ap.parse_args()

    cpp = load_cpp()
    origins, dirs, labels, objects = make_scene(args.detections, args.objects, args.outliers,
                                                math.radians(args.noise_deg), args.seed)
    opt = LocalizerOptions(min_detections=args.d_min)
    copt = cpp.Options()
    for name in vars(opt):
        setattr(copt, name, getattr(opt, name))

    cpp_ms, cres = timed(lambda: cpp.localize(origins, dirs, labels, options=copt), args.repeat)
    numpy_ms, pres = timed(lambda: localize(origins, dirs, labels, options=opt), min(2, args.repeat))
    errors, phantoms = score(objects, cres.objects)
    same = (len(cres.objects) == len(pres.objects)
            and all(list(a.support) == list(b.support) for a, b in zip(cres.objects, pres.objects)))
    figures = {
        "cpp_ms": round(cpp_ms, 2),
        "numpy_ms": round(numpy_ms, 1),
        "objects_true": len(objects),
        "objects_found": len(cres.objects),
        "max_error_m": round(max(errors), 4),
    }
    print(f"{args.detections} detections ({args.outliers:.0%} outliers, {args.noise_deg} deg noise), "
          f"{len(objects)} objects, d_min {args.d_min}, seed {args.seed}")
    print(f"C++ (pybind, median of {args.repeat}): {cpp_ms:.2f} ms   target < 50 ms: "
          f"{'met' if cpp_ms < 50 else 'MISSED'}")
    print(f"numpy: {numpy_ms:.1f} ms   ({numpy_ms / cpp_ms:.0f}x the C++ time)")
    print(f"found {len(cres.objects)}, missed {sum(e > 1.0 for e in errors)}, phantoms {len(phantoms)} "
          f"(supports {[len(f.support) for f in phantoms]})")
    print(f"position error: max {max(errors):.3f} m, mean {np.mean(errors):.3f} m; supports "
          f"{sorted(len(f.support) for f in cres.objects)}; unused {len(cres.unused)}")
    print(f"numpy and C++ give the same objects and supports: {same}")
    if args.json:
        args.json.write_text(json.dumps(figures, indent=1) + "\n")
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
