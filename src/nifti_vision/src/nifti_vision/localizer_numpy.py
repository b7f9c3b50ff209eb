"""Greedy RANSAC localization of objects from bearing rays (Algorithm 3 of the paper), in numpy.

The reference of the C++ core (nifti_vision/bearing_localizer.h, module nifti_vision._localizer): same
specification, options and defaults, and the same random stream (raw 32-bit draws of an MT19937 seeded with
`seed`, turned into indices by multiply-shift), so both place the same objects from the same detections.
Hypotheses are generated and pre-scored in batches; the greedy loop and the refinements are sequential.

    result = localize(origins, directions, labels, sides=None, confidences=None, options=None)
"""
import math
from dataclasses import dataclass, field

import numpy as np

_SIDES = {"": 0, "unknown": 0, "back": 1, "rear": 1, "front": 2, "left": 3, "right": 4}
_YAW_OFFSET = np.array([0.0, 0.0, math.pi, 0.5 * math.pi, -0.5 * math.pi])  # per side code


@dataclass
class LocalizerOptions:
    """Same fields and defaults as nifti_vision::LocalizerOptions (see bearing_localizer.h)."""

    min_detections: int = 10
    max_iterations: int = 1000
    angle_threshold: float = 0.05  # rad; <= 0 disables
    distance_threshold: float = 0.0  # m; <= 0 disables
    min_range: float = 0.2  # m
    max_range: float = 30.0  # m
    min_pair_angle: float = 0.1  # rad
    min_baseline: float = 1.0  # m
    min_condition: float = 1e-4
    max_refinements: int = 20
    sample_size: int = 400
    weight_by_range: bool = True
    ground_plane: bool = False
    min_yaw_agreement: float = 0.5
    seed: int = 1

    def validate(self):
        """Empty string when valid, else what is wrong."""
        why = []
        if self.min_detections < 2:
            why.append("min_detections must be >= 2")
        if self.max_iterations < 1:
            why.append("max_iterations must be >= 1")
        if not math.isfinite(self.angle_threshold) or self.angle_threshold >= 0.5 * math.pi:
            why.append("angle_threshold must be finite and below pi/2")
        if not math.isfinite(self.distance_threshold):
            why.append("distance_threshold must be finite")
        if not (self.angle_threshold > 0 or self.distance_threshold > 0):
            why.append("enable angle_threshold or distance_threshold (> 0)")
        if not math.isfinite(self.min_range) or self.min_range < 0:
            why.append("min_range must be >= 0")
        if not math.isfinite(self.max_range) or not self.max_range > self.min_range:
            why.append("max_range must be finite and > min_range")
        if not (math.isfinite(self.min_baseline) and self.min_baseline >= 0):
            why.append("min_baseline must be >= 0")
        if not 0 < self.min_pair_angle < 0.5 * math.pi:
            why.append("min_pair_angle must be in (0, pi/2)")
        if not 0 < self.min_condition < 1:
            why.append("min_condition must be in (0, 1)")
        if self.max_refinements < 1:
            why.append("max_refinements must be >= 1")
        if not 0 <= self.min_yaw_agreement <= 1:
            why.append("min_yaw_agreement must be in [0, 1]")
        if not 0 <= self.seed < 2**32:
            why.append("seed must fit in 32 bits")
        return "; ".join(why)


@dataclass
class LocalizedObject:
    label: str
    position: np.ndarray  # (3,) m
    covariance: np.ndarray  # (3, 3) m^2
    support: np.ndarray  # indices into the input detections, ascending
    confidence: float
    yaw_known: bool
    yaw: float  # rad
    rms_angle: float  # rad


@dataclass
class LocalizeResult:
    objects: list = field(default_factory=list)
    unused: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    dropped: int = 0


class _Stream:
    """Raw 32-bit outputs of MT19937(seed), identical to std::mt19937(seed)()."""

    def __init__(self, seed):
        self._state = np.random.RandomState(seed)

    def raw(self, count):
        return self._state.randint(0, 2**32, size=count, dtype=np.uint32).astype(np.uint64)


