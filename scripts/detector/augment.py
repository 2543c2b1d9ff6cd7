"""Training augmentation in the spirit of the seed paper's 27 CLoDSA operations, applied to a
random crop of a letterboxed image with its boxes transformed consistently.

Geometric (one affine warp per crop): random crop / translation, scale, small rotation, shear,
horizontal and vertical flips, quarter turns (square crops; the camera looks straight down).
Photometric: average / gaussian / median / bilateral blur, sharpen, gaussian and salt-and-pepper
noise, pixel dropout, gamma, histogram equalisation, hue / saturation / value shifts, raised or
shifted colour channels.

Boxes are treated as the ellipses inscribed in them (bolls are round): a warped box is the
bounding box of the warped ellipse, so rotation does not inflate it.  Crops lie inside the image
whenever it is large enough, so the image border meets the crop border as it meets the network
input's border at run time.  A box cut by the crop edge is clipped, as the labelling rule clips
bolls cut by the image border (docs/detection_training.md): it keeps its label while both sides
stay >= MIN_SIDE px, is ignored by the loss down to IGNORE_SIDE px and dropped below.
"""

import math

import cv2
import numpy as np

from .data import PAD_VALUE

MIN_SIDE = 3.0     # [net px]: the rule's 6 px at 1280 px width, letterboxed to 512
IGNORE_SIDE = 1.5


class AugmentConfig:
    """Probabilities and ranges (defaults used for the shipped model)."""

    def __init__(self, **kw):
        self.scale = (0.75, 1.35)     # crop zoom, log-uniform
        self.rotate_deg = 12.0        # +- small rotation
        self.p_rotate = 0.5
        self.shear = 0.1              # +- shear factor
        self.p_shear = 0.3
        self.p_flip = 0.5             # each of h and v
        self.p_quarter = 0.5          # quarter turns (square crops only)
        self.p_blur = 0.25
        self.p_sharpen = 0.1
        self.p_noise = 0.3
        self.noise_std = (2.0, 10.0)
        self.p_salt = 0.1
        self.p_dropout = 0.05
        self.p_gamma = 0.3
        self.gamma = (0.7, 1.5)
        self.p_equalize = 0.05
        self.p_hsv = 0.5
        self.hue = 6.0                # OpenCV hue units (0..180)
        self.sat = (0.7, 1.3)
        self.val = (0.7, 1.3)
        self.p_channel = 0.3
        self.channel = 15.0           # +- grey levels per channel
        for k, v in kw.items():
            if not hasattr(self, k):
                raise KeyError(k)
            setattr(self, k, v)


def _affine(rng, cfg, src_w, src_h, out_w, out_h, geometric):
    """2x3 matrix source -> crop."""
    a = np.eye(2)
    if geometric:
        s = math.exp(rng.uniform(math.log(cfg.scale[0]), math.log(cfg.scale[1])))
        a = a * s
        if rng.random() < cfg.p_shear:
            sh = np.array([[1.0, rng.uniform(-cfg.shear, cfg.shear)], [rng.uniform(-cfg.shear, cfg.shear), 1.0]])
            a = sh @ a
        if rng.random() < cfg.p_rotate:
            t = math.radians(rng.uniform(-cfg.rotate_deg, cfg.rotate_deg))
            a = np.array([[math.cos(t), -math.sin(t)], [math.sin(t), math.cos(t)]]) @ a
        if out_w == out_h and rng.random() < cfg.p_quarter:
            k = int(rng.integers(1, 4))
            for _ in range(k):
                a = np.array([[0.0, -1.0], [1.0, 0.0]]) @ a
        f = np.diag([-1.0 if rng.random() < cfg.p_flip else 1.0, -1.0 if rng.random() < cfg.p_flip else 1.0])
        a = f @ a
        # Crop centre (translation / random crop): the crop's footprint in the source stays
        # inside the image where the image is large enough, else anywhere over it.
        inv = np.linalg.inv(a)
        half = np.abs(inv) @ np.array([out_w / 2.0, out_h / 2.0])
        c = np.array([rng.uniform(half[0], src_w - half[0]) if src_w > 2 * half[0] else rng.uniform(0, src_w),
                      rng.uniform(half[1], src_h - half[1]) if src_h > 2 * half[1] else rng.uniform(0, src_h)])
    else:
        c = np.array([src_w / 2.0, src_h / 2.0])
    t = np.array([out_w / 2.0, out_h / 2.0]) - a @ c
    return np.hstack([a, t[:, None]])


