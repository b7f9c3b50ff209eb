"""A mission's figures from what the evaluator recorded (ROS-free): objects against ground truth, coverage,
trajectory error, spoken reports, plans.

Poses of ground truth are in the world frame; the robot's (SLAM's map frame) start at the robot's start pose:
`to_start_frame` moves the first into the second.
"""
import math
from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from nifti_dialogue.reports import parse_report_interpretation

__all__ = ["FoundObject", "TrueObject", "ate_series", "coverage_series", "match_objects", "path_length",
           "plan_figures", "report_figures", "time_to_fraction", "to_start_frame"]

MATCH_RADIUS = 1.0   # m: a found object farther than this from every true one of its type is false


@dataclass(frozen=True)
class TrueObject:
    id: str
    type: str
    color: str
    x: float
    y: float


@dataclass(frozen=True)
class FoundObject:
    id: str
    type: str
    color: str
    x: float
    y: float
    found_s: Optional[float] = None   # mission time of its first report


def to_start_frame(start, x, y):
    """World (x, y) in the frame of the start pose (x, y, yaw): SLAM's map frame."""
    dx, dy = x - start[0], y - start[1]
    c, s = math.cos(start[2]), math.sin(start[2])
    return c * dx + s * dy, -s * dx + c * dy


def match_objects(found: Sequence[FoundObject], truth: Sequence[TrueObject], radius=MATCH_RADIUS):
    """One-to-one matches of found to true objects of the same type within `radius`, nearest pairs first.
    Returns ({found id: (true id, error m)}, [found ids matching nothing], [true ids not found])."""
    pairs = sorted((math.hypot(f.x - t.x, f.y - t.y), i, j) for i, f in enumerate(found)
                   for j, t in enumerate(truth) if f.type == t.type)
    matched, used = {}, set()
    for error, i, j in pairs:
        if error > radius:
            break
        if found[i].id in matched or j in used:
            continue
        matched[found[i].id] = (truth[j].id, error)
        used.add(j)
    false = [f.id for f in found if f.id not in matched]
    missed = [t.id for j, t in enumerate(truth) if j not in used]
    return matched, false, missed


def coverage_series(samples, reachable_m2):
    """[(t, fraction of the reachable free area known)] from [(t, known free m^2)], at most 1 (the SLAM map's
    free cells spill a little beyond the world's: 1.001 in container_yard)."""
    if reachable_m2 <= 0:
        raise ValueError("reachable area must be > 0, got %r" % reachable_m2)
    return [(float(t), min(1.0, float(a) / reachable_m2)) for t, a in samples]


def time_to_fraction(series, fraction):
    """First time the series reaches `fraction`, or None."""
    return next((t for t, f in series if f >= fraction), None)


def path_length(points):
    """m along [(t, x, y)], ignoring jumps over 2 m (a restarted simulator)."""
    p = np.asarray([(x, y) for _, x, y in points], dtype=float).reshape(-1, 2)
    steps = np.hypot(*np.diff(p, axis=0).T) if len(p) > 1 else np.zeros(0)
    return float(steps[steps < 2.0].sum())


def ate_series(estimate, truth):
    """[(t, position error m)] of each estimate (t, x, y) against the truth (t, x, y), both in the map frame,
    the truth interpolated at the estimate's time; estimates outside the truth's time span are left out."""
    if len(truth) < 2:
        return []
    tt = np.asarray([p[0] for p in truth])
    tx, ty = np.asarray([p[1] for p in truth]), np.asarray([p[2] for p in truth])
    out = []
    for t, x, y in estimate:
        if tt[0] <= t <= tt[-1]:
            out.append((float(t), float(math.hypot(x - np.interp(t, tt, tx), y - np.interp(t, tt, ty)))))
    return out


def report_figures(robot_turns) -> Tuple[int, int, Dict[str, float]]:
    """From the robot's turns [(t, interpretation)] in order: (reports spoken, reports repeated, {id: time of
    its first report}). A repeat is a "found" report of an id already found and not corrected since."""
    spoken = repeated = 0
    first, standing = {}, set()
    for t, interpretation in robot_turns:
        report = parse_report_interpretation(interpretation)
        if report is None:
            continue
        spoken += 1
        correction, _, oid = report
        if not correction:
            repeated += oid in standing
            standing.add(oid)
            first.setdefault(oid, float(t))
        else:
            standing.add(oid)
    return spoken, repeated, first


def plan_figures(plans) -> Dict[str, int]:
    """From the finished and running plans {plan_id: (status name, reason)}: posted, succeeded, re-plans."""
    return {"plans_posted": len(plans),
            "plans_succeeded": sum(1 for status, _ in plans.values() if status == "succeeded"),
            "replans": sum(reason.count("re-planned after:") for _, reason in plans.values())}


def summary_objects(found: List[FoundObject], truth: List[TrueObject]):
    """The object keys of report.json."""
    matched, false, _ = match_objects(found, truth)
    errors = [e for _, e in matched.values()]
    return {"objects_true": len(truth), "objects_found": len(matched), "objects_false": len(false),
            "object_error_max_m": max(errors) if errors else None,
            "object_error_mean_m": float(np.mean(errors)) if errors else None}
