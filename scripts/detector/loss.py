"""YOLOv3 loss: each labelled box is assigned to the anchor (over every head) whose shape fits
it best (plus any other anchor fitting nearly as well), in the cell holding its centre; x, y by
binary cross-entropy on the sigmoid offsets, w, h by squared error in log space (weighted
2 - relative area), plus a GIoU term on the decoded box (the evaluation counts IoU >= 0.5);
objectness by binary cross-entropy towards the box's target (1 for plain labels, graded for
rendered sets: detector/data.soft_target), the box terms weighted by it; predictions overlapping
a label or an ignore box by IoU > ignore_iou are not pushed towards 0; classes by binary
cross-entropy.
"""

import numpy as np
import torch
import torch.nn.functional as F


def wh_iou(wh, anchors):
    """IoU of boxes N x 2 and anchors A x 2 sharing a centre (N x A)."""
    inter = np.minimum(wh[:, None, 0], anchors[None, :, 0]) * np.minimum(wh[:, None, 1], anchors[None, :, 1])
    return inter / (wh[:, None, 0] * wh[:, None, 1] + anchors[None, :, 0] * anchors[None, :, 1] - inter)


def giou(a, b):
    """Generalised IoU of matching rows of x0, y0, x1, y1 boxes (torch, N)."""
    lt = torch.max(a[:, :2], b[:, :2])
    rb = torch.min(a[:, 2:], b[:, 2:])
    inter = (rb - lt).clamp(min=0).prod(-1)
    area_a = (a[:, 2:] - a[:, :2]).clamp(min=0).prod(-1)
    area_b = (b[:, 2:] - b[:, :2]).clamp(min=0).prod(-1)
    union = area_a + area_b - inter + 1e-9
    hull = (torch.max(a[:, 2:], b[:, 2:]) - torch.min(a[:, :2], b[:, :2])).clamp(min=0).prod(-1) + 1e-9
    return inter / union - (hull - union) / hull


def box_iou(a, b):
    """IoU of x0, y0, x1, y1 boxes a (N x 4) and b (M x 4), torch."""
    lt = torch.max(a[:, None, :2], b[None, :, :2])
    rb = torch.min(a[:, None, 2:], b[None, :, 2:])
    inter = (rb - lt).clamp(min=0).prod(-1)
    area_a = (a[:, 2:] - a[:, :2]).clamp(min=0).prod(-1)
    area_b = (b[:, 2:] - b[:, :2]).clamp(min=0).prod(-1)
    return inter / (area_a[:, None] + area_b[None, :] - inter + 1e-9)


