#!/usr/bin/env python3
"""The Operator Control Unit's costs: map encoding, and a live page over the demo stack.

    .venv/bin/python tests/bench/ocu_bench.py [--json PATH] [--no-live] [--world NAME] [--seconds S]

Map (no ROS): a 1200 x 800 grid at 0.05 m (an office block, nifti_toposeg.synthetic) revealed by laser scans
along a drive, as SLAM grows its map. map_push_ms is the median server time of one update: grid -> grey
image -> changed 128-cell tiles as PNG -> binary frames; bytes_per_map_update the mean bytes those frames
hold. The baseline in the same run is the grid as JSON (what a rosbridge-style page would be sent):
json_map_ms, json_bytes_per_map_update. map_push_full_ms / bytes_full_map: the final map for a page that
connects then (every tile).

Live (a ROS master of its own): launch/demo.launch (the stack, no operator script) and headless chromium on the page.
camera_fps: camera frames the page drew a second; idle_cpu_percent: CPU of the ocu process (% of one core)
with the page open and nobody at it; command_latency_ms: median over --commands clicks on Explore from the
page's send to the new plan on /planner/plan (the planner has then taken the /planner/post_task call; an
upper bound of click -> call), operator_turn_ms the part up to the OperatorTurn the OCU publishes;
stop_latency_ms: Stop click to the zero /cmd_vel. Targets: map push < 50 ms, camera >= 4 fps, command < 200 ms.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
for pkg in ("nifti_ocu", "nifti_toposeg"):
    sys.path.insert(0, str(ROOT / "src" / pkg / "src"))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from private_master import free_port, start_launch, stop_launch  # noqa: E402
from nifti_ocu import GridGeometry, TileLayer, occupancy_image, pack  # noqa: E402
from nifti_toposeg import synthetic  # noqa: E402

WIDTH, HEIGHT, RESOLUTION = 1200, 800, 0.05


def drive_updates(steps=30):
    """Successive maps of a drive through an office block: each reveals one more 360-degree scan."""
    world = synthetic.office_block(4, 9, room=5.0, corridor=2.5, resolution=RESOLUTION)
    grid = np.full((HEIGHT, WIDTH), synthetic.OCCUPIED, dtype=world.dtype)
    h, w = min(HEIGHT, world.shape[0]), min(WIDTH, world.shape[1])
    grid[:h, :w] = world[:h, :w]
    free_rows, free_cols = np.nonzero(grid == synthetic.FREE)
    corridor_row = int(np.median(free_rows))
    cols = np.linspace(free_cols.min() + 20, free_cols.max() - 20, steps).astype(int)
    known = np.full(grid.shape, synthetic.UNKNOWN, dtype=grid.dtype)
    maps = []
    for col in cols:
        rows = free_rows[free_cols == col]
        row = int(rows[np.argmin(abs(rows - corridor_row))]) if len(rows) else corridor_row
        known = synthetic.reveal_scans(grid, known, (row, int(col)), int(12.0 / RESOLUTION))
        maps.append(known)  # already OccupancyGrid values (-1, 0, 100)
    return maps


def map_figures(repeats=3):
    maps = drive_updates()
    geometry = GridGeometry(WIDTH, HEIGHT, RESOLUTION, (0.0, 0.0, 0.0))
    push_ms, push_bytes, json_ms, json_bytes, full_ms, full_bytes = [], [], [], [], [], []
    for _ in range(repeats):
        layer = TileLayer("map", 128)
        for i, data in enumerate(maps):
            t0 = time.perf_counter()
            reset, tiles = layer.update(occupancy_image(data, WIDTH, HEIGHT), geometry)
            frames = [pack(t.header(), t.png) for t in tiles]
            elapsed = (time.perf_counter() - t0) * 1000.0
            size = sum(len(f) for f in frames)
            if i > 0:
                push_ms.append(elapsed)
                push_bytes.append(size)
            t0 = time.perf_counter()
            text = json.dumps({"type": "map", "width": WIDTH, "height": HEIGHT, "data": data.ravel().tolist()})
            json_ms.append((time.perf_counter() - t0) * 1000.0)
            json_bytes.append(len(text))
        t0 = time.perf_counter()  # the final map into a fresh layer: every tile, as for a page arriving late
        _, tiles = TileLayer("map", 128).update(occupancy_image(maps[-1], WIDTH, HEIGHT), geometry)
        frames = [pack(t.header(), t.png) for t in tiles]
        full_ms.append((time.perf_counter() - t0) * 1000.0)
        full_bytes.append(sum(len(f) for f in frames))
    return {"map_push_ms": round(statistics.median(push_ms), 2),
            "map_push_p95_ms": round(float(np.percentile(push_ms, 95)), 2),
            "bytes_per_map_update": int(statistics.mean(push_bytes)),
            "map_push_full_ms": round(statistics.median(full_ms), 2), "bytes_full_map": int(statistics.mean(full_bytes)),
            "json_map_ms": round(statistics.median(json_ms), 2),
            "json_bytes_per_map_update": int(statistics.mean(json_bytes)), "map_updates": len(maps) - 1}


def cpu_seconds(pid):
    with open("/proc/%d/stat" % pid) as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def ocu_pid():
    out = subprocess.run(["pgrep", "-f", "ocu_node.py"], capture_output=True, text=True).stdout.split()
    pids = [int(p) for p in out if int(p) != os.getpid()]
    return pids[0] if pids else None


def live_worker(port, token, seconds, commands, out_path):
    """Runs with ROS_MASTER_URI on the bench's own master."""
    import rospy
    from geometry_msgs.msg import Twist

    from nifti_msgs.msg import OperatorTurn, Plan
    from nifti_ocu.browser import OcuBrowser

    rospy.init_node("ocu_bench", disable_signals=True)
    events = {"plans": {}, "turns": [], "zero": []}
    lock = threading.Lock()

    def on_plan(m):
        with lock:
            events["plans"].setdefault(m.plan_id, (time.time(), m.task.task))

    def on_turn(m):
        with lock:
            events["turns"].append((time.time(), m.text))

    def on_cmd(m):
        if m.linear.x == 0.0 and m.angular.z == 0.0:
            with lock:
                events["zero"].append(time.time())

    rospy.Subscriber("/planner/plan", Plan, on_plan)
    rospy.Subscriber("/dialogue/operator", OperatorTurn, on_turn)
    rospy.Subscriber("/cmd_vel", Twist, on_cmd)
    figures = {}
    with OcuBrowser("http://127.0.0.1:%d/" % port, token, connect_timeout=120) as browser:
        browser.wait_for("window.ocu.stats.tiles > 0 && window.ocu.state.pose && window.ocu.stats.camera_frames > 0",
                         120, "no map, pose and camera on the page")
        time.sleep(5.0)
        pid = ocu_pid()
        frames0, cpu0, t0 = browser.evaluate("window.ocu.stats.camera_frames"), cpu_seconds(pid), time.time()
        time.sleep(seconds)
        frames1, cpu1, t1 = browser.evaluate("window.ocu.stats.camera_frames"), cpu_seconds(pid), time.time()
        figures["camera_fps"] = round((frames1 - frames0) / (t1 - t0), 2)
        figures["idle_cpu_percent"] = round(100.0 * (cpu1 - cpu0) / (t1 - t0), 1)
        latencies, turn_latencies, stops = [], [], []
        for _ in range(commands):
            with lock:
                known = set(events["plans"])
            browser.page.click("#btn-explore")
            sent = browser.evaluate("window.ocu.sent.filter(m => m.type === 'button').slice(-1)[0].t") / 1000.0

            def new_plan():
                with lock:
                    return next((t for i, (t, task) in events["plans"].items() if i not in known and task == "explore"), None)
            deadline = time.time() + 30
            while new_plan() is None and time.time() < deadline:
                time.sleep(0.01)
            accepted = new_plan()
            with lock:
                turn = next((t for t, text in events["turns"] if t >= sent and text.startswith("explore")), None)
            if accepted is not None:
                latencies.append((accepted - sent) * 1000.0)
            if turn is not None:
                turn_latencies.append((turn - sent) * 1000.0)
            time.sleep(4.0)
            browser.page.click("#btn-stop")
            stop_sent = browser.evaluate("window.ocu.sent.filter(m => m.type === 'button').slice(-1)[0].t") / 1000.0
            time.sleep(3.0)
            with lock:
                zero = next((t for t in events["zero"] if t >= stop_sent), None)
            if zero is not None:
                stops.append((zero - stop_sent) * 1000.0)
            time.sleep(2.0)
        figures["command_latency_ms"] = round(statistics.median(latencies), 1) if latencies else None
        figures["command_latency_max_ms"] = round(max(latencies), 1) if latencies else None
        figures["operator_turn_ms"] = round(statistics.median(turn_latencies), 1) if turn_latencies else None
        figures["stop_latency_ms"] = round(statistics.median(stops), 1) if stops else None
        figures["commands"] = len(latencies)
        figures["page_errors"] = len(browser.console_errors)
    with open(out_path, "w") as f:
        json.dump(figures, f)


