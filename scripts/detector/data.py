"""Datasets in the YOLO layout (DIR/images/<stem>.<ext>, DIR/labels/<stem>.txt with lines
"class cx cy w h" normalised to the image; rendered sets may add DIR/visibility/<stem>.txt,
"class cx cy w h share labelled" for every open boll, see soft_target()) and the letterbox of the
C++ Detector
(perception/letterbox.cpp): uniform scale = min(net_w / w, net_h / h), resized size rounded,
whole-pixel centred padding with grey 127, INTER_AREA when shrinking (halvings first while
the target is at most half the size, a remaining shrink of at most 4/3 then INTER_LINEAR),
INTER_LINEAR otherwise.
"""

import math
import os
import sys

import cv2
import numpy as np

IMAGE_EXTS = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff")
PAD_VALUE = 127


class Geometry:
    """net = image * (sx, sy) + (pad_x, pad_y)."""

    def __init__(self, w, h, net_w, net_h):
        scale = min(net_w / float(w), net_h / float(h))
        self.rw = max(1, min(net_w, int(math.floor(w * scale + 0.5))))
        self.rh = max(1, min(net_h, int(math.floor(h * scale + 0.5))))
        self.sx, self.sy = self.rw / float(w), self.rh / float(h)
        self.pad_x, self.pad_y = (net_w - self.rw) // 2, (net_h - self.rh) // 2
        self.w, self.h, self.net_w, self.net_h = w, h, net_w, net_h

    def to_net(self, boxes):
        """x0, y0, x1, y1 image px -> net px (N x 4)."""
        b = np.asarray(boxes, dtype=np.float64).reshape(-1, 4).copy()
        b[:, [0, 2]] = b[:, [0, 2]] * self.sx + self.pad_x
        b[:, [1, 3]] = b[:, [1, 3]] * self.sy + self.pad_y
        return b

    def to_image(self, boxes):
        """x0, y0, x1, y1 net px -> image px, clipped to the image (N x 4)."""
        b = np.asarray(boxes, dtype=np.float64).reshape(-1, 4).copy()
        b[:, [0, 2]] = (b[:, [0, 2]] - self.pad_x) / self.sx
        b[:, [1, 3]] = (b[:, [1, 3]] - self.pad_y) / self.sy
        b[:, [0, 2]] = b[:, [0, 2]].clip(0, self.w)
        b[:, [1, 3]] = b[:, [1, 3]].clip(0, self.h)
        return b


