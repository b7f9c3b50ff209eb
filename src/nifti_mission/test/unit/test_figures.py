import math

import pytest

from nifti_mission.figures import (FoundObject, TrueObject, ate_series, coverage_series, match_objects, path_length,
                                   plan_figures, report_figures, summary_objects, time_to_fraction, to_start_frame)


def test_objects_match_one_to_one_by_type_within_a_metre():
    truth = [TrueObject("car_1", "car", "red", 0.0, 0.0), TrueObject("car_2", "car", "blue", 10.0, 0.0),
             TrueObject("container_1", "container", "green", 5.0, 5.0)]
    found = [FoundObject("car_1", "car", "red", 0.3, 0.4), FoundObject("car_9", "car", "red", 0.1, 0.0),
             FoundObject("car_3", "car", "blue", 5.0, 5.2), FoundObject("container_4", "container", "", 5.5, 5.0)]
    matched, false, missed = match_objects(found, truth)
    assert matched == {"car_9": ("car_1", pytest.approx(0.1)), "container_4": ("container_1", pytest.approx(0.5))}
    assert false == ["car_1", "car_3"]         # a duplicate of car_1, and a car where only a container stands
    assert missed == ["car_2"]
    s = summary_objects(found, truth)
    assert (s["objects_true"], s["objects_found"], s["objects_false"]) == (3, 2, 2)
    assert s["object_error_max_m"] == pytest.approx(0.5) and s["object_error_mean_m"] == pytest.approx(0.3)


def test_no_objects_found():
    s = summary_objects([], [TrueObject("car_1", "car", "red", 0.0, 0.0)])
    assert s["objects_found"] == 0 and s["object_error_max_m"] is None


def test_world_poses_move_into_the_start_frame():
    x, y = to_start_frame((2.0, 3.0, math.pi / 2), 2.0, 5.0)
    assert (x, y) == (pytest.approx(2.0), pytest.approx(0.0))


def test_coverage_path_and_trajectory_error():
    series = coverage_series([(0, 10.0), (5, 96.0), (9, 99.0)], 100.0)
    assert series[-1] == (9.0, 0.99) and time_to_fraction(series, 0.95) == 5.0 and time_to_fraction(series, 1) is None
    assert coverage_series([(3, 100.4)], 100.0) == [(3.0, 1.0)]
    with pytest.raises(ValueError):
        coverage_series([], 0.0)
    assert path_length([(0, 0, 0), (1, 1, 0), (2, 2, 0), (3, 30, 0), (4, 31, 0)]) == pytest.approx(3.0)  # no jump
    ate = ate_series([(0.5, 0.5, 0.1), (1.0, 1.0, 0.0), (9.0, 0.0, 0.0)], [(0, 0, 0), (1, 1, 0)])
    assert ate == [(0.5, pytest.approx(0.1)), (1.0, 0.0)]


def test_reports_count_repeats_but_not_corrections():
    turns = [(1, "found car car_1"), (2, "task explore"), (3, "found car car_1"), (4, "corrected car car_1"),
             (5, "found container container_1"), (6, "")]
    spoken, repeated, first = report_figures(turns)
    assert (spoken, repeated) == (4, 1) and first == {"car_1": 1.0, "container_1": 5.0}


def test_plan_figures():
    plans = {1: ("cancelled", ""), 2: ("succeeded", "re-planned after: blocked; re-planned after: blocked"),
             3: ("succeeded", "")}
    assert plan_figures(plans) == {"plans_posted": 3, "plans_succeeded": 2, "replans": 2}
