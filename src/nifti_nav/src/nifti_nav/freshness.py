"""Whether the inputs a velocity command is computed from are recent enough to drive on, and whether the
control cycles keep up with the clock."""
import collections

__all__ = ["CycleLag", "Inbox", "stale_input"]


def stale_input(now, scan_stamp, pose_stamp, max_age):
    """Why a command computed now from a scan and a pose with these stamps (s, or None when there is none
    yet) must not move the robot; "" when both are younger than max_age (s)."""
    for name, stamp in (("scan", scan_stamp), ("pose", pose_stamp)):
        if stamp is None:
            return "no %s yet" % name
        age = now - stamp
        if age > max_age:
            return "the %s is %.2f s old (more than ~max_input_age %.2f s)" % (name, age, max_age)
    return ""


class CycleLag:
    """Counts control cycles that start more than one period late on the (simulated) clock: the node lags
    behind the simulator. report() says so at most every `every` seconds of the clock, "" otherwise."""

    def __init__(self, period, every=10.0):
        if period <= 0:
            raise ValueError("period must be > 0, got %r" % period)
        self.period, self.every = period, every
        self.cycles = self.late = 0
        self.worst = 0.0
        self.reported = None

    def cycle(self, due, now):
        """A cycle due at `due` starts at `now` (s)."""
        self.cycles += 1
        lateness = now - due
        if lateness > self.period:
            self.late += 1
            self.worst = max(self.worst, lateness)

    def report(self, now):
        if self.reported is None:
            self.reported = now
        if not self.late or now - self.reported < self.every:
            return ""
        text = "%d of %d control cycles started more than a period (%.2f s) late, the worst %.2f s: the stack " \
               "lags behind the clock (a loaded CPU? rate:=0 steps the simulator only as the stack keeps up)" % (
                   self.late, self.cycles, self.period, self.worst)
        self.cycles = self.late = 0
        self.worst, self.reported = 0.0, now
        return text


class Inbox:
    """The latest messages of a topic with their stamps (s). latest(before=t) is the newest stamped before t:
    in synchronous mode every message stamped before the clock's time is in hand (the simulator waits for
    its consumers' acks), while one stamped at the clock's time may or may not have arrived yet, so a
    control cycle that takes the newest before its own time acts the same in every run."""

    def __init__(self, keep=2):
        self.items = collections.deque(maxlen=keep)

    def put(self, stamp, message):
        if self.items and stamp < self.items[-1][0]:
            self.items.clear()  # the clock went back (a restarted simulation)
        self.items.append((float(stamp), message))

    def latest(self, before=None):
        for stamp, message in reversed(self.items):
            if before is None or stamp < before - 1e-9:
                return message
        return None
