"""For benchmarks at rate 0: hold the simulator's clock at a time until the bench's goal is taken in, so that
a run starts at the same simulated moment every time (the simulator must expect the bench: sync_expect)."""
import threading
import time

__all__ = ["ClockHold"]


class ClockHold:
    """Joins the synchronous barrier as a participant that lets the simulator step up to `at` (s) only, and
    acks again every second of wall time (the simulator drops a participant it waited on for its sync_timeout);
    release() leaves the barrier. Needs rospy.init_node first."""

    def __init__(self, at):
        import rospy
        from nifti_msgs.msg import SyncAck

        self.rospy, self.SyncAck, self.at = rospy, SyncAck, float(at)
        self.pub = rospy.Publisher("/sim_sync/ack", SyncAck, queue_size=10, latch=True)
        self.released, self.lock = threading.Event(), threading.Lock()
        threading.Thread(target=self._keep, daemon=True).start()

    def _keep(self):
        while True:
            with self.lock:  # never an ack after the leaving one
                if self.released.is_set():
                    return
                self.pub.publish(self._ack(leaving=False))
            self.released.wait(1.0)

    def _ack(self, leaving):
        return self.SyncAck(participant=self.rospy.get_name(), stamp=self.rospy.Time.from_sec(self.at), period=1.0,
                            leaving=leaving)

    def wait_for_clock(self, timeout=120.0):
        """Blocks until the clock stands at the held time (wall timeout)."""
        deadline = time.monotonic() + timeout
        while self.rospy.get_time() < self.at - 1e-6:
            if time.monotonic() > deadline or self.rospy.is_shutdown():
                raise RuntimeError("the clock did not reach %.2f s in %.0f s" % (self.at, timeout))
            time.sleep(0.001)

    def release(self):
        with self.lock:
            self.released.set()
            self.pub.publish(self._ack(leaving=True))
