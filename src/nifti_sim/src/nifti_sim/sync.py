"""The synchronous mode's barrier (ROS-free): how far the simulator may step, given its participants' acks.

A periodic participant (period > 0) acks a horizon: its next wake-up. The simulator keeps stepping while its
time is before every horizon, so it reaches (or passes by less than a step) the time the participant waits
for, then waits for its next ack. A scan participant (period 0) acks the stamp of the last scan it
processed: the simulator does not step while a scan it published (`scan_published`) is not acked yet. A
participant the simulator has waited on for `timeout` wall seconds is dropped (and reported); it joins again
with its next ack.
"""
from dataclasses import dataclass

__all__ = ["Barrier", "Participant"]

EPS = 1e-6


@dataclass
class Participant:
    period: float
    stamp: float
    waiting_since: float = None   # wall time the simulator started waiting on it


class Barrier:
    def __init__(self, timeout=5.0):
        self.timeout = float(timeout)
        self.participants = {}
        self.scans = []               # stamps of published scans some scan participant has not acked yet

    def scan_published(self, stamp):
        self.scans.append(float(stamp))
        self._forget_acked_scans()

    def _forget_acked_scans(self):
        oldest = min((p.stamp for p in self.participants.values() if p.period == 0), default=float("inf"))
        self.scans = [t for t in self.scans if t > oldest + EPS]

    def ack(self, name, stamp, period, leaving=False):
        """Record an ack; returns "joined", "left" or "" (an update)."""
        if leaving:
            return "left" if self.participants.pop(name, None) is not None else ""
        known = self.participants.get(name)
        if known is None:
            self.participants[name] = Participant(float(period), float(stamp))
            return "joined"
        known.period = float(period)
        known.stamp = max(known.stamp, float(stamp))
        known.waiting_since = None
        self._forget_acked_scans()
        return ""

    def holds(self, participant, now):
        """Whether the participant holds the step from simulated time `now`."""
        if participant.period > 0:
            return now >= participant.stamp  # exact: a clock a hair short of it must step once more
        return any(s > participant.stamp + EPS for s in self.scans)

    def blocking(self, now, wall_now):
        """(names the next step from simulated time `now` waits on, names dropped now for timing out)."""
        waiting, dropped = [], []
        for name, p in list(self.participants.items()):
            if not self.holds(p, now):
                p.waiting_since = None
                continue
            if p.waiting_since is None:
                p.waiting_since = wall_now
            if wall_now - p.waiting_since > self.timeout:
                del self.participants[name]
                dropped.append(name)
            else:
                waiting.append(name)
        return waiting, dropped

    def waits_for_a_scan(self, names):
        """Whether one of these participants is a scan participant (whose scan might have been lost)."""
        return any(name in self.participants and self.participants[name].period == 0 for name in names)
