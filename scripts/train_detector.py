#!/usr/bin/python3
"""Train a boll detector (darknet, YOLOv3 family) and export it for the C++ Detector (OpenCV
DNN): PREFIX.cfg, PREFIX.weights, PREFIX.names.

  /usr/bin/python3 scripts/train_detector.py                  # the shipped fast model, boll_tiny
  /usr/bin/python3 scripts/train_detector.py --preset field   # the shipped field model, boll_field
  /usr/bin/python3 scripts/train_detector.py --data DIR --val-data VAL --init config/models/boll_field \
      --out PREFIX                                            # fine-tune on your own field's images

Training data, mixed: real labelled images (--data DIR, YOLO layout: DIR/images/*.png|jpg,
DIR/labels/<stem>.txt with box or polygon lines, any image size; repeatable), simulator renders
(--render N, the built render_dataset) and Python field scenes with real boll crops pasted in
(--scenes N, detector/scene.py; --boll-crops DIR); --real-fraction sets the share of crops from
the real sets.  Starting weights: --init PREFIX (fine-tune a model as it is), --pretrained
PREFIX|coco (its architecture and weights, new one-class heads) or --backbone PREFIX|coco (the
boll_tiny architecture, leading convolutions from it).  After training the model is exported,
loaded back with cv2.dnn.readNetFromDarknet and checked against torch; the confidence threshold
is chosen on a validation set (--val-data DIR..., else rendered / scene sets of their own seeds;
the lowest with precision >= --min-precision), never on a held-out set; then every held-out set
(--eval-data DIR..., default the CC BY photographs' valid/ and test/, and --eval-render N
rendered images) is evaluated with OpenCV: precision / recall / AP@0.5, before and after for
--init, and ms per frame on one thread.  Seeded: the same command and thread count give the same
model.  See docs/detection_training.md.
"""

import argparse
import os
import random
import sys
import time

import cv2
import numpy as np
import torch

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, HERE)

from detector import augment, darknet, data, loss as yloss, metrics, model as dmodel  # noqa: E402
from detector.sources import (RULE_ARGS, add_stride8_head, coco_prefix, copy_convs, find_render_tool,  # noqa: E402
                              kmeans_anchors, log, n_anchors, pretrained_model, render, scenes)


# ------------------------------------------------------------------------------------ data
def make_batch(samples, idx, crop_w, crop_h, rng, cfg):
    imgs, targets, ignores = [], [], []
    for i in idx:
        img, boxes, cls, obj, ign = augment.random_crop(samples[i], crop_w, crop_h, rng, cfg)
        imgs.append(img)
        targets.append((boxes, cls, obj))
        ignores.append(ign)
    x = torch.from_numpy(np.stack(imgs).astype(np.float32).transpose(0, 3, 1, 2) / 255.0)
    return x, targets, ignores


# ------------------------------------------------------------------------------------ training
class Ema:
    """Exponential moving average of the weights and BN statistics (what gets exported)."""

    def __init__(self, model, decay):
        import copy
        self.model = copy.deepcopy(model).eval()
        self.decay = decay
        self.updates = 0

    def update(self, model):
        self.updates += 1
        d = self.decay * (1 - np.exp(-self.updates / 200.0))
        with torch.no_grad():
            for e, p in zip(self.model.state_dict().values(), model.state_dict().values()):
                if e.dtype.is_floating_point:
                    e.mul_(d).add_(p.detach(), alpha=1 - d)
                else:
                    e.copy_(p)


def frozen_layers(model, n):
    """Freeze the first n sections (their parameters and BN statistics): fine-tuning keeps
    the pretrained low-level features, and back-propagation stops early (faster on a CPU)."""
    for i in range(min(n, len(model.layers))):
        for p in model.layers[i].parameters():
            p.requires_grad_(False)


def set_train_mode(model, n_frozen):
    model.train()
    for i in range(min(n_frozen, len(model.layers))):
        model.layers[i].eval()


