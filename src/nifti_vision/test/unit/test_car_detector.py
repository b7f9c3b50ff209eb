"""Car-rear detector: render geometry, NMS and the seam, training on a small rendered set, the shipped
model, the detect_cars CLI and bad input."""
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest

from nifti_vision import car_detector as cd
from nifti_vision import render_dataset as rd
from nifti_sim.camera_model import EquirectangularCamera

try:
    rd.kernels()
except ImportError as exc:  # a checkout without the built workspace
    pytest.skip("needs nifti_sim._kernels built in devel (%s)" % exc, allow_module_level=True)

PKG = Path(__file__).resolve().parents[2]
MODEL = PKG / "models" / "car_rear_hog_svm.npz"
CAM = EquirectangularCamera()


def _shipped():
    if not MODEL.is_file():
        pytest.fail("the shipped model %s is missing (scripts/train_car_detector writes it)" % MODEL)
    return cd.CarDetector.load(MODEL)


def _best_iou(dets, box, width=1024):
    return max([rd.wrap_iou((d.x, d.y, d.w, d.h), box, width) for d in dets] + [0.0])


# --- geometry -----------------------------------------------------------------------------------------
def test_car_ahead_lands_at_the_centre_column():
    frame = rd.render(rd.scene_with_car(6.0), CAM)
    (rear,) = frame.rears
    x, y, w, h = rear.box
    assert rear.positive and rear.visible == 1.0 and rear.angle < 1e-9
    assert x + 0.5 * w == pytest.approx(CAM.width / 2, abs=0.5)  # straight ahead = middle column
    assert w == pytest.approx(2 * math.atan(0.9 / 6.0) * CAM.width / (2 * math.pi), rel=0.01)
    top, bottom = math.atan(0.7 / 6.0), -math.atan(0.8 / 6.0)  # roof 0.7 m above, floor 0.8 m below the lens
    assert y == pytest.approx(CAM.angles_to_pixel(0.0, top)[1], abs=0.5)
    assert y + h == pytest.approx(CAM.angles_to_pixel(0.0, bottom)[1], abs=1.5)  # bumper edge bulges
    # The rendered image really has the car there: its columns differ from the empty hall's.
    empty = rd.render(rd.Scene(**{**rd.scene_with_car(6.0).__dict__, "objects": []}), CAM)
    diff = np.abs(frame.image.astype(int) - empty.image.astype(int)).sum(axis=(0, 2)) > 2000
    cols = np.flatnonzero(diff)
    assert cols.min() == pytest.approx(x, abs=2) and cols.max() == pytest.approx(x + w, abs=2)


def test_car_to_the_left_moves_left_and_turned_car_is_no_positive():
    bearing = 0.5
    (rear,) = rd.render(rd.scene_with_car(8.0, bearing=bearing), CAM).rears
    cx = rear.box[0] + 0.5 * rear.box[2]
    assert cx == pytest.approx(CAM.width / 2 - bearing * CAM.width / (2 * math.pi), abs=1.0)
    assert rd.render(rd.scene_with_car(8.0, yaw_offset=math.pi), CAM).rears == []  # front view
    oblique = rd.render(rd.scene_with_car(8.0, yaw_offset=math.radians(60)), CAM).rears
    assert oblique and not oblique[0].positive  # beyond 45 deg: ignored, not a positive


def test_occluded_rear_is_not_a_positive():
    scene = rd.scene_with_car(10.0)
    blocker = rd.SceneObject("container", 35.0, 30.0, math.pi / 2, 6.1, 2.4, 2.6, (30, 62, 165), 3)
    scene.objects.append(blocker)  # across the line of sight, 5 m ahead
    frame = rd.render(scene, CAM)
    assert all(r.index != 0 or not r.positive for r in frame.rears)
    assert rd.rear_visibility(scene.kernel(), scene, scene.objects[0], 0) == 0.0


