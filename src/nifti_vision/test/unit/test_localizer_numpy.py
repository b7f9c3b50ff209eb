"""nifti_vision.localizer_numpy, and its agreement with the C++ core nifti_vision._localizer."""
import math

import numpy as np
import pytest

from nifti_vision.localizer_numpy import LocalizerOptions, _Stream, cpp_module, localize

DEG = math.pi / 180
TRUTH = [("car", (5.0, 4.0, 0.75)), ("car", (12.0, 16.0, 0.75)), ("car", (25.0, 5.0, 0.75)),
         ("container", (18.0, 3.0, 1.3)), ("container", (30.0, 15.0, 1.3))]


def load_cpp():
    return cpp_module()


CPP = load_cpp()
needs_cpp = pytest.mark.skipif(CPP is None, reason="nifti_vision._localizer is not built: build the workspace "
                               "and `source devel/setup.bash` to compare with the C++ core")


def bearing(az, el):
    return np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], -1)


def scene(truth, noise, outliers, seed, step=0.25, side=""):
    """Cameras (0.8 m) every `step` m along y = 10, x = -5..35, each seeing every object 3..20 m away with
    `noise` rad on azimuth and elevation; random rays (any azimuth, elevation within 0.2 rad, random label)
    make `outliers` of the total."""
    rng = np.random.default_rng(seed)
    cams = np.array([[x, 10.0, 0.8] for x in np.arange(-5.0, 35.0 + 1e-9, step)])
    origins, dirs, labels = [], [], []
    for label, p in truth:
        v = np.asarray(p) - cams
        r = np.linalg.norm(v, axis=1)
        near = (r >= 3.0) & (r <= 20.0)
        v = v[near]
        az = np.arctan2(v[:, 1], v[:, 0]) + rng.normal(0.0, noise, len(v))
        el = np.arctan2(v[:, 2], np.hypot(v[:, 0], v[:, 1])) + rng.normal(0.0, noise, len(v))
        origins.append(cams[near])
        dirs.append(bearing(az, el))
        labels += [label] * len(v)
    inliers = len(labels)
    m = int(round(inliers * outliers / (1.0 - outliers)))
    origins.append(cams[rng.integers(0, len(cams), m)])
    dirs.append(bearing(rng.uniform(0.0, 2 * math.pi, m), rng.uniform(-0.2, 0.2, m)))
    names = sorted({t[0] for t in truth})
    labels += [names[k] for k in rng.integers(0, len(names), m)]
    perm = rng.permutation(inliers + m)
    sides = [side if k < inliers else "" for k in range(inliers + m)]
    return (np.concatenate(origins)[perm], np.concatenate(dirs)[perm], [labels[k] for k in perm],
            [sides[k] for k in perm])


def assert_recovered(truth, objects, tol):
    found = [(o.label, np.round(o.position, 2).tolist(), len(o.support)) for o in objects]
    assert len(objects) == len(truth), f"phantom or missed objects: {found}"
    matched = set()
    for label, p in truth:
        errors = [(np.linalg.norm(np.asarray(o.position) - p), k) for k, o in enumerate(objects)
                  if o.label == label]
        error, which = min(errors)
        assert error < tol, f"{label} at {p}: error {error:.3f} m; found {found}"
        assert which not in matched
        matched.add(which)


def test_stream_is_std_mt19937():
    # The C++ standard's check: the 10000th output of a default-seeded std::mt19937 is 4123659995.
    assert int(_Stream(5489).raw(10000)[-1]) == 4123659995


@pytest.mark.parametrize("seed", [1, 2])
def test_recovers_objects_among_outliers_without_phantoms(seed):
    o, d, labels, _ = scene(TRUTH, 0.5 * DEG, 0.3, seed)
    result = localize(o, d, labels)
    assert_recovered(TRUTH, result.objects, 0.1)
    assert result.dropped == 0
    assert sum(len(x.support) for x in result.objects) + len(result.unused) == len(o)
    for x in result.objects:
        assert np.allclose(x.covariance, x.covariance.T)
        assert np.all(np.linalg.eigvalsh(x.covariance) > 0)
        assert x.rms_angle < 2 * DEG
        assert all(labels[k] == x.label for k in x.support)


