"""The mission report (ROS-free): report.json (flat figures) and a self-contained report.html from a
mission record (what the evaluator recorded; `MissionRecord`).

The HTML embeds its images (PNG) and the robot's spoken reports (WAV) as data URIs, so that it reads offline
and can be mailed as one file.
"""
import base64
import html
import io
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional

import numpy as np

from .figures import (FoundObject, TrueObject, ate_series, coverage_series, path_length, plan_figures,
                      report_figures, summary_objects, time_to_fraction, to_start_frame)

__all__ = ["MissionRecord", "figures_of", "write_report"]


@dataclass
class MissionRecord:
    world: str
    start_pose: tuple                        # robot start (x, y, yaw) in the world frame
    reachable_m2: float
    sim_time_s: float = 0.0
    wall_time_s: float = 0.0
    completed: bool = False
    end_reason: str = ""
    coverage_samples: list = field(default_factory=list)   # [(t, known free m^2)]
    truth_path: list = field(default_factory=list)         # [(t, x, y)] world frame
    slam_path: list = field(default_factory=list)          # [(t, x, y)] map frame
    map_grid: Optional[np.ndarray] = None                  # int8 rows x cols (row 0 = y origin)
    map_resolution: float = 0.05
    map_origin: tuple = (0.0, 0.0)
    region_labels: Optional[np.ndarray] = None             # int32, same shape as the map, -1 = none
    graph_nodes: list = field(default_factory=list)        # [(id, x, y)]
    graph_edges: list = field(default_factory=list)        # [(from id, to id)]
    objects_true: List[TrueObject] = field(default_factory=list)   # world frame
    objects_found: List[FoundObject] = field(default_factory=list)  # map frame
    plans: Dict[int, dict] = field(default_factory=dict)  # id -> {task, arguments, status, reason, steps, t}
    dialogue: list = field(default_factory=list)          # [(t, speaker "operator"|"robot", text, interpretation)]
    audio: list = field(default_factory=list)             # [(t, text, path of the WAV)]
    cpu_s: Dict[str, float] = field(default_factory=dict)
    collisions: int = 0

    def truth_in_map(self):
        return [TrueObject(o.id, o.type, o.color, *to_start_frame(self.start_pose, o.x, o.y))
                for o in self.objects_true]

    def truth_path_in_map(self):
        return [(t, *to_start_frame(self.start_pose, x, y)) for t, x, y in self.truth_path]


def figures_of(record: MissionRecord) -> dict:
    """The flat keys of report.json."""
    coverage = coverage_series(record.coverage_samples, record.reachable_m2)
    ate = ate_series(record.slam_path, record.truth_path_in_map())
    robot = [(t, interp) for t, speaker, _, interp in record.dialogue if speaker == "robot"]
    spoken, repeated, _ = report_figures(robot)
    plans = plan_figures({pid: (p["status"], p.get("reason", "")) for pid, p in record.plans.items()})
    figures = {"mission_completed": bool(record.completed), "end_reason": record.end_reason}
    figures.update(summary_objects(record.objects_found, record.truth_in_map()))
    figures.update({
        "reports_spoken": spoken, "reports_repeated": repeated,
        "coverage_fraction": coverage[-1][1] if coverage else 0.0,
        "time_to_95_s": time_to_fraction(coverage, 0.95),
        "path_length_m": path_length(record.truth_path),
        "collisions": int(record.collisions),
        "ate_rms_m": float(math.sqrt(np.mean([e * e for _, e in ate]))) if ate else None,
    })
    figures.update(plans)
    figures.update({"sim_time_s": record.sim_time_s, "wall_time_s": record.wall_time_s,
                    "realtime_factor": record.sim_time_s / record.wall_time_s if record.wall_time_s > 0 else None})
    figures.update({"cpu_s_" + name.strip("/").replace("/", "_"): s for name, s in sorted(record.cpu_s.items())})
    return figures


# --- drawing -------------------------------------------------------------------------------------------------
def _png(fig) -> str:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110, bbox_inches="tight")
    return "data:image/png;base64," + base64.b64encode(buffer.getvalue()).decode("ascii")


