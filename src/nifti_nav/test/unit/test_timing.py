import threading

import pytest

from nifti_nav.timing import Timings


def test_timings_summarise_per_name():
    timings = Timings()
    assert str(timings) == "nothing timed" and timings.summary() == {}
    for seconds in (0.010, 0.030, 0.020):
        timings.add("costmap", seconds)
    timings.add("plan", 0.5)
    summary = timings.summary()
    assert list(summary) == ["costmap", "plan"]
    assert summary["costmap"]["count"] == 3
    assert summary["costmap"]["mean_ms"] == pytest.approx(20.0)
    assert summary["costmap"]["max_ms"] == pytest.approx(30.0)
    assert summary["costmap"]["last_ms"] == pytest.approx(20.0)
    assert ("plan_max_ms", pytest.approx(500.0)) in timings.flat()
    assert str(timings).startswith("costmap 20.0 ms mean, 30.0 max (3)")


def test_timings_count_every_add_from_many_threads():
    timings = Timings()
    threads = [threading.Thread(target=lambda: [timings.add("plan", 0.001) for _ in range(1000)]) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert timings.summary()["plan"]["count"] == 4000
