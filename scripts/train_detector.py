#!/usr/bin/python3
"""Train the boll detector (a small YOLOv3-tiny-style darknet model) and export it for the C++
Detector (OpenCV DNN): PREFIX.cfg, PREFIX.weights, PREFIX.names.

  /usr/bin/python3 scripts/train_detector.py                  # the shipped config/models/boll_tiny
  /usr/bin/python3 scripts/train_detector.py --data DIR --out PREFIX [--init config/models/boll_tiny]

Training data: --data DIR (YOLO layout: DIR/images/*.png|jpg, DIR/labels/<stem>.txt, any image
size; repeatable) or --render N --seed S (calls the built render_dataset).  After training the
model is exported, loaded back with cv2.dnn.readNetFromDarknet and checked against torch, then
evaluated with OpenCV on a held-out set (--eval-data DIR, or --eval-render N --eval-seed S):
precision / recall / AP@0.5 and ms per frame at 1280x720 on one thread, letterbox included,
with DIR/ignore/ boxes (bolls the labelling rule does not require) counted neither way.  The
confidence threshold is chosen on a separate validation set (--val-data DIR, or --val-render N
--val-seed S; the lowest with precision >= --min-precision), never on the held-out set.
Seeded: the same command gives the same model.  See docs/detection_training.md.
"""

import argparse
import hashlib
import os
import random
import shutil
import subprocess
import sys
import time

import cv2
import numpy as np
import torch

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, HERE)

from detector import augment, darknet, data, loss as yloss, metrics, model as dmodel  # noqa: E402

# The labelling rule (docs/detection_training.md), passed explicitly so a cached set names it.
RULE_ARGS = "--min-visible 0.4 --min-size 6 --max-overlap 0.45"


def log(*a):
    print(*a, flush=True)


# ------------------------------------------------------------------------------------ data
def find_render_tool(explicit):
    if explicit:
        return explicit
    for cand in (os.path.join(REPO, ".ws/devel/lib/cotton_rover/render_dataset"),
                 os.path.join(REPO, ".ws/build/devel/lib/cotton_rover/render_dataset"),
                 shutil.which("render_dataset") or ""):
        if cand and os.access(cand, os.X_OK):
            return cand
    sys.exit("train_detector: render_dataset not found: build the package (scripts/setup) or "
             "pass --render-tool PATH")


def render(tool, count, seed, work, scenario=None, rule=RULE_ARGS):
    """Rendered set DIR (reused when an identical one exists)."""
    args = ["--count", str(count), "--seed", str(seed), "--visibility"] + rule.split()
    if scenario:
        args += ["--scenario", os.path.abspath(scenario)]
    st = os.stat(tool)  # a rebuilt tool may label differently: it is part of the key
    key = hashlib.sha1(("%s %d %d" % (" ".join(args), st.st_size, int(st.st_mtime))).encode()).hexdigest()[:8]
    out = os.path.join(work, "render_s%d_n%d_%s" % (seed, count, key))
    stamp = os.path.join(out, "complete")
    if os.path.exists(stamp):
        log("  reusing %s" % out)
        return out
    os.makedirs(work, exist_ok=True)
    if os.path.isdir(out):
        shutil.rmtree(out)
    t = time.time()
    res = subprocess.run([tool, "--out", out] + args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         universal_newlines=True)
    for line in res.stdout.splitlines():
        log("  " + line)
    if res.returncode != 0:
        sys.exit("train_detector: render_dataset failed (%d)" % res.returncode)
    with open(stamp, "w") as f:
        f.write(" ".join(args) + "\n")
    log("  rendered %d images in %.0f s" % (count, time.time() - t))
    return out


def kmeans_anchors(samples, k, seed):
    """k anchors (w, h) by k-means with 1 - IoU distance over every box, sorted by area."""
    boxes = [s.boxes[s.labelled] for s in samples]  # the boxes the labelling rule requires
    wh = np.concatenate([np.stack([b[:, 2] - b[:, 0], b[:, 3] - b[:, 1]], 1) for b in boxes if len(b)],
                        0).astype(np.float64)
    wh = wh[(wh > 1).all(1)]
    if len(wh) < k:
        raise SystemExit("train_detector: only %d labelled boxes, need at least %d" % (len(wh), k))
    rng = np.random.default_rng(seed)
    # Start from quantiles of the area so the result does not depend on luck.
    order = np.argsort(wh.prod(1))
    cent = wh[order[((np.arange(k) + 0.5) / k * len(wh)).astype(int)]].copy()
    for _ in range(100):
        assign = yloss.wh_iou(wh, cent).argmax(1)
        new = np.array([np.median(wh[assign == j], 0) if np.any(assign == j) else wh[rng.integers(len(wh))]
                        for j in range(k)])
        if np.allclose(new, cent):
            break
        cent = new
    cent = cent[np.argsort(cent.prod(1))]
    fit = yloss.wh_iou(wh, cent).max(1).mean()
    return [(float(round(w)), float(round(h))) for w, h in cent], fit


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