def test_presampled_scoring_and_ground_plane():
    o, d, labels, _ = scene(TRUTH, 0.5 * DEG, 0.3, 3)
    assert_recovered(TRUTH, localize(o, d, labels, options=LocalizerOptions(sample_size=100)).objects, 0.1)
    ground = LocalizerOptions(ground_plane=True, angle_threshold=0.03, min_detections=15)
    assert_recovered(TRUTH, localize(o, d, labels, options=ground).objects, 0.1)


def test_labels_never_mix():
    p = np.array([10.0, 5.0, 0.75])
    origins = np.array([[2.0 * k - 5.0, 0.0, 0.8] for k in range(16)])
    dirs = (p - origins) / np.linalg.norm(p - origins, axis=1)[:, None]
    labels = ["car" if k % 2 else "container" for k in range(16)]
    assert not localize(origins, dirs, labels, options=LocalizerOptions(min_detections=10)).objects
    result = localize(origins, dirs, labels, options=LocalizerOptions(min_detections=8))
    assert len(result.objects) == 2
    for x in result.objects:
        assert np.linalg.norm(x.position - p) < 1e-6
        assert all(labels[k] == x.label for k in x.support)


def test_degenerate_input_gives_no_object():
    assert not localize(np.zeros((0, 3)), np.zeros((0, 3)), []).objects
    parallel = localize(np.array([[0.0, 0.2 * k, 0.8] for k in range(50)]), np.tile([1.0, 0.0, 0.0], (50, 1)),
                        ["car"] * 50)
    assert not parallel.objects and len(parallel.unused) == 50

    p = np.array([10.0, 5.0, 0.75])
    origins = np.array([[2.0 * k, 0.0, 0.8] for k in range(9)])
    dirs = (p - origins) / np.linalg.norm(p - origins, axis=1)[:, None]
    assert not localize(origins, dirs, ["car"] * 9).objects  # 9 < D_min
    assert not localize(np.vstack([origins, origins[:1]]), -np.vstack([dirs, dirs[:1]]), ["car"] * 10).objects

    nan, inf = float("nan"), float("inf")
    bad_o = np.vstack([origins, origins[:4], [[nan, 0.0, 0.8]]])
    bad_d = np.vstack([dirs, [[nan, 0, 0], [inf, 1, 0], [0, 0, 0], dirs[0]], dirs[:1]])
    conf = np.ones(len(bad_o))
    conf[12] = nan
    result = localize(bad_o, bad_d, ["car"] * len(bad_o), confidences=conf)
    assert result.dropped == 5 and not result.objects and len(result.unused) == 9
    tenth = np.array([[19.0, -1.0, 0.8]])
    result = localize(np.vstack([bad_o, tenth]), np.vstack([bad_d, 3.0 * (p - tenth)]), ["car"] * (len(bad_o) + 1),
                      confidences=np.append(conf, 1.0))
    assert result.dropped == 5 and len(result.objects) == 1 and len(result.unused) == 0
    assert np.linalg.norm(result.objects[0].position - p) < 1e-6

    nans = localize(np.full((20, 3), nan), np.ones((20, 3)), ["car"] * 20)
    assert nans.dropped == 20 and not nans.objects


def test_bad_arguments_raise():
    with pytest.raises(ValueError, match="N x 3"):
        localize(np.zeros((3, 2)), np.zeros((3, 3)), ["a"] * 3)
    with pytest.raises(ValueError, match="same length"):
        localize(np.zeros((3, 3)), np.zeros((3, 3)), ["a"] * 2)
    with pytest.raises(ValueError, match="min_detections"):
        localize(np.zeros((3, 3)), np.zeros((3, 3)), ["a"] * 3, options=LocalizerOptions(min_detections=1))
    with pytest.raises(ValueError, match="unknown side"):
        localize(np.zeros((1, 3)), np.ones((1, 3)), ["a"], sides=["top"])


def arc_behind(yaw, seed, side):
    """40 rays at a car facing `yaw`, from cameras on an arc behind it (+-30 deg, 8..15 m)."""
    rng = np.random.default_rng(seed)
    car = np.array([10.0, 5.0, 0.75])
    a = yaw + math.pi + (np.arange(40) % 20 - 10) * 3 * DEG
    rng_ = 8.0 + np.arange(40) % 8
    origins = np.stack([car[0] + rng_ * np.cos(a), car[1] + rng_ * np.sin(a), np.full(40, 0.8)], 1)
    v = car - origins
    az = np.arctan2(v[:, 1], v[:, 0]) + rng.normal(0, 0.5 * DEG, 40)
    el = np.arctan2(v[:, 2], np.hypot(v[:, 0], v[:, 1])) + rng.normal(0, 0.5 * DEG, 40)
    return origins, bearing(az, el), ["car"] * 40, [side] * 40