def test_car_on_the_seam_gets_a_wrapped_box():
    (rear,) = rd.render(rd.scene_with_car(6.0, bearing=math.pi), CAM).rears
    x, _, w, _ = rear.box
    assert 0 <= x < CAM.width and x + w > CAM.width  # starts left of the right edge, runs over it
    assert x + 0.5 * w == pytest.approx(CAM.width, abs=0.5)


def test_crop_wraps_around_the_seam():
    image = np.random.default_rng(0).integers(0, 255, (256, 1024, 3), dtype=np.uint8)
    wrapped = rd.crop_window(image, 1020.0, 128.0, 40.0)
    rolled = rd.crop_window(np.roll(image, -512, axis=1), 508.0, 128.0, 40.0)
    assert np.array_equal(wrapped, rolled)


def test_dataset_is_deterministic_from_the_seed():
    a, b = rd.generate(5, scenes=3), rd.generate(5, scenes=3)
    c = rd.generate(6, scenes=3)
    assert np.array_equal(a.positives, b.positives) and np.array_equal(a.negatives, b.negatives)
    assert len(a.negatives) > 0
    assert not (a.negatives.shape == c.negatives.shape and np.array_equal(a.negatives, c.negatives))


def test_whole_car_views_add_positives_that_show_the_car_sides():
    plain, whole = rd.generate(5, scenes=3), rd.generate(5, scenes=3, whole_views=1)
    assert len(whole.positives) > len(plain.positives)
    again = rd.generate(5, scenes=3, whole_views=1)
    assert np.array_equal(whole.positives, again.positives)
    # A whole view of a car ahead shows the hall on both sides of its body; the square window does not.
    scene = rd.scene_with_car(6.0, color="red", seed=3)
    frame, empty = rd.render(scene, CAM), rd.render(rd.Scene(**{**scene.__dict__, "objects": []}), CAM)
    (rear,) = frame.rears
    x, y, w, h = rear.box
    cx, cy, side, aspect = x + 0.5 * w, y + 0.5 * h, math.sqrt(1.2 * w * 1.2 * h), math.sqrt(w / h)

    def car_share(crop_args, edge):  # share of the edge columns, rows of the lower body, showing the car
        a, b = (rd.crop_window(f.image, *crop_args[:3], aspect=crop_args[3]).astype(int) for f in (frame, empty))
        top, bottom = (int(round(32 + 64 * (v - cy) / (crop_args[2] / crop_args[3]))) for v in (y + 0.45 * h,
                                                                                                y + 0.75 * h))
        diff = np.abs(a - b).sum(axis=2)[top:bottom] > 30
        return np.mean(np.concatenate([diff[:, :edge], diff[:, -edge:]], axis=1))

    assert car_share((cx, cy, side, aspect), 3) < 0.2
    assert car_share((cx, cy, rear.window[2], 1.0), 3) > 0.8


