"""A darknet-layout network in torch: the same list of sections becomes the torch module and the
darknet .cfg (detector/darknet.py), so what is trained is exactly what OpenCV DNN loads.

Sections are dicts, as in a darknet cfg:
  {"type": "convolutional", "filters": 16, "size": 3, "stride": 1, "batch_normalize": 1,
   "activation": "leaky"}            (pad=1 always: padding = size // 2)
  {"type": "maxpool", "size": 2, "stride": 2}
  {"type": "route", "layers": [-1, 4]}        (negative = relative, else absolute index)
  {"type": "upsample", "stride": 2}
  {"type": "yolo", "mask": [0, 1, 2], "anchors": [(w, h), ...], "classes": 1}

The network input is RGB in 0..1 (cv::dnn::blobFromImage(img, 1/255, size, Scalar(),
swapRB=true, crop=false) on a BGR frame), letterboxed into [net] width x height.
"""

import math

import torch
import torch.nn as nn
import torch.nn.functional as F

# OpenCV's darknet importer builds its BatchNorm layers with eps = 1e-6 (darknet's .000001).
BN_EPS = 1e-6
LEAKY_SLOPE = 0.1


def boll_tiny_sections(anchors, classes=1, width=1.0):
    """The shipped boll model: a YOLOv3-tiny-style backbone (conv + BN + leaky, max-pool),
    two [yolo] heads at strides 16 and 8 joined by route / upsample as in yolov3-tiny.

    `anchors`: 6 (w, h) pairs in network-input pixels, sorted by area; the three large ones go
    to the stride-16 head, the three small ones to the stride-8 head.  `width` scales the
    channel counts (model-size experiments).
    """
    def c(n):
        return max(8, int(round(n * width / 8.0)) * 8)

    na = 3
    out = na * (5 + classes)
    s = [
        # 0: stride 2
        {"type": "convolutional", "filters": c(16), "size": 3, "stride": 2},
        # 1: stride 4
        {"type": "maxpool", "size": 2, "stride": 2},
        {"type": "convolutional", "filters": c(32), "size": 3, "stride": 1},
        # 3: stride 8
        {"type": "maxpool", "size": 2, "stride": 2},
        {"type": "convolutional", "filters": c(64), "size": 3, "stride": 1},
        # 5: stride 16
        {"type": "maxpool", "size": 2, "stride": 2},
        {"type": "convolutional", "filters": c(128), "size": 3, "stride": 1},
        {"type": "convolutional", "filters": c(64), "size": 1, "stride": 1},
        {"type": "convolutional", "filters": c(128), "size": 3, "stride": 1},
        # 9, 10: stride-16 head (large bolls)
        {"type": "convolutional", "filters": out, "size": 1, "stride": 1,
         "batch_normalize": 0, "activation": "linear"},
        {"type": "yolo", "mask": [3, 4, 5], "anchors": anchors, "classes": classes},
        # 11..: stride-8 head (small and partly hidden bolls)
        {"type": "route", "layers": [-4]},
        {"type": "convolutional", "filters": c(32), "size": 1, "stride": 1},
        {"type": "upsample", "stride": 2},
        {"type": "route", "layers": [-1, 4]},
        {"type": "convolutional", "filters": c(48), "size": 3, "stride": 1},
        {"type": "convolutional", "filters": out, "size": 1, "stride": 1,
         "batch_normalize": 0, "activation": "linear"},
        {"type": "yolo", "mask": [0, 1, 2], "anchors": anchors, "classes": classes},
    ]
    return s


def _defaults(sec):
    sec = dict(sec)
    if sec["type"] == "convolutional":
        sec.setdefault("batch_normalize", 1)
        sec.setdefault("activation", "leaky")
        sec.setdefault("stride", 1)
    return sec