def _index(raw, n):
    """Multiply-shift: uniform integers in [0, n) from raw draws (n may be an array)."""
    return ((raw * np.asarray(n, dtype=np.uint64)) >> np.uint64(32)).astype(np.int64)


class _Rays:
    def __init__(self, o, d, tan_el, index):
        self.o, self.d, self.tan_el, self.index = o, d, tan_el, index

    def take(self, k):
        return _Rays(self.o[k], self.d[k], self.tan_el[k], self.index[k])

    def __len__(self):
        return len(self.index)


class _Test:
    def __init__(self, opt):
        self.min_range = opt.min_range
        self.max_range2 = opt.max_range * opt.max_range
        c = math.cos(opt.angle_threshold)
        self.cos2 = c * c
        self.dist2 = opt.distance_threshold * opt.distance_threshold
        self.use_angle = opt.angle_threshold > 0
        self.use_dist = opt.distance_threshold > 0

    def mask(self, rays, p):
        """Consistency of every ray with p (3,), or of every ray with every p (H, 3): (H, n)."""
        p = np.asarray(p)
        if p.ndim == 2:
            px, py, pz = p[:, 0:1], p[:, 1:2], p[:, 2:3]
        else:
            px, py, pz = p[0], p[1], p[2]
        o, d = rays.o, rays.d
        vx, vy, vz = px - o[:, 0], py - o[:, 1], pz - o[:, 2]
        t = vx * d[:, 0] + vy * d[:, 1] + vz * d[:, 2]
        n2 = vx * vx + vy * vy + vz * vz
        ok = (t >= self.min_range) & (n2 <= self.max_range2)
        if self.use_angle:
            ok &= t * t >= self.cos2 * n2
        if self.use_dist:
            ok &= n2 - t * t <= self.dist2
        return ok


def _dot(a, b):
    return a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1] + a[..., 2] * b[..., 2]


def _weights(opt, t):
    if not opt.weight_by_range:
        return np.ones_like(t)
    r = np.maximum(t, max(opt.min_range, 1e-3))
    return 1.0 / (r * r)


def _normal_equations(rays, idx, p, opt):
    o, d = rays.o[idx], rays.d[idx]
    w = _weights(opt, _dot(p - o, d))
    m = np.eye(3) - d[:, :, None] * d[:, None, :]
    a = np.einsum("k,kij->ij", w, m)
    b = np.einsum("k,kij,kj->i", w, m, o)
    return a, b


def _refine(rays, idx, p, opt):
    """Least-squares position of the rays idx, or None when ill-conditioned."""
    if len(idx) < 2:
        return None
    a, b = _normal_equations(rays, idx, p, opt)
    lam, v = np.linalg.eigh(a)
    if not lam[2] > 0 or lam[0] < opt.min_condition * lam[2]:
        return None
    q = v @ ((v.T @ b) / lam)
    return q if np.all(np.isfinite(q)) else None


def _pair_points(rays, i, j, opt):
    """Midpoints of the shortest segments between rays i[k], j[k]: (H, 3) and a validity mask."""
    o1, d1, o2, d2 = rays.o[i], rays.d[i], rays.o[j], rays.d[j]
    w0 = o1 - o2
    b, dd, e = _dot(d1, d2), _dot(d1, w0), _dot(d2, w0)
    den = 1.0 - b * b
    sin_p = math.sin(opt.min_pair_angle)
    ok = den >= sin_p * sin_p
    safe = np.where(ok, den, 1.0)
    s = (b * e - dd) / safe
    t = (e - b * dd) / safe
    ok &= (s >= opt.min_range) & (t >= opt.min_range) & (s <= opt.max_range) & (t <= opt.max_range)
    p = 0.5 * ((o1 + s[:, None] * d1) + (o2 + t[:, None] * d2))
    return p, ok


