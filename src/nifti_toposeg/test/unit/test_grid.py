"""Down-sampling spec and metric tests."""
import numpy as np
import pytest

from nifti_toposeg import SegmentationParams, downsample, updated_nodes
from nifti_toposeg.metrics import precision_recall


def test_downsample_counts_centres_and_free_flags():
    grid = np.full((5, 7), -1, np.int8)
    grid[0:2, 0:2] = 0          # node (0, 0): all free
    grid[0:2, 2:4] = [[0, 100], [70, 10]]  # node (0, 1): 2 free of 4, 1 occupied (>= 65), value 70 occupied
    p = SegmentationParams(node_size=0.1, min_free_fraction=0.5)
    ng = downsample(grid, 0.05, (1.0, 2.0), p)
    assert ng.block == 2 and ng.shape == (3, 4)
    assert ng.free_count[0, 0] == 4 and ng.free[0, 0]
    assert ng.free_count[0, 1] == 2 and ng.occupied_count[0, 1] == 2 and ng.free[0, 1]
    assert ng.unknown_count[2, 3] == 1 and ng.cell_count[2, 3] == 1  # clipped corner node
    assert not ng.free[1, 0]
    assert ng.centre_x[0, 0] == pytest.approx(1.0 + 0.05) and ng.centre_y[0, 0] == pytest.approx(2.0 + 0.05)
    assert ng.centre_x[2, 3] == pytest.approx(1.0 + 6.5 * 0.05) and ng.centre_y[2, 3] == pytest.approx(2.0 + 4.5 * 0.05)


def test_updated_nodes_flags_changes_only():
    p = SegmentationParams(node_size=0.1)
    grid = np.zeros((6, 6), np.int8)
    a = downsample(grid, 0.05, (0, 0), p)
    grid[5, 5] = 100
    b = downsample(grid, 0.05, (0, 0), p)
    upd = updated_nodes(b, a)
    assert upd.sum() == 1 and upd[2, 2]
    assert updated_nodes(b, None).all()


def test_precision_recall_definitions():
    gt = np.zeros((40, 40), int)
    gt[:, :20] = 1
    gt[:, 20:] = 2
    perfect = precision_recall(gt, gt)
    assert perfect["precision_micro"] == 1.0 and perfect["recall_macro"] == 1.0
    one = precision_recall((gt > 0).astype(int), gt)
    assert one["recall_micro"] == 1.0 and one["precision_micro"] == pytest.approx(0.5)
    tiny = gt.copy()
    tiny[0:5, 0:5] = 3  # 25 px segment: dropped
    assert precision_recall(tiny, gt)["segments"] == 2
