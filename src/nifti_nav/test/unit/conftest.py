import numpy as np
import pytest


@pytest.fixture
def free_grid():
    """Returns a function making an all-free int8 grid of (rows, cols)."""

    def make(rows, cols):
        return np.zeros((rows, cols), dtype=np.int8)

    return make
