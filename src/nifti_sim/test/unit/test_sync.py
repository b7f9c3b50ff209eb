from nifti_sim.sync import Barrier


def test_no_participants_never_wait():
    b = Barrier()
    b.scan_published(0.1)
    b.scan_published(9.9)
    assert b.blocking(10.0, 0.0) == ([], []) and b.scans == []    # nobody to keep them for


def test_periodic_participant_bounds_the_step_by_its_horizon():
    b = Barrier()
    assert b.ack("nav", 0.1, 0.1) == "joined"
    assert b.blocking(0.08, 0.0) == ([], [])
    assert b.blocking(0.0999999, 0.0) == ([], [])      # float steps just short of it: one more step
    assert b.blocking(0.1, 0.0) == (["nav"], [])
    b.ack("nav", 0.2, 0.1)
    assert b.blocking(0.12, 0.1) == ([], [])


def test_scan_participant_holds_the_step_after_an_unprocessed_scan():
    b = Barrier()
    b.ack("slam", 0.0, 0.0)
    assert b.blocking(0.08, 0.0) == ([], [])
    b.scan_published(0.1)
    assert b.blocking(0.1, 0.0) == (["slam"], [])   # scan 0.1 published: wait for its processing
    assert b.waits_for_a_scan(["slam"]) and not b.waits_for_a_scan(["nav"])
    b.ack("slam", 0.1, 0.0)
    assert b.blocking(0.1, 0.0) == ([], []) and b.scans == []


def test_a_stalled_participant_is_dropped_after_the_timeout_and_can_rejoin():
    b = Barrier(timeout=5.0)
    b.ack("nav", 1.0, 0.1)
    assert b.blocking(1.0, 100.0) == (["nav"], [])
    assert b.blocking(1.0, 104.0) == (["nav"], [])
    assert b.blocking(1.0, 105.5) == ([], ["nav"])
    assert b.ack("nav", 2.0, 0.1) == "joined"


def test_leaving_and_stale_acks():
    b = Barrier()
    b.ack("slam", 0.5, 0.0)
    b.ack("slam", 0.3, 0.0)                               # an older ack never moves it back
    assert b.participants["slam"].stamp == 0.5
    assert b.ack("slam", 0.0, 0.0, leaving=True) == "left" and not b.participants
