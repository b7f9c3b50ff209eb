#!/usr/bin/env python3
"""Online fern detector benchmark: a simulated drive in tunnel_accident past container_3 (approach, drive past
it, into the south room where it is hidden and the blue container_1 is in view). Learns container_3 from the
projected ground-truth box of the first frame, then runs process() (detect + track + P-N update) per frame,
and a frozen copy's detect() on the same frames for comparison.

    source devel/setup.bash && PYTHONPATH=src/nifti_vision/src:$PYTHONPATH \\
        .venv/bin/python tests/bench/ferns_bench.py [--json PATH]

Figures: learn_ms (one learn), detect_ms (detect() per frame, learnt detector), process_ms, redetect_rate
(frames with the object in view where process() gives IoU >= 0.5), false_positives (frames where process()
reports a box that is not the object: IoU < 0.5 or object hidden), frozen_* the same for the frozen detector.
Timed on one core: *_ms are wall-clock medians, *_cpu_ms the process CPU time (less sensitive to other load). Target (issue): detect_ms < 50 for a 1024 x 256 panorama.
"""
import argparse
import json
import math
import os
import time

import numpy as np

from nifti_sim.simulator import Simulator
from nifti_sim.world import load_world
from nifti_vision.online_ferns import OnlineFernDetector, box_iou
from nifti_vision.projection import object_box_in_panorama


def drive():
    """Poses (x, y, yaw): approach along the line of sight, drive past on the south side, turn into the room."""
    poses = [(55 - math.cos(0.17) * r, 21.5 - math.sin(0.17) * r, 0.3 * math.sin(r))
             for r in np.linspace(10.0, 6.5, 8)]
    poses += [(48.5 + 0.7 * i, 17.0 - 0.1 * i, 0.2 - 0.1 * i) for i in range(8)]
    poses += [(48.5, 12.0, -1.2), (50.0, 11.0, -0.8), (52.0, 10.0, -0.4), (54.0, 9.0, 0.0), (56.0, 8.0, 0.4),
              (57.0, 6.0, 0.8)]  # into the south room: container_3 hidden by its wall, blue container_1 near
    poses += [(55 - math.cos(0.17) * r, 21.5 - math.sin(0.17) * r, -0.5 + 0.3 * math.sin(r))
              for r in np.linspace(7.0, 12.0, 6)]
    return poses


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", help="write the figures to this file")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--verbose", action="store_true", help="print every frame's boxes")
    args = ap.parse_args()
    os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})  # one core

    world = load_world("tunnel_accident")
    sim = Simulator(world, seed=args.seed)
    target = next(o for o in world.objects if o.id == "container_3")
    frames = []
    for pose in drive():
        sim.true_pose = pose
        frames.append((sim.panorama(), object_box_in_panorama(sim.camera_model, pose, sim.camera.z, target,
                                                               sim.kernel)))
    image0, gt0 = frames[0]
    learn_times = []
    for _ in range(3):
        start = time.perf_counter()
        det = OnlineFernDetector().learn(image0, gt0)
        learn_times.append(time.perf_counter() - start)
    frozen = OnlineFernDetector.from_state(det.state())

    def score(outputs):
        visible = [g for _, g in frames[1:] if g is not None]
        hits = sum(bool(o) and g is not None and box_iou([o[0][0]], g, 1024)[0] >= 0.5
                   for o, (_, g) in zip(outputs, frames[1:]))
        wrong = sum(bool(o) and (g is None or box_iou([o[0][0]], g, 1024)[0] < 0.5)
                    for o, (_, g) in zip(outputs, frames[1:]))
        return hits / max(1, len(visible)), int(wrong)

    detect_times, detect_cpu, frozen_out = [], [], []
    for image, _ in frames[1:]:
        start, cpu = time.perf_counter(), time.process_time()
        frozen_out.append(frozen.detect(image.copy()))
        detect_times.append(time.perf_counter() - start)
        detect_cpu.append(time.process_time() - cpu)
    process_times, process_cpu, online_out = [], [], []
    for image, _ in frames[1:]:
        start, cpu = time.perf_counter(), time.process_time()
        online_out.append(det.process(image))
        process_times.append(time.perf_counter() - start)
        process_cpu.append(time.process_time() - cpu)
    rate, fp = score(online_out)
    frozen_rate, frozen_fp = score(frozen_out)
    figures = {
        "learn_ms": 1000 * float(np.median(learn_times)),
        "detect_ms": 1000 * float(np.median(detect_times)),
        "detect_ms_max": 1000 * float(np.max(detect_times)),
        "detect_cpu_ms": 1000 * float(np.median(detect_cpu)),
        "process_ms": 1000 * float(np.median(process_times)),
        "process_cpu_ms": 1000 * float(np.median(process_cpu)),
        "redetect_rate": rate,
        "false_positives": fp,
        "frozen_redetect_rate": frozen_rate,
        "frozen_false_positives": frozen_fp,
        "frames": len(frames) - 1,
        "frames_visible": int(sum(g is not None for _, g in frames[1:])),
        "windows_per_frame": int(sum(g["nx"] * g["ny"] for g in det._grid)),
    }
    if args.verbose:
        for (_, g), o, fo in zip(frames[1:], online_out, frozen_out):
            print("gt", g and tuple(round(v) for v in g), "online", o and (tuple(round(v) for v in o[0][0]), round(o[0][1], 2)),
                  "frozen", fo and (tuple(round(v) for v in fo[0][0]), round(fo[0][1], 2)))
    for key, value in figures.items():
        print("%-24s %s" % (key, "%.3f" % value if isinstance(value, float) else value))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(figures, f, indent=1)


if __name__ == "__main__":
    main()
