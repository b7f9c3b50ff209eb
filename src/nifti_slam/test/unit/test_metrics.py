import math

import numpy as np
import pytest

from nifti_slam.metrics import (absolute_trajectory_error, compose, inverse, load_relations, load_trajectory,
                                relation_error_summary, relation_errors)


def test_perfect_trajectory_has_zero_relation_error():
    trajectory = {"1.00000": (0.0, 0.0, 0.0), "2.00000": (1.0, 0.0, math.pi / 2), "3.00000": (1.0, 1.0, math.pi)}
    relations = [("1.00000", "2.00000", (1.0, 0.0, math.pi / 2)), ("2.00000", "3.00000", (1.0, 0.0, math.pi / 2))]
    trans, rot = relation_errors(trajectory, relations)
    np.testing.assert_allclose(trans, 0.0, atol=1e-12)
    np.testing.assert_allclose(rot, 0.0, atol=1e-12)


def test_errors_are_measured_in_the_reference_frame():
    # The estimate overshoots a 1 m forward relation by 0.1 m and turns 2 degrees too far.
    trajectory = {"1.00000": (5.0, 5.0, 1.0), "2.00000": compose((5.0, 5.0, 1.0), (1.1, 0.0, math.radians(2)))}
    summary = relation_error_summary(trajectory, [("1.00000", "2.00000", (1.0, 0.0, 0.0))])
    assert summary["trans_err_mean_m"] == pytest.approx(0.1)
    assert summary["rot_err_mean_deg"] == pytest.approx(2.0)
    assert summary["trans_err_std_m"] == 0.0


def test_missing_stamp_is_named():
    with pytest.raises(KeyError, match="9.00000"):
        relation_errors({"1.00000": (0, 0, 0)}, [("1.00000", "9.00000", (0, 0, 0))])


def test_file_formats(tmp_path):
    (tmp_path / "t.txt").write_text("1134864629.895182 1 2 0.5\n")
    (tmp_path / "r.txt").write_text("1.00000 2.00000 0.3 0.0 0 0 0 0.2\nbad line\n")
    assert load_trajectory(tmp_path / "t.txt") == {"1134864629.89518": (1.0, 2.0, 0.5)}
    with pytest.raises(ValueError, match="r.txt:2"):
        load_relations(tmp_path / "r.txt")


def test_ate_is_invariant_to_a_rigid_motion_of_the_estimate():
    rng = np.random.default_rng(0)
    truth = rng.uniform(-10, 10, (50, 2))
    c, s = math.cos(0.7), math.sin(0.7)
    moved = truth @ np.array([[c, -s], [s, c]]).T + [3.0, -2.0]
    assert absolute_trajectory_error(moved, truth) == pytest.approx(0.0, abs=1e-9)
    noisy = moved + rng.normal(0, 0.1, moved.shape)
    assert 0.05 < absolute_trajectory_error(noisy, truth) < 0.15
    assert inverse(compose((1, 2, 0.3), (0, 0, 0)))[2] == pytest.approx(-0.3)