def train(args, samples, model):
    rng = np.random.default_rng(args.seed)
    cfg = augment.AugmentConfig(scale=tuple(args.zoom))
    crit = yloss.YoloLoss(model)
    decay, no_decay = [], []
    for name, p in model.named_parameters():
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
        model.train()
        order = np.concatenate([rng.permutation(n) for _ in range(args.crops_per_image)])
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
            torch.nn.utils.clip_grad_norm_(model.parameters(), 10.0)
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


def evaluate(prefix, eval_set, nms_iou):
    det = darknet.CvDetector(prefix)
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
def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", action="append", default=[], help="YOLO-layout training set (repeatable)")
    p.add_argument("--render", type=int, default=None, help="render this many training images (default 600 "
                   "when no --data is given)")
    p.add_argument("--seed", type=int, default=1, help="render and training seed (default 1)")
    p.add_argument("--scenario", default=None, help="scenario for rendering (render_dataset's default: "
                   "config/scenarios/paper_picking.yaml)")
    p.add_argument("--render-tool", default=None, help="render_dataset binary (default: .ws/devel/lib/...)")
    p.add_argument("--work", default=os.path.join(REPO, ".ws", "detector_data"),
                   help="where rendered sets go (reused when identical)")
    p.add_argument("--eval-data", default=None, help="held-out YOLO-layout set (default: rendered)")
    p.add_argument("--eval-render", type=int, default=200, help="held-out rendered images (default 200)")
    p.add_argument("--eval-seed", type=int, default=777, help="held-out render seed (default 777)")
    p.add_argument("--val-data", default=None, help="validation YOLO-layout set that chooses the confidence "
                   "threshold (default: rendered when training renders)")
    p.add_argument("--val-render", type=int, default=200, help="validation rendered images (default 200)")
    p.add_argument("--min-precision", type=float, default=0.96, help="the confidence threshold is the lowest "
                   "whose validation precision reaches this (default 0.96)")
    p.add_argument("--val-seed", type=int, default=2, help="validation render seed (default 2)")
    p.add_argument("--out", default=os.path.join(REPO, "config", "models", "boll_tiny"),
                   help="output prefix: PREFIX.cfg, .weights, .names (default config/models/boll_tiny)")
    p.add_argument("--names", default="open_boll", help="comma-separated class names (default open_boll)")
    p.add_argument("--init", default=None, help="start from this PREFIX.cfg/.weights (fine-tuning; keeps its "
                   "architecture, input size and anchors)")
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
                   help="torch / OpenCV threads (default 1, as the shipped model: the weights depend on it)")
    p.add_argument("--limit", type=int, default=None, help="use at most this many training images")
    a = p.parse_args(argv)
    if a.render is None and not a.data:
        a.render = 600
    for v, name in ((a.net_width, "--net-width"), (a.net_height, "--net-height")):
        if v <= 0 or v % 32:
            p.error("%s must be a positive multiple of 32" % name)
    if a.crop <= 0 or a.crop % 16:
        p.error("--crop must be a positive multiple of 16")
    return a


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

    init = darknet.load_model(args.init) if args.init else None
    net_w, net_h = (init.width, init.height) if init else (args.net_width, args.net_height)

    log("== data")
    dirs = list(args.data)
    tool = None
    if args.render:
        tool = find_render_tool(args.render_tool)
        dirs.append(render(tool, args.render, args.seed, args.work, args.scenario, args.rule))
    samples = []
    for d in dirs:
        s = data.load_dataset(d, net_w, net_h, len(names), args.limit, band=tuple(args.soft_band))
        n_soft = sum(int((x.targets < 1).sum()) for x in s)
        log("  %s: %d images, %d boxes%s" % (d, len(s), sum(int(x.labelled.sum()) for x in s),
                                            ", soft objectness targets from visibility/ (%d graded)" % n_soft
                                            if n_soft else ""))
        samples += s
    if not samples:
        sys.exit("train_detector: no training images")
    if args.eval_data:
        eval_dir = args.eval_data
    else:
        tool = tool or find_render_tool(args.render_tool)
        eval_dir = render(tool, args.eval_render, args.eval_seed, args.work, args.scenario, args.rule)
    eval_set = data.load_eval_set(eval_dir, len(names))
    log("  held-out %s: %d images, %d boxes" % (eval_dir, len(eval_set), sum(len(l) for _, _, l, _ in eval_set)))

    if init is not None:
        model = init.train()
        anchors = model.sections[model.heads[0]]["anchors"]
        log("== model from %s (%dx%d), anchors %s" % (args.init, net_w, net_h, anchors))
    else:
        anchors, fit = kmeans_anchors(samples, 6, args.seed)
        log("== anchors (k-means, mean best IoU %.2f): %s" % (fit, anchors))
        model = dmodel.DarknetModel(dmodel.boll_tiny_sections(anchors, len(names), args.width_mult), net_w, net_h)
    n_par = sum(p.numel() for p in model.parameters())
    log("  %d parameters, input %dx%d RGB 0..1 letterboxed" % (n_par, net_w, net_h))

    log("== training: %d epochs x %d crops of %dx%d, batch %d" % (
        args.epochs, len(samples) * args.crops_per_image, args.crop, args.crop, args.batch))
    model, train_s = train(args, samples, model)

    log("== export")
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    darknet.export(model, args.out, names, comment=cfg_comment(names, args.conf, args.nms),
                   seen=len(samples) * args.crops_per_image * args.epochs)
    diff = verify_export(model, args.out, eval_set)
    size_kb = os.path.getsize(args.out + ".weights") / 1024.0
    log("  %s.cfg / .weights (%.0f KB) / .names; OpenCV vs torch max |diff| %.2e" % (args.out, size_kb, diff))
    if diff > 1e-3:
        sys.exit("train_detector: OpenCV output differs from torch by %.2e" % diff)

    if args.conf is None:
        val_dir = args.val_data
        if val_dir is None and args.render:
            val_dir = render(tool, args.val_render, args.val_seed, args.work, args.scenario, args.rule)
        if val_dir is not None:
            val = evaluate(args.out, data.load_eval_set(val_dir, len(names)), args.nms)
            args.conf, vp, vr, rule = choose_confidence(val, args.min_precision)
            log("== confidence threshold %.2f: %s on the validation set %s (precision %.4f recall %.4f)"
                % (args.conf, rule, val_dir, vp, vr))
        else:
            args.conf = 0.5
            log("== confidence threshold 0.50 (no validation set: --val-data DIR chooses one)")
        with open(args.out + ".cfg", "w") as f:  # the header now names the chosen confidence
            f.write(darknet.cfg_text(model, cfg_comment(names, args.conf, args.nms)))

    n_ign = sum(len(i) for _, _, _, i in eval_set)
    log("== held-out evaluation (OpenCV DNN, IoU 0.5, NMS %.2f; %d difficult boxes counted neither way)"
        % (args.nms, n_ign))
    ev = evaluate(args.out, eval_set, args.nms)
    log("  AP@0.5 %.4f over %d labelled bolls" % (ev.ap(), ev.n_gt))
    for th in sorted(set(CONF_GRID[1::2] + [args.conf])):
        p, r, tp, fp, fn = ev.at(th)
        log("  conf %.2f: precision %.4f recall %.4f (tp %d fp %d fn %d, %d on difficult boxes)%s" % (
            th, p, r, tp, fp, fn, ev.ignored(th), "   <- chosen" if abs(th - args.conf) < 1e-9 else ""))
    p, r, tp, fp, fn = ev.at(args.conf)
    ms, fw, fh = time_frames(args.out, eval_set)
    log("  %.1f ms per %dx%d frame on one thread (letterbox + forward)" % (ms, fw, fh))
    log("== summary: precision %.4f recall %.4f AP@0.5 %.4f at conf %.2f; %.1f ms/frame; training %.0f s, "
        "total %.0f s" % (p, r, ev.ap(), args.conf, ms, train_s, time.time() - t_start))
    return 0


if __name__ == "__main__":
    sys.exit(main())