def live_figures(world, seconds, commands):
    port, master = free_port(), free_port()
    token = "bench-%d" % os.getpid()
    workdir = Path(tempfile.mkdtemp(prefix="ocu_bench_"))
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % master, ROS_HOME=str(workdir / "ros_home"))
    with open(workdir / "launch.log", "w") as log:
        launch = start_launch(["-p", str(master), str(ROOT / "launch" / "demo.launch"), "world:=" + world,
                               "ocu_port:=%d" % port, "ocu_token:=" + token], env, log)
        try:
            out = workdir / "live.json"
            subprocess.run([sys.executable, __file__, "--worker", str(port), token, str(seconds), str(commands), str(out)],
                           env=env, check=True, timeout=900)
            return json.loads(out.read_text())
        finally:
            stop_launch(launch)


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--worker":
        port, token, seconds, commands, out = sys.argv[2:7]
        live_worker(int(port), token, float(seconds), int(commands), out)
        return
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--json")
    ap.add_argument("--no-live", action="store_true", help="only the map encoding (no ROS, no browser)")
    ap.add_argument("--world", default="tunnel_accident")
    ap.add_argument("--seconds", type=float, default=20.0, help="wall seconds of camera and idle CPU measurement")
    ap.add_argument("--commands", type=int, default=5, help="Explore / Stop clicks timed")
    args = ap.parse_args()
    figures = map_figures()
    print(json.dumps(figures, indent=2))
    if not args.no_live:
        live = live_figures(args.world, args.seconds, args.commands)
        print(json.dumps(live, indent=2))
        figures.update(live)
    if args.json:
        Path(args.json).write_text(json.dumps(figures, indent=2) + "\n")


if __name__ == "__main__":
    main()