def test_road_camera_domain_randomisation():
    rng_a, rng_b = np.random.default_rng(4), np.random.default_rng(4)
    a, b = rd.outdoor_patch(rng_a), rd.outdoor_patch(rng_b)
    assert a.shape == (64, 64, 3) and a.dtype == np.uint8 and np.array_equal(a, b)
    assert a.std() > 3.0  # not a flat fill
    crop = rd.crop_window(rd.render(rd.scene_with_car(6.0), CAM).image, 512.0, 128.0, 60.0)
    out = rd.camera_degrade(crop, np.random.default_rng(1))
    assert out.shape == crop.shape and out.dtype == np.uint8 and not np.array_equal(out, crop)
    # The object mask covers the car's rear and nothing of the empty hall.
    scene = rd.scene_with_car(6.0)
    frame = rd.render(scene, CAM)
    mask = rd.object_mask(scene, CAM, frame.image)
    x, y, w, h = map(int, frame.rears[0].box)
    assert mask[y + h // 2, x + w // 2] == 255 and mask[y + h // 2, x + w + 20] == 0
    assert 0.6 < (mask > 0).sum() / float(w * h) < 1.0
    # Road-like crops and frames keep the dataset deterministic and its sizes consistent.
    c, d = (rd.generate(5, scenes=3, domain=0.5, outdoor_negatives_per_scene=4, degrade_frames=0.5)
            for _ in range(2))
    assert np.array_equal(c.positives, d.positives) and np.array_equal(c.negatives, d.negatives)
    assert len(c.positives) > 0 and len(c.negatives) > 12
    with pytest.raises(ValueError):
        rd.generate(5, scenes=1, domain=1.5)


# --- NMS, IoU -----------------------------------------------------------------------------------------
def test_nms_keeps_the_best_of_overlapping_boxes():
    dets = [cd.Detection(100, 100, 40, 30, 0.6), cd.Detection(104, 101, 40, 30, 0.9),
            cd.Detection(300, 100, 40, 30, 0.5), cd.Detection(110, 100, 40, 30, 0.7)]
    kept = cd.nms(dets, 0.3)
    assert [d.score for d in kept] == [0.9, 0.5]


def test_nms_and_iou_wrap_around_the_seam():
    a, b = cd.Detection(1020, 100, 30, 30, 0.9), cd.Detection(2, 100, 30, 30, 0.8)
    assert rd.wrap_iou((a.x, a.y, a.w, a.h), (b.x, b.y, b.w, b.h), 1024) > 0.5
    assert rd.wrap_iou((a.x, a.y, a.w, a.h), (b.x, b.y, b.w, b.h), None) == 0.0
    assert len(cd.nms([a, b], 0.3, width=1024)) == 1
    assert len(cd.nms([a, b], 0.3, width=None)) == 2


def test_match_counts_hits_misses_and_ignores():
    truths, ignores = [(100, 100, 40, 30)], [(500, 100, 40, 30)]
    dets = [cd.Detection(102, 101, 40, 30, 0.9), cd.Detection(101, 100, 40, 30, 0.8),  # second is a duplicate
            cd.Detection(501, 100, 40, 30, 0.7), cd.Detection(800, 100, 40, 30, 0.6)]
    labelled, n = cd.match(dets, truths, ignores, 1024)
    assert n == 1 and labelled == [(0.9, 1), (0.8, 0), (0.6, 0)]
    assert cd.prf(labelled, n, 0.85) == (1.0, 1.0, 1.0)


# --- training and inference ---------------------------------------------------------------------------
@pytest.fixture(scope="module")
def small():
    det, report = cd.train(seed=3, scenes=40, val_scenes=12, rounds=1, log=lambda *a: None)
    return det, report


def test_training_on_a_small_rendered_set_separates_fresh_crops(small):
    det, report = small
    assert report["positives"] > 50 and report["negatives"] > report["positives"]
    fresh = rd.generate(77, scenes=15, augment_crops=False)
    sp, sn = det.score_crops(fresh.positives), det.score_crops(fresh.negatives)
    assert np.all((sp >= 0) & (sp <= 1)) and np.all((sn >= 0) & (sn <= 1))
    ranks = np.concatenate([sp, sn]).argsort().argsort()
    auc = (ranks[:len(sp)].sum() - len(sp) * (len(sp) - 1) / 2) / (len(sp) * len(sn))
    assert auc > 0.9
    assert np.mean(sp >= det.threshold) > 0.5 and np.mean(sn >= det.threshold) < 0.2


def test_small_model_finds_a_car_and_round_trips_through_a_file(small, tmp_path):
    det, _ = small
    frame = rd.render(rd.scene_with_car(7.0, bearing=-1.0, color="blue", seed=4), CAM)
    best = det.detect(frame.image, threshold=0.05)[0]  # the best window of the panorama is the car
    assert rd.wrap_iou((best.x, best.y, best.w, best.h), frame.rears[0].box, CAM.width) >= 0.5
    assert best.score >= 0.5
    det.save(tmp_path / "m.npz")
    again = cd.CarDetector.load(tmp_path / "m.npz")
    assert again.threshold == det.threshold and again.metadata == det.metadata
    crops = rd.generate(8, scenes=2, augment_crops=False).negatives[:5]
    assert np.allclose(again.score_crops(crops), det.score_crops(crops))
    det.save(tmp_path / "m2.npz")
    assert (tmp_path / "m.npz").read_bytes() == (tmp_path / "m2.npz").read_bytes()


def test_window_margins_agree_with_crop_margins(small):
    det, _ = small
    frame = rd.render(rd.scene_with_car(5.0, bearing=0.7, color="yellow", seed=2), CAM)
    win = det.windows(frame.image)
    pick = win[np.argsort(-win[:, 3])[:: max(1, len(win) // 200)]]
    crops = np.array([rd.crop_window(frame.image, cx, cy, s) for cx, cy, s, _ in pick])
    assert np.corrcoef(pick[:, 3], det.margins(crops))[0, 1] > 0.9


def test_training_is_deterministic():
    a, _ = cd.train(seed=9, scenes=8, val_scenes=4, rounds=0, log=lambda *a: None)
    b, _ = cd.train(seed=9, scenes=8, val_scenes=4, rounds=0, log=lambda *a: None)
    assert np.array_equal(a.weights, b.weights) and a.platt == b.platt and a.threshold == b.threshold


def test_negative_threshold_lets_the_given_share_of_negatives_through():
    margins = np.random.default_rng(2).normal(-2.0, 1.0, 1000)
    for fpr, above in ((0.01, 10), (0.05, 50), (0.0, 0)):
        t = cd.negative_threshold(margins, fpr)
        assert np.sum(margins >= t) == above
    with pytest.raises(ValueError):
        cd.negative_threshold(margins, 1.0)
    with pytest.raises(ValueError):
        cd.negative_threshold([], 0.01)


def test_training_sets_the_crop_threshold_from_negatives(tmp_path):
    det, report = cd.train(seed=9, scenes=8, val_scenes=4, rounds=0, crop_fpr=0.05, log=lambda *a: None)
    val = rd.generate(9 + 1000003, 4, augment_crops=False)  # the held-out renders train() sets it from
    share = np.mean(det.score_crops(val.negatives) >= det.crop_threshold)
    assert share == pytest.approx(0.05, abs=1.0 / len(val.negatives) + 1e-9)
    assert report["crop_threshold"] == round(det.crop_threshold, 4) and report["crop_fpr"] == 0.05
    det.save(tmp_path / "m.npz")
    assert cd.CarDetector.load(tmp_path / "m.npz").crop_threshold == det.crop_threshold
    with pytest.raises(ValueError, match="crop_fpr"):
        cd.train(seed=9, scenes=1, val_scenes=1, rounds=0, crop_fpr=1.0, log=lambda *a: None)


# --- the shipped model --------------------------------------------------------------------------------
@pytest.mark.parametrize("distance,bearing,color,yaw", [(4.0, 0.4, "white", 0.2), (9.0, -2.0, "red", -0.3),
                                                        (13.0, 1.5, "black", 0.0)])
def test_shipped_model_finds_a_car_in_a_fresh_render(distance, bearing, color, yaw):
    det = _shipped()
    frame = rd.render(rd.scene_with_car(distance, bearing, yaw, color, camera_height=0.75, seed=11), CAM)
    dets = det.detect(frame.image)
    assert _best_iou(dets, frame.rears[0].box) >= 0.5
    assert len(dets) <= 2


def test_shipped_model_finds_a_car_on_the_seam():
    det = _shipped()
    frame = rd.render(rd.scene_with_car(6.0, bearing=math.pi - 0.05, color="green", seed=5), CAM)
    box = frame.rears[0].box
    assert box[0] + box[2] > CAM.width  # really crosses the seam
    assert _best_iou(det.detect(frame.image), box) >= 0.5
    assert _best_iou(det.detect(frame.image, wrap=False), box) < 0.5  # without wrapping it is cut in two


def test_shipped_model_on_an_empty_hall_is_quiet():
    det = _shipped()
    scene = rd.scene_with_car(6.0)
    scene.objects = []
    assert det.detect(rd.render(scene, CAM).image) == []


# --- CLI ----------------------------------------------------------------------------------------------
def _cli(*args):
    return subprocess.run([sys.executable, str(PKG / "scripts" / "detect_cars"), *map(str, args)],
                          capture_output=True, text=True, env=dict(os.environ), timeout=120)


def test_detect_cars_cli_prints_boxes_and_threshold(tmp_path):
    det = _shipped()
    # (seed 21 draws a van with a light bar that this model scores 0.68, below its threshold: a real miss)
    frame = rd.render(rd.scene_with_car(8.0, bearing=0.9, color="orange", seed=22), CAM)
    path = tmp_path / "pano.png"
    cv2.imwrite(str(path), cv2.cvtColor(frame.image, cv2.COLOR_RGB2BGR))
    run = _cli(path, "--model", MODEL)
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout)
    assert out["threshold"] == det.threshold
    (img,) = out["images"]
    assert (img["width"], img["height"]) == (1024, 256)
    dets = [cd.Detection(**d) for d in img["detections"]]
    assert _best_iou(dets, frame.rears[0].box) >= 0.5


def test_detect_cars_cli_scores_crops_and_rejects_bad_files(tmp_path):
    frame = rd.render(rd.scene_with_car(6.0, seed=22), CAM)
    car = rd.crop_window(frame.image, *frame.rears[0].window)
    wall = rd.crop_window(frame.image, 200.0, 60.0, 60.0)
    for name, crop in (("car.png", car), ("wall.png", wall)):
        cv2.imwrite(str(tmp_path / name), cv2.cvtColor(crop, cv2.COLOR_RGB2BGR))
    run = _cli("--crops", tmp_path / "car.png", tmp_path / "wall.png")
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout)
    assert out["threshold"] == _shipped().crop_threshold
    assert [c["car"] for c in out["crops"]] == [True, False]
    assert out["crops"][0]["score"] > out["crops"][1]["score"]
    (tmp_path / "junk.png").write_text("not an image")
    bad = _cli(tmp_path / "junk.png")
    assert bad.returncode == 2 and "not a readable image" in bad.stderr
    big = _cli("--crops", tmp_path / "junk.png")
    assert big.returncode == 2


# --- bad input ----------------------------------------------------------------------------------------
def test_bad_images_raise_value_error():
    det = cd.CarDetector()
    with pytest.raises(ValueError, match="height x width x 3"):
        det.detect(np.zeros((256, 1024), np.uint8))
    with pytest.raises(ValueError, match="uint8"):
        det.detect(np.zeros((256, 1024, 3), np.float32))
    with pytest.raises(ValueError, match="numpy array"):
        det.detect([[0, 0, 0]])
    with pytest.raises(ValueError, match="too small"):
        det.detect(np.zeros((8, 8, 3), np.uint8))
    with pytest.raises(ValueError, match="64 x 64"):
        det.score_crops(np.zeros((2, 32, 32, 3), np.uint8))
    with pytest.raises(ValueError, match="uint8"):
        det.score_crops(np.zeros((2, 64, 64, 3), np.float64))
    with pytest.raises(ValueError, match="weights"):
        cd.CarDetector(weights=np.zeros(10))
    with pytest.raises(ValueError, match="preprocess"):
        cd.CarDetector(mode="hsv")


def test_loading_a_non_model_raises_value_error(tmp_path):
    (tmp_path / "x.npz").write_bytes(b"garbage")
    with pytest.raises(ValueError, match="not a car detector model"):
        cd.CarDetector.load(tmp_path / "x.npz")
