#!/usr/bin/env python3
"""SLAM accuracy and speed on the MIT CSAIL log (Kummerle et al. 2009 relations), on one core.

    source devel/setup.bash && .venv/bin/python tests/bench/slam_csail.py [--fractions 0.25,0.5,1] [--json PATH]
        [--tool PATH] [option=value ...]

Runs devel/lib/nifti_slam/carmen_slam (the same core as the node) on growing prefixes of the log and scores
each with the relations inside it. Flat JSON keys are those of the full log; per prefix they carry a suffix
"_<percent>pct". Baselines in the same run: raw odometry's error. Published: GMapping 0.049 +- 0.049 m,
graph SLAM 0.004 +- 0.009 m. Targets: error at or below GMapping's, >= 10x faster than real time
(realtime_factor: wall clock; cpu_realtime_factor: the process's CPU time, which load on the machine does not
distort).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT.parent / "shared" / "data" / "slam"
sys.path.insert(0, str(ROOT / "src" / "nifti_slam" / "src"))
from nifti_slam.metrics import load_relations, load_trajectory, relation_error_summary  # noqa: E402


def flaser_lines(log):
    with open(log) as f:
        return [line for line in f if line.startswith("FLASER")]


def stamp_of(line):
    fields = line.split()
    return float(fields[int(fields[1]) + 8])


def odometry_trajectory(lines, path):
    with open(path, "w") as f:
        for line in lines:
            fields = line.split()
            n = int(fields[1])
            f.write("%.5f %s %s %s\n" % (float(fields[n + 8]), fields[n + 5], fields[n + 6], fields[n + 7]))


def run_prefix(tool, lines, relations, fraction, workdir, extra):
    count = max(2, int(round(len(lines) * fraction)))
    prefix = lines[:count]
    log = workdir / ("prefix_%d.clf" % count)
    log.write_text("".join(prefix))
    out = workdir / ("trajectory_%d.txt" % count)
    result = subprocess.run(["taskset", "-c", "0", str(tool), str(log), str(out)] + extra,
                            capture_output=True, text=True, check=True)
    figures = dict(zip(*[iter(result.stdout.split("\n")[-2].split())] * 2))
    end = stamp_of(prefix[-1])
    inside = [r for r in relations if float(r[0]) <= end and float(r[1]) <= end]
    summary = relation_error_summary(load_trajectory(out), inside)
    odom = workdir / "odometry.txt"
    odometry_trajectory(prefix, odom)
    baseline = relation_error_summary(load_trajectory(odom), inside)
    summary.update({
        "realtime_factor": float(figures["realtime_factor"]),
        "cpu_realtime_factor": float(figures["cpu_realtime_factor"]),
        "processing_s": float(figures["processing_s"]),
        "log_s": float(figures["log_s"]),
        "filter_updates": int(figures["updates"]),
        "odometry_trans_err_mean_m": baseline["trans_err_mean_m"],
        "odometry_rot_err_mean_deg": baseline["rot_err_mean_deg"],
    })
    return summary


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--fractions", default="0.25,0.5,1.0")
    parser.add_argument("--json", type=Path)
    parser.add_argument("--tool", type=Path, default=ROOT / "devel" / "lib" / "nifti_slam" / "carmen_slam",
                        help="the carmen_slam binary (default: this workspace's devel space)")
    parser.add_argument("options", nargs="*", help="SLAM options as name=value (see carmen_slam)")
    args = parser.parse_args()
    tool = args.tool
    if not tool.exists() or not (DATA / "mit-csail.clf").exists():
        print("slam_csail: needs a built workspace (%s) and ../shared/data/slam" % tool, file=sys.stderr)
        return 1
    lines = flaser_lines(DATA / "mit-csail.clf")
    relations = load_relations(DATA / "mit-csail.relations")
    figures = {}
    with tempfile.TemporaryDirectory() as tmp:
        for fraction in sorted(float(f) for f in args.fractions.split(",")):
            summary = run_prefix(tool, lines, relations, fraction, Path(tmp), args.options)
            print("%5.0f%% of the log (%6.1f s, %4d relations): %.4f +- %.4f m, %.2f +- %.2f deg, %.1fx real time"
                  " (%.1fx in CPU time; odometry alone: %.3f m)" % (
                      100 * fraction, summary["log_s"], summary["relations"], summary["trans_err_mean_m"],
                      summary["trans_err_std_m"], summary["rot_err_mean_deg"], summary["rot_err_std_deg"],
                      summary["realtime_factor"], summary["cpu_realtime_factor"],
                      summary["odometry_trans_err_mean_m"]))
            suffix = "" if fraction == 1.0 else "_%dpct" % round(100 * fraction)
            figures.update({key + suffix: value for key, value in summary.items()})
    print("published: GMapping 0.049 +- 0.049 m, graph SLAM 0.004 +- 0.009 m")
    if args.json:
        args.json.write_text(json.dumps(figures, indent=2, sort_keys=True) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
