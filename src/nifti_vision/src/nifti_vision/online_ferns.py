"""Online learnable instance detector for the equirectangular panorama (after Hurych, Zimmermann & Svoboda
2011): several random-fern ensembles (Lepetit et al. 2005) share ONE set of binary pixel-pair features, computed
once per window, but are updated with different parameters, and they boost each other the way a tracker boosts
the detector in TLD (Kalal et al. 2010).

Pipeline per frame (``process``):
  1. detect: scale-space sliding windows around the learnt size; windows whose grey variance is below
     variance_ratio x the learnt patch's are rejected (integral images); every remaining window gets one
     posterior per ensemble from the shared fern codes. Combination rule: combined = mean of the ensembles'
     posteriors; the (at most max_candidates) windows with combined >= fern_threshold are verified by the
     object model (TLD's nearest-neighbour classifier on normalised 15 x 15 colour patches); its relative
     similarity is the reported confidence, and windows with confidence >= detect_threshold survive
     non-maximum suppression.
  2. track: normalised cross-correlation (cv2.matchTemplate) of the last confirmed appearance around the last
     box, at three scales.
  3. fuse (documented rule): the best detection wins when there is no valid track, when it overlaps the track
     (IoU >= 0.5), or when its confidence exceeds the object-model similarity at the tracked box by
     reinit_margin; otherwise a valid track (NCC >= track_min_ncc and similarity >= track_min_similarity) is
     kept; otherwise nothing is reported and the track is dropped.
  4. update (P-N learning): windows overlapping the confirmed box (IoU >= positive_iou) and warps of it become
     positives; windows overlapping it less than negative_iou (so also its sub-windows: the instance occupies
     one box) that some ensemble still called positive, plus a sample of nearby ones, become negatives; the
     object model takes the confirmed patch when it matched poorly, and confusing far windows as negatives. Each ensemble
     takes them only when the confirmation is backed by at least its min_sources agreeing sources (its own vote
     counts; the other ensembles' and the tracker's votes are what boosts it) and the fused confidence reaches
     its update_min_confidence. A conservative ensemble learns only from its own mistakes and never forgets;
     an aggressive one learns from every example and forgets old counts at its learning rate.

Boxes are (x, y, w, h) in pixels with 0 <= x < image width; x + w may exceed the width, the box then wraps over
the seam and continues at column 0 (the panorama covers the full azimuth circle).
"""
import json
from dataclasses import asdict, dataclass, field, fields

import cv2
import numpy as np

CHANNELS = ("grey", "red", "green", "blue")


@dataclass
class EnsembleParams:
    """Update policy of one fern ensemble (all ensembles share the features)."""
    name: str
    positive_threshold: float  # its posterior at or above which it calls a window positive
    learning_rate: float  # fraction of its counts forgotten before every online update (0: never forgets)
    update_min_confidence: float  # fused confidence a confirmation needs before this ensemble learns from it
    min_sources: int  # agreeing sources (ensembles, tracker) a confirmation needs before it learns from it
    errors_only: bool  # True: learn only examples it misclassifies (TLD bootstrapping); False: learn all


def default_ensembles():
    return [
        EnsembleParams("conservative", positive_threshold=0.6, learning_rate=0.0, update_min_confidence=0.6,
                       min_sources=2, errors_only=True),
        EnsembleParams("aggressive", positive_threshold=0.5, learning_rate=0.05, update_min_confidence=0.35,
                       min_sources=1, errors_only=False),
    ]


@dataclass
class FernParams:
    n_ferns: int = 10  # ferns per ensemble
    n_bits: int = 10  # binary features per fern (2^n_bits leaves)
    colour_fraction: float = 0.4  # share of features comparing two colour channels (tells colours apart)
    scale_step: float = 1.2  # ratio between neighbouring window scales
    n_scales: int = 3  # scales on each side of the learnt size: scale_step^-n .. scale_step^n
    shift: float = 0.1  # window step as a fraction of the window size
    min_window: int = 12  # smallest window side, pixels
    blur_sigma: float = 1.5  # Gaussian smoothing before the pixel comparisons, pixels
    variance_ratio: float = 0.5  # variance prefilter: keep windows with var >= ratio x learnt patch variance
    n_warps: int = 30  # synthetic positives at learning
    max_rotation: float = 0.08  # radians, warps
    max_scale: float = 0.08  # relative, warps (per axis)
    max_shift: float = 0.04  # relative to the box size, warps
    max_gain: float = 0.25  # relative brightness change, warps
    noise_std: float = 4.0  # grey levels, warps
    n_negatives: int = 800  # random negatives at learning
    bootstrap_rounds: int = 2  # rescans of the learning frame that add its false positives as negatives
    fern_threshold: float = 0.35  # combined fern confidence a window needs to reach the object model
    max_candidates: int = 100  # most windows per frame passed from the ferns to the object model
    detect_threshold: float = 0.6  # object-model similarity (the reported confidence) of a detection
    nn_patch: int = 15  # side of the normalised colour patches of the object model, pixels
    nn_max_positives: int = 100  # object model size limits (oldest examples dropped first)
    nn_max_negatives: int = 300
    nn_add_below: float = 0.75  # a confirmed appearance joins the model when its similarity is below this
    nms_iou: float = 0.3  # detections overlapping a better one more than this are suppressed
    positive_iou: float = 0.6  # windows overlapping a confirmed box this much are positives
    negative_iou: float = 0.4  # windows overlapping it less are negatives (sub-windows included: one box)
    n_update_positives: int = 6  # closest windows taken as positives per update
    n_update_warps: int = 4  # synthetic positives per update
    n_near_negatives: int = 40  # random nearby windows taken as negatives per update
    track_margin: float = 0.6  # tracker search margin, fraction of the box size on each side
    track_min_ncc: float = 0.65  # tracker result is valid from this normalised cross-correlation
    track_min_similarity: float = 0.55  # ... and this object-model similarity at the tracked box
    reinit_margin: float = 0.15  # a detection away from the track takes over when this much more confident
    seed: int = 0
    ensembles: list = field(default_factory=default_ensembles)

    def to_json(self):
        return json.dumps(asdict(self))

    @classmethod
    def from_json(cls, text):
        data = json.loads(text)
        data["ensembles"] = [EnsembleParams(**e) for e in data["ensembles"]]
        known = {f.name for f in fields(cls)}
        return cls(**{k: v for k, v in data.items() if k in known})


