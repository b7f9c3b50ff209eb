from nifti_nav.freshness import stale_input


def test_fresh_inputs_drive():
    assert stale_input(10.0, 9.9, 9.95, 0.5) == ""


def test_missing_or_old_inputs_say_why():
    assert stale_input(10.0, None, 9.9, 0.5) == "no scan yet"
    assert stale_input(10.0, 9.9, None, 0.5) == "no pose yet"
    assert stale_input(10.0, 9.2, 9.9, 0.5).startswith("the scan is 0.80 s old")
    assert stale_input(10.0, 9.9, 8.0, 0.5).startswith("the pose is 2.00 s old")
