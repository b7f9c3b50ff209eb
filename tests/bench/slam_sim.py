#!/usr/bin/env python3
"""SLAM in the simulator: absolute trajectory error and map agreement on a fixed loop per world.

    source devel/setup.bash && .venv/bin/python tests/bench/slam_sim.py [--worlds tunnel_accident,office_rescue]
        [--seeds 0,1,2] [--json PATH] [--keep DIR] [--config YAML] [option=value ...]

The ROS-free simulator (nifti_sim.Simulator, the sim node's defaults: odometry alphas 0.02 0.01 0.02 0.01,
10 Hz laser) drives a fixed loop of waypoints on its true pose and logs laser + odometry as CARMEN FLASER
lines; devel/lib/nifti_slam/carmen_slam (the node's core) maps them at full speed. Both trajectories are
anchored at the start pose, as the map frame is. Figures per world (keys suffixed _<world>, mean over seeds):
  ate_rms_m        RMS position error of the SLAM pose at every scan; baseline odom_ate_rms_m (raw odometry)
  ate_max_m        worst position error
  map_agreement    fraction of known map cells that match the world (free over free space, occupied within
                   one map cell of a wall or object); occupied_agreement for occupied cells alone (double walls
                   after a bad loop closure lower it)
Target (issue 4): ATE RMS under 0.10 m. The core gets the options of --config (default
src/nifti_slam/config/sim.yaml, what launch/sim_slam.launch loads over the defaults; --config none: the
core's defaults), then the extra arguments option=value, which override them.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml
from PIL import Image
from scipy import ndimage

ROOT = Path(__file__).resolve().parents[2]
from nifti_sim.motion import waypoint_command, wrap_angle  # noqa: E402
from nifti_sim.simulator import Simulator  # noqa: E402
from nifti_sim.world import load_world, occupancy_with_objects  # noqa: E402

SIM_ODOMETRY_ALPHAS = (0.02, 0.01, 0.02, 0.01)  # sim_node.py's default ~odometry_alphas
SCAN_PERIOD = 0.1
STEP = 0.02
# Loops in world coordinates (m), starting and ending at the world's robot start.
LOOPS = {
    # Round the first pillar of the tunnel, between the first two crashed cars, then into the first room.
    "tunnel_accident": [(6.0, 18.0), (21.0, 18.0), (21.0, 21.2), (7.5, 21.2), (7.5, 27.0), (7.5, 21.2),
                        (5.0, 18.0), (3.0, 17.0)],
    # Along the corridor, into a room on each side and back to the start.
    "office_rescue": [(23.4, 15.0), (23.4, 20.0), (23.4, 15.0), (10.1, 15.0), (10.1, 10.0), (10.1, 15.0),
                      (2.0, 15.0)],
}


def compose(a, b):
    c, s = math.cos(a[2]), math.sin(a[2])
    return a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], wrap_angle(a[2] + b[2])


def relative(origin, pose):
    dx, dy = pose[0] - origin[0], pose[1] - origin[1]
    c, s = math.cos(origin[2]), math.sin(origin[2])
    return c * dx + s * dy, -s * dx + c * dy, wrap_angle(pose[2] - origin[2])


def drive(world, seed, log_path, linear_speed=0.5, angular_speed=0.8, tolerance=0.2, time_limit=600.0):
    """Drive the loop; write FLASER lines; return (stamps, true poses, odometry poses, collisions)."""
    sim = Simulator(world, odometry_alphas=SIM_ODOMETRY_ALPHAS, seed=seed)
    mount = (sim.laser.x, sim.laser.y, 0.0)
    stamps, truth, odometry, collisions = [], [], [], 0
    next_scan = 0.0
    with open(log_path, "w") as log:
        for target in LOOPS[world.name]:
            while math.hypot(target[0] - sim.true_pose[0], target[1] - sim.true_pose[1]) >= tolerance:
                if sim.time > time_limit:
                    raise RuntimeError("%s: loop not finished in %.0f s of simulated time" % (world.name, time_limit))
                sim.set_command(*waypoint_command(sim.true_pose, target, linear_speed, angular_speed))
                collisions += sim.step(STEP) is not None
                if sim.time + 1e-9 >= next_scan:
                    next_scan += SCAN_PERIOD
                    ranges = np.nan_to_num(sim.scan(), posinf=sim.laser.range_max)
                    laser = compose(sim.odom_pose, mount)
                    log.write("FLASER %d %s %.6f %.6f %.6f %.6f %.6f %.6f %.5f sim %.5f\n" % (
                        len(ranges), " ".join("%.3f" % r for r in ranges), *laser, *sim.odom_pose, sim.time,
                        sim.time))
                    stamps.append(round(sim.time, 5))
                    truth.append(sim.true_pose)
                    odometry.append(sim.odom_pose)
    return stamps, truth, odometry, collisions


def map_agreement(world, occupied_world, map_base, start):
    """(agreement over all known cells, agreement over occupied cells) of a map_server PNG + YAML."""
    meta = yaml.safe_load(Path(map_base + ".yaml").read_text())
    image = np.asarray(Image.open(map_base + ".png")).astype(float)
    # map_server "scale" mode: occupied when (255 - value) / 255 > occupied_thresh, free below free_thresh.
    occupied_image = (255.0 - image) / 255.0 > float(meta["occupied_thresh"])
    free_image = (255.0 - image) / 255.0 < float(meta["free_thresh"])
    res = float(meta["resolution"])
    ox, oy = meta["origin"][:2]
    rows, cols = image.shape
    ys, xs = np.nonzero(occupied_image | free_image)
    mx = ox + (xs + 0.5) * res
    my = oy + (rows - 1 - ys + 0.5) * res
    c, s = math.cos(start[2]), math.sin(start[2])
    wx, wy = start[0] + c * mx - s * my, start[1] + s * mx + c * my
    wrows = world.occupied.shape[0] - 1 - np.floor((wy - world.origin[1]) / world.resolution).astype(int)
    wcols = np.floor((wx - world.origin[0]) / world.resolution).astype(int)
    inside = (wrows >= 0) & (wrows < world.occupied.shape[0]) & (wcols >= 0) & (wcols < world.occupied.shape[1])
    near_cells = int(math.ceil(res / world.resolution))
    near_obstacle = ndimage.binary_dilation(occupied_world, iterations=near_cells)
    is_occupied = occupied_image[ys, xs]
    matches = np.zeros(len(xs), dtype=bool)
    wr, wc = wrows[inside], wcols[inside]
    matches[inside] = np.where(is_occupied[inside], near_obstacle[wr, wc], ~occupied_world[wr, wc])
    occupied_fraction = float(matches[is_occupied].mean()) if is_occupied.any() else 0.0
    return float(matches.mean()), occupied_fraction


def position_errors(stamps, truth, estimate, start):
    by_stamp = {round(t, 5): p for t, p in estimate}
    errors = []
    for t, p in zip(stamps, truth):
        expected = relative(start, p)
        got = by_stamp[round(t, 5)]
        errors.append(math.hypot(got[0] - expected[0], got[1] - expected[1]))
    return np.asarray(errors)


def load_estimate(path):
    rows = []
    for line in Path(path).read_text().splitlines():
        t, x, y, yaw = map(float, line.split())
        rows.append((t, (x, y, yaw)))
    return rows


def run_world(tool, world_name, seed, workdir, extra):
    world = load_world(world_name)
    log = workdir / ("%s_%d.clf" % (world_name, seed))
    stamps, truth, odometry, collisions = drive(world, seed, log)
    out = workdir / ("%s_%d_trajectory.txt" % (world_name, seed))
    map_base = str(workdir / ("%s_%d_map" % (world_name, seed)))
    started = time.perf_counter()
    result = subprocess.run([str(tool), str(log), str(out), "--map", map_base, "--range-max", "30"] + extra,
                            capture_output=True, text=True)
    if result.returncode != 0:
        raise RuntimeError("carmen_slam failed: %s" % result.stderr[-2000:])
    seconds = time.perf_counter() - started
    start = truth[0]
    slam_errors = position_errors(stamps, truth, load_estimate(out), start)
    odom_errors = np.asarray([math.hypot(*np.subtract(relative(start, p)[:2], o[:2])) for p, o in zip(truth, odometry)])
    agreement, occupied_agreement = map_agreement(world, occupancy_with_objects(world), map_base, start)
    return {
        "ate_rms_m": float(np.sqrt(np.mean(slam_errors ** 2))),
        "ate_max_m": float(slam_errors.max()),
        "odom_ate_rms_m": float(np.sqrt(np.mean(odom_errors ** 2))),
        "map_agreement": agreement,
        "occupied_agreement": occupied_agreement,
        "drive_s": stamps[-1] - stamps[0],
        "slam_s": seconds,
        "collisions": collisions,
    }


def config_options(path):
    """A SLAM parameter file as carmen_slam arguments name=value (booleans as 1/0)."""
    if path == "none":
        return []
    values = yaml.safe_load(Path(path).read_text()) or {}
    return ["%s=%s" % (key, int(value) if isinstance(value, bool) else value) for key, value in values.items()]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--worlds", default="tunnel_accident,office_rescue")
    parser.add_argument("--seeds", default="0,1,2")
    parser.add_argument("--json", help="write the flat figures here")
    parser.add_argument("--keep", help="keep logs, trajectories and maps in this folder")
    parser.add_argument("--tool", default=str(ROOT / "devel" / "lib" / "nifti_slam" / "carmen_slam"))
    parser.add_argument("--config", default=str(ROOT / "src" / "nifti_slam" / "config" / "sim.yaml"),
                        help="SLAM parameter file for the core ('none': its defaults)")
    args, extra = parser.parse_known_args()
    extra = config_options(args.config) + extra
    if not os.access(args.tool, os.X_OK):
        sys.exit("slam_sim: %s not built; run 'bash catkin_ws_setup.sh' first" % args.tool)
    seeds = [int(s) for s in args.seeds.split(",")]
    figures = {}
    with tempfile.TemporaryDirectory() as tmp:
        workdir = Path(args.keep or tmp)
        workdir.mkdir(parents=True, exist_ok=True)
        for name in args.worlds.split(","):
            runs = [run_world(args.tool, name, seed, workdir, extra) for seed in seeds]
            for seed, run in zip(seeds, runs):
                print("%-16s seed %d: ATE RMS %.3f m (max %.3f, odometry %.3f), map agreement %.3f "
                      "(occupied %.3f), %.0f s driven, SLAM %.1f s, collisions %d"
                      % (name, seed, run["ate_rms_m"], run["ate_max_m"], run["odom_ate_rms_m"],
                         run["map_agreement"], run["occupied_agreement"], run["drive_s"], run["slam_s"],
                         run["collisions"]))
            for key in runs[0]:
                figures["%s_%s" % (key, name)] = float(np.mean([r[key] for r in runs]))
            print("%-16s mean: ATE RMS %.3f m, max %.3f m, map agreement %.3f, occupied %.3f" % (
                name, figures["ate_rms_m_" + name], figures["ate_max_m_" + name], figures["map_agreement_" + name],
                figures["occupied_agreement_" + name]))
    if args.json:
        Path(args.json).write_text(json.dumps(figures, indent=2, sort_keys=True) + "\n")


if __name__ == "__main__":
    main()
