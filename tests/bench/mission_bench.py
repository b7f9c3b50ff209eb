#!/usr/bin/env python3
"""The mission, end to end, in each world: launch/mission.launch (the whole stack, the default operator script,
the evaluator) on a ROS master of its own; the mission report's figures per world.

    .venv/bin/python tests/bench/mission_bench.py [--worlds tunnel_accident,office_rescue] [--rate 0]
        [--duration 2400] [--json F] [--workdir /tmp/mission_bench]

Each world's report (report.json, report.html, the spoken reports' WAVs; no bag) stays under
WORKDIR/<world>/. The JSON nests report.json's keys by world label and adds `all_completed`. A world is a
shipped name, a world.yaml path, or a generated world of make_worlds.py (e.g. large_yard, written under
WORKDIR).
"""
import argparse
import json
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(Path(__file__).resolve().parent))
from explore_bench import generated_world, world_label  # noqa: E402
from private_master import free_port, start_launch, stop_launch  # noqa: E402

from nifti_mission.summary import summary_line  # noqa: E402


def run_mission(world, rate, duration, workdir):
    """The report.json of one mission (None when the launch wrote none), after the launch has ended."""
    label = world_label(world)
    report = workdir / label
    report.mkdir(parents=True, exist_ok=True)
    (report / "report.json").unlink(missing_ok=True)
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_HOME=str(workdir / "ros_home"))
    with open(workdir / ("%s_launch.log" % label), "w") as log:
        launch = start_launch(["-p", str(port), str(ROOT / "launch" / "mission.launch"), "world:=" + world,
                               "rate:=%g" % rate, "report:=" + str(report), "duration:=%g" % duration,
                               "bag:=false", "ocu_port:=%d" % free_port()], env, log)
        # The launch ends with the report (the evaluator is required); the wall bound only guards a hang.
        deadline = time.monotonic() + duration / max(rate, 0.5) * 3 + 600
        try:
            while launch.poll() is None and time.monotonic() < deadline:
                time.sleep(2.0)
        finally:
            if launch.poll() is None:
                stop_launch(launch)
    path = report / "report.json"
    return json.loads(path.read_text()) if path.exists() else None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--worlds", default="tunnel_accident,office_rescue")
    ap.add_argument("--rate", type=float, default=0.0, help="simulated s per wall s; 0: synchronous")
    ap.add_argument("--duration", type=float, default=2400.0, help="simulated s at most per mission")
    ap.add_argument("--json")
    ap.add_argument("--workdir", default="/tmp/mission_bench")
    args = ap.parse_args()
    workdir = Path(args.workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    results = {}
    for name in args.worlds.split(","):
        world = generated_world(name, workdir) or name
        label = world_label(world)
        figures = run_mission(world, args.rate, args.duration, workdir)
        results[label] = figures or {"mission_completed": False, "end_reason": "no report written"}
        print("%-16s %s" % (label, summary_line(figures) if figures else "no report written (see the launch log)"),
              flush=True)
    results["all_completed"] = all(r.get("mission_completed") for r in results.values())
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1, sort_keys=True) + "\n")
    return 0 if results["all_completed"] else 1


if __name__ == "__main__":
    sys.exit(main())
