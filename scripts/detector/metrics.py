"""Detections from OpenCV's [yolo] rows, class-aware NMS, and precision / recall / AP at an IoU
threshold, counted as scripts' evaluate_detection does: every label is a boll to find, a
detection matching no label (IoU >= 0.5, each label matched once, best score first) is a false
positive, unless it overlaps a "difficult" box (IoU >= 0.5: render_dataset's ignore/, the real
bolls the labelling rule does not require; VOC's difficult flag, COCO's ignore regions), when it
is counted neither way."""

import numpy as np


def rows_to_detections(rows, geom, min_score=0.0):
    """(boxes N x 4 image px x0 y0 x1 y1, scores N, classes N) from N x (5+C) rows."""
    if rows.size == 0:
        return np.zeros((0, 4)), np.zeros(0), np.zeros(0, np.int64)
    scores_all = rows[:, 5:]
    cls = scores_all.argmax(1)
    score = scores_all[np.arange(len(rows)), cls]
    ok = np.isfinite(rows[:, :4]).all(1) & np.isfinite(score) & (score >= min_score) & (score > 0)
    rows, cls, score = rows[ok], cls[ok], score[ok]
    cx, cy = rows[:, 0] * geom.net_w, rows[:, 1] * geom.net_h
    w, h = rows[:, 2] * geom.net_w, rows[:, 3] * geom.net_h
    net_boxes = np.stack([cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2], 1)
    boxes = geom.to_image(net_boxes)
    keep = (boxes[:, 2] > boxes[:, 0]) & (boxes[:, 3] > boxes[:, 1])
    return boxes[keep], score[keep], cls[keep]


def iou_matrix(a, b):
    a = np.asarray(a, np.float64).reshape(-1, 4)
    b = np.asarray(b, np.float64).reshape(-1, 4)
    lt = np.maximum(a[:, None, :2], b[None, :, :2])
    rb = np.minimum(a[:, None, 2:], b[None, :, 2:])
    inter = np.clip(rb - lt, 0, None).prod(-1)
    aa = np.clip(a[:, 2:] - a[:, :2], 0, None).prod(-1)
    ab = np.clip(b[:, 2:] - b[:, :2], 0, None).prod(-1)
    return inter / np.maximum(aa[:, None] + ab[None, :] - inter, 1e-12)


def nms(boxes, scores, classes, iou_threshold=0.45):
    """Indices kept by greedy class-aware NMS, best score first."""
    order = np.argsort(-scores, kind="stable")
    keep = []
    suppressed = np.zeros(len(order), bool)
    ious = iou_matrix(boxes[order], boxes[order]) if len(order) else np.zeros((0, 0))
    for i in range(len(order)):
        if suppressed[i]:
            continue
        keep.append(order[i])
        same = classes[order] == classes[order[i]]
        suppressed |= (ious[i] > iou_threshold) & same
    return np.array(keep, dtype=np.int64)


def match(det_boxes, det_scores, gt_boxes, iou_threshold=0.5):
    """True-positive flag per detection (greedy by score; each label matched once) and, per
    label, the index of the detection matching it (-1 = missed)."""
    order = np.argsort(-det_scores, kind="stable")
    tp = np.zeros(len(det_boxes), bool)
    gt_match = -np.ones(len(gt_boxes), np.int64)
    if len(det_boxes) and len(gt_boxes):
        ious = iou_matrix(det_boxes, gt_boxes)
        for d in order:
            cand = np.where(gt_match < 0, ious[d], -1.0)
            g = int(cand.argmax())
            if cand[g] >= iou_threshold:
                tp[d] = True
                gt_match[g] = d
    return tp, gt_match


def average_precision(scores, tp, n_gt):
    """VOC all-point interpolated AP."""
    if n_gt == 0:
        return float("nan")
    order = np.argsort(-scores, kind="stable")
    tp = tp[order].astype(np.float64)
    ctp, cfp = np.cumsum(tp), np.cumsum(1 - tp)
    rec = ctp / n_gt
    prec = ctp / np.maximum(ctp + cfp, 1e-12)
    mrec = np.concatenate([[0.0], rec, [1.0]])
    mpre = np.concatenate([[1.0], prec, [0.0]])
    for i in range(len(mpre) - 2, -1, -1):
        mpre[i] = max(mpre[i], mpre[i + 1])
    idx = np.nonzero(mrec[1:] != mrec[:-1])[0]
    return float(np.sum((mrec[idx + 1] - mrec[idx]) * mpre[idx + 1]))


class Evaluator:
    """Accumulates detections (scored down to a low floor) and labels over images."""

    def __init__(self, iou_threshold=0.5):
        self.iou = iou_threshold
        self.scores, self.tp, self.n_gt = [], [], 0
        self.ignored_scores = []  # detections left out on difficult boxes

    def add(self, det_boxes, det_scores, gt_boxes, ignore_boxes=None):
        tp, _ = match(det_boxes, det_scores, gt_boxes, self.iou)
        if ignore_boxes is not None and len(ignore_boxes) and len(det_boxes):
            on_difficult = ~tp & (iou_matrix(det_boxes, ignore_boxes).max(1) >= self.iou)
            self.ignored_scores.append(np.asarray(det_scores)[on_difficult])
            det_scores, tp = det_scores[~on_difficult], tp[~on_difficult]
        self.scores.append(det_scores)
        self.tp.append(tp)
        self.n_gt += len(gt_boxes)

    def at(self, threshold):
        """(precision, recall, tp, fp, fn) counting detections scoring >= threshold.  Matching
        is greedy by score, so dropping low scores never changes the higher ones' matches."""
        s = np.concatenate(self.scores) if self.scores else np.zeros(0)
        t = np.concatenate(self.tp) if self.tp else np.zeros(0, bool)
        sel = s >= threshold
        tp = int(t[sel].sum())
        fp = int(sel.sum() - tp)
        fn = self.n_gt - tp
        p = tp / max(tp + fp, 1)
        r = tp / max(self.n_gt, 1)
        return p, r, tp, fp, fn

    def ignored(self, threshold):
        """Detections scoring >= threshold that were left out on difficult boxes."""
        s = np.concatenate(self.ignored_scores) if self.ignored_scores else np.zeros(0)
        return int((s >= threshold).sum())

    def ap(self):
        s = np.concatenate(self.scores) if self.scores else np.zeros(0)
        t = np.concatenate(self.tp) if self.tp else np.zeros(0, bool)
        return average_precision(s, t, self.n_gt)
