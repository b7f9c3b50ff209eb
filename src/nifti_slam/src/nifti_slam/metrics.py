"""SLAM accuracy metrics.

Relative-pose error (Kummerle et al. 2009, "On measuring the accuracy of SLAM algorithms"): for each
reference relation (t_from, t_to, dx, dy, dyaw) the estimated relation is inv(P(t_from)) (+) P(t_to);
the error is reference^-1 (+) estimate, reported as translational norm (m) and absolute rotation (deg).

Absolute trajectory error: RMS of position differences after the rigid 2D alignment (Horn/Umeyama,
without scale) of the estimate to the ground truth.
"""
import math

import numpy as np


def wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def compose(a, b):
    x, y, t = a
    c, s = math.cos(t), math.sin(t)
    return x + c * b[0] - s * b[1], y + s * b[0] + c * b[1], float(wrap(t + b[2]))


def inverse(p):
    x, y, t = p
    c, s = math.cos(t), math.sin(t)
    return -c * x - s * y, s * x - c * y, -t


def load_trajectory(path):
    """{stamp string with 5 decimals: (x, y, yaw)} from 'stamp x y yaw' lines."""
    poses = {}
    with open(path) as f:
        for line in f:
            parts = line.split()
            if len(parts) >= 4:
                poses["%.5f" % float(parts[0])] = tuple(float(v) for v in parts[1:4])
    return poses


def load_relations(path):
    """[(t_from, t_to, (x, y, yaw))] from 't_from t_to x y z roll pitch yaw' lines."""
    relations = []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            parts = line.split()
            if not parts:
                continue
            if len(parts) != 8:
                raise ValueError("%s:%d: expected 8 fields, got %d" % (path, number, len(parts)))
            relations.append((parts[0], parts[1], (float(parts[2]), float(parts[3]), float(parts[7]))))
    return relations


def relation_errors(trajectory, relations):
    """Arrays (translational m, rotational rad) over the relations; raises KeyError naming a missing stamp."""
    trans, rot = [], []
    for t_from, t_to, reference in relations:
        for t in (t_from, t_to):
            if t not in trajectory:
                raise KeyError("relation stamp %s has no estimated pose" % t)
        estimate = compose(inverse(trajectory[t_from]), trajectory[t_to])
        error = compose(inverse(reference), estimate)
        trans.append(math.hypot(error[0], error[1]))
        rot.append(abs(float(wrap(error[2]))))
    return np.array(trans), np.array(rot)


def relation_error_summary(trajectory, relations):
    trans, rot = relation_errors(trajectory, relations)
    return {
        "trans_err_mean_m": float(trans.mean()),
        "trans_err_std_m": float(trans.std()),
        "rot_err_mean_deg": float(np.degrees(rot.mean())),
        "rot_err_std_deg": float(np.degrees(rot.std())),
        "relations": len(relations),
    }


def align_rigid_2d(estimate, truth):
    """(R, t) minimising sum |R e + t - g|^2 over matched (N, 2) point arrays."""
    e = np.asarray(estimate, float)
    g = np.asarray(truth, float)
    me, mg = e.mean(axis=0), g.mean(axis=0)
    u, _, vt = np.linalg.svd((g - mg).T @ (e - me))
    d = np.sign(np.linalg.det(u @ vt))
    r = u @ np.diag([1.0, d]) @ vt
    return r, mg - r @ me


def absolute_trajectory_error(estimate, truth):
    """RMS position error (m) after rigid alignment of matched (N, 2) positions."""
    r, t = align_rigid_2d(estimate, truth)
    residual = (np.asarray(estimate, float) @ r.T + t) - np.asarray(truth, float)
    return float(np.sqrt((residual ** 2).sum(axis=1).mean()))