def _map_figure(record, plt):
    fig, ax = plt.subplots(figsize=(9, 7))
    if record.map_grid is not None:
        grid = record.map_grid
        image = np.full(grid.shape + (3,), 0.75)
        image[(grid >= 0) & (grid < 50)] = 1.0
        image[grid >= 50] = 0.1
        if record.region_labels is not None and record.region_labels.shape == grid.shape:
            labels = record.region_labels
            free = (labels >= 0) & (grid >= 0) & (grid < 50)
            palette = plt.get_cmap("tab20")
            image[free] = 0.55 * image[free] + 0.45 * np.asarray([palette(int(v) % 20)[:3] for v in labels[free]])
        h, w = grid.shape
        ox, oy = record.map_origin
        ax.imshow(image, origin="lower", extent=(ox, ox + w * record.map_resolution, oy, oy + h * record.map_resolution))
    nodes = {nid: (x, y) for nid, x, y in record.graph_nodes}
    for a, b in record.graph_edges:
        if a in nodes and b in nodes:
            ax.plot([nodes[a][0], nodes[b][0]], [nodes[a][1], nodes[b][1]], color="#555", lw=0.8)
    for nid, (x, y) in nodes.items():
        ax.plot(x, y, "o", color="#333", ms=3)
        ax.annotate(str(nid), (x, y), fontsize=6, color="#222", xytext=(2, 2), textcoords="offset points")
    if record.truth_path:
        path = np.asarray([(x, y) for _, x, y in record.truth_path_in_map()])
        ax.plot(path[:, 0], path[:, 1], color="#1f77b4", lw=1.0, label="robot path (ground truth)")
    for o in record.truth_in_map():
        ax.plot(o.x, o.y, "s", mfc="none", mec="black", ms=12, mew=1.5)
        ax.annotate("%s (true)" % o.id, (o.x, o.y), fontsize=7, xytext=(6, -10), textcoords="offset points")
    for o in record.objects_found:
        ax.plot(o.x, o.y, "x", color="crimson", ms=10, mew=2)
        ax.annotate(o.id, (o.x, o.y), fontsize=7, color="crimson", xytext=(6, 4), textcoords="offset points")
    ax.plot([], [], "s", mfc="none", mec="black", label="true objects")
    ax.plot([], [], "x", color="crimson", label="objects found")
    ax.set_xlabel("x [m] (map)")
    ax.set_ylabel("y [m] (map)")
    ax.set_aspect("equal")
    ax.legend(loc="upper right", fontsize=7)
    ax.set_title("SLAM map, regions, graph, path and objects")
    return fig


