import pytest

from nifti_nav.freshness import CycleLag, Inbox, stale_input


def test_fresh_inputs_drive():
    assert stale_input(10.0, 9.9, 9.95, 0.5) == ""


def test_missing_or_old_inputs_say_why():
    assert stale_input(10.0, None, 9.9, 0.5) == "no scan yet"
    assert stale_input(10.0, 9.9, None, 0.5) == "no pose yet"
    assert stale_input(10.0, 9.2, 9.9, 0.5).startswith("the scan is 0.80 s old")
    assert stale_input(10.0, 9.9, 8.0, 0.5).startswith("the pose is 2.00 s old")


def test_cycle_lag_reports_late_cycles_once_per_interval():
    lag = CycleLag(0.1, every=10.0)
    assert lag.report(0.0) == ""
    for i in range(50):  # on time, and a little late: within a period
        lag.cycle(i * 0.1, i * 0.1 + 0.05)
    assert lag.report(11.0) == ""
    lag.cycle(11.0, 11.35)
    text = lag.report(15.0)
    assert "1 of 51 control cycles" in text and "0.35 s" in text
    lag.cycle(15.0, 15.5)
    lag.cycle(15.1, 15.2)
    assert lag.report(20.0) == ""  # too soon after the last report
    text = lag.report(25.5)
    assert "1 of 2 control cycles" in text and "0.50 s" in text
    assert lag.report(40.0) == ""  # counted afresh after a report


def test_cycle_lag_needs_a_period():
    with pytest.raises(ValueError):
        CycleLag(0.0)


def test_inbox_gives_the_newest_message_stamped_before_a_time():
    box = Inbox()
    assert box.latest() is None and box.latest(before=1.0) is None
    box.put(2.0, "map 2")
    assert box.latest() == "map 2" and box.latest(before=2.0) is None   # not yet: it may not have arrived
    box.put(4.0, "map 4")
    assert box.latest(before=4.0) == "map 2" and box.latest(before=4.1) == "map 4" and box.latest() == "map 4"
    box.put(6.0, "map 6")                                               # keeps the latest two
    assert box.latest(before=4.5) == "map 4" and box.latest(before=4.0) is None
    box.put(1.0, "restarted")                                           # the clock went back
    assert box.latest() == "restarted" and box.latest(before=1.0) is None
