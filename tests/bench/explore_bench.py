#!/usr/bin/env python3
"""Frontier exploration of the simulated worlds with the whole stack (simulator, SLAM, toposeg, nav).

    source devel/setup.bash && .venv/bin/python tests/bench/explore_bench.py [--worlds tunnel_accident,office_rescue]
        [--rate 3] [--budget 1500] [--load N] [--json PATH] [--plots DIR] [--workdir DIR]

Per world, launch/sim_nav.launch runs on its own ROS master (simulated time, --rate x real time); an
Explore goal with a --budget s time budget is sent to /nav/explore. Recorded in simulated time: known free
area of /map over time, against the world's free area reachable from the start (flood fill of the world
image, objects removed); path length from /ground_truth/odom; /collision messages. Flat JSON keys per world:
coverage_fraction_<world>, time_to_95_s_<world> (-1 when 95% was never reached), path_length_m_<world>,
collisions_<world> (contact events, target 0; collision_messages_<world> counts /collision messages; where
and at which bearing each happened is kept in the .npz). realtime_factor_<world> (simulated over wall seconds
of the exploration) and stalled_s_<world> (simulated seconds in stretches of 60 s or more in which the known
free area grew by less than 1 m^2). With --plots, a PNG per world: explored area over time and the final map
with the driven path and the collisions. --load N keeps N busy processes running for the whole bench (started
and stopped by it). A world is a shipped name, a generated one (make_worlds.py GENERATED: large_yard, 100 x 100 m, written
under --workdir) or a path to a world.yaml; every output (runs, launch logs) goes under --workdir, named after
the world's label (the name, or the folder of a world.yaml). Also per world: mean_speed_mps_<world> (path over
simulated exploration time) and nav's map computations at the end of the run from /diagnostics, ms per update:
costmap_, frontiers_, frontier_choice_, plan_ + mean_ms/max_ms/last_ms/count, and map_cells.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
MAKE_WORLDS = ROOT / "src" / "nifti_sim" / "scripts" / "make_worlds.py"
sys.path.insert(0, str(Path(__file__).resolve().parent))
from clock_hold import ClockHold  # noqa: E402
from private_master import free_port, start_launch, stop_launch  # noqa: E402

START_AT = 2.0  # rate 0: the explore goal goes out at this simulated second, the clock held until nav has it
BENCH_NODE = "/explore_bench"


def reachable_free_area(world_name):
    """m^2 of free world cells connected to the robot's start (objects count as obstacles)."""
    from nifti_sim.world import load_world, reachable_free_area as reachable

    return reachable(load_world(world_name))


def worker(world_name, rate, budget, out_path):
    """Runs in a child process whose ROS_MASTER_URI points at the world's own master."""
    import actionlib
    import rospy
    from diagnostic_msgs.msg import DiagnosticArray
    from nav_msgs.msg import OccupancyGrid, Odometry

    from nifti_msgs.msg import Collision, ExploreAction, ExploreGoal

    rospy.init_node(BENCH_NODE.lstrip("/"))
    samples, path, collisions, latest = [], [], [0], {}
    rospy.Subscriber("/map", OccupancyGrid, lambda m: latest.__setitem__("map", m), queue_size=1, buff_size=1 << 24)
    rospy.Subscriber("/ground_truth/odom", Odometry, lambda m: path.append(
        (m.header.stamp.to_sec(), m.pose.pose.position.x, m.pose.pose.position.y)), queue_size=100)
    contacts = []  # (t, true x, y, bearing in base_link, obstacle) of every /collision message

    def on_collision(m):
        collisions[0] += 1
        if path:
            contacts.append((m.header.stamp.to_sec(), path[-1][1], path[-1][2], m.bearing, m.obstacle))
        rospy.logwarn("explore_bench: collision with %s at bearing %.2f rad", m.obstacle, m.bearing)

    rospy.Subscriber("/collision", Collision, on_collision)
    timings = {}  # nav's latest "map computations" diagnostics: durations of costmap, frontiers, choice, plan

    def on_diagnostics(m):
        for status in m.status:
            if status.name == "nav: map computations":
                timings.clear()
                timings.update({kv.key: float(kv.value) for kv in status.values})

    rospy.Subscriber("/diagnostics", DiagnosticArray, on_diagnostics)
    client = actionlib.SimpleActionClient("/nav/explore", ExploreAction)
    hold = ClockHold(START_AT) if rate == 0 else None
    client.wait_for_server(rospy.Duration(60))
    rospy.wait_for_message("/map", OccupancyGrid, timeout=60)
    taken = threading.Event()
    if hold is not None:
        hold.wait_for_clock()
    start, wall_start = rospy.Time.now(), time.monotonic()
    client.send_goal(ExploreGoal(time_budget=budget), feedback_cb=lambda _f: taken.set())
    if hold is not None:
        if not taken.wait(60.0):
            raise RuntimeError("nav took no explore goal in 60 s")
        hold.release()
    last_map = None
    while not rospy.is_shutdown() and not client.wait_for_result(rospy.Duration(1.0)):
        grid = latest.get("map")
        if grid is not None and grid is not last_map:
            data = np.asarray(grid.data, dtype=np.int8)
            area = float(np.count_nonzero((data >= 0) & (data < 50))) * grid.info.resolution ** 2
            samples.append(((rospy.Time.now() - start).to_sec(), area))
            last_map = grid
        if (rospy.Time.now() - start).to_sec() > budget + 120:
            client.cancel_goal()
            break
    result = client.get_result()
    sim_s, wall_s = (rospy.Time.now() - start).to_sec(), time.monotonic() - wall_start
    grid = latest["map"]
    data = np.asarray(grid.data, dtype=np.int8).reshape(grid.info.height, grid.info.width)
    np.savez(out_path, samples=np.asarray(samples), path=np.asarray(path), map=data,
             resolution=grid.info.resolution, origin=(grid.info.origin.position.x, grid.info.origin.position.y),
             collisions=collisions[0], contacts=np.asarray([c[:4] for c in contacts], dtype=float).reshape(-1, 4),
             contact_obstacles=np.asarray([c[4] for c in contacts]), outcome=result.outcome if result else -1,
             reason=result.reason if result else "no result", sim_s=sim_s, wall_s=wall_s,
             timing_keys=np.asarray(sorted(timings)), timing_values=np.asarray([timings[k] for k in sorted(timings)]))


