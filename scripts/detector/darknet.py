"""Darknet export of a DarknetModel (.cfg, .weights, .names) and OpenCV DNN inference.

.weights layout (little-endian): int32 major, minor, revision (0, 2, 0), uint64 `seen`; then
per [convolutional] section in cfg order: with batch_normalize=1 the BN beta, gamma, running
mean, running variance (each `filters` float32), else the bias; then the kernel
(filters x channels x size x size float32).  Nothing is folded: OpenCV's importer builds the
BatchNorm itself (eps 1e-6, as model.BN_EPS).
"""

import struct

import numpy as np
import torch

from .model import DarknetModel

HEADER = (0, 2, 0)


def cfg_text(model, comment="", yolo_thresh=0.005):
    """The darknet .cfg of `model`.  `yolo_thresh` is OpenCV's per-[yolo] score floor (scores
    below it are zeroed, default 0.2 when absent): kept low so evaluation sees low scores."""
    lines = []
    for c in comment.splitlines():
        lines.append("# " + c if c else "#")
    lines += ["[net]", "batch=1", "subdivisions=1", "width=%d" % model.width,
              "height=%d" % model.height, "channels=%d" % model.channels, ""]
    all_anchors = None
    for i, s in enumerate(model.sections):
        t = s["type"]
        lines.append("# %d" % i)
        lines.append("[%s]" % t)
        if t == "convolutional":
            if int(s["batch_normalize"]):
                lines.append("batch_normalize=1")
            lines += ["filters=%d" % s["filters"], "size=%d" % s["size"], "stride=%d" % s["stride"],
                      "pad=1", "activation=%s" % s["activation"]]
        elif t == "maxpool":
            lines += ["size=%d" % s["size"], "stride=%d" % s["stride"]]
        elif t == "route":
            lines.append("layers=" + ",".join(str(j) for j in s["layers"]))
        elif t == "upsample":
            lines.append("stride=%d" % s["stride"])
        elif t == "yolo":
            anchors = s["anchors"]
            all_anchors = anchors if all_anchors is None else all_anchors
            lines += ["mask=" + ",".join(str(m) for m in s["mask"]),
                      "anchors=" + ", ".join("%d,%d" % (round(a[0]), round(a[1])) for a in anchors),
                      "classes=%d" % s["classes"], "num=%d" % len(anchors),
                      "jitter=.3", "ignore_thresh=.7", "truth_thresh=1", "random=0",
                      "thresh=%g" % yolo_thresh]
        lines.append("")
    return "\n".join(lines)


def round_anchors(model):
    """Darknet anchors are whole pixels in the cfg: round the model's to match."""
    for s in model.sections:
        if s["type"] == "yolo":
            s["anchors"] = [(float(round(a[0])), float(round(a[1]))) for a in s["anchors"]]


def conv_layers(model):
    return [(i, model.layers[i]) for i, s in enumerate(model.sections) if s["type"] == "convolutional"]


def weights_bytes(model, seen=0):
    """The .weights content of `model` (eval-mode BN statistics)."""
    parts = [struct.pack("<iiiQ", HEADER[0], HEADER[1], HEADER[2], int(seen))]
    for i, seq in conv_layers(model):
        conv = seq[0]
        f32 = lambda t: t.detach().cpu().contiguous().numpy().astype("<f4").tobytes()
        if int(model.sections[i]["batch_normalize"]):
            bn = seq[1]
            parts += [f32(bn.bias), f32(bn.weight), f32(bn.running_mean), f32(bn.running_var)]
        else:
            parts.append(f32(conv.bias))
        parts.append(f32(conv.weight))
    return b"".join(parts)


def load_weights(model, data):
    """Fill `model` from .weights bytes; raises ValueError when sizes do not match."""
    if len(data) < 20:
        raise ValueError("weights file too short for its header")
    major, minor, _rev = struct.unpack("<iii", data[:12])
    off = 20 if major * 10 + minor >= 2 else 16
    arr = np.frombuffer(data, dtype="<f4", offset=off)
    pos = 0

    def take(t):
        nonlocal pos
        n = t.numel()
        if pos + n > arr.size:
            raise ValueError("weights file too short")
        with torch.no_grad():
            t.copy_(torch.from_numpy(arr[pos:pos + n].copy()).view_as(t))
        pos += n

    for i, seq in conv_layers(model):
        conv = seq[0]
        if int(model.sections[i]["batch_normalize"]):
            bn = seq[1]
            for t in (bn.bias, bn.weight, bn.running_mean, bn.running_var):
                take(t)
        else:
            take(conv.bias)
        take(conv.weight)
    if pos != arr.size:
        raise ValueError("weights file has %d unused floats" % (arr.size - pos))