def crop_order(rng, groups, fractions, total):
    """Sample indices for `total` crops: each crop comes from group g with probability
    fractions[g], uniformly within the group."""
    which = rng.choice(len(groups), size=total, p=fractions)
    return np.array([groups[g][int(rng.integers(len(groups[g])))] for g in which], np.int64)


def train(args, samples, model, groups=None, fractions=None):
    rng = np.random.default_rng(args.seed)
    cfg = augment.AugmentConfig(scale=tuple(args.zoom))
    crit = yloss.YoloLoss(model)
    frozen_layers(model, args.freeze)
    decay, no_decay = [], []
    for name, p in model.named_parameters():
        if not p.requires_grad:
            continue
        (no_decay if p.ndim <= 1 else decay).append(p)
    opt = torch.optim.AdamW([{"params": decay, "weight_decay": args.weight_decay},
                             {"params": no_decay, "weight_decay": 0.0}], lr=args.lr)
    n = len(samples)
    steps_per_epoch = max(1, (n * args.crops_per_image) // args.batch)
    total = steps_per_epoch * args.epochs
    warm = min(total // 10, steps_per_epoch * 2)
    ema = Ema(model, args.ema)
    step = 0
    t0 = time.time()
    for epoch in range(args.epochs):
        set_train_mode(model, args.freeze)
        if groups is None:
            order = np.concatenate([rng.permutation(n) for _ in range(args.crops_per_image)])
        else:
            order = crop_order(rng, groups, fractions, steps_per_epoch * args.batch)
        sums, count = {}, 0
        for s in range(steps_per_epoch):
            lr = args.lr * (step + 1) / warm if step < warm else \
                args.lr * (0.02 + 0.98 * 0.5 * (1 + np.cos(np.pi * (step - warm) / max(1, total - warm))))
            for g in opt.param_groups:
                g["lr"] = lr
            idx = order[s * args.batch:(s + 1) * args.batch]
            x, targets, ignores = make_batch(samples, idx, args.crop, args.crop, rng, cfg)
            raw = model(x)
            loss, parts = crit(raw, targets, ignores, args.crop, args.crop)
            if not torch.isfinite(loss):
                sys.exit("train_detector: loss is not finite at step %d" % step)
            opt.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_([p for p in model.parameters() if p.requires_grad], 10.0)
            opt.step()
            ema.update(model)
            step += 1
            count += 1
            for k, v in parts.items():
                sums[k] = sums.get(k, 0.0) + v
            sums["total"] = sums.get("total", 0.0) + float(loss)
        log("epoch %3d/%d  loss %.3f  (xy %.3f wh %.3f giou %.3f obj %.3f noobj %.3f cls %.3f)  lr %.2e  %.0f s" % (
            epoch + 1, args.epochs, sums["total"] / count, sums["xy"] / count, sums["wh"] / count,
            sums["giou"] / count, sums["obj"] / count, sums["noobj"] / count, sums["cls"] / count, lr,
            time.time() - t0))
    return ema.model.eval(), time.time() - t0


def cfg_comment(names, conf, nms):
    """The exported cfg's header comment: the input convention and the operating point."""
    return ("cotton_rover boll detector (scripts/train_detector.py, docs/detection_training.md)\n"
            "input: BGR frame letterboxed to width x height (uniform scale, centred grey-127 padding,\n"
            "INTER_AREA when shrinking), blobFromImage(1/255, swapRB=true): RGB 0..1\n"
            "classes: %s; recommended confidence %s, NMS IoU %.2f" % (
                ",".join(names), "??" if conf is None else "%.2f" % conf, nms))


# ------------------------------------------------------------------------------------ checks
def verify_export(model, prefix, eval_set, n=3):
    """Max |OpenCV - torch| over the decoded rows of a few frames (letterboxed as the Detector)."""
    det = darknet.CvDetector(prefix)
    worst = 0.0
    for stem, bgr, _, _ in eval_set[:n]:
        rows, _ = det.forward_image(bgr)
        img, _ = data.letterbox(bgr, model.width, model.height)
        x = torch.from_numpy(cv2.cvtColor(img, cv2.COLOR_BGR2RGB).astype(np.float32).transpose(2, 0, 1)[None] / 255.0)
        with torch.no_grad():
            ref = dmodel.decode_heads(model, model(x), thresh=darknet_thresh(prefix))[0].numpy()
        if rows.shape != ref.shape:
            sys.exit("train_detector: OpenCV output %s != torch %s" % (rows.shape, ref.shape))
        worst = max(worst, float(np.abs(rows - ref).max()))
    return worst


def darknet_thresh(prefix):
    with open(prefix + ".cfg") as f:
        for line in f:
            if line.startswith("thresh="):
                return float(line.split("=")[1])
    return 0.2


CONF_GRID = [round(0.05 * k, 2) for k in range(1, 15)]  # 0.05 .. 0.70


def choose_confidence(ev, min_precision):
    """The operating point on a validation set: the lowest confidence of CONF_GRID whose precision
    is at least `min_precision` (a harvester wants every boll it can get at a bounded false-positive
    rate); the best-F1 one when none reaches it.  Returns (confidence, precision, recall, rule)."""
    points = [(th,) + ev.at(th)[:2] for th in CONF_GRID]
    for th, p, r in points:
        if p >= min_precision:
            return th, p, r, "lowest with precision >= %.2f" % min_precision
    # Best F1; ties go to the higher confidence.
    th, p, r = max(reversed(points), key=lambda t: 2 * t[1] * t[2] / max(t[1] + t[2], 1e-9))
    return th, p, r, "best F1 (no confidence reaches precision %.2f)" % min_precision


def evaluate(prefix, eval_set, nms_iou, size=None):
    """Evaluator of PREFIX's model over eval_set, at its cfg's input or at size (w, h)."""
    det = darknet.CvDetector(prefix)
    if size:
        det.width, det.height = size
    ev = metrics.Evaluator(0.5)
    for _, bgr, labels, ignore in eval_set:
        rows, geom = det.forward_image(bgr)
        boxes, scores, cls = metrics.rows_to_detections(rows, geom, min_score=0.01)
        keep = metrics.nms(boxes, scores, cls, nms_iou)
        ev.add(boxes[keep], scores[keep], labels[:, 1:5], ignore[:, 1:5])
    return ev


def time_frames(prefix, eval_set, n=60):
    """Median ms per 1280x720 frame (letterbox + blob + forward) on one thread."""
    threads = cv2.getNumThreads()
    cv2.setNumThreads(1)
    det = darknet.CvDetector(prefix)
    frames = [bgr for _, bgr, _, _ in eval_set[:10]]
    for f in frames[:5]:
        det.forward_image(f)
    ts = []
    for i in range(n):
        t = time.perf_counter()
        det.forward_image(frames[i % len(frames)])
        ts.append(time.perf_counter() - t)
    cv2.setNumThreads(threads)
    return 1e3 * float(np.median(ts)), frames[0].shape[1], frames[0].shape[0]


# ------------------------------------------------------------------------------------ main
CCBY = os.path.join(os.path.dirname(REPO), "shared", "data", "real_bolls_ccby")

# The shipped models' recipes: `--preset fast` (the default) trains config/models/boll_tiny,
# `--preset field` config/models/boll_field.  Options given on the command line win.
PRESETS = {
    "fast": dict(out=os.path.join(REPO, "config", "models", "boll_tiny"), render=600, scenes=600,
                 backbone="coco", epochs=30, crop=256, zoom=[0.6, 1.5], threads=1, freeze=0, val_scenes=0,
                 min_precision=0.95),
    "field": dict(out=os.path.join(REPO, "config", "models", "boll_field"), render=600, scenes=600,
                  pretrained="coco", net_width=608, net_height=608, epochs=6, crop=320, batch=8,
                  crops_per_image=1, zoom=[0.5, 1.6], lr=1e-3, threads=1, freeze=4, ema=0.998,
                  min_precision=0.9),
}


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--preset", choices=sorted(PRESETS), default=None,
                   help="a shipped model's recipe: fast (boll_tiny, the default with no --data) or field "
                   "(boll_field); other options override it")
    p.add_argument("--data", action="append", default=[], help="YOLO-layout real training set (repeatable; box "
                   "or polygon labels; classes beyond --names are dropped)")
    p.add_argument("--real-fraction", type=float, default=None, help="share of training crops drawn from --data "
                   "sets when generated images (--render, --scenes) are mixed in (default 0.3)")
    p.add_argument("--render", type=int, default=None, help="render this many simulator images (render_dataset)")
    p.add_argument("--scenes", type=int, default=None, help="this many Python field scenes (detector/scene.py)")
    p.add_argument("--scene-seed", type=int, default=11, help="field-scene seed (default 11)")
    p.add_argument("--boll-crops", action="append", default=None, help="YOLO-layout set whose class-0 boxes or "
                   "polygons are cut and pasted into the field scenes (repeatable; default the CC BY set's train/ "
                   "at %s when present)" % os.path.join(CCBY, "train"))
    p.add_argument("--seed", type=int, default=1, help="render and training seed (default 1)")
    p.add_argument("--scenario", default=None, help="scenario for rendering (render_dataset's default: "
                   "config/scenarios/paper_picking.yaml)")
    p.add_argument("--render-tool", default=None, help="render_dataset binary (default: .ws/devel/lib/...)")
    p.add_argument("--work", default=os.path.join(REPO, ".ws", "detector_data"),
                   help="where generated sets and the COCO download go (reused when identical)")
    p.add_argument("--eval-data", action="append", default=None, help="held-out YOLO-layout set, printed on its "
                   "own (repeatable; default the CC BY set's valid/ and test/ when present)")
    p.add_argument("--eval-render", type=int, default=200, help="held-out rendered images (default 200; 0 = none)")
    p.add_argument("--eval-seed", type=int, default=777, help="held-out render seed (default 777)")
    p.add_argument("--val-data", action="append", default=[], help="validation YOLO-layout set that chooses the "
                   "confidence threshold (repeatable, pooled; default: rendered / scenes when training uses them)")
    p.add_argument("--val-render", type=int, default=200, help="validation rendered images (default 200)")
    p.add_argument("--val-seed", type=int, default=2, help="validation render seed (default 2)")
    p.add_argument("--val-scenes", type=int, default=150, help="validation field scenes (seed --scene-seed + 1000, "
                   "default 150) when training uses scenes")
    p.add_argument("--min-precision", type=float, default=0.96, help="the confidence threshold is the lowest "
                   "whose validation precision reaches this (default 0.96)")
    p.add_argument("--out", default=None, help="output prefix: PREFIX.cfg, .weights, .names")
    p.add_argument("--names", default="open_boll", help="comma-separated class names (default open_boll)")
    p.add_argument("--init", default=None, help="start from this PREFIX.cfg/.weights (fine-tuning; keeps its "
                   "architecture, anchors and heads, and its input size unless --net-width / --net-height are "
                   "given); its figures are printed before and after")
    p.add_argument("--pretrained", default=None, help="darknet PREFIX (or 'coco': COCO YOLOv3-tiny) whose "
                   "architecture and weights are used with new one-class heads and k-means anchors")
    p.add_argument("--backbone", default=None, help="darknet PREFIX (or 'coco') whose leading convolutions "
                   "initialise the boll_tiny architecture's where the shapes match")
    p.add_argument("--freeze", type=int, default=0, help="freeze the first N sections (default 0)")
    p.add_argument("--third-head", action="store_true", help="add a stride-8 [yolo] head to a two-head "
                   "YOLOv3-tiny model (--pretrained or --init), as darknet's yolov3-tiny-3l: small bolls")
    p.add_argument("--net-width", type=int, default=640, help="network input width, multiple of 32 (640)")
    p.add_argument("--net-height", type=int, default=352, help="network input height, multiple of 32 (352)")
    p.add_argument("--width-mult", type=float, default=1.0, help="channel multiplier (1.0)")
    p.add_argument("--epochs", type=int, default=35)
    p.add_argument("--batch", type=int, default=16)
    p.add_argument("--crop", type=int, default=256, help="square training crop [net px], multiple of 16")
    p.add_argument("--crops-per-image", type=int, default=2, help="crops per image per epoch")
    p.add_argument("--zoom", type=float, nargs=2, default=[0.75, 1.35], help="crop zoom range (0.75 1.35)")
    p.add_argument("--rule", default=RULE_ARGS, help="render_dataset labelling-rule arguments (default \"%s\")"
                   % RULE_ARGS)
    p.add_argument("--soft-band", type=float, nargs=2, default=list(data.SOFT_BAND), metavar=("LO", "HI"),
                   help="graded objectness of open bolls from their visible share (rendered sets): 0 at LO, "
                   "1 at HI (default %g %g)" % data.SOFT_BAND)
    p.add_argument("--lr", type=float, default=3e-3)
    p.add_argument("--weight-decay", type=float, default=5e-4)
    p.add_argument("--ema", type=float, default=0.999)
    p.add_argument("--conf", type=float, default=None, help="confidence threshold (default: chosen on the "
                   "validation set, see --min-precision; 0.5 without one)")
    p.add_argument("--nms", type=float, default=0.45, help="NMS IoU (default 0.45, as the Detector)")
    p.add_argument("--threads", type=int, default=1,
                   help="torch / OpenCV threads (default 1, as the shipped models: the weights depend on it)")
    p.add_argument("--limit", type=int, default=None, help="use at most this many images of each set")
    explicit = {a.dest for a in p._actions if any(o in argv for o in a.option_strings)}
    a = p.parse_args(argv)
    preset = a.preset or (None if a.data else "fast")
    if preset:
        for k, v in PRESETS[preset].items():
            if k not in explicit:
                setattr(a, k, v)
        if "data" not in explicit:  # the real photographs of the CC BY set, when present
            a.data = [d for d in [os.path.join(CCBY, "train")] if os.path.isdir(d)]
            if "real_fraction" not in explicit:
                a.real_fraction = 0.25
    a.preset = preset
    a.resize_init = bool({"net_width", "net_height"} & explicit)
    if a.out is None:
        p.error("--out PREFIX is needed without a --preset")
    if a.render is None:
        a.render = 0
    if a.scenes is None:
        a.scenes = 0
    if a.boll_crops is None:
        a.boll_crops = [os.path.join(CCBY, "train")] if os.path.isdir(os.path.join(CCBY, "train")) else []
    if a.eval_data is None:
        a.eval_data = [os.path.join(CCBY, x) for x in ("valid", "test") if os.path.isdir(os.path.join(CCBY, x))]
    if a.real_fraction is None:
        a.real_fraction = 0.3
    if not 0 <= a.real_fraction <= 1:
        p.error("--real-fraction must lie in [0, 1]")
    if a.init and (a.pretrained or a.backbone):
        p.error("--init keeps a model's architecture: do not combine it with --pretrained / --backbone")
    for v, name in ((a.net_width, "--net-width"), (a.net_height, "--net-height")):
        if v <= 0 or v % 32:
            p.error("%s must be a positive multiple of 32" % name)
    if a.crop <= 0 or a.crop % 16:
        p.error("--crop must be a positive multiple of 16")
    return a


def describe(ev, conf):
    p, r, tp, fp, fn = ev.at(conf)
    return "precision %.4f recall %.4f AP@0.5 %.4f (tp %d fp %d fn %d) at conf %.2f" % (p, r, ev.ap(), tp, fp, fn, conf)


def recommended_conf(prefix, default=0.5):
    with open(prefix + ".cfg") as f:
        for line in f:
            if "recommended confidence" in line:
                try:
                    return float(line.split("recommended confidence")[1].split(",")[0])
                except ValueError:
                    break
    return default


def main(argv=None):
    args = parse_args(argv if argv is not None else sys.argv[1:])
    torch.set_num_threads(args.threads)
    torch.set_flush_denormal(True)  # tiny weights late in training are slow as denormals
    cv2.setNumThreads(args.threads)
    random.seed(args.seed)
    np.random.seed(args.seed)
    torch.manual_seed(args.seed)
    names = [n.strip() for n in args.names.split(",") if n.strip()]
    t_start = time.time()
    log("== recipe: preset %s, out %s" % (args.preset or "none", args.out))

    for k in ("pretrained", "backbone"):
        if getattr(args, k) == "coco":
            setattr(args, k, coco_prefix(args.work))
    init = darknet.load_model(args.init) if args.init else None
    if init is not None and args.resize_init:  # convolutions do not depend on the input size
        log("== input of %s changed from %dx%d to %dx%d" % (args.init, init.width, init.height,
                                                            args.net_width, args.net_height))
        init.width, init.height = args.net_width, args.net_height
    net_w, net_h = (init.width, init.height) if init else (args.net_width, args.net_height)

    log("== data")
    real_dirs, gen_dirs = list(args.data), []
    tool = None
    if args.render:
        tool = find_render_tool(args.render_tool)
        gen_dirs.append(render(tool, args.render, args.seed, args.work, args.scenario, args.rule))
    if args.scenes:
        gen_dirs.append(scenes(args.scenes, args.scene_seed, args.work, args.boll_crops))
    samples, groups = [], [[], []]
    for g, dirs in enumerate((real_dirs, gen_dirs)):
        for d in dirs:
            s = data.load_dataset(d, net_w, net_h, len(names), args.limit, band=tuple(args.soft_band))
            n_soft = sum(int((x.targets < 1).sum()) for x in s)
            log("  %s: %d images, %d boxes%s" % (d, len(s), sum(int(x.labelled.sum()) for x in s),
                                                ", soft objectness targets from visibility/ (%d graded)" % n_soft
                                                if n_soft else ""))
            groups[g] += range(len(samples), len(samples) + len(s))
            samples += s
    if not samples:
        sys.exit("train_detector: no training images")
    if groups[0] and groups[1]:
        fractions = [args.real_fraction, 1 - args.real_fraction]
        log("  crops: %.0f %% from the real sets, %.0f %% from the generated ones" % (100 * fractions[0], 100 * fractions[1]))
        groups_used = groups
    else:
        groups_used, fractions = None, None

    eval_sets = []
    if args.eval_render:
        tool = tool or find_render_tool(args.render_tool)
        eval_sets.append(("rendered held-out (seed %d)" % args.eval_seed,
                          render(tool, args.eval_render, args.eval_seed, args.work, args.scenario, args.rule)))
    eval_sets += [("real %s" % d, d) for d in args.eval_data]
    eval_loaded = [(name, data.load_eval_set(d, len(names), args.limit)) for name, d in eval_sets]
    for name, es in eval_loaded:
        log("  held-out %s: %d images, %d boxes" % (name, len(es), sum(len(l) for _, _, l, _ in es)))
    val_dirs = list(args.val_data)
    if not val_dirs and args.conf is None:
        if args.render:
            val_dirs.append(render(tool, args.val_render, args.val_seed, args.work, args.scenario, args.rule))
        if args.scenes and args.val_scenes:
            val_dirs.append(scenes(args.val_scenes, args.scene_seed + 1000, args.work, args.boll_crops))
    val_set = [x for d in val_dirs for x in data.load_eval_set(d, len(names), args.limit)]

    before = {}
    if init is not None:
        model = init.train()
        log("== model from %s (%dx%d), anchors %s" % (args.init, net_w, net_h, model.sections[model.heads[0]]["anchors"]))
        c0 = recommended_conf(args.init, args.conf or 0.5)
        for name, es in eval_loaded:
            before[name] = (evaluate(args.init, es, args.nms, (net_w, net_h)), c0)  # at the training input
    else:
        k = n_anchors(args.pretrained) if args.pretrained else 6
        anchors, fit = kmeans_anchors(samples, k, args.seed)
        log("== anchors (k-means, mean best IoU %.2f): %s" % (fit, anchors))
        if args.pretrained:
            model, copied, fresh = pretrained_model(args.pretrained, anchors, len(names), net_w, net_h)
            log("== model %s with new %d-class heads: %d convolutions pretrained, %d new" % (
                args.pretrained, len(names), copied, fresh))
        else:
            model = dmodel.DarknetModel(dmodel.boll_tiny_sections(anchors, len(names), args.width_mult), net_w, net_h)
            if args.backbone:
                copied = copy_convs(model, darknet.load_model(args.backbone), leading_only=True)
                log("== boll_tiny architecture, first %d convolutions from %s" % (copied, args.backbone))
    if args.third_head:
        small, _ = kmeans_anchors(samples, 9, args.seed)
        model = add_stride8_head(model, small[:3])
        log("== third [yolo] head at stride 8 (yolov3-tiny-3l), anchors %s" % small[:3])
    n_par = sum(p.numel() for p in model.parameters())
    log("  %d parameters, input %dx%d RGB 0..1 letterboxed, first %d sections frozen" % (n_par, net_w, net_h, args.freeze))

    log("== training: %d epochs x %d crops of %dx%d, batch %d, %d thread(s)" % (
        args.epochs, len(samples) * args.crops_per_image, args.crop, args.crop, args.batch, args.threads))
    model, train_s = train(args, samples, model, groups_used, fractions)

    log("== export")
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    darknet.export(model, args.out, names, comment=cfg_comment(names, args.conf, args.nms),
                   seen=len(samples) * args.crops_per_image * args.epochs)
    check_set = eval_loaded[0][1] if eval_loaded else val_set
    diff = verify_export(model, args.out, check_set)
    size_kb = os.path.getsize(args.out + ".weights") / 1024.0
    log("  %s.cfg / .weights (%.0f KB) / .names; OpenCV vs torch max |diff| %.2e" % (args.out, size_kb, diff))
    if diff > 1e-3:
        sys.exit("train_detector: OpenCV output differs from torch by %.2e" % diff)

    if args.conf is None:
        if val_set:
            val = evaluate(args.out, val_set, args.nms)
            args.conf, vp, vr, rule = choose_confidence(val, args.min_precision)
            log("== confidence threshold %.2f: %s on the validation set %s (%d images; precision %.4f recall %.4f)"
                % (args.conf, rule, ", ".join(val_dirs), len(val_set), vp, vr))
        else:
            args.conf = 0.5
            log("== confidence threshold 0.50 (no validation set: --val-data DIR chooses one)")
        with open(args.out + ".cfg", "w") as f:  # the header now names the chosen confidence
            f.write(darknet.cfg_text(model, cfg_comment(names, args.conf, args.nms)))

    log("== held-out evaluation (OpenCV DNN, IoU 0.5, NMS %.2f; difficult boxes counted neither way)" % args.nms)
    summary = []
    for name, es in eval_loaded:
        ev = evaluate(args.out, es, args.nms)
        log("  %s: %d images, %d bolls" % (name, len(es), ev.n_gt))
        for th in sorted(set(CONF_GRID[1::2] + [args.conf])):
            p, r, tp, fp, fn = ev.at(th)
            log("    conf %.2f: precision %.4f recall %.4f (tp %d fp %d fn %d, %d on difficult boxes)%s" % (
                th, p, r, tp, fp, fn, ev.ignored(th), "   <- chosen" if abs(th - args.conf) < 1e-9 else ""))
        if name in before:
            log("    before (%s at %dx%d): %s" % (args.init, net_w, net_h, describe(*before[name])))
        log("    after: %s" % describe(ev, args.conf))
        summary.append("%s: P %.3f R %.3f AP %.3f" % ((name,) + ev.at(args.conf)[:2] + (ev.ap(),)))
    ms, fw, fh = time_frames(args.out, check_set)
    log("  %.1f ms per %dx%d frame on one thread (letterbox + forward)" % (ms, fw, fh))
    log("== summary at conf %.2f: %s; %.1f ms/frame; training %.0f s, total %.0f s" % (
        args.conf, "; ".join(summary), ms, train_s, time.time() - t_start))
    return 0


if __name__ == "__main__":
    sys.exit(main())
