"""Online fern detector on simulator panoramas (tunnel_accident): learn from one box, re-detect along a path.

Run: source devel/setup.bash (devel's nifti_sim carries _kernels), then
    PYTHONPATH=src/nifti_vision/src:$PYTHONPATH .venv/bin/python -m pytest -q src/nifti_vision/test/unit
Measured with the default parameters (seed 0), IoU >= 0.5 against the projected ground truth:
container_3 path (13 frames): process() 12/13, frozen detect() 8/13; car_1 path (10 frames): 10/10 and 8/10.
The asserted bounds leave room for numeric differences between machines.
"""
import dataclasses
import math

import numpy as np
import pytest

sim_mod = pytest.importorskip("nifti_sim.simulator", reason="nifti_sim._kernels not built: source devel/setup.bash")
from nifti_sim.world import load_world  # noqa: E402

from nifti_vision.online_ferns import (FernParams, InstanceDetectorBank, OnlineFernDetector,  # noqa: E402
                                       box_iou, check_box)
from nifti_vision.projection import circular_span, object_box_in_panorama  # noqa: E402

WIDTH = 1024
# Radial approach to container_3 (its door end), 10 m -> 6.5 m -> 12 m, turning by up to 0.3 rad.
CONTAINER_PATH = [(55 - math.cos(0.17) * r, 21.5 - math.sin(0.17) * r, 0.3 * math.sin(r))
                  for r in (10, 9.5, 9, 8.5, 8, 7.5, 7, 6.5, 7, 8, 9, 10, 11, 12)]
# Towards the rear of car_1 and back, 7 m -> 4.5 m -> 9 m.
CAR_PATH = [(14 - r, 16.6, 0.25 * math.sin(r)) for r in (7, 6.5, 6, 5.5, 5, 4.5, 5, 6, 7, 8, 9)]
HIDDEN_POSES = [(30.0, 6.0, 0.0), (20.0, 32.0, 1.0), (8.0, 30.0, -2.0)]  # rooms from which container_3 is unseen


@pytest.fixture(scope="module")
def world():
    return load_world("tunnel_accident")


def make_sim(world):
    return sim_mod.Simulator(world, seed=0)


def obj(world, oid):
    return next(o for o in world.objects if o.id == oid)


def frames(sim, target, poses):
    """(image, ground-truth box or None) per pose."""
    out = []
    for pose in poses:
        sim.true_pose = pose
        out.append((sim.panorama(), object_box_in_panorama(sim.camera_model, pose, sim.camera.z, target, sim.kernel)))
    return out


def hit(dets, gt):
    return bool(dets) and gt is not None and box_iou([dets[0][0]], gt, WIDTH)[0] >= 0.5


def run_path(world, oid, poses):
    """Learn at the first pose; (online hits, frozen hits, frames) over the rest."""
    seq = frames(make_sim(world), obj(world, oid), poses)
    image, gt = seq[0]
    online = OnlineFernDetector().learn(image, gt)
    frozen = OnlineFernDetector.from_state(online.state())
    online_hits = [hit(online.process(im), g) for im, g in seq[1:]]
    frozen_hits = [hit(frozen.detect(im), g) for im, g in seq[1:]]
    return online_hits, frozen_hits, seq, online


@pytest.fixture(scope="module")
def container_run(world):
    return run_path(world, "container_3", CONTAINER_PATH)


@pytest.fixture(scope="module")
def car_run(world):
    return run_path(world, "car_1", CAR_PATH)


# --- projection -------------------------------------------------------------------------------------------
def test_ground_truth_box_covers_object_pixels(world, container_run):
    _, _, seq, _ = container_run
    image, gt = seq[0]
    x, y, w, h = (int(round(v)) for v in gt)
    patch = image[y:y + h, x:x + w].astype(float)
    r, g, b = patch[..., 0].mean(), patch[..., 1].mean(), patch[..., 2].mean()
    assert g > r + 20 and g > b + 20  # container_3 is green
    below = image[y + h + 3:y + h + 13, x:x + w].astype(float)  # the floor under it is grey
    assert abs(below[..., 1].mean() - below[..., 0].mean()) < 10


def test_ground_truth_none_when_hidden(world):
    sim = make_sim(world)
    for pose in HIDDEN_POSES:
        assert object_box_in_panorama(sim.camera_model, pose, sim.camera.z, obj(world, "container_3"),
                                      sim.kernel) is None


def test_circular_span():
    m = np.zeros(10, bool)
    m[[8, 9, 0, 1]] = True
    assert circular_span(m) == (8, 4)
    m[:] = False
    m[3:6] = True
    assert circular_span(m) == (3, 3)
    assert circular_span(np.zeros(5, bool)) is None


# --- re-detection ------------------------------------------------------------------------------------------
def test_container_redetected_along_path(container_run):
    online_hits, _, _, _ = container_run
    assert np.mean(online_hits) >= 0.75, online_hits  # measured 12/13


def test_car_redetected_along_path(car_run):
    online_hits, _, _, _ = car_run
    assert np.mean(online_hits) >= 0.75, online_hits  # measured 10/10


def test_online_update_keeps_or_improves_recall(container_run, car_run):
    for online_hits, frozen_hits, _, _ in (container_run, car_run):
        assert sum(online_hits) >= sum(frozen_hits), (online_hits, frozen_hits)


def test_ensembles_diverge_online(container_run):
    det = container_run[3]
    # same features, different update parameters: after the sequence their counts differ
    assert not np.allclose(det.counts[0], det.counts[1])