def export(model, prefix, class_names, comment="", seen=0, yolo_thresh=0.005):
    """Write prefix.cfg, prefix.weights and prefix.names (anchors rounded to whole pixels)."""
    round_anchors(model)
    with open(prefix + ".cfg", "w") as f:
        f.write(cfg_text(model, comment, yolo_thresh))
    with open(prefix + ".weights", "wb") as f:
        f.write(weights_bytes(model, seen))
    with open(prefix + ".names", "w") as f:
        f.write("".join(n + "\n" for n in class_names))


def parse_cfg(text):
    """Sections of a cfg written by cfg_text() (or a plain darknet cfg using the same section
    types): returns (net dict, section list) ready for DarknetModel."""
    net, sections, cur = {}, [], None
    for raw in text.splitlines():
        line = raw.split("#")[0].split(";")[0].strip()
        if not line:
            continue
        if line.startswith("["):
            cur = {"type": line.strip("[]").strip()}
            if cur["type"] == "net":
                net = cur
            else:
                sections.append(cur)
            continue
        k, v = [x.strip() for x in line.split("=", 1)]
        cur[k] = v
    out = []
    for s in sections:
        t = s["type"]
        if t == "convolutional":
            out.append({"type": t, "filters": int(s["filters"]), "size": int(s["size"]),
                        "stride": int(s.get("stride", 1)),
                        "batch_normalize": int(s.get("batch_normalize", 0)),
                        "activation": s.get("activation", "linear")})
        elif t == "maxpool":
            out.append({"type": t, "size": int(s["size"]), "stride": int(s.get("stride", 1))})
        elif t == "route":
            out.append({"type": t, "layers": [int(x) for x in s["layers"].split(",")]})
        elif t == "upsample":
            out.append({"type": t, "stride": int(s.get("stride", 2))})
        elif t == "yolo":
            a = [float(x) for x in s["anchors"].split(",")]
            out.append({"type": t, "mask": [int(x) for x in s["mask"].split(",")],
                        "anchors": list(zip(a[0::2], a[1::2])), "classes": int(s["classes"])})
        else:
            raise ValueError("unsupported section [%s]" % t)
    return net, out


def load_model(prefix):
    """DarknetModel from prefix.cfg + prefix.weights (fine-tuning, tests)."""
    with open(prefix + ".cfg") as f:
        net, sections = parse_cfg(f.read())
    model = DarknetModel(sections, int(net["width"]), int(net["height"]), int(net.get("channels", 3)))
    with open(prefix + ".weights", "rb") as f:
        load_weights(model, f.read())
    return model.eval()


class CvDetector:
    """OpenCV DNN inference as the C++ Detector does it: letterbox (detector/data.letterbox),
    blobFromImage(1/255, swapRB=true), forward every unconnected output layer."""

    def __init__(self, prefix, threads=None):
        import cv2
        self.cv2 = cv2
        if threads is not None:
            cv2.setNumThreads(int(threads))
        self.net = cv2.dnn.readNetFromDarknet(prefix + ".cfg", prefix + ".weights")
        self.net.setPreferableBackend(cv2.dnn.DNN_BACKEND_OPENCV)
        self.net.setPreferableTarget(cv2.dnn.DNN_TARGET_CPU)
        with open(prefix + ".cfg") as f:
            net, _ = parse_cfg(f.read())
        self.width, self.height = int(net["width"]), int(net["height"])
        ids = sorted(int(i) for i in np.array(self.net.getUnconnectedOutLayers()).flatten())
        names = self.net.getLayerNames()
        self.outputs = [names[i - 1] for i in ids]

    def forward_blob(self, blob):
        """Rows of every output layer, concatenated in cfg order (N x (5+C))."""
        self.net.setInput(blob)
        outs = self.net.forward(self.outputs)
        return np.concatenate([o.reshape(-1, o.shape[-1]) for o in outs], 0)

    def forward_image(self, bgr):
        """(rows, letterbox geometry) for a BGR frame."""
        from .data import letterbox
        img, geom = letterbox(bgr, self.width, self.height)
        blob = self.cv2.dnn.blobFromImage(img, 1.0 / 255.0, (self.width, self.height), (0, 0, 0),
                                          swapRB=True, crop=False)
        return self.forward_blob(blob), geom