def world_label(world):
    """A file-name-safe label: the shipped world's name, or the folder name of a world.yaml path."""
    path = Path(world)
    name = (path.parent.name or path.stem) if path.suffix in (".yaml", ".yml") else world
    return re.sub(r"[^A-Za-z0-9_.-]", "_", name) or "world"


def run_world(world_name, rate, budget, workdir):
    label = world_label(world_name)
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_HOME=str(workdir / "ros_home"))
    log = open(workdir / ("%s_launch.log" % label), "w")
    launch = start_launch(["-p", str(port), str(ROOT / "launch" / "sim_nav.launch"), "world:=" + world_name,
                           "rate:=%g" % rate, "sync_expect_more:=" + (BENCH_NODE if rate == 0 else "")], env, log)
    out = workdir / ("%s.npz" % label)
    try:
        time.sleep(5.0)
        subprocess.run([sys.executable, __file__, "--worker", world_name, "--rate", str(rate), "--budget",
                        str(budget), "--out", str(out)], env=env, check=True, timeout=budget / max(rate, 0.5) * 4 + 300)
    finally:
        stop_launch(launch)
        log.close()
    return dict(np.load(out, allow_pickle=True))


def figures_of(world_name, run, reachable):
    samples, path = run["samples"], run["path"]
    coverage = samples[:, 1] / reachable if len(samples) else np.zeros(1)
    reached = np.nonzero(coverage >= 0.95)[0]
    steps = np.diff(path[:, 1:], axis=0) if len(path) > 1 else np.zeros((0, 2))
    return {
        "coverage_fraction": float(min(1.0, coverage[-1])),
        "time_to_95_s": float(samples[reached[0], 0]) if len(reached) else -1.0,
        "path_length_m": float(np.hypot(steps[:, 0], steps[:, 1]).sum()),
        # Contact events: /collision messages closer than 1 s in time are one event.
        "collisions": contact_events(run["contacts"]),
        "collision_messages": int(run["collisions"]),
        "explored_m2": float(samples[-1, 1]) if len(samples) else 0.0,
        "reachable_m2": reachable,
        "realtime_factor": float(run["sim_s"] / run["wall_s"]) if float(run["wall_s"]) > 0 else 0.0,
        "stalled_s": stalled_seconds(samples, float(run["sim_s"])),
        "mean_speed_mps": float(np.hypot(steps[:, 0], steps[:, 1]).sum() / float(run["sim_s"]))
        if float(run["sim_s"]) > 0 else 0.0,
        # nav's map-sized computations at the end of the run, ms per update: costmap_mean_ms, plan_max_ms, ...
        **{str(k): float(v) for k, v in zip(run.get("timing_keys", ()), run.get("timing_values", ()))},
    }


def stalled_seconds(samples, end, min_gain=1.0, min_stretch=60.0):
    """Simulated seconds in stretches of at least min_stretch s in which the known area grew by less than
    min_gain m^2 (samples: (t, area) rows; end: the run's last simulated second)."""
    if not len(samples):
        return float(end)
    stalled, since, level = 0.0, float(samples[0, 0]), float(samples[0, 1])
    for t, area in samples[1:]:
        if area >= level + min_gain:
            if t - since >= min_stretch:
                stalled += t - since
            since, level = float(t), float(area)
    if end - since >= min_stretch:
        stalled += end - since
    return stalled


