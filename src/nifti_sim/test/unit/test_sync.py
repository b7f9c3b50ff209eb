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
    assert b.awaited_products(["slam"]) == {"scan"} and b.awaited_products(["nav"]) == set()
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


def test_a_product_announced_by_a_participant_holds_the_step_until_its_consumers_ack_it():
    b = Barrier()
    b.ack("slam", 0.0, 0.0)
    b.ack("nav/map", 0.0, 0.0, product="map")
    b.scan_published(2.0)
    b.published("map", 2.0)                              # SLAM's map of that scan, announced before its ack
    b.ack("slam", 2.0, 0.0)
    assert b.blocking(2.0, 0.0) == (["nav/map"], [])     # the scan is done, the map not yet taken
    assert b.awaited_products(["nav/map"]) == {"map"}     # no scan to send again for a map consumer
    b.ack("nav/map", 2.0, 0.0, product="map")
    assert b.blocking(2.0, 0.0) == ([], []) and b.pending == {"scan": [], "map": []}


def test_an_ack_that_overtakes_the_announcement_counts():
    b = Barrier()
    b.ack("nav/map", 0.0, 0.0, product="map")
    b.ack("nav/map", 2.0, 0.0, product="map")            # consumer's ack arrived first (another connection)
    b.published("map", 2.0)
    assert b.blocking(2.0, 0.0) == ([], [])


def test_products_without_consumers_are_not_kept_and_a_dropped_consumer_releases_them():
    b = Barrier(timeout=1.0)
    b.published("map", 1.0)
    assert b.pending["map"] == []
    b.ack("nav/map", 0.0, 0.0, product="map")
    b.published("map", 2.0)
    assert b.blocking(2.0, 10.0) == (["nav/map"], [])
    assert b.blocking(2.0, 11.5) == ([], ["nav/map"]) and b.pending["map"] == []


def test_unstamped_items_are_counted_whichever_arrives_first():
    b = Barrier()
    b.ack("sim/cmd_vel", 0.0, 0.0, product="cmd_vel", counted=True)
    b.ack("nav", 0.1, 0.1)
    b.published("cmd_vel", 0.1)                           # nav's commands of its cycle at 0.1, announced
    b.published("cmd_vel", 0.1)                           # (two in one cycle: a stop, then a command)
    b.ack("nav", 0.2, 0.1)
    assert b.blocking(0.1, 0.0) == (["sim/cmd_vel"], [])  # the commands themselves have not arrived
    b.took_one("sim/cmd_vel")
    assert b.blocking(0.1, 0.0) == (["sim/cmd_vel"], [])  # one still on its way
    b.took_one("sim/cmd_vel")
    assert b.blocking(0.1, 0.0) == ([], [])
    b.took_one("sim/cmd_vel")                             # the next command arrives before its announcement
    b.published("cmd_vel", 0.2)
    assert b.blocking(0.2, 0.0) == (["nav"], [])          # only nav's horizon holds now
    assert b.participants["sim/cmd_vel"].credit == 0 and b.pending["cmd_vel"] == []
    b.took_one("nobody")                                  # not a participant: ignored