def test_no_detection_where_object_is_hidden(world, container_run):
    det = OnlineFernDetector.from_state(container_run[3].state())
    sim = make_sim(world)
    for image, gt in frames(sim, obj(world, "container_3"), HIDDEN_POSES):
        assert gt is None
        assert det.detect(image) == []
        det.reset_track()
        assert det.process(image) == []


def test_not_confused_with_other_colour(world, container_run):
    """The same container painted blue at the same place (same texture seed) is not detected."""
    learnt = container_run[3]
    blue = [dataclasses.replace(o, color="blue") if o.id == "container_3" else o for o in world.objects]
    blue_world = dataclasses.replace(world, objects=blue)
    green_seq = frames(make_sim(world), obj(world, "container_3"), CONTAINER_PATH[1:8])
    blue_seq = frames(make_sim(blue_world), obj(blue_world, "container_3"), CONTAINER_PATH[1:8])
    det = OnlineFernDetector.from_state(learnt.state())
    green_hits = sum(hit(det.detect(im), g) for im, g in green_seq)
    blue_hits = sum(any(box_iou([b], g, WIDTH)[0] >= 0.3 for b, _ in det.detect(im)) for im, g in blue_seq)
    assert green_hits >= 4
    assert blue_hits == 0


def test_seam_wrap_around(world, car_run):
    sim = make_sim(world)
    target = obj(world, "car_1")
    (im_mid, gt_mid), (im_seam, gt_seam) = frames(sim, target, [(8.0, 16.6, 0.0), (8.0, 16.6, math.pi)])
    assert gt_seam[0] + gt_seam[2] > WIDTH  # the car straddles the seam
    det = OnlineFernDetector.from_state(car_run[3].state())
    assert hit(det.detect(im_seam), gt_seam)
    # learning from a box that crosses the seam, re-detecting it in the middle of the image
    seam_learnt = OnlineFernDetector().learn(im_seam, gt_seam)
    assert hit(seam_learnt.detect(im_mid), gt_mid)


def test_iou_wraps():
    assert box_iou([[1000, 0, 48, 10]], (0, 0, 24, 10), WIDTH)[0] == pytest.approx(0.5)
    assert box_iou([[1000, 0, 48, 10]], (0, 0, 24, 10))[0] == 0.0


# --- API ---------------------------------------------------------------------------------------------------
def test_bad_input(container_run):
    _, _, seq, learnt = container_run
    image, gt = seq[0]
    det = OnlineFernDetector()
    with pytest.raises(RuntimeError):
        det.detect(image)
    for box in [(-5, 10, 40, 40), (1030, 10, 40, 40), (10, 240, 40, 40), (10, 10, 0, 40), (10, 10, 40, -1),
                (10, 10, 4, 4), (10, 10, 600, 40), (1, 2, 3), "box", (np.nan, 1, 40, 40)]:
        with pytest.raises(ValueError):
            det.learn(image, box)
    assert not det.learnt  # a failed learn leaves nothing half-learnt
    for bad in [image.astype(np.float32), image[..., 0], image[..., :2], image.tolist(), image[:100]]:
        with pytest.raises(ValueError):
            learnt.detect(bad)
    with pytest.raises(ValueError):
        det.learn(image.astype(np.float32), gt)
    with pytest.raises(ValueError):
        learnt.update(image, [((2000, 0, 10, 10), 0.9)])
    with pytest.raises(ValueError):
        check_box((10, 10, 20, 20, 5), image.shape)


def test_deterministic_with_seed(world):
    image, gt = frames(make_sim(world), obj(world, "car_1"), [CAR_PATH[0]])[0]
    a = OnlineFernDetector(FernParams(seed=3)).learn(image, gt)
    b = OnlineFernDetector(FernParams(seed=3)).learn(image, gt)
    c = OnlineFernDetector(FernParams(seed=4)).learn(image, gt)
    assert np.array_equal(a.counts, b.counts) and np.array_equal(a.features, b.features)
    assert not np.array_equal(a.features, c.features)


def test_save_load_round_trip(tmp_path, car_run):
    _, _, seq, learnt = car_run
    path = tmp_path / "car.npz"
    learnt.save(path)
    loaded = OnlineFernDetector.load(path)
    assert np.array_equal(loaded.counts, learnt.counts)
    for image, _ in seq[1:4]:
        assert loaded.detect(image) == OnlineFernDetector.from_state(learnt.state()).detect(image)
    broken = dict(np.load(path))
    del broken["counts"]
    np.savez(tmp_path / "broken.npz", **broken)
    with pytest.raises(ValueError):
        OnlineFernDetector.load(tmp_path / "broken.npz")


def test_bank_holds_instances(tmp_path, world):
    seq = frames(make_sim(world), obj(world, "car_1"), CAR_PATH[:3])
    cont = frames(make_sim(world), obj(world, "container_3"), CONTAINER_PATH[:1])
    bank = InstanceDetectorBank()
    bank.learn("car_1", "car", *seq[0])
    bank.learn("container_3", "container", *cont[0])
    with pytest.raises(ValueError):
        bank.learn("", "car", *seq[0])
    with pytest.raises(ValueError):
        bank.learn("car_2", "car", seq[0][0], (2000, 0, 10, 10))
    assert "car_2" not in bank and len(bank) == 2
    bank.save(tmp_path / "bank.npz")
    loaded = InstanceDetectorBank.load(tmp_path / "bank.npz")
    assert loaded.detectors["car_1"].label == "car" and loaded.detectors["container_3"].label == "container"
    result = loaded.process(seq[2][0])
    assert hit(result["car_1"], seq[2][1])
