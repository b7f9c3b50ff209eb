"""Category car detector for rear views: HOG (OpenCV) + linear SVM, multi-scale sliding window over the
equirectangular panorama (wrapping around its seam), non-maximum suppression and a logistic score in
[0, 1]. Trained on simulator renders only (render_dataset), with hard-negative mining on full panoramas.

HOG of a 64 x 64 window: 16 x 16 blocks on an 8 px grid, 8 x 8 cells, 9 bins = 7 x 7 blocks x 36. The
detector computes the block grid once per scaled image strip and scores every window as a sum of 49
block dot products, so a window's features equal those of its 64 x 64 crop (up to the border gradient).
"""
import io
import json
import math
import time
import zipfile
from dataclasses import dataclass

import cv2
import numpy as np

from nifti_vision import render_dataset as rd

WINDOW = rd.WINDOW
BLOCK, STRIDE, CELL, BINS = 16, 8, 8, 9
GRID = (WINDOW - BLOCK) // STRIDE + 1  # blocks per window side (7)
BLOCK_LEN = (BLOCK // CELL) ** 2 * BINS  # 36
FEATURES = GRID * GRID * BLOCK_LEN
PREPROCESS = ("rgb", "gray", "gray_eq")
FORMAT_VERSION = 1


@dataclass
class Detection:
    x: float  # left column, pixels; in [0, width) for panoramas, the box may run over the right edge
    y: float
    w: float
    h: float
    score: float  # calibrated car probability in [0, 1]


def _hog(width, height):
    return cv2.HOGDescriptor((width, height), (BLOCK, BLOCK), (STRIDE, STRIDE), (CELL, CELL), BINS)


def _check_image(image, name="image"):
    if not isinstance(image, np.ndarray):
        raise ValueError("%s must be a numpy array, got %s" % (name, type(image).__name__))
    if image.dtype != np.uint8:
        raise ValueError("%s must be uint8 RGB, got dtype %s" % (name, image.dtype))
    if image.ndim != 3 or image.shape[2] != 3:
        raise ValueError("%s must be height x width x 3 (RGB), got shape %s" % (name, image.shape))


def preprocess(image, mode):
    """The image HOG sees: RGB (max gradient over channels), grey, or grey with CLAHE equalisation."""
    if mode == "rgb":
        return np.ascontiguousarray(image)
    grey = cv2.cvtColor(image, cv2.COLOR_RGB2GRAY)
    if mode == "gray_eq":
        grey = cv2.createCLAHE(clipLimit=2.0, tileGridSize=(4, 4)).apply(grey)
    return grey


def block_grid(image):
    """HOG blocks of a whole image as (block rows, block cols, 36); sides must be 16 + 8k pixels."""
    h, w = image.shape[:2]
    if (h - BLOCK) % STRIDE or (w - BLOCK) % STRIDE or h < BLOCK or w < BLOCK:
        raise ValueError("HOG image sides must be 16 + 8k pixels, got %d x %d" % (w, h))
    d = _hog(w, h).compute(image)
    return d.reshape((w - BLOCK) // STRIDE + 1, (h - BLOCK) // STRIDE + 1, BLOCK_LEN).transpose(1, 0, 2)


def _ious(box, boxes, width):
    """IoU of one box (x, y, w, h) with boxes (N, 4), wrapping around `width` (None: no wrap)."""
    ix = np.zeros(len(boxes))
    for shift in ((0.0,) if width is None else (-width, 0.0, width)):
        xs = boxes[:, 0] + shift
        ix = np.maximum(ix, np.minimum(box[0] + box[2], xs + boxes[:, 2]) - np.maximum(box[0], xs))
    iy = np.clip(np.minimum(box[1] + box[3], boxes[:, 1] + boxes[:, 3]) - np.maximum(box[1], boxes[:, 1]), 0, None)
    inter = ix * iy
    return inter / (box[2] * box[3] + boxes[:, 2] * boxes[:, 3] - inter)


def nms(detections, iou=0.3, width=None):
    """Greedy non-maximum suppression, best score first; `width` makes boxes wrap around (panorama)."""
    dets = sorted(detections, key=lambda d: -d.score)
    if not dets:
        return []
    boxes = np.array([(d.x, d.y, d.w, d.h) for d in dets], float)
    alive = np.ones(len(dets), bool)
    kept = []
    for i in range(len(dets)):
        if not alive[i]:
            continue
        kept.append(dets[i])
        alive[i + 1:] &= _ious(boxes[i], boxes[i + 1:], width) <= iou
    return kept


def match(detections, truths, ignores=(), width=None, iou=0.5):
    """Greedy matching by descending score: list of (score, label) with label 1 = true positive,
    0 = false positive; detections on ignored regions are dropped. Returns (labelled, number of truths)."""
    free = list(range(len(truths)))
    out = []
    for d in sorted(detections, key=lambda d: -d.score):
        box = (d.x, d.y, d.w, d.h)
        best, best_iou = None, iou
        for i in free:
            v = rd.wrap_iou(box, truths[i], width)
            if v >= best_iou:
                best, best_iou = i, v
        if best is not None:
            free.remove(best)
            out.append((d.score, 1))
        elif not any(rd.wrap_iou(box, g, width) >= iou for g in ignores):
            out.append((d.score, 0))
    return out, len(truths)


def prf(labelled, truths, threshold):
    """(precision, recall, F1) of matched detections at a score threshold."""
    tp = sum(1 for s, l in labelled if s >= threshold and l)
    fp = sum(1 for s, l in labelled if s >= threshold and not l)
    p = tp / (tp + fp) if tp + fp else 1.0
    r = tp / truths if truths else 1.0
    return p, r, (2 * p * r / (p + r) if p + r else 0.0)


def best_threshold(labelled, truths, floor=0.05):
    """Score threshold of the highest F1 (midway to the next lower score), never below floor."""
    ranked = sorted(labelled, key=lambda t: -t[0])
    best, best_f1, tp = 0.5, -1.0, 0
    for k, (s, l) in enumerate(ranked):
        tp += l
        p, r = tp / (k + 1), tp / max(truths, 1)
        f1 = 2 * p * r / (p + r) if p + r else 0.0
        if f1 > best_f1 and s >= floor:
            nxt = ranked[k + 1][0] if k + 1 < len(ranked) else floor
            best, best_f1 = max(floor, 0.5 * (s + nxt)), f1
    return best


def negative_threshold(margins, fpr):
    """SVM margin above which a fraction `fpr` of negative crops lies (midway between the two margins
    around that rank): a threshold set by negatives alone, with no look at how positives score."""
    m = np.sort(np.asarray(margins, float))[::-1]
    if not len(m):
        raise ValueError("need negative margins to set a threshold")
    if not 0.0 <= fpr < 1.0:
        raise ValueError("fpr must be in [0, 1), got %r" % fpr)
    k = int(math.floor(fpr * len(m)))  # negatives allowed above the threshold
    if k == 0:
        return float(m[0]) + 1e-3
    return 0.5 * float(m[k - 1] + m[k])


class CarDetector:
    def __init__(self, weights=None, bias=0.0, platt=(1.0, 0.0), threshold=0.5, mode="gray",
                 min_side=20.0, max_side=160.0, scale_step=1.15, band=0.3, nms_iou=0.3,
                 elevation_range=(-math.pi / 4, math.pi / 4), metadata=None, crop_threshold=None):
        if mode not in PREPROCESS:
            raise ValueError("preprocess mode must be one of %s, got %r" % (", ".join(PREPROCESS), mode))
        if not (0 < min_side <= max_side) or scale_step <= 1.0:
            raise ValueError("need 0 < min_side <= max_side and scale_step > 1, got %r, %r, %r"
                             % (min_side, max_side, scale_step))
        self.weights = np.zeros(FEATURES, np.float32) if weights is None else np.asarray(weights, np.float32)
        if self.weights.shape != (FEATURES,):
            raise ValueError("weights must have %d values, got shape %s" % (FEATURES, self.weights.shape))
        self.bias = float(bias)
        self.platt = (float(platt[0]), float(platt[1]))
        self.threshold = float(threshold)  # detections in panoramas
        # Decisions on single crops (score_crops), a balanced car / not-car question; None: as detections.
        self.crop_threshold = self.threshold if crop_threshold is None else float(crop_threshold)
        self.mode = mode
        self.min_side, self.max_side, self.scale_step = float(min_side), float(max_side), float(scale_step)
        self.band = float(band)
        self.nms_iou = float(nms_iou)
        self.elevation_range = (float(elevation_range[0]), float(elevation_range[1]))
        self.metadata = dict(metadata or {})

    # --- crops ----------------------------------------------------------------------------------------
    def features(self, crops):
        """HOG features (N, 1764) float32 of 64 x 64 RGB uint8 crops (array (N, 64, 64, 3) or a list)."""
        crops = self._check_crops(crops)
        out = np.empty((len(crops), FEATURES), np.float32)
        for i, crop in enumerate(crops):
            out[i] = block_grid(preprocess(crop, self.mode)).ravel()
        return out

    def margins(self, crops):
        return self.features(crops) @ self.weights + self.bias

    def probability(self, margin):
        a, b = self.platt
        return 1.0 / (1.0 + np.exp(-(a * np.asarray(margin, float) + b)))

    def score_crops(self, crops):
        """Car probability in [0, 1] of each 64 x 64 crop; compare with self.crop_threshold."""
        return self.probability(self.margins(crops))

    @staticmethod
    def _check_crops(crops):
        if isinstance(crops, np.ndarray) and crops.ndim == 3:
            crops = crops[None]
        if isinstance(crops, (list, tuple)):
            for i, c in enumerate(crops):
                _check_image(c, "crop %d" % i)
            crops = np.array(crops) if crops else np.zeros((0, WINDOW, WINDOW, 3), np.uint8)
        if not isinstance(crops, np.ndarray) or crops.dtype != np.uint8:
            raise ValueError("crops must be uint8 RGB arrays, got %s" % getattr(crops, "dtype", type(crops)))
        if crops.ndim != 4 or crops.shape[1:] != (WINDOW, WINDOW, 3):
            raise ValueError("crops must be N x 64 x 64 x 3, got shape %s" % (crops.shape,))
        return crops

    # --- panoramas ------------------------------------------------------------------------------------
    def sides(self):
        """Window sides (pixels of the input image) searched, smallest first."""
        n = int(math.floor(math.log(self.max_side / self.min_side) / math.log(self.scale_step) + 1e-9)) + 1
        return [self.min_side * self.scale_step ** k for k in range(n)]

    def horizon_row(self, height):
        lo, hi = self.elevation_range
        return hi * height / (hi - lo)

    def windows(self, image, wrap=True, band=True):
        """Raw margins of every window: arrays (cx, cy, side, margin) in input pixels. wrap: the image is
        a 360 deg panorama (windows run over the right edge into column 0); band: search only rows where a
        car's rear can be, given the camera model (its centre near the horizon row)."""
        _check_image(image)
        h, w = image.shape[:2]
        if h < WINDOW // 4 or w < WINDOW // 4:
            raise ValueError("image of %d x %d pixels is too small to search" % (w, h))
        prepared = preprocess(image, self.mode)
        v0 = self.horizon_row(h)
        w_block = np.ascontiguousarray(self.weights.reshape(GRID, GRID, BLOCK_LEN).transpose(2, 0, 1))
        out = []
        for side in self.sides():
            if side > min(h, w) and not band:
                break
            scale = WINDOW / side
            if band:
                reach = self.band * side / rd.WINDOW_MARGIN + 6.0
                top = max(0, int(math.floor(v0 - reach - 0.5 * side)))
                bottom = min(h, int(math.ceil(v0 + reach + 0.5 * side)) + 1)
            else:
                top, bottom = 0, h
            if bottom - top < side:
                continue
            strip = prepared[top:bottom]
            pad = int(math.ceil(side + STRIDE / scale)) + 1 if wrap else 0
            if pad:
                strip = np.concatenate([strip, strip[:, :pad]], axis=1)
            sh, sw = strip.shape[:2]
            th = BLOCK + STRIDE * ((int(round(sh * scale)) - BLOCK) // STRIDE)
            tw = BLOCK + STRIDE * ((int(round(sw * scale)) - BLOCK) // STRIDE)
            if th < WINDOW or tw < WINDOW:
                continue
            rw, rh = int(round(sw * scale)), int(round(sh * scale))
            fx, fy = rw / sw, rh / sh
            # Scale the whole strip, then cut it to sides HOG accepts.
            sized = cv2.resize(strip, (rw, rh), interpolation=cv2.INTER_AREA if scale < 1 else cv2.INTER_LINEAR)
            sized = sized[:th, :tw]
            grid = block_grid(np.ascontiguousarray(sized))
            gr, gc = grid.shape[:2]
            nr, nc = gr - GRID + 1, gc - GRID + 1
            # Window score = sum over the 36 block components of a 7 x 7 correlation (plain numpy BLAS is
            # slow here; cv2's filter is not).
            score = np.full((gr, gc), self.bias, np.float32)
            for k in range(BLOCK_LEN):
                score += cv2.filter2D(np.ascontiguousarray(grid[:, :, k]), -1, w_block[k], anchor=(0, 0),
                                      borderType=cv2.BORDER_CONSTANT)
            score = score[:nr, :nc]
            rows, cols = np.mgrid[0:nr, 0:nc]
            x0 = cols.ravel() * STRIDE / fx
            y0 = top + rows.ravel() * STRIDE / fy
            keep = x0 < w if wrap else np.ones_like(x0, bool)
            s = WINDOW / fx
            out.append(np.stack([x0[keep] + 0.5 * s, y0[keep] + 0.5 * s, np.full(keep.sum(), s),
                                 score.ravel()[keep]], axis=1))
        return np.concatenate(out) if out else np.zeros((0, 4))

    def detect(self, image_rgb, threshold=None, wrap=True, band=True, max_candidates=3000):
        """Cars in an RGB uint8 image (a 360 deg panorama by default): Detection list, best first."""
        threshold = self.threshold if threshold is None else float(threshold)
        win = self.windows(image_rgb, wrap=wrap, band=band)
        if len(win) > max_candidates:  # NMS on the best windows only
            win = win[np.argsort(-win[:, 3], kind="stable")[:max_candidates]]
        prob = self.probability(win[:, 3]) if len(win) else np.zeros(0)
        width = image_rgb.shape[1] if wrap else None
        dets = []
        for (cx, cy, side, _), p in zip(win[prob >= threshold], prob[prob >= threshold]):
            x, y, bw, bh = rd.window_box(cx, cy, side)
            dets.append(Detection(float(x % image_rgb.shape[1]) if wrap else float(x), float(y), float(bw),
                                  float(bh), float(p)))
        return nms(dets, self.nms_iou, width)

    # --- training -------------------------------------------------------------------------------------
    def fit(self, positives, negatives, c=0.05, seed=0):
        """Linear SVM (hinge loss, balanced classes) on HOG of crops; returns (pos count, neg count)."""
        from sklearn.svm import LinearSVC

        x = np.concatenate([self.features(positives), self.features(negatives)])
        y = np.concatenate([np.ones(len(positives)), np.zeros(len(negatives))])
        svm = LinearSVC(C=c, loss="hinge", class_weight="balanced", max_iter=20000, random_state=seed)
        svm.fit(x, y)
        self.weights = svm.coef_.ravel().astype(np.float32)
        self.bias = float(svm.intercept_[0])
        return len(positives), len(negatives)

    def calibrate(self, frames, positives, negatives, floor=-3.0):
        """Platt scaling on held-out renders: a logistic fit of the SVM margin of the detections on full
        frames (true vs false after matching) and of held-out crops. Returns (labelled margins, truths)."""
        from sklearn.linear_model import LogisticRegression

        self.platt = (1.0, 0.0)  # scores = sigmoid(margin) while matching
        labelled, truths = self.evaluate(frames, floor=float(self.probability(floor)))
        det_m = np.array([math.log(max(s, 1e-12) / max(1.0 - s, 1e-12)) for s, _ in labelled])
        det_y = np.array([l for _, l in labelled], float)
        m = np.concatenate([det_m, self.margins(positives), self.margins(negatives)])[:, None]
        y = np.concatenate([det_y, np.ones(len(positives)), np.zeros(len(negatives))])
        lr = LogisticRegression(C=1.0).fit(m, y)
        self.platt = (float(lr.coef_[0, 0]), float(lr.intercept_[0]))
        return [(float(self.probability(mm)), l) for mm, l in zip(det_m, det_y.astype(int))], truths

    def mine(self, frames, limit, floor=0.2):
        """Crops of false detections (score >= floor, IoU < 0.3 with every car rear) on full frames."""
        found = []
        for frame in frames:
            width = frame.image.shape[1]
            avoid = [r.box for r in frame.rears]
            for d in self.detect(frame.image, threshold=floor):
                if all(rd.wrap_iou((d.x, d.y, d.w, d.h), a, width) < 0.3 for a in avoid):
                    cx, cy, side = rd.box_window((d.x, d.y, d.w, d.h))
                    found.append((d.score, rd.crop_window(frame.image, cx, cy, side)))
        found.sort(key=lambda t: -t[0])  # stable: ties keep frame order
        return np.array([c for _, c in found[:limit]], np.uint8).reshape(-1, WINDOW, WINDOW, 3)

    def evaluate(self, frames, threshold=None, floor=0.05):
        """(labelled, truths) over frames, for prf/best_threshold; ignored rears do not count."""
        labelled, truths = [], 0
        for frame in frames:
            dets = self.detect(frame.image, threshold=floor)
            pos = [r.box for r in frame.rears if r.positive]
            ign = [r.box for r in frame.rears if not r.positive]
            lab, n = match(dets, pos, ign, frame.image.shape[1])
            labelled += lab
            truths += n
        return labelled, truths

    # --- files ----------------------------------------------------------------------------------------
    def to_dict(self):
        return {"format": FORMAT_VERSION, "bias": self.bias, "platt": list(self.platt),
                "threshold": self.threshold, "crop_threshold": self.crop_threshold, "mode": self.mode,
                "min_side": self.min_side, "max_side": self.max_side, "scale_step": self.scale_step, "band": self.band,
                "nms_iou": self.nms_iou, "elevation_range": list(self.elevation_range),
                "hog": {"window": WINDOW, "block": BLOCK, "stride": STRIDE, "cell": CELL, "bins": BINS},
                "window_margin": rd.WINDOW_MARGIN, "box_aspect": rd.BOX_ASPECT, "metadata": self.metadata}

    def save(self, path):
        """Write an npz (weights + JSON parameters) with fixed zip timestamps: same model, same bytes."""
        entries = {"weights.npy": self.weights,
                   "params.npy": np.frombuffer(json.dumps(self.to_dict(), sort_keys=True).encode(), np.uint8)}
        with zipfile.ZipFile(str(path), "w", zipfile.ZIP_DEFLATED) as z:
            for name, array in entries.items():
                buf = io.BytesIO()
                np.lib.format.write_array(buf, np.ascontiguousarray(array), allow_pickle=False)
                info = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
                info.compress_type = zipfile.ZIP_DEFLATED
                z.writestr(info, buf.getvalue())

    @classmethod
    def load(cls, path):
        try:
            with np.load(str(path), allow_pickle=False) as f:
                weights = f["weights"]
                params = json.loads(bytes(f["params"]).decode())
        except (OSError, KeyError, ValueError, zipfile.BadZipFile) as exc:
            raise ValueError("%s is not a car detector model (%s)" % (path, exc))
        if params.get("format") != FORMAT_VERSION:
            raise ValueError("%s: model format %r, expected %d" % (path, params.get("format"), FORMAT_VERSION))
        hog = params["hog"]
        if (hog["window"], hog["block"], hog["stride"], hog["cell"], hog["bins"]) != (WINDOW, BLOCK, STRIDE,
                                                                                     CELL, BINS):
            raise ValueError("%s: HOG parameters %s differ from this code's" % (path, hog))
        if abs(float(params.get("window_margin", 1.3)) - rd.WINDOW_MARGIN) > 1e-6:
            raise ValueError("%s: trained for windows of %.2f x the rear height, this code uses %.2f (retrain)"
                             % (path, params.get("window_margin", 1.3), rd.WINDOW_MARGIN))
        return cls(weights, params["bias"], params["platt"], params["threshold"], params["mode"],
                   params["min_side"], params["max_side"], params["scale_step"], params["band"],
                   params["nms_iou"], params["elevation_range"], params["metadata"], params.get("crop_threshold"))


def train(seed=0, scenes=400, val_scenes=80, rounds=2, mine_limit=3000, mode="gray", c=0.05,
          augment=True, domain=0.0, outdoor_negatives=0, val_degrade=0.0, car_variety=True,
          positive_max_angle=rd.REAR_MAX_ANGLE, warp=0.12, crop_fpr=0.01, whole_views=1,
          log=print):
    """Train, mine hard negatives, calibrate and pick the threshold, all from renders (augment: False,
    True or "strong"; domain, outdoor_negatives: road-camera look-alike crops and procedural road-side
    negatives; val_degrade: the fraction of held-out panoramas degraded like video before calibration and
    threshold choice; car_variety, positive_max_angle (rad), warp: more varied car proportions, oblique
    rears and squeezed/stretched views among the training positives; see render_dataset.generate).
    The panorama threshold gives the best F1 on held-out panoramas; the crop threshold (score_crops
    decisions) is the score that a fraction crop_fpr of held-out negative crops exceeds, set from negatives
    alone (how rendered cars score plays no part, so it does not inherit their render look). whole_views:
    views per rear of the whole car with a small border, squeezed into the square (render_dataset.generate).
    Returns (detector, report)."""
    if not 0.0 <= crop_fpr < 1.0:
        raise ValueError("crop_fpr must be in [0, 1), got %r" % (crop_fpr,))
    t0 = time.time()
    data = rd.generate(seed, scenes, augment_crops=augment, domain=domain, outdoor_negatives_per_scene=outdoor_negatives,
                       car_variety=car_variety, positive_max_angle=positive_max_angle, warp=warp,
                       whole_views=whole_views)
    val = rd.generate(seed + 1000003, val_scenes, augment_crops=False, domain=domain,
                      outdoor_negatives_per_scene=outdoor_negatives, degrade_frames=val_degrade)
    det = CarDetector(mode=mode)
    pos, neg = data.positives, data.negatives
    log("training set: %d positive, %d negative crops from %d scenes" % (len(pos), len(neg), scenes))
    det.fit(pos, neg, c=c, seed=seed)
    mined_total = 0
    for k in range(rounds):
        hard = det.mine(data.frames, mine_limit, floor=float(det.probability(-1.0)))
        mined_total += len(hard)
        log("mining round %d: %d hard negatives" % (k + 1, len(hard)))
        if not len(hard):
            break
        neg = np.concatenate([neg, hard])
        det.fit(pos, neg, c=c, seed=seed)
    labelled, truths = det.calibrate(val.frames, val.positives, val.negatives)
    det.threshold = best_threshold(labelled, truths)
    det.crop_threshold = float(det.probability(negative_threshold(det.margins(val.negatives), crop_fpr)))
    crop_recall = float(np.mean(det.score_crops(val.positives) >= det.crop_threshold))
    p, r, f1 = prf(labelled, truths, det.threshold)
    report = {"seed": seed, "scenes": scenes, "val_scenes": val_scenes, "rounds": rounds, "mode": mode, "c": c,
              "whole_views": whole_views, "augment": augment, "domain": domain, "outdoor_negatives": outdoor_negatives,
              "val_degrade": val_degrade, "car_variety": car_variety,
              "positive_max_angle_deg": round(math.degrees(positive_max_angle), 2), "warp": warp,
              "crop_fpr": crop_fpr, "crop_threshold": round(det.crop_threshold, 4),
              "val_crop_recall": round(crop_recall, 4), "positives": int(len(pos)), "negatives": int(len(neg)),
              "mined": int(mined_total), "val_cars": truths, "val_precision": round(p, 4),
              "val_recall": round(r, 4), "val_f1": round(f1, 4), "threshold": round(det.threshold, 4)}
    det.metadata = report
    log("validation renders (%d scenes, %d cars): precision %.3f recall %.3f F1 %.3f at threshold %.3f"
        % (val_scenes, truths, p, r, f1, det.threshold))
    log("crop threshold %.3f: %.1f%% of held-out negative crops above it, %.1f%% of positive crops"
        % (det.crop_threshold, 100.0 * crop_fpr, 100.0 * crop_recall))
    log("training took %.1f s" % (time.time() - t0))
    return det, report