# --- boxes ------------------------------------------------------------------------------------------------
def check_image(image, shape=None):
    """Raise ValueError unless image is an H x W x 3 uint8 array (of the given H, W when shape is set)."""
    if not isinstance(image, np.ndarray):
        raise ValueError("image must be a numpy array, got %s" % type(image).__name__)
    if image.ndim != 3 or image.shape[2] != 3:
        raise ValueError("image must be H x W x 3 (RGB), got shape %s" % (image.shape,))
    if image.dtype != np.uint8:
        raise ValueError("image must be uint8, got %s" % image.dtype)
    if image.shape[0] < 16 or image.shape[1] < 16:
        raise ValueError("image of %d x %d pixels is too small" % (image.shape[1], image.shape[0]))
    if shape is not None and image.shape[:2] != tuple(shape):
        raise ValueError("image is %d x %d but the detector learnt on %d x %d images"
                         % (image.shape[1], image.shape[0], shape[1], shape[0]))


def check_box(box, image_shape, min_size=1):
    """The box as a float tuple, or ValueError: it must lie in the image (x + w may pass the right edge:
    it wraps over the seam), be at least min_size pixels on each side and at most half the width wide."""
    try:
        x, y, w, h = (float(v) for v in box)
    except (TypeError, ValueError):
        raise ValueError("box must be 4 numbers (x, y, w, h), got %r" % (box,))
    height, width = image_shape[:2]
    if not all(np.isfinite([x, y, w, h])):
        raise ValueError("box %r has non-finite values" % (box,))
    if w <= 0 or h <= 0:
        raise ValueError("box %r is empty (w and h must be > 0)" % (box,))
    if w < min_size or h < min_size:
        raise ValueError("box %r is smaller than %d pixels" % (box, min_size))
    if not (0 <= x < width) or y < 0 or y + h > height + 1e-9:
        raise ValueError("box %r lies outside the %d x %d image (need 0 <= x < %d, 0 <= y, y + h <= %d)"
                         % (box, width, height, width, height))
    if w > width / 2:
        raise ValueError("box %r is wider than half the panorama" % (box,))
    return x, y, w, h


def box_iou(boxes, box, width=None):
    """IoU of every row of boxes (N x 4) with box; when width is given, boxes wrap around it horizontally."""
    b = np.atleast_2d(np.asarray(boxes, dtype=float))
    x, y, w, h = (float(v) for v in box)
    iy = np.clip(np.minimum(b[:, 1] + b[:, 3], y + h) - np.maximum(b[:, 1], y), 0, None)
    shifts = (0.0,) if width is None else (-float(width), 0.0, float(width))
    ix = np.zeros(len(b))
    for s in shifts:
        ix = np.maximum(ix, np.clip(np.minimum(b[:, 0] + b[:, 2], x + s + w) - np.maximum(b[:, 0], x + s), 0, None))
    inter = ix * iy
    return inter / (b[:, 2] * b[:, 3] + w * h - inter)


def non_max_suppression(boxes, scores, iou, width=None):
    """Indices of the boxes kept by greedy NMS, best score first."""
    order = list(np.argsort(-np.asarray(scores), kind="stable"))
    keep = []
    boxes = np.asarray(boxes, dtype=float)
    while order:
        i = order.pop(0)
        keep.append(i)
        if order:
            rest = np.array(order)
            order = list(rest[box_iou(boxes[rest], boxes[i], width) <= iou])
    return keep


