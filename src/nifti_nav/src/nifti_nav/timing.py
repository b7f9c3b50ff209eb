"""Durations of the map-sized computations (costmap, frontiers, frontier choice, planning), for a report."""

import threading

__all__ = ["Timings"]


class Timings:
    """Count, mean, max and last duration per named computation; thread-safe (nav plans in a thread pool)."""

    def __init__(self):
        self._lock = threading.Lock()
        self._stats = {}

    def add(self, name, seconds):
        with self._lock:
            count, total, worst, _ = self._stats.get(name, (0, 0.0, 0.0, 0.0))
            self._stats[name] = (count + 1, total + seconds, max(worst, seconds), seconds)

    def summary(self):
        """{name: {"count", "mean_ms", "max_ms", "last_ms"}}, names sorted."""
        with self._lock:
            stats = dict(self._stats)
        return {name: {"count": count, "mean_ms": 1e3 * total / count, "max_ms": 1e3 * worst,
                       "last_ms": 1e3 * last}
                for name, (count, total, worst, last) in sorted(stats.items())}

    def flat(self):
        """[(name_field, value)] of summary(), e.g. ("costmap_mean_ms", 12.5): flat keys for a report."""
        return [("%s_%s" % (name, field), value) for name, fields in self.summary().items()
                for field, value in fields.items()]

    def __str__(self):
        return ", ".join("%s %.1f ms mean, %.1f max (%d)" % (name, f["mean_ms"], f["max_ms"], f["count"])
                         for name, f in self.summary().items()) or "nothing timed"