def _finish(rays, idx, p, label, conf, side, origin_z, opt):
    n = len(idx)
    o, d = rays.o[idx], rays.d[idx]
    a, _ = _normal_equations(rays, idx, p, opt)
    v = p - o
    t = _dot(v, d)
    res = v - t[:, None] * d
    wr2 = float(np.sum(_weights(opt, t) * _dot(res, res)))
    ang = np.arctan2(np.sqrt(_dot(res, res)), t)
    k = rays.index[idx]
    sides = side[k]
    sided = (sides != 0) & (v[:, 0] * v[:, 0] + v[:, 1] * v[:, 1] > 1e-18)
    yaw_known, yaw = False, 0.0
    if np.any(sided):
        facing = np.arctan2(v[sided, 1], v[sided, 0]) + _YAW_OFFSET[sides[sided]]
        fx, fy = float(np.sum(np.cos(facing))), float(np.sum(np.sin(facing)))
        length = math.hypot(fx, fy)
        if length >= opt.min_yaw_agreement * int(np.sum(sided)) and length > 1e-12:
            yaw_known, yaw = True, math.atan2(fy, fx)
    position = np.array(p, dtype=float)
    if not opt.ground_plane:
        cov = wr2 / max(1.0, 2.0 * n - 3.0) * np.linalg.inv(a)
    else:
        cov = np.zeros((3, 3))
        cov[:2, :2] = wr2 / max(1.0, n - 2.0) * np.linalg.inv(a[:2, :2])
        heights = origin_z[k] + rays.tan_el[idx] * t
        position[2] = float(np.mean(heights))
        cov[2, 2] = float(np.var(heights, ddof=1) if n > 1 else 0.0) / n
    return LocalizedObject(label=label, position=position, covariance=cov, support=np.sort(k),
                           confidence=float(np.mean(conf[k])), yaw_known=yaw_known, yaw=yaw,
                           rms_angle=float(math.sqrt(np.mean(ang * ang))))


def _search(pool, opt, test, stream):
    """One object of the greedy loop: (position, pool positions of its consensus set) or (None, [])."""
    n = len(pool)
    presample = opt.sample_size > 0 and n > opt.sample_size
    if presample:
        m = opt.sample_size
        order = np.arange(n)
        j = np.arange(m) + _index(stream.raw(m), n - np.arange(m))
        for k in range(m):
            order[k], order[j[k]] = order[j[k]], order[k]
        sample = pool.take(order[:m])
    raw = stream.raw(2 * opt.max_iterations)
    i = _index(raw[0::2], n)
    j = _index(raw[1::2], n - 1)
    j += j >= i
    points, valid = _pair_points(pool, i, j, opt)
    hyps = np.flatnonzero(valid)
    if presample:
        scores = test.mask(sample, points[hyps]).sum(axis=1)
        first = None
    else:
        first = test.mask(pool, points[hyps])
    gate = 1
    best_p, best = None, np.zeros(0, dtype=np.int64)
    for h, hyp in enumerate(hyps):
        if presample:
            if scores[h] < gate:
                continue
            gate = int(scores[h])
            current = np.flatnonzero(test.mask(pool, points[hyp]))
        else:
            current = np.flatnonzero(first[h])
            if len(current) < 2:
                continue  # the least-squares refinement needs two rays: never an object
        p = points[hyp]
        refined = False
        for _ in range(opt.max_refinements):
            q = _refine(pool, current, p, opt)
            if q is None:
                break
            p, refined = q, True
            grown = np.flatnonzero(test.mask(pool, p))
            if len(grown) <= len(current):
                break
            current = grown
        if refined and len(current) > len(best):
            best_p, best = p, current
    return best_p, best