def _wrap_crop(image, x0, y0, w, h):
    """Crop with horizontal wrap-around and replicated rows above/below the image."""
    rows = np.clip(np.arange(y0, y0 + h), 0, image.shape[0] - 1)
    cols = np.arange(x0, x0 + w) % image.shape[1]
    return image[rows][:, cols]


def _channels(rgb, sigma):
    """Smoothed grey, red, green, blue planes (uint8, contiguous)."""
    blurred = cv2.GaussianBlur(rgb, (0, 0), sigma) if sigma > 0 else rgb
    grey = cv2.cvtColor(blurred, cv2.COLOR_RGB2GRAY)
    return [grey] + [np.ascontiguousarray(blurred[:, :, c]) for c in range(3)]


# --- the detector ----------------------------------------------------------------------------------------
class OnlineFernDetector:
    """One learnt object instance: fern ensembles sharing one feature set, a tracker and the P-N update."""

    def __init__(self, params=None, label=""):
        self.params = params or FernParams()
        p = self.params
        if p.n_ferns < 1 or not 1 <= p.n_bits <= 16 or not p.ensembles:
            raise ValueError("need n_ferns >= 1, 1 <= n_bits <= 16 and at least one ensemble")
        self.label = str(label)
        self._rng = np.random.default_rng(p.seed)
        self.features = self._make_features()
        n_leaves = 1 << p.n_bits
        # counts[e, f, code, 0] = positives, [..., 1] = negatives
        self.counts = np.zeros((len(p.ensembles), p.n_ferns, n_leaves, 2), dtype=np.float64)
        self._posterior = np.zeros((p.n_ferns, n_leaves, len(p.ensembles)), dtype=np.float32)
        self.image_shape = None
        self.size = None  # learnt (w, h)
        self.min_variance = 0.0
        self.template = None  # last confirmed appearance (RGB, learnt size)
        self.track_box = None
        dim = 3 * p.nn_patch * p.nn_patch
        self.nn_pos = np.zeros((0, dim), dtype=np.float32)  # object model: normalised colour patches
        self.nn_neg = np.zeros((0, dim), dtype=np.float32)
        self._grid = None
        self._scan = None
        self._cache = None

    # --- features ---
    def _make_features(self):
        """(n_ferns, n_bits, 6) float: x1, y1, channel1, x2, y2, channel2 with x, y in window fractions."""
        p, rng = self.params, self._rng
        n = p.n_ferns * p.n_bits
        pts = rng.uniform(0.05, 0.95, size=(n, 4))
        ch = np.zeros((n, 2))
        colour = rng.random(n) < p.colour_fraction
        for i in np.flatnonzero(colour):
            ch[i] = rng.choice([1, 2, 3], size=2, replace=False)
            if rng.random() < 0.5:  # same point: pure chromaticity, gain-invariant
                pts[i, 2:] = pts[i, :2]
        feats = np.concatenate([pts[:, :2], ch[:, :1], pts[:, 2:], ch[:, 1:]], axis=1)
        return feats.reshape(p.n_ferns, p.n_bits, 6)

    @property
    def learnt(self):
        return self.size is not None

    # --- windows ---
    def _build_grid(self):
        """Per scale: window size, steps, counts and the pixel offsets of every feature."""
        p = self.params
        height, width = self.image_shape
        bw, bh = self.size
        grid = []
        for k in range(-p.n_scales, p.n_scales + 1):
            s = p.scale_step ** k
            ww, wh = int(round(bw * s)), int(round(bh * s))
            if min(ww, wh) < p.min_window or wh > height or ww > width // 2:
                continue
            sx, sy = max(1, int(round(ww * p.shift))), max(1, int(round(wh * p.shift)))
            nx, ny = (width - 1) // sx + 1, (height - wh) // sy + 1
            off = np.empty((p.n_ferns, p.n_bits, 4), dtype=np.int64)
            off[..., 0] = np.floor(self.features[..., 0] * ww)
            off[..., 1] = np.floor(self.features[..., 1] * wh)
            off[..., 2] = np.floor(self.features[..., 3] * ww)
            off[..., 3] = np.floor(self.features[..., 4] * wh)
            grid.append(dict(w=ww, h=wh, sx=sx, sy=sy, nx=nx, ny=ny, off=off))
        if not grid:
            raise ValueError("no window scale fits the image for a learnt size of %d x %d" % (bw, bh))
        self._pad = max(g["w"] for g in grid) + 1
        self._grid = grid

    def _frame(self, image):
        """Channels of the frame and the raw frame, wrap-padded on the right, and integral images of the grey
        plane; cached for the last image seen."""
        if self._cache is not None and self._cache[0] is image:
            return self._cache[1]
        p = self.params
        k = max(1, int(np.ceil(3 * p.blur_sigma)))
        padded = np.concatenate([image[:, -k:], image, image[:, :self._pad + k]], axis=1)
        chans = [c[:, k:-k] for c in _channels(padded, p.blur_sigma)]
        s, sq = cv2.integral2(chans[0], sdepth=cv2.CV_64F)
        data = (chans, s, sq, padded[:, k:-k])
        self._cache = (image, data)
        return data

    def _scan_frame(self, image):
        """Every window passing the variance filter: boxes (N x 4), codes (N x F), posteriors (N x E)."""
        p = self.params
        chans, s, sq, _ = self._frame(image)
        ch_index = self.features[..., [2, 5]].astype(int)
        out_boxes, out_codes = [], []
        for g in self._grid:
            ww, wh, sx, sy, nx, ny = g["w"], g["h"], g["sx"], g["sy"], g["nx"], g["ny"]
            ys, xs = slice(0, (ny - 1) * sy + 1, sy), slice(0, (nx - 1) * sx + 1, sx)
            ys2, xs2 = slice(wh, wh + (ny - 1) * sy + 1, sy), slice(ww, ww + (nx - 1) * sx + 1, sx)
            area = float(ww * wh)
            total = s[ys2, xs2] - s[ys2, xs] - s[ys, xs2] + s[ys, xs]
            total_sq = sq[ys2, xs2] - sq[ys2, xs] - sq[ys, xs2] + sq[ys, xs]
            keep = (total_sq / area - (total / area) ** 2) >= self.min_variance
            if not keep.any():
                continue
            codes = np.zeros((p.n_ferns, ny, nx), dtype=np.uint16 if p.n_bits <= 16 else np.int32)
            for f in range(p.n_ferns):
                code = codes[f]
                for b in range(p.n_bits):
                    dx1, dy1, dx2, dy2 = g["off"][f, b]
                    a = chans[ch_index[f, b, 0]][dy1:dy1 + (ny - 1) * sy + 1:sy, dx1:dx1 + (nx - 1) * sx + 1:sx]
                    c = chans[ch_index[f, b, 1]][dy2:dy2 + (ny - 1) * sy + 1:sy, dx2:dx2 + (nx - 1) * sx + 1:sx]
                    code <<= 1
                    code |= a > c
            iy, ix = np.nonzero(keep)
            out_codes.append(codes[:, iy, ix].T.astype(np.int32))
            out_boxes.append(np.stack([ix * sx, iy * sy, np.full(ix.size, ww), np.full(ix.size, wh)], axis=1))
        if not out_boxes:
            return np.zeros((0, 4)), np.zeros((0, p.n_ferns), dtype=np.int32), np.zeros((0, len(p.ensembles)))
        boxes = np.concatenate(out_boxes).astype(float)
        codes = np.concatenate(out_codes)
        return boxes, codes, self._vote(codes)

    def _vote(self, codes):
        """Posterior per ensemble (N x E): the mean over its ferns of positives / (positives + negatives)."""
        total = np.zeros((codes.shape[0], len(self.params.ensembles)), dtype=np.float32)
        for f in range(self.params.n_ferns):
            total += self._posterior[f][codes[:, f]]
        return total / self.params.n_ferns

    def _codes_at(self, chans, boxes):
        """Fern codes (N x F) of arbitrary integer boxes in the given channel planes."""
        p = self.params
        b = np.asarray(boxes, dtype=np.int64).reshape(-1, 4)
        feats = self.features.reshape(-1, 6)
        height, width = chans[0].shape
        stack = np.stack(chans)

        def pixels(cx, cy, cc):
            u = np.clip(b[:, :1] + np.floor(feats[None, :, cx] * b[:, 2:3]).astype(np.int64), 0, width - 1)
            v = np.clip(b[:, 1:2] + np.floor(feats[None, :, cy] * b[:, 3:4]).astype(np.int64), 0, height - 1)
            return stack[feats[:, cc].astype(np.int64)[None, :], v, u]

        bits = (pixels(0, 1, 2) > pixels(3, 4, 5)).reshape(len(b), p.n_ferns, p.n_bits)
        weights = (1 << np.arange(p.n_bits - 1, -1, -1)).astype(np.int32)
        return (bits.astype(np.int32) * weights).sum(axis=2).astype(np.int32)

    def _frame_codes(self, image, boxes):
        chans = self._frame(image)[0]
        return self._codes_at(chans, self._frame_boxes(boxes))

    def _frame_boxes(self, boxes):
        """Integer boxes (N x 4) inside the padded frame."""
        b = np.round(np.asarray(boxes, dtype=float)).reshape(-1, 4)
        b[:, 0] %= self.image_shape[1]
        b[:, 2:] = np.maximum(b[:, 2:], 1)
        b[:, 2] = np.minimum(b[:, 2], self._pad + self.image_shape[1] - b[:, 0])
        b[:, 3] = np.minimum(b[:, 3], self.image_shape[0] - b[:, 1])
        return b.astype(int)

    # --- object model (TLD's nearest-neighbour classifier) ---
    def _patch_vectors(self, rgb_crops):
        n = self.params.nn_patch
        out = np.empty((len(rgb_crops), 3 * n * n), dtype=np.float32)
        for i, crop in enumerate(rgb_crops):
            v = cv2.resize(crop, (n, n), interpolation=cv2.INTER_AREA).astype(np.float32).ravel()
            v -= v.mean()
            out[i] = v / max(float(np.linalg.norm(v)), 1e-6)
        return out

    def _nn_vectors(self, image, boxes):
        padded = self._frame(image)[3]
        return self._patch_vectors([padded[y:y + h, x:x + w] for x, y, w, h in self._frame_boxes(boxes)])

    def similarity(self, vectors):
        """Relative similarity to the object model, d- / (d+ + d-) with d = 1 - NCC to the nearest positive (d+)
        and negative (d-) patch: 1 = a stored positive, 0.5 = as close to both, 0 = a stored negative."""
        if len(vectors) == 0:
            return np.zeros(0)
        d_pos = 1 - (vectors @ self.nn_pos.T).max(axis=1) if len(self.nn_pos) else np.full(len(vectors), 2.0)
        d_neg = 1 - (vectors @ self.nn_neg.T).max(axis=1) if len(self.nn_neg) else np.full(len(vectors), 2.0)
        d_pos, d_neg = np.maximum(d_pos, 0), np.maximum(d_neg, 0)
        return d_neg / np.maximum(d_pos + d_neg, 1e-9)

    def _nn_add(self, positives=None, negatives=None):
        p = self.params
        if positives is not None and len(positives):
            self.nn_pos = np.concatenate([self.nn_pos, positives])[-p.nn_max_positives:]
        if negatives is not None and len(negatives):
            self.nn_neg = np.concatenate([self.nn_neg, negatives])[-p.nn_max_negatives:]

    def _warped_codes(self, image, box, count):
        """Codes of count randomly warped, relit and noised copies of the box's appearance."""
        p, rng = self.params, self._rng
        x, y, w, h = box
        mx, my = int(np.ceil(0.15 * w)) + 4, int(np.ceil(0.15 * h)) + 4  # room for the warps
        x0, y0 = int(np.floor(x)) - mx, int(np.floor(y)) - my
        crop = _wrap_crop(image, x0, y0, int(np.ceil(w)) + 2 * mx, int(np.ceil(h)) + 2 * my).astype(np.float32)
        cx, cy = x - x0 + w / 2, y - y0 + h / 2
        inner = np.array([[x - x0, y - y0, round(w), round(h)]])
        codes = []
        for _ in range(count):
            a = rng.uniform(-p.max_rotation, p.max_rotation)
            sx, sy = 1 + rng.uniform(-p.max_scale, p.max_scale, size=2)
            tx, ty = rng.uniform(-p.max_shift, p.max_shift, size=2) * (w, h)
            m = np.array([[sx * np.cos(a), -sx * np.sin(a)], [sy * np.sin(a), sy * np.cos(a)]])
            t = np.array([cx + tx, cy + ty]) - m @ np.array([cx, cy])
            warped = cv2.warpAffine(crop, np.hstack([m, t[:, None]]), (crop.shape[1], crop.shape[0]),
                                    flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
            gain = 1 + rng.uniform(-p.max_gain, p.max_gain)
            warped = warped * gain + p.noise_std * rng.standard_normal(warped.shape, dtype=np.float32)
            chans = _channels(np.clip(warped, 0, 255).astype(np.uint8), p.blur_sigma)
            codes.append(self._codes_at(chans, np.round(inner)))
        return np.concatenate(codes) if codes else np.zeros((0, p.n_ferns), dtype=np.int32)

    # --- counts ---
    def _add(self, ensemble, codes, positive, weight=1.0):
        if len(codes) == 0:
            return
        col = 0 if positive else 1
        for f in range(self.params.n_ferns):
            np.add.at(self.counts[ensemble, f, :, col], codes[:, f], weight)

    def _refresh(self):
        pos, neg = self.counts[..., 0], self.counts[..., 1]
        with np.errstate(invalid="ignore", divide="ignore"):
            post = np.where(pos + neg > 0, pos / (pos + neg), 0.0)
        self._posterior = np.ascontiguousarray(np.transpose(post, (1, 2, 0)).astype(np.float32))

    def _teach(self, ensemble, pos_codes, neg_codes):
        """Add examples to one ensemble following its policy (errors_only: only misclassified ones)."""
        e = self.params.ensembles[ensemble]
        if e.errors_only:
            if len(pos_codes):
                pos_codes = pos_codes[self._vote(pos_codes)[:, ensemble] < e.positive_threshold]
            if len(neg_codes):
                neg_codes = neg_codes[self._vote(neg_codes)[:, ensemble] >= 1.0 - e.positive_threshold]
        self._add(ensemble, pos_codes, True)
        self._add(ensemble, neg_codes, False)

    # --- public API ---
    def learn(self, image_rgb, box):
        """Learn the instance inside box of one frame (forgets anything learnt before)."""
        check_image(image_rgb)
        p = self.params
        box = check_box(box, image_rgb.shape, p.min_window)
        self.__init__(p, self.label)
        self.image_shape = image_rgb.shape[:2]
        self.size = (int(round(box[2])), int(round(box[3])))
        try:
            self._build_grid()
        except ValueError:
            self.__init__(p, self.label)  # nothing half-learnt
            raise
        grey = cv2.cvtColor(_wrap_crop(image_rgb, int(box[0]), int(box[1]), *self.size), cv2.COLOR_RGB2GRAY)
        self.min_variance = p.variance_ratio * float(np.var(grey.astype(np.float64)))
        boxes, codes, _ = self._scan_frame(image_rgb)
        iou = box_iou(boxes, box, self.image_shape[1]) if len(boxes) else np.zeros(0)
        close = np.argsort(-iou)[:p.n_update_positives]
        pos = [self._frame_codes(image_rgb, [box]), codes[close[iou[close] >= p.positive_iou]],
               self._warped_codes(image_rgb, box, p.n_warps)]
        pos = np.concatenate(pos)
        far = np.flatnonzero(iou < p.negative_iou)
        neg = codes[self._rng.choice(far, size=min(p.n_negatives, far.size), replace=False)]
        for e in range(len(p.ensembles)):
            self._add(e, pos, True)
            self._add(e, neg, False)
        self._refresh()
        for _ in range(p.bootstrap_rounds):  # hard negatives of the learning frame
            votes = self._vote(codes)
            hard = far[(votes[far] >= 0.4).any(axis=1)]
            if hard.size == 0:
                break
            for e in range(len(p.ensembles)):
                self._add(e, codes[hard], False)
            self._refresh()
        # object model: the box, a few warps of it, and what the ferns still confuse with it
        pos_patches = [self._wrap_patch(image_rgb, box)] + self._warped_patches(image_rgb, box, 6)
        self._nn_add(positives=self._patch_vectors(pos_patches))
        votes = self._vote(codes).mean(axis=1)
        confusing = far[np.argsort(-votes[far])[:p.max_candidates]]
        confusing = confusing[votes[confusing] >= 0.3]
        sample = self._rng.choice(far, size=min(50, far.size), replace=False)
        self._nn_add(negatives=self._nn_vectors(image_rgb, boxes[np.union1d(confusing, sample).astype(int)]))
        self.template = self._patch(image_rgb, box)
        self.track_box = box
        self._scan = None
        return self

    def _wrap_patch(self, image, box):
        x, y, w, h = (int(round(v)) for v in box)
        return _wrap_crop(image, x, y, max(1, w), max(1, h))

    def _warped_patches(self, image, box, count):
        """Small shifts and scalings of the box (crops of the frame)."""
        rng, p = self._rng, self.params
        x, y, w, h = box
        out = []
        for _ in range(count):
            sw, sh = 1 + rng.uniform(-p.max_scale, p.max_scale, size=2)
            tx, ty = rng.uniform(-p.max_shift, p.max_shift, size=2) * (w, h)
            nw, nh = w * sw, h * sh
            ny = min(max(0.0, y + h / 2 + ty - nh / 2), image.shape[0] - nh)
            out.append(self._wrap_patch(image, ((x + w / 2 + tx - nw / 2) % image.shape[1], ny, nw, nh)))
        return out

    def _patch(self, image, box):
        x, y, w, h = box
        crop = _wrap_crop(image, int(round(x)), int(round(y)), max(1, int(round(w))), max(1, int(round(h))))
        return cv2.resize(crop, self.size, interpolation=cv2.INTER_AREA)

    def _require(self, image):
        if not self.learnt:
            raise RuntimeError("the detector has not learnt an instance yet (call learn first)")
        check_image(image, self.image_shape)

    def _scan_cached(self, image):
        if self._scan is None or self._scan[0] is not image:
            self._scan = (image,) + self._scan_frame(image)
        return self._scan[1:]

    def ensemble_votes(self, image_rgb, boxes):
        """Posterior of every ensemble (N x E) at the given boxes."""
        self._require(image_rgb)
        b = np.array([check_box(bx, image_rgb.shape) for bx in boxes], dtype=float).reshape(-1, 4)
        return self._vote(self._frame_codes(image_rgb, b)) if len(b) else np.zeros((0, len(self.params.ensembles)))

    def detect(self, image_rgb):
        """[(box, confidence)], best first: windows with combined confidence >= detect_threshold after NMS."""
        self._require(image_rgb)
        p = self.params
        boxes, _, votes = self._scan_cached(image_rgb)
        cand = self._candidates(votes)
        conf = self.similarity(self._nn_vectors(image_rgb, boxes[cand]))
        hit = cand[conf >= p.detect_threshold]
        conf = conf[conf >= p.detect_threshold]
        keep = non_max_suppression(boxes[hit], conf, p.nms_iou, self.image_shape[1])
        return [(tuple(float(v) for v in boxes[hit[i]]), float(conf[i])) for i in keep]

    def _candidates(self, votes):
        """Indices of the windows whose combined fern confidence passes, at most max_candidates, best first."""
        if len(votes) == 0:
            return np.zeros(0, dtype=int)
        combined = votes.mean(axis=1)
        cand = np.flatnonzero(combined >= self.params.fern_threshold)
        return cand[np.argsort(-combined[cand], kind="stable")[:self.params.max_candidates]]

    def track(self, image_rgb):
        """(box, ncc) of the last confirmed appearance searched around the last box, or None."""
        self._require(image_rgb)
        if self.track_box is None or self.template is None:
            return None
        p = self.params
        x, y, w, h = self.track_box
        f = max(1.0, min(w, h) / 24.0)  # match at reduced resolution: template sides of about 24 pixels
        mx, my = int(round(p.track_margin * w)) + 1, int(round(p.track_margin * h)) + 1
        x0, y0 = int(round(x)) - mx, max(0, int(round(y)) - my)
        y1 = min(image_rgb.shape[0], int(round(y + h)) + my)
        region = _wrap_crop(image_rgb, x0, y0, int(round(w)) + 2 * mx, y1 - y0)
        small = cv2.resize(region, (max(1, int(round(region.shape[1] / f))), max(1, int(round(region.shape[0] / f)))),
                           interpolation=cv2.INTER_AREA)
        best = None
        for s in (1 / 1.08, 1.0, 1.08):
            tw, th = w * s, h * s
            sw, sh = int(round(tw / f)), int(round(th / f))
            if min(sw, sh) < 4 or sw > small.shape[1] or sh > small.shape[0] or th > image_rgb.shape[0]:
                continue
            tmpl = cv2.resize(self.template, (sw, sh), interpolation=cv2.INTER_AREA)
            _, val, _, loc = cv2.minMaxLoc(cv2.matchTemplate(small, tmpl, cv2.TM_CCOEFF_NORMED))
            if best is None or val > best[1]:
                by = min(max(0.0, y0 + loc[1] * f), image_rgb.shape[0] - th)
                best = (((x0 + loc[0] * f) % image_rgb.shape[1], by, tw, th), float(val))
        return best

    def update(self, image_rgb, detections, tracked=None):
        """P-N update from the confirmed object box = detections[0] (box, confidence); tracked: the tracker's
        box of this frame, if any, counted as one more agreeing source. Returns the ensembles that learnt."""
        self._require(image_rgb)
        if not detections:
            return []
        box, confidence = detections[0]
        box = check_box(box, image_rgb.shape)
        p = self.params
        width = self.image_shape[1]
        boxes, codes, votes = self._scan_cached(image_rgb)
        at_box = self._vote(self._frame_codes(image_rgb, [box]))[0]
        agree = [at_box[e] >= ens.positive_threshold for e, ens in enumerate(p.ensembles)]
        tracker_agrees = tracked is not None and box_iou([tracked], box, width)[0] >= 0.5
        iou = box_iou(boxes, box, width) if len(boxes) else np.zeros(0)
        close = np.argsort(-iou)[:p.n_update_positives]
        pos = np.concatenate([self._frame_codes(image_rgb, [box]), codes[close[iou[close] >= p.positive_iou]],
                              self._warped_codes(image_rgb, box, p.n_update_warps)])
        far = iou < p.negative_iou
        hard = np.flatnonzero(far & (votes >= 0.5 * np.array([e.positive_threshold for e in p.ensembles])).any(1))
        cx = box[0] + box[2] / 2
        dx = np.abs((boxes[:, 0] + boxes[:, 2] / 2 - cx + width / 2) % width - width / 2)
        near = np.flatnonzero(far & (dx < 2 * box[2]))
        near = self._rng.choice(near, size=min(p.n_near_negatives, near.size), replace=False)
        neg = codes[np.union1d(hard, near).astype(int)]
        # object model: a poorly matched confirmed appearance joins it; what still looks like it far away is negative
        if self.similarity(self._nn_vectors(image_rgb, [box]))[0] < p.nn_add_below:
            self._nn_add(positives=self._nn_vectors(image_rgb, [box]))
        cand = self._candidates(votes)
        cand = cand[far[cand]]
        if cand.size:
            vec = self._nn_vectors(image_rgb, boxes[cand])
            self._nn_add(negatives=vec[self.similarity(vec) > 0.5])
        learnt = []
        for e, ens in enumerate(p.ensembles):
            sources = sum(agree) + int(tracker_agrees)
            if confidence < ens.update_min_confidence or sources < ens.min_sources:
                continue
            if ens.learning_rate > 0:
                self.counts[e] *= 1.0 - ens.learning_rate
            self._teach(e, pos, neg)
            learnt.append(ens.name)
        if learnt:
            self._refresh()
            self._scan = None
        self.template = self._patch(image_rgb, box)
        return learnt

    def process(self, image_rgb):
        """Detect + track + fuse + update on one frame; returns [(box, confidence)] with at most one entry
        (an instance appears once): the fused object box, or [] when it is not found."""
        self._require(image_rgb)
        p = self.params
        width = self.image_shape[1]
        dets = self.detect(image_rgb)
        tracked = self.track(image_rgb)
        track_conf = 0.0
        if tracked is not None and tracked[1] >= p.track_min_ncc:
            track_conf = float(self.similarity(self._nn_vectors(image_rgb, [tracked[0]]))[0])
            if track_conf < p.track_min_similarity:
                tracked = None
        else:
            tracked = None
        result = None
        if dets:
            best = dets[0]
            if (tracked is None or box_iou([tracked[0]], best[0], width)[0] >= 0.5
                    or best[1] >= track_conf + p.reinit_margin):
                result = best
        if result is None and tracked is not None:
            result = (tuple(float(v) for v in tracked[0]), track_conf)
        if result is None:
            self.track_box = None
            return []
        teach_conf = result[1]
        if tracked is not None and box_iou([tracked[0]], result[0], width)[0] >= 0.5:
            teach_conf = max(teach_conf, tracked[1])
        self.update(image_rgb, [(result[0], teach_conf)], tracked[0] if tracked is not None else None)
        self.track_box = result[0]
        return [result]

    def reset_track(self):
        self.track_box = None

    # --- persistence ---
    def state(self, prefix=""):
        """Arrays of the learnt state for np.savez (keys start with prefix)."""
        if not self.learnt:
            raise RuntimeError("nothing learnt to save")
        return {prefix + "params": np.array(self.params.to_json()), prefix + "label": np.array(self.label),
                prefix + "features": self.features, prefix + "counts": self.counts,
                prefix + "image_shape": np.array(self.image_shape), prefix + "size": np.array(self.size),
                prefix + "min_variance": np.array(self.min_variance), prefix + "template": self.template,
                prefix + "nn_pos": self.nn_pos, prefix + "nn_neg": self.nn_neg,
                prefix + "rng": np.array(json.dumps(self._rng.bit_generator.state))}

    @classmethod
    def from_state(cls, data, prefix=""):
        try:
            det = cls(FernParams.from_json(str(data[prefix + "params"])), str(data[prefix + "label"]))
            features = np.asarray(data[prefix + "features"], dtype=float)
            counts = np.asarray(data[prefix + "counts"], dtype=float)
            if features.shape != det.features.shape or counts.shape != det.counts.shape:
                raise ValueError("feature or count arrays do not match the stored parameters")
            det.features, det.counts = features, counts
            det.image_shape = tuple(int(v) for v in data[prefix + "image_shape"])
            det.size = tuple(int(v) for v in data[prefix + "size"])
            det.min_variance = float(data[prefix + "min_variance"])
            det.template = np.asarray(data[prefix + "template"], dtype=np.uint8)
            det.nn_pos = np.asarray(data[prefix + "nn_pos"], dtype=np.float32)
            det.nn_neg = np.asarray(data[prefix + "nn_neg"], dtype=np.float32)
            if det.nn_pos.shape[1:] != det.nn_neg.shape[1:] or det.nn_pos.shape[1] != 3 * det.params.nn_patch ** 2:
                raise ValueError("object model patches do not match nn_patch")
            det._rng.bit_generator.state = json.loads(str(data[prefix + "rng"]))
        except KeyError as exc:
            raise ValueError("saved detector state lacks %s" % exc)
        det._build_grid()
        det._refresh()
        return det

    def save(self, path):
        np.savez_compressed(path, **self.state())

    @classmethod
    def load(cls, path):
        with np.load(path, allow_pickle=False) as data:
            return cls.from_state(data)


class InstanceDetectorBank:
    """Several learnt instances, keyed by instance id, each with a label (e.g. the object class) and its own
    fern ensembles; all share the same feature geometry (same params and seed)."""

    def __init__(self, params=None):
        self.params = params or FernParams()
        self.detectors = {}

    def learn(self, instance_id, label, image_rgb, box):
        if not isinstance(instance_id, str) or not instance_id or "/" in instance_id:
            raise ValueError("instance id must be a non-empty string without '/', got %r" % (instance_id,))
        det = OnlineFernDetector(self.params, label).learn(image_rgb, box)
        self.detectors[instance_id] = det  # replaced only after learning succeeded
        return det

    def remove(self, instance_id):
        del self.detectors[instance_id]

    def __contains__(self, instance_id):
        return instance_id in self.detectors

    def __len__(self):
        return len(self.detectors)

    def detect(self, image_rgb):
        """{instance id: [(box, confidence)]}."""
        return {i: d.detect(image_rgb) for i, d in self.detectors.items()}

    def process(self, image_rgb):
        """{instance id: [(box, confidence)]} with detect + track + update for every instance."""
        return {i: d.process(image_rgb) for i, d in self.detectors.items()}

    def save(self, path):
        state = {"ids": np.array(json.dumps(sorted(self.detectors)))}
        for i, d in self.detectors.items():
            state.update(d.state(i + "/"))
        np.savez_compressed(path, **state)

    @classmethod
    def load(cls, path, params=None):
        bank = cls(params)
        with np.load(path, allow_pickle=False) as data:
            if "ids" not in data:
                raise ValueError("%s is not a saved detector bank" % path)
            for i in json.loads(str(data["ids"])):
                bank.detectors[i] = OnlineFernDetector.from_state(data, i + "/")
        return bank