def contact_events(contacts):
    times = np.sort(np.asarray(contacts, dtype=float).reshape(-1, 4)[:, 0])
    return int(len(times) and 1 + np.count_nonzero(np.diff(times) > 1.0))


def plot(world_name, run, reachable, path_png):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (left, right) = plt.subplots(1, 2, figsize=(13, 5))
    samples = run["samples"]
    left.plot(samples[:, 0], samples[:, 1], label="known free area")
    left.axhline(reachable, color="grey", linestyle="--", label="reachable free area (world)")
    left.axhline(0.95 * reachable, color="grey", linestyle=":", label="95%")
    left.set_xlabel("simulated time (s)")
    left.set_ylabel("m^2")
    left.set_title("%s: exploration" % world_name)
    left.legend()
    grid, res, origin = run["map"], float(run["resolution"]), run["origin"]
    image = np.where(grid < 0, 0.6, np.where(grid >= 65, 0.0, 1.0))
    extent = (origin[0], origin[0] + grid.shape[1] * res, origin[1], origin[1] + grid.shape[0] * res)
    right.imshow(image, cmap="gray", origin="lower", extent=extent, vmin=0, vmax=1)
    path = run["path"]
    if len(path):
        # Ground truth is in the world frame; the map frame is the start pose (yaw 0 in the shipped worlds).
        right.plot(path[:, 1] - path[0, 1], path[:, 2] - path[0, 2], color="tab:red", linewidth=1)
        contacts = run["contacts"]
        if len(contacts):
            right.plot(contacts[:, 1] - path[0, 1], contacts[:, 2] - path[0, 2], "x", color="magenta", markersize=9,
                       label="collisions")
            right.legend(loc="lower right")
    right.set_title("final SLAM map and driven path")
    fig.tight_layout()
    fig.savefig(path_png, dpi=90)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--worlds", default="tunnel_accident,office_rescue")
    ap.add_argument("--rate", type=float, default=3.0, help="simulated time per wall second")
    ap.add_argument("--budget", type=float, default=1500.0, help="s of simulated time per world")
    ap.add_argument("--json")
    ap.add_argument("--plots", help="folder for one PNG per world")
    ap.add_argument("--workdir", default="/tmp/explore_bench")
    ap.add_argument("--load", type=int, default=0, help="busy processes kept running during the bench")
    ap.add_argument("--worker", help=argparse.SUPPRESS)
    ap.add_argument("--out", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        return worker(args.worker, args.rate, args.budget, args.out)
    workdir = Path(args.workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    figures = {}
    busy = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(args.load)]
    try:
        for name in args.worlds.split(","):
            figures.update(bench_world(name, args, workdir))
    finally:
        for process in busy:
            process.kill()
    if args.json:
        Path(args.json).write_text(json.dumps(figures, indent=2, sort_keys=True) + "\n")


def generated_world(name, workdir):
    """The world.yaml of a generated world (make_worlds.py GENERATED, e.g. large_yard), written under workdir;
    None for any other name."""
    sys.path.insert(0, str(MAKE_WORLDS.parent))
    import make_worlds
    if name not in make_worlds.GENERATED:
        return None
    make_worlds.write_world(workdir / "worlds", name, make_worlds.GENERATED[name])
    return str(workdir / "worlds" / name / "world.yaml")


def bench_world(name, args, workdir):
    """One world's run and its flat keys (suffixed with the world's label)."""
    name = generated_world(name, workdir) or name
    label = world_label(name)
    reachable = reachable_free_area(name)
    run = run_world(name, args.rate, args.budget, workdir)
    world_figures = figures_of(name, run, reachable)
    print("%-16s coverage %.3f of %.0f m^2, 95%% at %s, path %.1f m (%.2f m/s), collisions %d, stalled %.0f s, "
          "%.2fx real time (explore: %s)" % (
              label, world_figures["coverage_fraction"], reachable,
              "%.0f s" % world_figures["time_to_95_s"] if world_figures["time_to_95_s"] >= 0 else "never",
              world_figures["path_length_m"], world_figures["mean_speed_mps"], world_figures["collisions"],
              world_figures["stalled_s"], world_figures["realtime_factor"], run["reason"]), flush=True)
    timed = {k: v for k, v in world_figures.items() if k.endswith("_ms") or k == "map_cells"}
    if timed:
        print("%-16s nav per update: %s" % (label, ", ".join("%s %.1f" % kv for kv in sorted(timed.items()))),
              flush=True)
    if args.plots:
        Path(args.plots).mkdir(parents=True, exist_ok=True)
        plot(label, run, reachable, Path(args.plots) / ("explore_%s.png" % label))
    return {"%s_%s" % (k, label): v for k, v in world_figures.items()}

if __name__ == "__main__":
    main()