def maxpool(x, size, stride):
    """Darknet's (and OpenCV's importer's) max-pool: padding size - 1 in all, (size - 1) // 2
    before and the rest after; padded cells never win.  With stride == size this is
    ceil-mode pooling; with stride 1 (YOLOv3-tiny's `size=2 stride=1`) the output keeps the input
    size, each cell the max over itself and its right / lower neighbours."""
    if stride == size:
        return F.max_pool2d(x, size, size, ceil_mode=True)
    pad = size - 1
    x = F.pad(x, (pad // 2, pad - pad // 2, pad // 2, pad - pad // 2), value=float("-inf"))
    return F.max_pool2d(x, size, stride)


def route_indices(layers, index):
    """Absolute indices of a route section at `index`."""
    return [j if j >= 0 else index + j for j in layers]


class DarknetModel(nn.Module):
    """Torch module of a section list; forward() returns the raw [yolo] inputs (one per head,
    shape B x A*(5+C) x H x W, darknet channel order)."""

    def __init__(self, sections, width, height, channels=3):
        super().__init__()
        self.sections = [_defaults(s) for s in sections]
        self.width, self.height, self.channels = int(width), int(height), int(channels)
        self.layers = nn.ModuleList()
        out_ch, strides = [], []
        ch, stride = channels, 1
        for i, s in enumerate(self.sections):
            t = s["type"]
            if t == "convolutional":
                k = int(s["size"])
                bn = int(s["batch_normalize"]) == 1
                if s["activation"] not in ("leaky", "linear"):
                    raise ValueError("section %d: activation %s not supported" % (i, s["activation"]))
                conv = nn.Conv2d(ch, int(s["filters"]), k, int(s["stride"]), k // 2, bias=not bn)
                mods = [conv]
                if bn:
                    mods.append(nn.BatchNorm2d(int(s["filters"]), eps=BN_EPS, momentum=0.03))
                if s["activation"] == "leaky":
                    mods.append(nn.LeakyReLU(LEAKY_SLOPE))
                self.layers.append(nn.Sequential(*mods))
                ch = int(s["filters"])
                stride *= int(s["stride"])
            elif t == "maxpool":
                if int(s["stride"]) not in (1, int(s["size"])):
                    raise ValueError("section %d: maxpool needs stride 1 or stride == size" % i)
                self.layers.append(nn.Identity())
                stride *= int(s["stride"])
            elif t == "route":
                idx = route_indices(s["layers"], i)
                ch = sum(out_ch[j] for j in idx)
                stride = strides[idx[0]]
                self.layers.append(nn.Identity())
            elif t == "upsample":
                self.layers.append(nn.Identity())
                stride //= int(s["stride"])
            elif t == "yolo":
                na = len(s["mask"])
                if ch != na * (5 + int(s["classes"])):
                    raise ValueError("section %d: [yolo] input has %d channels, needs %d"
                                     % (i, ch, na * (5 + int(s["classes"]))))
                self.layers.append(nn.Identity())
            else:
                raise ValueError("section %d: unknown type %s" % (i, t))
            out_ch.append(ch)
            strides.append(stride)
        self.strides = strides
        self.heads = [i for i, s in enumerate(self.sections) if s["type"] == "yolo"]
        if not self.heads:
            raise ValueError("no [yolo] section")
        for h in self.heads:
            anchors = self.sections[h]["anchors"]
            if len(anchors) == 0 or any(len(a) != 2 for a in anchors):
                raise ValueError("section %d: anchors must be (w, h) pairs" % h)
        self.init_weights()

    def init_weights(self):
        for i, s in enumerate(self.sections):
            if s["type"] != "convolutional":
                continue
            conv = self.layers[i][0]
            nn.init.kaiming_normal_(conv.weight, a=LEAKY_SLOPE, nonlinearity="leaky_relu")
            if conv.bias is not None:
                nn.init.zeros_(conv.bias)
                nxt = self.sections[i + 1] if i + 1 < len(self.sections) else None
                if nxt is not None and nxt["type"] == "yolo":
                    # Low prior objectness: most cells hold no boll.
                    nc = 5 + int(nxt["classes"])
                    with torch.no_grad():
                        b = conv.bias.view(len(nxt["mask"]), nc)
                        b[:, 4] = -math.log(99.0)
                    nn.init.normal_(conv.weight, std=0.01)

    def head_anchors(self, head):
        s = self.sections[head]
        return [tuple(s["anchors"][m]) for m in s["mask"]]

    def forward(self, x):
        outs, heads = [], []
        for i, s in enumerate(self.sections):
            t = s["type"]
            if t == "convolutional":
                x = self.layers[i](x)
            elif t == "maxpool":
                x = maxpool(x, int(s["size"]), int(s["stride"]))
            elif t == "route":
                idx = route_indices(s["layers"], i)
                x = outs[idx[0]] if len(idx) == 1 else torch.cat([outs[j] for j in idx], 1)
            elif t == "upsample":
                x = F.interpolate(x, scale_factor=int(s["stride"]), mode="nearest")
            elif t == "yolo":
                heads.append(x)
            outs.append(x)
        return heads


def decode_heads(model, raw_heads, net_w=None, net_h=None, thresh=0.0):
    """Decode raw head outputs as OpenCV's [yolo] layer does: rows (y, x, anchor) per head,
    columns cx, cy, w, h (normalised to the network input), objectness, and per class
    objectness x sigmoid(class) (zeroed below `thresh`).  Returns B x N x (5+C)."""
    net_w = net_w or model.width
    net_h = net_h or model.height
    out = []
    for head, raw in zip(model.heads, raw_heads):
        sec = model.sections[head]
        nc = int(sec["classes"])
        anchors = torch.tensor(model.head_anchors(head), dtype=raw.dtype)
        na = anchors.shape[0]
        b, _, gh, gw = raw.shape
        p = raw.view(b, na, 5 + nc, gh, gw).permute(0, 3, 4, 1, 2)  # B, H, W, A, 5+C
        gy, gx = torch.meshgrid(torch.arange(gh, dtype=raw.dtype), torch.arange(gw, dtype=raw.dtype),
                                indexing="ij")
        cx = (torch.sigmoid(p[..., 0]) + gx[None, :, :, None]) / gw
        cy = (torch.sigmoid(p[..., 1]) + gy[None, :, :, None]) / gh
        w = torch.exp(p[..., 2]) * anchors[:, 0] / net_w
        h = torch.exp(p[..., 3]) * anchors[:, 1] / net_h
        obj = torch.sigmoid(p[..., 4])
        cls = obj[..., None] * torch.sigmoid(p[..., 5:])
        cls = torch.where(cls > thresh, cls, torch.zeros_like(cls))
        d = torch.cat([cx[..., None], cy[..., None], w[..., None], h[..., None], obj[..., None], cls], -1)
        out.append(d.reshape(b, -1, 5 + nc))
    return torch.cat(out, 1)
