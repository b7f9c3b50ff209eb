"""One line that sums a mission report up; `python -m nifti_mission.summary report.json` prints it and exits 0
when the mission was completed, 1 otherwise."""
import json
import sys

__all__ = ["summary_line"]


def summary_line(f) -> str:
    def num(key, fmt):
        return fmt % f[key] if f.get(key) is not None else "-"
    return ("mission %s: objects %d/%d found, %d false, error max %s m; reports %d (%d repeated); coverage %s "
            "(95%% at %s s); path %s m; collisions %d; plans %d (%d succeeded, %d re-plans); %s s simulated at %sx "
            "real time; %s" % (
                "completed" if f["mission_completed"] else "NOT completed", f["objects_found"], f["objects_true"],
                f["objects_false"], num("object_error_max_m", "%.2f"), f["reports_spoken"], f["reports_repeated"],
                num("coverage_fraction", "%.3f"), num("time_to_95_s", "%.0f"), num("path_length_m", "%.0f"),
                f["collisions"], f["plans_posted"], f["plans_succeeded"], f["replans"], num("sim_time_s", "%.0f"),
                num("realtime_factor", "%.2f"), f.get("end_reason", "")))


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        print("usage: python -m nifti_mission.summary REPORT_DIR/report.json", file=sys.stderr)
        return 2
    with open(argv[0]) as f:
        figures = json.load(f)
    print(summary_line(figures))
    return 0 if figures.get("mission_completed") else 1


if __name__ == "__main__":
    sys.exit(main())