def letterbox(bgr, net_w, net_h):
    """(network input image, Geometry) for a frame of any size."""
    h, w = bgr.shape[:2]
    g = Geometry(w, h, net_w, net_h)
    if (g.rw, g.rh) == (w, h):
        resized = bgr
    else:
        src, halved = bgr, False
        while g.rw * 2 <= src.shape[1] and g.rh * 2 <= src.shape[0]:
            src = cv2.resize(src, (src.shape[1] // 2, src.shape[0] // 2), interpolation=cv2.INTER_AREA)
            halved = True
        shrink = g.rw < src.shape[1] or g.rh < src.shape[0]
        mild = halved and g.rw * 4 >= src.shape[1] * 3 and g.rh * 4 >= src.shape[0] * 3
        if (g.rw, g.rh) == (src.shape[1], src.shape[0]):
            resized = src
        else:
            resized = cv2.resize(src, (g.rw, g.rh),
                                 interpolation=cv2.INTER_AREA if shrink and not mild else cv2.INTER_LINEAR)
    if (g.rw, g.rh) == (net_w, net_h):
        return np.ascontiguousarray(resized), g
    out = np.full((net_h, net_w) + bgr.shape[2:], PAD_VALUE, dtype=bgr.dtype)
    out[g.pad_y:g.pad_y + g.rh, g.pad_x:g.pad_x + g.rw] = resized
    return out, g


def parse_label_line(parts):
    """(class, cx, cy, w, h) normalised from one YOLO label line: a box ("class cx cy w h") or a
    segmentation polygon ("class x1 y1 ... xn yn", n >= 3), whose bounding box it returns.
    Raises ValueError on anything else."""
    if len(parts) < 5:
        raise ValueError("too few fields")
    c = int(float(parts[0]))
    v = [float(x) for x in parts[1:]]
    if len(v) == 4:
        return (c,) + tuple(v)
    if len(v) < 6 or len(v) % 2:
        raise ValueError("neither a box nor a polygon")
    xs, ys = v[0::2], v[1::2]
    return c, (min(xs) + max(xs)) / 2, (min(ys) + max(ys)) / 2, max(xs) - min(xs), max(ys) - min(ys)


def read_labels(path, num_classes, w, h, warnings=None):
    """Labels of one image as N x 5 (class, x0, y0, x1, y1) image px; box or polygon lines (see
    parse_label_line).  Bad lines are skipped (counted in `warnings` when given); so are classes
    the model does not have (e.g. "cluster" boxes of a two-class set: counted as "other_class")."""
    rows = []
    if not os.path.exists(path):
        return np.zeros((0, 5))
    with open(path) as f:
        for line in f:
            parts = line.split()
            if not parts:
                continue
            try:
                c, cx, cy, bw, bh = parse_label_line(parts)
            except ValueError:
                if warnings is not None:
                    warnings["malformed"] = warnings.get("malformed", 0) + 1
                continue
            vals = np.array([cx, cy, bw, bh])
            if c >= num_classes and c >= 0:
                if warnings is not None:
                    warnings["other_class"] = warnings.get("other_class", 0) + 1
                continue
            if not np.all(np.isfinite(vals)) or bw <= 0 or bh <= 0 or c < 0:
                if warnings is not None:
                    warnings["rejected"] = warnings.get("rejected", 0) + 1
                continue
            x0, x1 = (cx - bw / 2) * w, (cx + bw / 2) * w
            y0, y1 = (cy - bh / 2) * h, (cy + bh / 2) * h
            rows.append([c, max(0.0, x0), max(0.0, y0), min(float(w), x1), min(float(h), y1)])
    a = np.array(rows, np.float64).reshape(-1, 5)
    return a[(a[:, 3] > a[:, 1]) & (a[:, 4] > a[:, 2])]


def list_images(directory):
    """(stem, image path, label path) of every image in DIR/images, sorted by stem."""
    img_dir = os.path.join(directory, "images")
    lab_dir = os.path.join(directory, "labels")
    if not os.path.isdir(img_dir):
        raise FileNotFoundError("%s: no images/ directory (YOLO layout: images/, labels/)" % directory)
    out = []
    for name in sorted(os.listdir(img_dir)):
        stem, ext = os.path.splitext(name)
        if ext.lower() in IMAGE_EXTS:
            out.append((stem, os.path.join(img_dir, name), os.path.join(lab_dir, stem + ".txt")))
    return out


# Graded objectness targets from the visible share (rendered sets): 1 for every boll the labelling
# rule requires; below the rule's share (0.4) linear from 0 at band[0] to 1 at band[1].  A
# detector cannot tell 38 % from 42 % of a 15 px disc: graded targets teach it the share as a
# quantity instead of a coin toss at the rule's threshold.
SOFT_BAND = (0.1, 0.4)


def soft_target(share, band=SOFT_BAND):
    lo, hi = band
    return np.clip((np.asarray(share, np.float64) - lo) / (hi - lo), 0.0, 1.0)


class Sample:
    """One letterboxed image (RGB uint8, net size) with boxes in net px, their classes, objectness
    targets (1 for plain labels) and whether the labelling rule requires them, and boxes the loss
    ignores."""
    __slots__ = ("stem", "image", "boxes", "classes", "targets", "labelled", "ignore")

    def __init__(self, stem, image, boxes, classes, targets=None, ignore=None, labelled=None):
        self.stem, self.image, self.boxes, self.classes = stem, image, boxes, classes
        self.targets = np.ones(len(boxes), np.float32) if targets is None else targets
        self.labelled = np.ones(len(boxes), bool) if labelled is None else labelled
        self.ignore = np.zeros((0, 4), np.float32) if ignore is None else ignore


def read_visibility(path, w, h):
    """(boxes N x 4 image px, share N, labelled N) of a visibility file, or None."""
    if not os.path.exists(path):
        return None
    rows = []
    with open(path) as f:
        for line in f:
            p = line.split()
            if len(p) < 7:
                continue
            try:
                v = [float(x) for x in p[1:7]]
            except ValueError:
                continue
            if all(np.isfinite(v)) and v[2] > 0 and v[3] > 0:
                rows.append(v)
    a = np.array(rows, np.float64).reshape(-1, 6)
    boxes = np.stack([(a[:, 0] - a[:, 2] / 2) * w, (a[:, 1] - a[:, 3] / 2) * h,
                      (a[:, 0] + a[:, 2] / 2) * w, (a[:, 1] + a[:, 3] / 2) * h], 1)
    return boxes, a[:, 4], a[:, 5] > 0.5


def load_dataset(directory, net_w, net_h, num_classes, limit=None, log=sys.stdout, soft=True,
                 band=SOFT_BAND):
    """Every image of a YOLO-layout directory letterboxed to the network input; with `soft` and a
    visibility/ file (rendered sets, one class) the soft objectness targets."""
    items = list_images(directory)
    if limit:
        items = items[:limit]
    samples, warnings, unreadable = [], {}, 0
    for stem, ip, lp in items:
        bgr = cv2.imread(ip, cv2.IMREAD_COLOR)
        if bgr is None or bgr.size == 0:
            unreadable += 1
            continue
        h, w = bgr.shape[:2]
        lab = read_labels(lp, num_classes, w, h, warnings)
        img, g = letterbox(bgr, net_w, net_h)
        rgb = cv2.cvtColor(img, cv2.COLOR_BGR2RGB)
        vis = read_visibility(os.path.join(directory, "visibility", stem + ".txt"), w, h) if soft else None
        if vis is not None and num_classes == 1:
            vb, share, labelled = vis
            t = soft_target(share, band)
            # Labelled: the band's target at its share (1 when the band ends at or below the
            # rule's share).  Below the rule's share: graded where a part shows, plain negative
            # where hardly anything does.  At or above the share but not labelled (too small, or
            # overlapping a nearer label): ignored.
            pos = labelled | (~labelled & (share < 0.4) & (t > 0))
            ign = ~labelled & (share >= 0.4)
            samples.append(Sample(stem, rgb, g.to_net(vb[pos]).astype(np.float32), np.zeros(int(pos.sum()), np.int64),
                                  t[pos].astype(np.float32), g.to_net(vb[ign]).astype(np.float32),
                                  labelled[pos]))
            continue
        boxes = g.to_net(lab[:, 1:5]) if len(lab) else np.zeros((0, 4))
        samples.append(Sample(stem, rgb, boxes.astype(np.float32), lab[:, 0].astype(np.int64)))
    if unreadable or warnings:
        print("  %s: %d unreadable images, label lines skipped: %s" % (directory, unreadable, warnings),
              file=log)
    return samples


def load_eval_set(directory, num_classes, limit=None):
    """(stem, BGR image, N x 5 labels in image px, M x 5 difficult boxes) of a YOLO-layout
    directory, full size; the difficult boxes come from DIR/ignore/<stem>.txt when present."""
    out = []
    for stem, ip, lp in list_images(directory)[:limit] if limit else list_images(directory):
        bgr = cv2.imread(ip, cv2.IMREAD_COLOR)
        if bgr is None or bgr.size == 0:
            continue
        h, w = bgr.shape[:2]
        ignore = read_labels(os.path.join(directory, "ignore", stem + ".txt"), num_classes, w, h)
        out.append((stem, bgr, read_labels(lp, num_classes, w, h), ignore))
    return out
