"""The robot's trail: a point every `step` metres, at most `max_points`, oldest dropped."""
import math
from collections import deque

__all__ = ["Trail"]


class Trail:
    def __init__(self, step=0.2, max_points=2000):
        self.step = step
        self.points = deque(maxlen=max_points)

    def add(self, x, y):
        """True when the point was kept (the robot moved at least `step` since the last one)."""
        if self.points and math.hypot(x - self.points[-1][0], y - self.points[-1][1]) < self.step:
            return False
        self.points.append([round(x, 3), round(y, 3)])
        return True

    def message(self):
        return {"type": "trail", "points": list(self.points)}