def test_yaw_from_the_seen_side():
    yaw = 0.3
    for side, expected in [("back", yaw), ("front", yaw + math.pi), ("left", yaw + math.pi / 2),
                           ("right", yaw - math.pi / 2)]:
        o, d, labels, sides = arc_behind(yaw, 1, side)
        (x,) = localize(o, d, labels, sides=sides).objects
        assert x.yaw_known
        assert abs(math.remainder(x.yaw - expected, 2 * math.pi)) < 3 * DEG
    o, d, labels, sides = arc_behind(yaw, 1, "")
    (x,) = localize(o, d, labels, sides=sides).objects
    assert not x.yaw_known
    mixed = ["back" if k % 2 else "front" for k in range(40)]
    (x,) = localize(o, d, labels, sides=mixed).objects
    assert not x.yaw_known


def cpp_options(opt):
    c = CPP.Options()
    for name in vars(opt):
        setattr(c, name, getattr(opt, name))
    return c


def assert_same(py, cpp):
    assert py.dropped == cpp.dropped
    assert list(py.unused) == list(cpp.unused)
    assert len(py.objects) == len(cpp.objects)
    for a, b in zip(py.objects, cpp.objects):
        assert a.label == b.label
        assert list(a.support) == list(b.support)
        assert np.allclose(a.position, b.position, atol=1e-9)
        assert np.allclose(a.covariance, b.covariance, rtol=1e-6, atol=1e-15)
        assert a.yaw_known == b.yaw_known and abs(a.yaw - b.yaw) < 1e-9
        assert abs(a.confidence - b.confidence) < 1e-12 and abs(a.rms_angle - b.rms_angle) < 1e-12


@needs_cpp
@pytest.mark.parametrize("opt", [LocalizerOptions(), LocalizerOptions(sample_size=150, seed=7),
                                 LocalizerOptions(ground_plane=True, angle_threshold=0.03, min_detections=15),
                                 LocalizerOptions(angle_threshold=0.0, distance_threshold=0.5, min_range=3.0,
                                                  min_detections=15, weight_by_range=False)])
def test_agrees_with_the_cpp_core(opt):
    o, d, labels, sides = scene(TRUTH, 0.5 * DEG, 0.3, 5, step=0.5, side="back")
    o[3, 1] = float("nan")
    d[7] = 0.0
    conf = np.linspace(0.2, 1.0, len(o))
    py = localize(o, d, labels, sides=sides, confidences=conf, options=opt)
    cpp = CPP.localize(o, d, labels, sides=sides, confidences=conf, options=cpp_options(opt))
    assert len(py.objects) == 5
    assert_same(py, cpp)


@needs_cpp
def test_cpp_bad_arguments_raise():
    with pytest.raises(ValueError, match="N x 3"):
        CPP.localize(np.zeros((3, 2)), np.zeros((3, 3)), ["a"] * 3)
    opt = CPP.Options()
    opt.angle_threshold = 0.0
    with pytest.raises(ValueError, match="angle_threshold or distance_threshold"):
        CPP.localize(np.zeros((3, 3)), np.zeros((3, 3)), ["a"] * 3, options=opt)


@needs_cpp
def test_cpp_object_map_keeps_ids():
    first = CPP.localize(*scene(TRUTH, 0.5 * DEG, 0.3, 8, step=0.5)[:3]).objects
    second = CPP.localize(*scene(TRUTH, 0.5 * DEG, 0.3, 9, step=0.5)[:3]).objects
    m = CPP.ObjectMap(2.0)
    ids1 = m.update(first)
    assert sorted(ids1) == ["car_1", "car_2", "car_3", "container_1", "container_2"]
    ids2 = m.update(second)
    for a, i in zip(first, ids1):
        for b, j in zip(second, ids2):
            if np.linalg.norm(np.asarray(a.position) - b.position) < 0.5:
                assert i == j
    assert len(m.objects) == 5 and all(x.updates == 2 for x in m.objects)
