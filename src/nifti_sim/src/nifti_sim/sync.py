"""The synchronous mode's barrier (ROS-free): how far the simulator may step, given its participants' acks.

A periodic participant (period > 0) acks a horizon: its next wake-up. The simulator keeps stepping while its
time is before every horizon, so it reaches (or passes by less than a step) the time the participant waits
for, then waits for its next ack. A scan participant (period 0) acks the stamp of the last scan it
processed: the simulator does not step while a scan it published is not acked yet. A participant the simulator has waited
on for `timeout` wall seconds is dropped (and reported); it joins again with its next ack.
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
        return ""

    def holds(self, participant, now, scans):
        """Whether the participant holds the step from simulated time `now` (scans: stamps published)."""
        if participant.period > 0:
            return now >= participant.stamp  # exact: a clock a hair short of it must step once more
        return any(s > participant.stamp + EPS for s in scans)

    def blocking(self, now, scans, wall_now):
        """(names the next step from simulated time `now` waits on, names dropped now for timing out)."""
        waiting, dropped = [], []
        for name, p in list(self.participants.items()):
            if not self.holds(p, now, scans):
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

    def oldest_scan_needed(self):
        """Scans older than this no participant needs (for trimming the simulator's list)."""
        stamps = [p.stamp for p in self.participants.values() if p.period == 0]
        return min(stamps) if stamps else float("inf")