def _side_codes(sides, n):
    if sides is None:
        return np.zeros(n, dtype=np.int64)
    sides = list(sides)
    if len(sides) != n:
        raise ValueError("sides must have one entry per detection")
    codes = []
    for s in sides:
        key = str(s).lower()
        if key not in _SIDES:
            raise ValueError(f"unknown side '{s}' (back, front, left, right or unknown)")
        codes.append(_SIDES[key])
    return np.array(codes, dtype=np.int64)


def localize(origins, directions, labels, sides=None, confidences=None, options=None):
    """Objects from N bearing rays: origins, directions (N, 3) in the map frame, labels (N strings), sides
    (N of back/front/left/right/'' or None), confidences (N or None = 1). Returns a LocalizeResult."""
    opt = options if options is not None else LocalizerOptions()
    why = opt.validate()
    if why:
        raise ValueError("invalid localizer options: " + why)
    origins = np.asarray(origins, dtype=float)
    directions = np.asarray(directions, dtype=float)
    if origins.ndim != 2 or origins.shape[1] != 3:
        raise ValueError("origins must be an N x 3 array")
    if directions.ndim != 2 or directions.shape[1] != 3:
        raise ValueError("directions must be an N x 3 array")
    labels = [str(x) for x in labels]
    n = len(origins)
    if len(directions) != n or len(labels) != n:
        raise ValueError("origins, directions and labels must have the same length")
    side = _side_codes(sides, n)
    conf = np.ones(n) if confidences is None else np.asarray(confidences, dtype=float)
    if conf.shape != (n,):
        raise ValueError("confidences must be a 1-D array with one entry per detection")

    with np.errstate(invalid="ignore", over="ignore"):
        norm = np.sqrt(_dot(directions, directions))
        valid = (np.all(np.isfinite(origins), axis=1) & np.all(np.isfinite(directions), axis=1)
                 & np.isfinite(conf) & (norm > 1e-9))
    result = LocalizeResult(dropped=int(n - np.count_nonzero(valid)))
    d = np.zeros_like(directions)
    d[valid] = directions[valid] / norm[valid, None]
    o = origins.copy()
    tan_el = np.zeros(n)
    usable = valid.copy()
    if opt.ground_plane:
        h = np.hypot(d[:, 0], d[:, 1])
        usable &= h >= 1e-6
        hs = np.where(usable, h, 1.0)
        tan_el = np.where(usable, d[:, 2] / hs, 0.0)
        d = np.stack([d[:, 0] / hs, d[:, 1] / hs, np.zeros(n)], axis=1)
        o[:, 2] = 0.0

    test = _Test(opt)
    stream = _Stream(opt.seed)
    used = np.zeros(n, dtype=bool)
    label_array = np.array(labels, dtype=object)
    for label in sorted(set(label_array[usable])):
        k = np.flatnonzero(usable & (label_array == label))
        pool = _Rays(o[k], d[k], tan_el[k], k)
        while len(pool) >= opt.min_detections:
            p, best = _search(pool, opt, test, stream)
            if len(best) < opt.min_detections:
                break
            spread = pool.o[best, :2] - pool.o[best, :2].mean(axis=0)
            if 2.0 * np.hypot(spread[:, 0], spread[:, 1]).max() >= opt.min_baseline:
                result.objects.append(_finish(pool, best, p, label, conf, side, origins[:, 2], opt))
                used[pool.index[best]] = True
            keep = np.ones(len(pool), dtype=bool)
            keep[best] = False
            pool = pool.take(np.flatnonzero(keep))
    result.unused = np.flatnonzero(valid & ~used)
    return result


def cpp_module():
    """The C++ twin, nifti_vision._localizer, from the devel space (also when this source package shadows it
    on sys.path), or None when it is not built."""
    import glob
    import importlib.util
    import os
    import sys

    try:
        from nifti_vision import _localizer
        return _localizer
    except ImportError:
        pass
    for entry in sys.path:
        for path in glob.glob(os.path.join(entry, "nifti_vision", "_localizer*.so")):
            spec = importlib.util.spec_from_file_location("nifti_vision._localizer", path)
            module = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(module)
            return module
    return None
