import json

import numpy as np

from nifti_mission.figures import FoundObject, TrueObject
from nifti_mission.report import MissionRecord, write_report


def test_report_files_hold_the_figures_and_embed_their_media(tmp_path):
    wav = tmp_path / "audio" / "r.wav"
    wav.parent.mkdir()
    wav.write_bytes(b"RIFF....WAVEfmt ")
    grid = np.full((40, 60), -1, dtype=np.int8)
    grid[5:35, 5:55] = 0
    grid[5, 5:55] = 100
    labels = np.full(grid.shape, -1, dtype=np.int32)
    labels[6:35, 5:30], labels[6:35, 30:55] = 0, 1
    record = MissionRecord(
        world="tiny", start_pose=(1.0, 1.0, 0.0), reachable_m2=3.0, sim_time_s=100.0, wall_time_s=25.0,
        completed=True, end_reason="the operator script is done",
        coverage_samples=[(0.0, 0.5), (50.0, 2.9), (100.0, 2.95)],
        truth_path=[(0.0, 1.0, 1.0), (50.0, 2.0, 1.0), (100.0, 3.0, 1.0)],
        slam_path=[(0.0, 0.0, 0.0), (50.0, 1.05, 0.0), (100.0, 2.0, 0.1)],
        map_grid=grid, map_resolution=0.1, map_origin=(-0.5, -0.5), region_labels=labels,
        graph_nodes=[(0, 0.8, 1.5), (1, 3.3, 1.5)], graph_edges=[(0, 1)],
        objects_true=[TrueObject("car_1", "car", "red", 3.0, 2.0)],
        objects_found=[FoundObject("car_1", "car", "red", 2.2, 1.0, 40.0)],
        plans={1: {"task": "explore", "arguments": [], "status": "succeeded", "reason": "", "t": 1.0,
                   "steps": [{"action": "explore", "arguments": [], "status": "succeeded", "reason": ""}]}},
        dialogue=[(1.0, "operator", "explore the area", "task explore"), (1.2, "robot", "I will explore.", ""),
                  (40.0, "robot", "I found a red car <b>.", "found car car_1")],
        audio=[(40.0, "I found a red car.", str(wav))], cpu_s={"/nav": 12.0, "/nifti_slam": 4.0}, collisions=0)
    figures = write_report(record, tmp_path / "out")
    stored = json.loads((tmp_path / "out" / "report.json").read_text())
    assert stored == figures
    assert figures["mission_completed"] is True and figures["objects_found"] == 1 and figures["objects_false"] == 0
    assert abs(figures["object_error_max_m"] - 0.2) < 1e-9      # car_1 at (2, 1) in the start frame
    assert figures["reports_spoken"] == 1 and figures["reports_repeated"] == 0
    assert abs(figures["coverage_fraction"] - 2.95 / 3.0) < 1e-9 and figures["time_to_95_s"] == 50.0
    assert figures["path_length_m"] == 2.0 and figures["realtime_factor"] == 4.0 and figures["plans_posted"] == 1
    assert figures["ate_rms_m"] > 0 and figures["cpu_s_nav"] == 12.0
    page = (tmp_path / "out" / "report.html").read_text()
    assert page.count("data:image/png;base64,") == 3 and "data:audio/wav;base64," in page
    assert "&lt;b&gt;" in page and "<b>." not in page          # text from the mission is escaped
    assert "src=\"http" not in page                              # nothing fetched from outside
