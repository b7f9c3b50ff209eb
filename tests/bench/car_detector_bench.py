#!/usr/bin/env python3
"""Car-rear detector benchmark: real crops, held-out renders, runtime.

    export PATH=/usr/bin:$PATH && source devel/setup.bash
    .venv/bin/python tests/bench/car_detector_bench.py [--model PATH] [--scenes 100] [--seed 31337]
                                                       [--frames 10] [--json PATH]

- real: the 150 + 150 real 64 x 64 crops of ../shared/data/cars_rear_dev (GTI rear views of cars on
  motorways and road-scene negatives), scored with CarDetector.score_crops against the model's own crop
  threshold (set from rendered negatives only; the model never saw these crops); real_*_at_detection_threshold:
  the same against the model's panorama detection threshold. Also printed, for insight only: ROC AUC and the best F1 any
  threshold would give on this set (an oracle; never used to pick the shipped threshold).
- sim: full 1024 x 256 panoramas of --scenes random scenes rendered from a seed no training run uses;
  ground-truth rear boxes from the renderer, a detection is a hit at IoU >= 0.5 (wrapping at the seam),
  rears seen at 45-70 deg, partly hidden or beyond 15 m are ignored.
- runtime: detect() on --frames panoramas with OpenCV on one thread; mean and max milliseconds.
Flat JSON keys: real_precision, real_recall, real_f1, real_auc, real_precision_at_detection_threshold,
real_recall_at_detection_threshold, real_f1_at_detection_threshold, sim_precision, sim_recall, sim_f1,
sim_cars, panorama_ms (wall clock), panorama_ms_max, panorama_cpu_ms, panorama_cpu_ms_max, threshold,
crop_threshold. real_* are null when ../shared is absent.
"""
import argparse
import json
import sys
import time
from pathlib import Path

import cv2
import numpy as np

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT.parent / "shared" / "data" / "cars_rear_dev"
sys.path.insert(0, str(ROOT / "src" / "nifti_vision" / "src"))
from nifti_vision import car_detector as cd  # noqa: E402
from nifti_vision import render_dataset as rd  # noqa: E402

MODEL = ROOT / "src" / "nifti_vision" / "models" / "car_rear_hog_svm.npz"


def load_crops(folder):
    crops = []
    for path in sorted(folder.glob("*.png")):
        image = cv2.imread(str(path), cv2.IMREAD_COLOR)
        if image is None or image.shape != (64, 64, 3):
            raise SystemExit("%s: expected a 64 x 64 colour image" % path)
        crops.append(cv2.cvtColor(image, cv2.COLOR_BGR2RGB))
    return np.array(crops, np.uint8).reshape(-1, 64, 64, 3)


def auc(pos, neg):
    ranks = np.concatenate([pos, neg]).argsort(kind="stable").argsort() + 1.0
    return float((ranks[:len(pos)].sum() - len(pos) * (len(pos) + 1) / 2) / (len(pos) * len(neg)))


def real_scores(det):
    pos, neg = load_crops(DATA / "pos"), load_crops(DATA / "neg")
    sp, sn = det.score_crops(pos), det.score_crops(neg)
    labelled = [(float(s), 1) for s in sp] + [(float(s), 0) for s in sn]
    p, r, f1 = cd.prf(labelled, len(pos), det.crop_threshold)
    pd, rdt, fd = cd.prf(labelled, len(pos), det.threshold)
    oracle = max(cd.prf(labelled, len(pos), t)[2] for t, _ in labelled)
    return {"real_precision": p, "real_recall": r, "real_f1": f1, "real_auc": auc(sp, sn),
            "real_precision_at_detection_threshold": pd, "real_recall_at_detection_threshold": rdt,
            "real_f1_at_detection_threshold": fd, "real_oracle_f1": oracle, "real_pos": len(pos),
            "real_neg": len(neg)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--model", type=Path, default=MODEL)
    ap.add_argument("--scenes", type=int, default=100)
    ap.add_argument("--seed", type=int, default=31337)
    ap.add_argument("--frames", type=int, default=10)
    ap.add_argument("--json", type=Path)
    args = ap.parse_args(argv)
    cv2.setNumThreads(1)
    det = cd.CarDetector.load(args.model)
    out = {"threshold": det.threshold, "crop_threshold": det.crop_threshold}
    print("model %s (mode %s, detection threshold %.3f, crop threshold %.3f)"
          % (args.model, det.mode, det.threshold, det.crop_threshold))

    if DATA.is_dir():
        out.update(real_scores(det))
        print("real crops (%d pos, %d neg) at the crop threshold: precision %.3f recall %.3f F1 %.3f | "
              "at the detection threshold: precision %.3f recall %.3f F1 %.3f | AUC %.3f, oracle-threshold F1 %.3f"
              % (out["real_pos"], out["real_neg"], out["real_precision"], out["real_recall"], out["real_f1"],
                 out["real_precision_at_detection_threshold"], out["real_recall_at_detection_threshold"],
                 out["real_f1_at_detection_threshold"], out["real_auc"], out["real_oracle_f1"]))
    else:
        out.update(real_precision=None, real_recall=None, real_f1=None, real_auc=None,
                   real_precision_at_detection_threshold=None, real_recall_at_detection_threshold=None,
                   real_f1_at_detection_threshold=None)
        print("real crops: skipped, %s is absent" % DATA)

    data = rd.generate(args.seed, args.scenes, augment_crops=False)
    labelled, truths = det.evaluate(data.frames)
    p, r, f1 = cd.prf(labelled, truths, det.threshold)
    out.update(sim_precision=p, sim_recall=r, sim_f1=f1, sim_cars=truths, sim_scenes=args.scenes)
    print("held-out renders (%d panoramas, %d cars): precision %.3f recall %.3f F1 %.3f"
          % (args.scenes, truths, p, r, f1))

    times, cpu = [], []
    frames = [f.image for f in data.frames[:max(1, args.frames)]]
    det.detect(frames[0])  # warm-up
    for image in frames:
        t, c = time.perf_counter(), time.process_time()
        det.detect(image)
        times.append(1000.0 * (time.perf_counter() - t))
        cpu.append(1000.0 * (time.process_time() - c))
    out.update(panorama_ms=float(np.mean(times)), panorama_ms_max=float(np.max(times)),
               panorama_cpu_ms=float(np.mean(cpu)), panorama_cpu_ms_max=float(np.max(cpu)))
    print("runtime per 1024 x 256 panorama (1 thread, %d frames): wall mean %.1f ms, max %.1f ms; "
          "CPU mean %.1f ms, max %.1f ms" % (len(times), out["panorama_ms"], out["panorama_ms_max"],
                                             out["panorama_cpu_ms"], out["panorama_cpu_ms_max"]))
    if args.json:
        args.json.write_text(json.dumps({k: (round(v, 4) if isinstance(v, float) else v) for k, v in out.items()},
                                        indent=1, sort_keys=True))
    return 0


if __name__ == "__main__":
    sys.exit(main())
