"""The synchronous mode's barrier (ROS-free): how far the simulator may step, given its participants' acks.

A periodic participant (period > 0) acks a horizon: its next wake-up. The simulator keeps stepping while its
time is before every horizon, so it reaches (or passes by less than a step) the time the participant waits
for, then waits for its next ack. A consumer (period 0) acks the stamp of the last item of a product it has
consumed: the simulator's own scans (product "scan"), or data a participant publishes and announces (e.g.
SLAM's "map"). The simulator does not step while a published item is not acked by every consumer of its
product. Items without a stamp of their own (nav's velocity commands, product "cmd_vel", consumed by the
simulator itself) are counted by a `counted` consumer instead: `took_one` takes the oldest announced item
not yet taken, or, when its announcement has not arrived yet (it comes over another connection), the next
one announced. A participant the simulator has waited on for `timeout` wall seconds is dropped (and reported); it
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
    counted: bool = False          # consumers of items without stamps: taken one by one (took_one)
    credit: int = 0                # counted: items taken before their announcement arrived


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
        counter = self._counter(product)
        if counter is not None and counter.credit > 0:
            counter.credit -= 1
            return
        self.pending.setdefault(product, []).append(float(stamp))
        self._forget_consumed()

    def _counter(self, product):
        return next((p for p in self.participants.values() if p.counted and p.product == product), None)

    def took_one(self, name):
        """Consumer `name` took one item of its product, an item that carries no stamp (FIFO)."""
        p = self.participants.get(name)
        if p is None:
            return
        items = self.pending.get(p.product)
        if items:
            items.pop(0)
            p.waiting_since = None
        else:
            p.credit += 1

    def scan_published(self, stamp):
        self.published(SCAN, stamp)

    def _forget_consumed(self):
        for product, stamps in self.pending.items():
            if self._counter(product) is not None:
                continue
            oldest = min((p.stamp for p in self.participants.values() if p.period == 0 and p.product == product),
                         default=float("inf"))
            self.pending[product] = [t for t in stamps if t > oldest + EPS]

    def ack(self, name, stamp, period, leaving=False, product=SCAN, counted=False):
        """Record an ack; returns "joined", "left" or "" (an update). `counted`: a consumer of unstamped items."""
        if leaving:
            return "left" if self.participants.pop(name, None) is not None else ""
        product = product or SCAN
        known = self.participants.get(name)
        if known is None:
            self.participants[name] = Participant(float(period), float(stamp), product, counted=bool(counted))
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
        if participant.counted:
            return bool(self.pending.get(participant.product))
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
