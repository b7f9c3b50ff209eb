#!/usr/bin/env python3
"""rostest node: waits for the mission report of mission_sim.test and checks its figures and files."""
import json
import time
import unittest
from pathlib import Path

import rospy
import rostest


class MissionCheck(unittest.TestCase):
    def test_the_mission_runs_from_the_script_to_the_report(self):
        report = Path(rospy.get_param("~report_dir"))
        started, deadline = time.time(), time.monotonic() + 840.0

        def fresh():  # not one an earlier run left in the folder
            path = report / "report.json"
            return path.exists() and path.stat().st_mtime >= started

        while not fresh():
            self.assertLess(time.monotonic(), deadline, "no report.json in %s" % report)
            time.sleep(1.0)
        f = json.loads((report / "report.json").read_text())
        summary = json.dumps(f, sort_keys=True)
        self.assertTrue(f["mission_completed"], summary)
        self.assertEqual((f["objects_true"], f["objects_found"], f["objects_false"]), (1, 1, 0), summary)
        self.assertLess(f["object_error_max_m"], 0.5, summary)
        self.assertGreaterEqual(f["reports_spoken"], 1, summary)
        self.assertEqual(f["reports_repeated"], 0, summary)
        self.assertGreaterEqual(f["coverage_fraction"], 0.9, summary)
        self.assertEqual(f["collisions"], 0, summary)
        self.assertGreaterEqual(f["plans_posted"], 3, summary)   # explore, behind the car, ..., back to the start
        self.assertLess(f["ate_rms_m"], 0.3, summary)
        page = (report / "report.html").read_text()
        self.assertIn("data:image/png;base64,", page)
        self.assertIn("data:audio/wav;base64,", page)        # the car report, as spoken
        self.assertTrue(list(report.glob("mission.bag*")), "no mission.bag in %s" % report)


if __name__ == "__main__":
    rospy.init_node("mission_check")
    rostest.rosrun("nifti_mission", "mission_check", MissionCheck)
