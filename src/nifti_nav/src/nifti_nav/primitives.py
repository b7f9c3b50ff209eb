"""Simple motion primitives ("move forward 1 m", "turn 90 deg", "move left 0.5 m").

A primitive is planned as a list of Segments (straight drives and turns on the spot) in
the robot frame; motion_is_free() checks the footprint swept by them on a Costmap.
"""

import math
from dataclasses import dataclass

import numpy as np

TRANSLATE = "translate"
ROTATE = "rotate"
MOTIONS = ("forward", "back", "turn", "left", "right")


@dataclass(frozen=True)
class Segment:
    """One piece of a motion.

    Attributes:
        kind: "translate" (drive straight along the heading) or "rotate" (turn on the spot).
        amount: signed distance [m] (negative drives backwards) or signed angle [rad]
            (positive is counter-clockwise).
    """

    kind: str
    amount: float


def plan_motion(motion, amount):
    """Segments for a motion.

    Args:
        motion: "forward" / "back" / "left" / "right" with a distance amount >= 0 [m], or
            "turn" with a signed angle [rad] (positive turns left). "left" / "right" turn
            90 degrees, drive the distance and turn back.
    """
    if motion not in MOTIONS:
        raise ValueError(f"motion must be one of {MOTIONS}, got {motion!r}")
    if not (isinstance(amount, (int, float)) and math.isfinite(amount)):
        raise ValueError(f"amount must be a finite number, got {amount!r}")
    if motion == "turn":
        return [Segment(ROTATE, float(amount))]
    if amount < 0:
        raise ValueError(f"distance for {motion!r} must be >= 0, got {amount}")
    if motion == "forward":
        return [Segment(TRANSLATE, float(amount))]
    if motion == "back":
        return [Segment(TRANSLATE, -float(amount))]
    side = 1.0 if motion == "left" else -1.0
    return [Segment(ROTATE, side * math.pi / 2), Segment(TRANSLATE, float(amount)),
            Segment(ROTATE, -side * math.pi / 2)]


def apply_segments(pose, segments):
    """Poses (x, y, yaw) after each segment, starting from pose (not included)."""
    x, y, yaw = (float(v) for v in pose)
    poses = []
    for segment in segments:
        if segment.kind == TRANSLATE:
            x += segment.amount * math.cos(yaw)
            y += segment.amount * math.sin(yaw)
        elif segment.kind == ROTATE:
            yaw = math.atan2(math.sin(yaw + segment.amount), math.cos(yaw + segment.amount))
        else:
            raise ValueError(f"unknown segment kind {segment.kind!r}")
        poses.append((x, y, yaw))
    return poses


def _centre_allowed(costmap, x, y, start_clearance):
    """A footprint centre may be non-lethal, or lethal but no closer to obstacles than at
    the start of the segment (to let the robot back out of the inflated zone)."""
    row, col = costmap.world_to_cell(x, y)
    if not costmap.contains_cell(row, col) or costmap.obstacle[row, col]:
        return False
    if not costmap.lethal[row, col]:
        return True
    return costmap.clearance[row, col] >= start_clearance - 1e-9


def motion_is_free(costmap, pose, segments):
    """Whether the circular footprint (costmap robot_radius) swept by the segments from
    pose stays clear of obstacles. The costmap lethal zone is already inflated by the
    robot radius, so the footprint is checked through its centre."""
    x, y, yaw = (float(v) for v in pose)
    for segment, end in zip(segments, apply_segments(pose, segments)):
        row, col = costmap.world_to_cell(x, y)
        if not costmap.contains_cell(row, col):
            return False
        start_clearance = costmap.clearance[row, col]
        if segment.kind == TRANSLATE:
            # Sample the straight drive at a quarter cell.
            samples = int(math.ceil(abs(segment.amount) / (0.25 * costmap.resolution))) + 1
            for fraction in np.linspace(0.0, 1.0, samples + 1):
                px = x + fraction * (end[0] - x)
                py = y + fraction * (end[1] - y)
                if not _centre_allowed(costmap, px, py, start_clearance):
                    return False
        elif not _centre_allowed(costmap, x, y, start_clearance):
            return False  # a turn on the spot sweeps only the current footprint
        x, y, yaw = end
    return True