def warp_boxes(m, boxes, out_w, out_h):
    """(boxes clipped to the crop, area fraction kept inside) after the affine `m`."""
    if len(boxes) == 0:
        return np.zeros((0, 4)), np.zeros(0)
    b = np.asarray(boxes, np.float64)
    cx, cy = (b[:, 0] + b[:, 2]) / 2, (b[:, 1] + b[:, 3]) / 2
    ax, ay = (b[:, 2] - b[:, 0]) / 2, (b[:, 3] - b[:, 1]) / 2
    a = m[:, :2]
    ncx = a[0, 0] * cx + a[0, 1] * cy + m[0, 2]
    ncy = a[1, 0] * cx + a[1, 1] * cy + m[1, 2]
    ex = np.sqrt((a[0, 0] * ax) ** 2 + (a[0, 1] * ay) ** 2)
    ey = np.sqrt((a[1, 0] * ax) ** 2 + (a[1, 1] * ay) ** 2)
    full = np.stack([ncx - ex, ncy - ey, ncx + ex, ncy + ey], 1)
    clip = full.copy()
    clip[:, [0, 2]] = clip[:, [0, 2]].clip(0, out_w)
    clip[:, [1, 3]] = clip[:, [1, 3]].clip(0, out_h)
    area = lambda x: np.maximum(0, x[:, 2] - x[:, 0]) * np.maximum(0, x[:, 3] - x[:, 1])
    frac = area(clip) / np.maximum(area(full), 1e-9)
    return clip, frac


def photometric(img, rng, cfg):
    """CLoDSA-style colour and noise operations on an RGB uint8 image (new array)."""
    out = img
    if rng.random() < cfg.p_blur:
        k = int(rng.integers(0, 4))
        if k == 0:
            out = cv2.blur(out, (3, 3))
        elif k == 1:
            out = cv2.GaussianBlur(out, (0, 0), rng.uniform(0.5, 1.2))
        elif k == 2:
            out = cv2.medianBlur(out, 3)
        else:
            out = cv2.bilateralFilter(out, 5, 40, 5)
    if rng.random() < cfg.p_sharpen:
        blur = cv2.GaussianBlur(out, (0, 0), 1.0)
        out = cv2.addWeighted(out, 1.6, blur, -0.6, 0)
    if rng.random() < cfg.p_hsv:
        hsv = cv2.cvtColor(out, cv2.COLOR_RGB2HSV).astype(np.float32)
        hsv[..., 0] = (hsv[..., 0] + rng.uniform(-cfg.hue, cfg.hue)) % 180.0
        hsv[..., 1] *= rng.uniform(*cfg.sat)
        hsv[..., 2] *= rng.uniform(*cfg.val)
        out = cv2.cvtColor(hsv.clip(0, 255).astype(np.uint8), cv2.COLOR_HSV2RGB)
    if rng.random() < cfg.p_gamma:
        g = rng.uniform(*cfg.gamma)
        lut = (255.0 * (np.arange(256) / 255.0) ** g + 0.5).clip(0, 255).astype(np.uint8)
        out = cv2.LUT(out, lut)
    if rng.random() < cfg.p_equalize:
        yuv = cv2.cvtColor(out, cv2.COLOR_RGB2YUV)
        yuv[..., 0] = cv2.equalizeHist(yuv[..., 0])
        out = cv2.cvtColor(yuv, cv2.COLOR_YUV2RGB)
    if rng.random() < cfg.p_channel:
        shift = rng.uniform(-cfg.channel, cfg.channel, size=3)
        if rng.random() < 0.3:  # "shift channels": permute them
            out = np.ascontiguousarray(out[..., rng.permutation(3)])
        out = (out.astype(np.float32) + shift).clip(0, 255).astype(np.uint8)
    if rng.random() < cfg.p_noise:
        n = rng.normal(0.0, rng.uniform(*cfg.noise_std), size=out.shape)
        out = (out.astype(np.float32) + n).clip(0, 255).astype(np.uint8)
    if rng.random() < cfg.p_salt:
        out = out.copy()
        amount = rng.uniform(0.001, 0.005)
        mask = rng.random(out.shape[:2])
        out[mask < amount / 2] = 0
        out[mask > 1 - amount / 2] = 255
    if rng.random() < cfg.p_dropout:
        out = out.copy()
        out[rng.random(out.shape[:2]) < rng.uniform(0.005, 0.02)] = 0
    return out if out is not img else img.copy()


def random_crop(sample, out_w, out_h, rng, cfg, augment=True):
    """(crop RGB uint8, boxes N x 4, classes N, targets N, ignore boxes M x 4) of one Sample."""
    h, w = sample.image.shape[:2]
    m = _affine(rng, cfg, w, h, out_w, out_h, augment)
    img = cv2.warpAffine(sample.image, m, (out_w, out_h), flags=cv2.INTER_LINEAR,
                         borderMode=cv2.BORDER_CONSTANT, borderValue=(PAD_VALUE,) * 3)
    boxes, frac = warp_boxes(m, sample.boxes, out_w, out_h)
    side = np.minimum(boxes[:, 2] - boxes[:, 0], boxes[:, 3] - boxes[:, 1]) if len(boxes) else np.zeros(0)
    keep = (side >= MIN_SIDE) & (frac > 0)
    ign = (side >= IGNORE_SIDE) & ~keep & (frac > 0)
    ignore, ifrac = warp_boxes(m, sample.ignore, out_w, out_h)
    ignore = np.concatenate([boxes[ign], ignore[ifrac > 0]], 0)
    if augment:
        img = photometric(img, rng, cfg)
    return (img, boxes[keep].astype(np.float32), sample.classes[keep], sample.targets[keep].astype(np.float32),
            ignore.astype(np.float32))
