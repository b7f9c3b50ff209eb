from nifti_planner.knowledge import region_at

# 4 x 3 label map, 0.5 m cells, origin (-1, 0): row 0 is y in [0, 0.5).
LABELS = (1, 1, 0, 2,
          1, 0, 0, 2,
          0, 0, 0, 2)


def at(x, y, search_cells=0):
    return region_at(LABELS, 4, 3, 0.5, (-1.0, 0.0), x, y, search_cells)


def test_region_at_reads_the_cell_under_the_point():
    assert at(-0.9, 0.1) == 1
    assert at(0.6, 1.2) == 2
    assert at(0.2, 0.7) == 0


def test_region_at_is_zero_off_the_map():
    assert at(-1.1, 0.1) == 0
    assert at(0.0, 1.6) == 0
    assert at(0.0, -0.01, search_cells=5) == 0


def test_region_at_takes_the_most_common_region_nearby_when_searching():
    assert at(-0.4, 1.2, search_cells=1) == 1  # (row 2, col 1): neighbours hold one 1 and no 2
    assert at(0.2, 1.2, search_cells=1) == 2   # (row 2, col 2): two 2s beside it
    assert at(0.2, 1.2, search_cells=0) == 0