def _series_figure(plt, series, title, ylabel, hline=None):
    fig, ax = plt.subplots(figsize=(7, 3))
    if series:
        t, v = zip(*series)
        ax.plot(t, v)
    if hline is not None:
        ax.axhline(hline, color="grey", ls=":")
    ax.set_xlabel("mission time [s]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    return fig


def _wav_uri(path) -> Optional[str]:
    try:
        return "data:audio/wav;base64," + base64.b64encode(Path(path).read_bytes()).decode("ascii")
    except OSError:
        return None


def _table(rows, header):
    out = ["<table><tr>" + "".join("<th>%s</th>" % html.escape(h) for h in header) + "</tr>"]
    for row in rows:
        out.append("<tr>" + "".join("<td>%s</td>" % cell for cell in row) + "</tr>")
    return "\n".join(out + ["</table>"])


def _fmt(value):
    if value is None:
        return "-"
    if isinstance(value, float):
        return "%.3g" % value if abs(value) < 100 else "%.0f" % value
    return html.escape(str(value))


def render_html(record: MissionRecord, figures: dict) -> str:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    e = html.escape
    images = []
    for make in (lambda: _map_figure(record, plt),
                 lambda: _series_figure(plt, coverage_series(record.coverage_samples, record.reachable_m2),
                                        "Coverage of the reachable free area", "fraction", 0.95),
                 lambda: _series_figure(plt, ate_series(record.slam_path, record.truth_path_in_map()),
                                        "SLAM position error against ground truth", "error [m]")):
        fig = make()
        images.append(_png(fig))
        plt.close(fig)
    _, _, first = report_figures([(t, i) for t, s, _, i in record.dialogue if s == "robot"])
    found_rows = [(e(o.id), e(o.type), e(o.color) or "-", "%.2f, %.2f" % (o.x, o.y),
                   _fmt(first.get(o.id, o.found_s))) for o in record.objects_found]
    true_rows = [(e(o.id), e(o.type), e(o.color), "%.2f, %.2f" % (o.x, o.y)) for o in record.truth_in_map()]
    plan_rows = []
    for pid in sorted(record.plans):
        p = record.plans[pid]
        steps = "<br>".join(e("%s(%s): %s%s" % (s["action"], ", ".join(s["arguments"]), s["status"],
                                                 " (%s)" % s["reason"] if s.get("reason") else ""))
                            for s in p.get("steps", []))
        plan_rows.append((str(pid), _fmt(p.get("t")), e("%s(%s)" % (p["task"], ", ".join(p["arguments"]))),
                          steps, e(p["status"]), e(p.get("reason", ""))))
    dialogue_rows = [(_fmt(t), e(speaker), e(text), e(interp)) for t, speaker, text, interp in record.dialogue]
    audio_rows = []
    for t, text, path in record.audio:
        uri = _wav_uri(path)
        audio_rows.append((_fmt(t), e(text), '<audio controls src="%s"></audio>' % uri if uri else "(missing)"))
    key_rows = [(e(k), _fmt(v)) for k, v in figures.items()]
    cpu_rows = [(e(n), "%.1f" % s) for n, s in sorted(record.cpu_s.items(), key=lambda kv: -kv[1])]
    verdict = "completed" if record.completed else "not completed"
    return """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>Mission report: %(world)s</title>
<style>body{font-family:sans-serif;margin:2em;max-width:1100px}table{border-collapse:collapse;margin:1em 0}
td,th{border:1px solid #ccc;padding:3px 8px;font-size:13px;vertical-align:top;text-align:left}
th{background:#eee}img{max-width:100%%}.ok{color:#161}.bad{color:#a11}</style></head><body>
<h1>Mission report: %(world)s</h1>
<p class="%(cls)s"><b>Mission %(verdict)s</b>: %(reason)s. %(sim).0f s simulated in %(wall).0f s wall.</p>
<h2>Map</h2><img alt="map" src="%(map)s">
<h2>Objects</h2><h3>Found</h3>%(found)s<h3>Ground truth (map frame)</h3>%(true)s
<h2>Coverage</h2><img alt="coverage" src="%(coverage)s">
<h2>SLAM trajectory error</h2><img alt="trajectory error" src="%(ate)s">
<h2>Plans</h2>%(plans)s
<h2>Dialogue</h2>%(dialogue)s
<h2>Spoken reports</h2>%(audio)s
<h2>Compute</h2>%(cpu)s
<h2>Figures (report.json)</h2>%(keys)s
</body></html>
""" % {"world": e(record.world), "cls": "ok" if record.completed else "bad", "verdict": verdict,
       "reason": e(record.end_reason), "sim": record.sim_time_s, "wall": record.wall_time_s,
       "map": images[0], "coverage": images[1], "ate": images[2],
       "found": _table(found_rows, ("id", "type", "colour", "x, y [m]", "first reported [s]")),
       "true": _table(true_rows, ("id", "type", "colour", "x, y [m]")),
       "plans": _table(plan_rows, ("plan", "posted [s]", "task", "steps", "outcome", "reason")),
       "dialogue": _table(dialogue_rows, ("t [s]", "speaker", "text", "understood / reported")),
       "audio": _table(audio_rows, ("t [s]", "text", "WAV")),
       "cpu": _table(cpu_rows, ("node", "CPU s")),
       "keys": _table(key_rows, ("key", "value"))}


def write_report(record: MissionRecord, out_dir) -> dict:
    """Writes report.html, then report.json (its presence says the report is complete) under out_dir; returns
    the figures."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    figures = figures_of(record)
    (out / "report.html").write_text(render_html(record, figures), encoding="utf-8")
    partial = out / "report.json.partial"
    partial.write_text(json.dumps(figures, indent=1, sort_keys=True) + "\n")
    partial.replace(out / "report.json")
    return figures
