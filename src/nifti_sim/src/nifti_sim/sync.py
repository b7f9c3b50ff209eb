"""The synchronous mode's barrier (ROS-free): how far the simulator may step, given its participants' acks.

A periodic participant (period > 0) acks a horizon: its next wake-up. The simulator keeps stepping while its
time is before every horizon, so it reaches (or passes by less than a step) the time the participant waits
for, then waits for its next ack. A consumer (period 0) acks the stamp of the last item of a product it has
consumed: the simulator's own scans (product "scan"), or data a participant publishes and announces (e.g.
SLAM's "map"). The simulator does not step while a published item is not acked by every consumer of its
product. A participant the simulator has waited on for `timeout` wall seconds is dropped (and reported); it
joins again with its next ack.
"""
from dataclasses import dataclass

__all__ = ["Barrier", "Participant", "SCAN"]

EPS = 1e-6
SCAN = "scan"   # the product the simulator publishes itself


@dataclass
class Participant:
    period: float
    stamp: float
    product: str = SCAN            # consumers (period 0): what they consume
    waiting_since: float = None    # wall time the simulator started waiting on it


class Barrier:
    def __init__(self, timeout=5.0):
        self.timeout = float(timeout)
        self.participants = {}
        self.pending = {}   # product -> stamps published that some consumer of it has not acked yet

    @property
    def scans(self):
        return self.pending.get(SCAN, [])

    def published(self, product, stamp):
        """An item of `product` stamped `stamp` was published (by the simulator, or announced by a participant)."""
        self.pending.setdefault(product, []).append(float(stamp))
        self._forget_consumed()

    def scan_published(self, stamp):
        self.published(SCAN, stamp)

    def _forget_consumed(self):
        for product, stamps in self.pending.items():
            oldest = min((p.stamp for p in self.participants.values() if p.period == 0 and p.product == product),
                         default=float("inf"))
            self.pending[product] = [t for t in stamps if t > oldest + EPS]

    def ack(self, name, stamp, period, leaving=False, product=SCAN):
        """Record an ack; returns "joined", "left" or "" (an update)."""
        if leaving:
            return "left" if self.participants.pop(name, None) is not None else ""
        product = product or SCAN
        known = self.participants.get(name)
        if known is None:
            self.participants[name] = Participant(float(period), float(stamp), product)
            self._forget_consumed()
            return "joined"
        known.period, known.product = float(period), product
        known.stamp = max(known.stamp, float(stamp))
        known.waiting_since = None
        self._forget_consumed()
        return ""

    def holds(self, participant, now):
        """Whether the participant holds the step from simulated time `now`."""
        if participant.period > 0:
            return now >= participant.stamp  # exact: a clock a hair short of it must step once more
        return any(s > participant.stamp + EPS for s in self.pending.get(participant.product, ()))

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
        if dropped:
            self._forget_consumed()
        return waiting, dropped

    def awaited_products(self, names):
        """The products these (waiting) consumers wait for: items of them might have been lost."""
        return {self.participants[n].product for n in names if n in self.participants
                and self.participants[n].period == 0}