class YoloLoss:
    def __init__(self, model, ignore_iou=0.6, extra_anchor_iou=0.7, w_xy=1.0, w_wh=1.0, w_giou=1.0,
                 w_obj=1.0, w_noobj=1.0, w_cls=1.0):
        self.model = model
        self.heads = model.heads
        sec = model.sections[self.heads[0]]
        self.anchors = np.array(sec["anchors"], dtype=np.float64)  # all anchors (net px)
        self.masks = [list(model.sections[h]["mask"]) for h in self.heads]
        self.classes = int(sec["classes"])
        self.ignore_iou, self.extra_anchor_iou = ignore_iou, extra_anchor_iou
        self.w = dict(xy=w_xy, wh=w_wh, giou=w_giou, obj=w_obj, noobj=w_noobj, cls=w_cls)

    def __call__(self, raw_heads, targets, ignores, in_w, in_h):
        """raw_heads: model outputs; targets: per image (boxes N x 4 net px, classes N, objectness
        targets N); ignores: per image M x 4.  Returns (loss, dict of parts) averaged over the
        batch."""
        b = raw_heads[0].shape[0]
        nc = self.classes
        parts = {k: raw_heads[0].new_zeros(()) for k in ("xy", "wh", "giou", "obj", "noobj", "cls")}
        # Anchor assignment over every head.
        assign = []  # per image: list of (head k, anchor local a, gx, gy, box, cls)
        for boxes, cls, _ in targets:
            rows = []
            if len(boxes):
                wh = np.stack([boxes[:, 2] - boxes[:, 0], boxes[:, 3] - boxes[:, 1]], 1).astype(np.float64)
                ious = wh_iou(wh, self.anchors)
                best = ious.argmax(1)
                for i in range(len(boxes)):
                    chosen = {int(best[i])} | set(int(j) for j in np.nonzero(ious[i] > self.extra_anchor_iou)[0])
                    for g in chosen:
                        for k, mask in enumerate(self.masks):
                            if g in mask:
                                rows.append((k, mask.index(g), i))
            assign.append(rows)
        for k, (head, raw) in enumerate(zip(self.heads, raw_heads)):
            mask = self.masks[k]
            na = len(mask)
            _, _, gh, gw = raw.shape
            stride_x, stride_y = in_w / gw, in_h / gh
            p = raw.view(b, na, 5 + nc, gh, gw).permute(0, 1, 3, 4, 2)  # B, A, H, W, 5+C
            anc = torch.tensor(self.anchors[mask], dtype=raw.dtype)
            with torch.no_grad():
                gy, gx = torch.meshgrid(torch.arange(gh, dtype=raw.dtype), torch.arange(gw, dtype=raw.dtype),
                                        indexing="ij")
                pcx = (torch.sigmoid(p[..., 0]) + gx) * stride_x
                pcy = (torch.sigmoid(p[..., 1]) + gy) * stride_y
                pw = torch.exp(p[..., 2].clamp(max=8)) * anc[:, 0].view(1, na, 1, 1)
                ph = torch.exp(p[..., 3].clamp(max=8)) * anc[:, 1].view(1, na, 1, 1)
                pbox = torch.stack([pcx - pw / 2, pcy - ph / 2, pcx + pw / 2, pcy + ph / 2], -1)
            noobj = torch.ones(b, na, gh, gw, dtype=torch.bool)
            idx_b, idx_a, idx_y, idx_x, t_xy, t_wh, t_scale, t_cls, t_box, t_obj = [], [], [], [], [], [], [], [], [], []
            for bi, ((boxes, cls, obj), ign) in enumerate(zip(targets, ignores)):
                every = [x for x in (boxes, ign) if len(x)]
                if every:
                    ref = torch.from_numpy(np.concatenate(every, 0).astype(np.float32)).to(raw.dtype)
                    best = box_iou(pbox[bi].reshape(-1, 4), ref).max(1).values.view(na, gh, gw)
                    noobj[bi] &= best <= self.ignore_iou
                for (kk, a, i) in assign[bi]:
                    if kk != k:
                        continue
                    x0, y0, x1, y1 = (float(v) for v in boxes[i])
                    cx, cy, w, h = (x0 + x1) / 2, (y0 + y1) / 2, x1 - x0, y1 - y0
                    ix = min(gw - 1, max(0, int(cx / stride_x)))
                    iy = min(gh - 1, max(0, int(cy / stride_y)))
                    idx_b.append(bi)
                    idx_a.append(a)
                    idx_y.append(iy)
                    idx_x.append(ix)
                    t_xy.append([cx / stride_x - ix, cy / stride_y - iy])
                    t_wh.append([np.log(w / self.anchors[mask[a], 0]), np.log(h / self.anchors[mask[a], 1])])
                    t_scale.append((2.0 - (w * h) / (in_w * in_h)) * float(obj[i]))
                    t_obj.append(float(obj[i]))
                    t_cls.append(int(cls[i]))
                    t_box.append([x0, y0, x1, y1])
            if idx_b:
                ib, ia, iy, ix = (torch.tensor(v) for v in (idx_b, idx_a, idx_y, idx_x))
                noobj[ib, ia, iy, ix] = False
                pp = p[ib, ia, iy, ix]
                txy = torch.tensor(t_xy, dtype=raw.dtype).clamp(1e-4, 1 - 1e-4)
                twh = torch.tensor(t_wh, dtype=raw.dtype)
                sc = torch.tensor(t_scale, dtype=raw.dtype)[:, None]
                parts["xy"] = parts["xy"] + (F.binary_cross_entropy_with_logits(pp[:, 0:2], txy, reduction="none") * sc).sum()
                parts["wh"] = parts["wh"] + (0.5 * (pp[:, 2:4] - twh) ** 2 * sc).sum()
                a_w = torch.tensor([self.anchors[mask[a], 0] for a in idx_a], dtype=raw.dtype)
                a_h = torch.tensor([self.anchors[mask[a], 1] for a in idx_a], dtype=raw.dtype)
                pcx_ = (torch.sigmoid(pp[:, 0]) + ix.to(raw.dtype)) * stride_x
                pcy_ = (torch.sigmoid(pp[:, 1]) + iy.to(raw.dtype)) * stride_y
                pw_ = torch.exp(pp[:, 2].clamp(max=8)) * a_w
                ph_ = torch.exp(pp[:, 3].clamp(max=8)) * a_h
                pb = torch.stack([pcx_ - pw_ / 2, pcy_ - ph_ / 2, pcx_ + pw_ / 2, pcy_ + ph_ / 2], 1)
                parts["giou"] = parts["giou"] + ((1.0 - giou(pb, torch.tensor(t_box, dtype=raw.dtype))) * sc[:, 0]).sum()
                tob = torch.tensor(t_obj, dtype=raw.dtype)
                onehot = F.one_hot(torch.tensor(t_cls), nc).to(raw.dtype)
                parts["cls"] = parts["cls"] + (F.binary_cross_entropy_with_logits(pp[:, 5:], onehot, reduction="none")
                                               * tob[:, None]).sum()
                parts["obj"] = parts["obj"] + F.binary_cross_entropy_with_logits(pp[:, 4], tob, reduction="sum")
            neg = p[..., 4][noobj]
            parts["noobj"] = parts["noobj"] + F.binary_cross_entropy_with_logits(neg, torch.zeros_like(neg),
                                                                                 reduction="sum")
        total = sum(self.w[k] * v for k, v in parts.items()) / b
        return total, {k: float(v) / b for k, v in parts.items()}
