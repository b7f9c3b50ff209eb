#!/usr/bin/env python3
"""Simulator benchmark: laser scans per second and panorama render time on one core, and the real-time
factor the full sim node reaches with rate:=0 (synchronous, with no participant to wait for: as fast as it can)
while a subscriber takes odom, scan and images.

    source devel/setup.bash && .venv/bin/python tests/bench/sim_bench.py [--world NAME] [--seconds S] [--json PATH]

Baseline in the same run: the same scans cast by vectorised numpy ray marching (half-cell steps).
Targets (issue 3): scans_per_s >= 1000, panorama_ms <= 20, realtime_factor >= 5.
"""
import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(Path(__file__).resolve().parent))
from private_master import free_port  # noqa: E402


def numpy_scans(sim, count):
    """Baseline: march all beams together in half-cell steps over the wall grid (objects ignored)."""
    world = sim.world
    x, y, th = sim.true_pose
    angles = sim.laser_angles() + th
    steps = np.arange(0.0, sim.laser.range_max, world.resolution / 2)
    rows = world.occupied.shape[0]
    for _ in range(count):
        px = x + np.outer(np.cos(angles), steps)
        py = y + np.outer(np.sin(angles), steps)
        col = np.clip((px / world.resolution).astype(int), 0, world.occupied.shape[1] - 1)
        row = np.clip(rows - 1 - (py / world.resolution).astype(int), 0, rows - 1)
        hit = world.occupied[row, col]
        first = np.where(hit.any(axis=1), hit.argmax(axis=1), -1)
        np.where(first >= 0, steps[first], np.inf)


def kernel_figures(world_name, seconds):
    from nifti_sim.simulator import Simulator
    from nifti_sim.world import load_world

    os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})  # one core
    sim = Simulator(load_world(world_name), seed=1)
    sim.true_pose = (20.0, 19.5, 0.3)

    def rate(fn, batch):
        n, start = 0, time.perf_counter()
        while time.perf_counter() - start < seconds:
            fn(batch)
            n += batch
        return n / (time.perf_counter() - start)

    scans = rate(lambda b: [sim.scan() for _ in range(b)], 50)
    baseline = rate(lambda b: numpy_scans(sim, b), 2)
    panoramas = rate(lambda b: [sim.panorama() for _ in range(b)], 5)
    os.sched_setaffinity(0, range(os.cpu_count()))
    return {"scans_per_s": scans, "baseline_numpy_scans_per_s": baseline, "panorama_ms": 1000.0 / panoramas,
            "laser_beams": len(sim.laser_angles()), "panorama_pixels": 1024 * 256}


def realtime_factor(world_name, seconds):
    """Runs launch/sim.launch rate:=0 on a private master and reads how fast /clock advances."""
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % free_port())
    os.environ.update(env)
    launch = subprocess.Popen(["roslaunch", str(ROOT / "launch/sim.launch"), "world:=" + world_name, "rate:=0"],
                              env=env, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
    try:
        import rospy
        from nav_msgs.msg import Odometry
        from rosgraph_msgs.msg import Clock
        from sensor_msgs.msg import Image, LaserScan

        rospy.init_node("sim_bench", anonymous=True, disable_signals=True)
        counts = {"odom": 0, "scan": 0, "image": 0}
        for topic, kind, key in (("/odom", Odometry, "odom"), ("/scan", LaserScan, "scan"),
                                 ("/omnicam/image_raw", Image, "image")):
            rospy.Subscriber(topic, kind, lambda _m, k=key: counts.__setitem__(k, counts[k] + 1), queue_size=50)
        rospy.wait_for_message("/clock", Clock, timeout=60)
        time.sleep(2.0)  # let every subscription connect
        sim0, wall0 = rospy.wait_for_message("/clock", Clock).clock.to_sec(), time.monotonic()
        base = dict(counts)
        time.sleep(seconds)
        sim1, wall1 = rospy.wait_for_message("/clock", Clock).clock.to_sec(), time.monotonic()
        simulated = sim1 - sim0
        figures = {"realtime_factor": simulated / (wall1 - wall0)}
        for key in counts:
            figures["received_%s_hz_sim" % key] = (counts[key] - base[key]) / simulated
        rospy.signal_shutdown("done")
        return figures
    finally:
        launch.terminate()
        launch.wait(timeout=30)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--world", default="tunnel_accident")
    parser.add_argument("--seconds", type=float, default=10.0, help="measuring time of each figure")
    parser.add_argument("--json", type=Path, help="write the figures as flat JSON keys")
    args = parser.parse_args()
    figures = kernel_figures(args.world, min(args.seconds, 5.0))
    figures.update(realtime_factor(args.world, args.seconds))
    for key, value in figures.items():
        print("%-32s %10.2f" % (key, value))
    targets = figures["scans_per_s"] >= 1000 and figures["panorama_ms"] <= 20 and figures["realtime_factor"] >= 5
    print("targets (>= 1000 scans/s, <= 20 ms per panorama, >= 5x real time):", "met" if targets else "NOT met")
    if args.json:
        args.json.write_text(json.dumps(figures, indent=2, sort_keys=True) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
