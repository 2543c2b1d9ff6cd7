"""Darknet export of the boll detector: a small random model written as .cfg/.weights loads in
OpenCV DNN and gives the torch model's decoded outputs; the weights round-trip; the letterbox
matches the C++ Detector's geometry; augmented boxes follow the image; bad labels are skipped;
graded objectness targets; difficult boxes are counted neither way.

  /usr/bin/python3 test/python/test_darknet_export.py
  /usr/bin/python3 -m unittest discover -s test/python -p 'test_*.py'

(`python3 -m unittest test/python/test_darknet_export.py` from the repository root imports
Python's own `test` package instead.)
"""

import os
import struct
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts"))

import cv2  # noqa: E402
import torch  # noqa: E402

from detector import augment, darknet, data, metrics, model as dmodel  # noqa: E402

ANCHORS = [(6, 7), (10, 9), (12, 14), (18, 16), (24, 26), (34, 30)]


def random_model(seed, width=0.5, classes=1, net_w=128, net_h=64):
    torch.manual_seed(seed)
    m = dmodel.DarknetModel(dmodel.boll_tiny_sections(ANCHORS, classes, width), net_w, net_h)
    g = torch.Generator().manual_seed(seed + 1)
    with torch.no_grad():
        for _, seq in darknet.conv_layers(m):
            conv = seq[0]
            fan_in = conv.weight[0].numel()
            conv.weight.normal_(0.0, 1.0 / fan_in ** 0.5, generator=g)
            if conv.bias is not None:
                conv.bias.normal_(0.0, 0.5, generator=g)
            if len(seq) > 1 and isinstance(seq[1], torch.nn.BatchNorm2d):
                bn = seq[1]
                bn.weight.uniform_(0.5, 1.5, generator=g)
                bn.bias.normal_(0.0, 0.2, generator=g)
                bn.running_mean.normal_(0.0, 0.5, generator=g)
                bn.running_var.uniform_(0.5, 2.0, generator=g)
    return m.eval()


class DarknetExportTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.prefix = os.path.join(self.tmp.name, "tiny")
        cv2.setNumThreads(1)
        torch.set_num_threads(1)

    def tearDown(self):
        self.tmp.cleanup()

    def test_opencv_matches_torch(self):
        for classes in (1, 2):
            m = random_model(3 + classes, classes=classes)
            darknet.export(m, self.prefix, ["c%d" % i for i in range(classes)], comment="test", yolo_thresh=0.0)
            det = darknet.CvDetector(self.prefix)
            self.assertEqual((det.width, det.height), (128, 64))
            rng = np.random.default_rng(7)
            for _ in range(3):
                img = rng.integers(0, 256, size=(64, 128, 3), dtype=np.uint8)  # RGB network input
                blob = img.astype(np.float32).transpose(2, 0, 1)[None] / 255.0
                with torch.no_grad():
                    ref = dmodel.decode_heads(m, m(torch.from_numpy(blob)))[0].numpy()
                # OpenCV gets the BGR frame and swaps to RGB itself, as the C++ Detector does.
                bgr = np.ascontiguousarray(img[:, :, ::-1])
                got, _ = det.forward_image(bgr)
                self.assertEqual(got.shape, ref.shape)
                # 2 heads: 3 anchors x (8x4 + 16x8) cells
                self.assertEqual(got.shape[0], 3 * (8 * 4 + 16 * 8))
                self.assertTrue(np.all(np.isfinite(got)))
                np.testing.assert_allclose(got, ref, atol=1e-4, rtol=0)
                # The outputs are not trivially constant: the comparison means something.
                self.assertGreater(float(np.std(ref[:, 4])), 1e-3)

    def test_weights_round_trip_and_header(self):
        m = random_model(11)
        blob = darknet.weights_bytes(m, seen=12345)
        self.assertEqual(struct.unpack("<iiiQ", blob[:20]), (0, 2, 0, 12345))
        n_params = sum(p.numel() for p in m.parameters()) + sum(
            b.numel() for name, b in m.named_buffers() if "running" in name)
        self.assertEqual(len(blob), 20 + 4 * n_params)
        m2 = random_model(12)
        darknet.load_weights(m2, blob)
        x = torch.rand(1, 3, 64, 128)
        with torch.no_grad():
            for a, b in zip(m(x), m2(x)):
                self.assertTrue(torch.equal(a, b))
        with self.assertRaises(ValueError):
            darknet.load_weights(m2, blob[:-4])
        with self.assertRaises(ValueError):
            darknet.load_weights(m2, blob + b"\0\0\0\0")

    def test_cfg_parses_back(self):
        m = random_model(5)
        darknet.export(m, self.prefix, ["open_boll"])
        m2 = darknet.load_model(self.prefix)
        self.assertEqual([s["type"] for s in m2.sections], [s["type"] for s in m.sections])
        x = torch.rand(2, 3, 64, 128)
        with torch.no_grad():
            for a, b in zip(m(x), m2(x)):
                torch.testing.assert_close(a, b)
        with open(self.prefix + ".names") as f:
            self.assertEqual(f.read(), "open_boll\n")

    def test_letterbox_geometry(self):
        # 16:9 frames fill a 16:9 input: no padding, uniform scale.
        img = np.zeros((720, 1280, 3), np.uint8)
        out, g = data.letterbox(img, 512, 288)
        self.assertEqual(out.shape, (288, 512, 3))
        self.assertEqual((g.pad_x, g.pad_y, g.rw, g.rh), (0, 0, 512, 288))
        # 4:3 frames: grey bars left and right, whole-pixel offset.
        img = np.full((480, 640, 3), 255, np.uint8)
        out, g = data.letterbox(img, 512, 288)
        self.assertEqual((g.rw, g.rh, g.pad_x, g.pad_y), (384, 288, 64, 0))
        self.assertEqual(int(out[100, 10, 0]), data.PAD_VALUE)
        self.assertEqual(int(out[100, 300, 0]), 255)
        box = np.array([[100.0, 50.0, 200.0, 150.0]])
        np.testing.assert_allclose(g.to_image(g.to_net(box)), box, atol=1e-9)

    def test_augmented_boxes_follow_the_image(self):
        # A white disc on grey: after every random crop / zoom / rotation / shear / flip / quarter
        # turn the transformed box must still frame the disc's pixels.
        img = np.full((288, 512, 3), 90, np.uint8)
        cv2.circle(img, (300, 140), 20, (255, 255, 255), -1)
        sample = data.Sample("s", img, np.array([[280.0, 120.0, 320.0, 160.0]], np.float32), np.zeros(1, np.int64))
        cfg = augment.AugmentConfig(p_blur=0, p_sharpen=0, p_noise=0, p_salt=0, p_dropout=0, p_gamma=0,
                                    p_equalize=0, p_hsv=0, p_channel=0)
        rng = np.random.default_rng(3)
        checked = 0
        for _ in range(200):
            crop, boxes, cls, obj, ign = augment.random_crop(sample, 256, 256, rng, cfg)
            ys, xs = np.nonzero(crop[:, :, 0] > 200)
            if len(boxes) == 0 or len(xs) < 200 or xs.min() == 0 or ys.min() == 0 or \
                    xs.max() == 255 or ys.max() == 255:
                continue  # disc cut by the crop edge or out of it
            truth = np.array([[xs.min(), ys.min(), xs.max() + 1, ys.max() + 1]], np.float64)
            self.assertGreater(metrics.iou_matrix(boxes[:1], truth)[0, 0], 0.8)
            self.assertEqual(float(obj[0]), 1.0)
            checked += 1
        self.assertGreater(checked, 50)

    def test_difficult_boxes_counted_neither_way(self):
        # One boll to find, one difficult boll: a detection on the difficult one is neither a
        # true nor a false positive; a detection on nothing is false.
        truth = np.array([[0.0, 0.0, 20.0, 20.0]])
        difficult = np.array([[100.0, 0.0, 120.0, 20.0]])
        dets = np.array([[0.0, 0.0, 20.0, 20.0], [101.0, 0.0, 121.0, 20.0], [300.0, 0.0, 320.0, 20.0]])
        scores = np.array([0.9, 0.8, 0.7])
        ev = metrics.Evaluator()
        ev.add(dets, scores, truth, difficult)
        p, r, tp, fp, fn = ev.at(0.5)
        self.assertEqual((tp, fp, fn), (1, 1, 0))
        self.assertEqual(ev.ignored(0.5), 1)
        strict = metrics.Evaluator()
        strict.add(dets, scores, truth)
        self.assertEqual(strict.at(0.5)[3], 2)

    def test_soft_targets(self):
        # 1 from the labelling rule's 40 % visible share, 0 below 10 %, linear between.
        np.testing.assert_allclose(data.soft_target([0.0, 0.1, 0.25, 0.4, 1.0]), [0, 0, 0.5, 1, 1])
        np.testing.assert_allclose(data.soft_target([0.4], (0.2, 0.6)), [0.5])

    def test_bad_labels_skipped(self):
        path = os.path.join(self.tmp.name, "l.txt")
        with open(path, "w") as f:
            f.write("0 0.5 0.5 0.1 0.1\n0 nan 0.5 0.1 0.1\n3 0.5 0.5 0.1 0.1\nbad line\n0 0.5 0.5 -1 0.1\n")
        w = {}
        lab = data.read_labels(path, 1, 100, 100, w)
        self.assertEqual(lab.shape, (1, 5))
        np.testing.assert_allclose(lab[0], [0, 45, 45, 55, 55])
        self.assertEqual(w, {"malformed": 1, "rejected": 2, "other_class": 1})

    def test_polygon_labels_become_boxes(self):
        # YOLO segmentation lines (the CC BY set's): the polygon's bounding box; a 2-point
        # "polygon" is malformed; class 1 ("cluster") is not a class of a one-class model.
        path = os.path.join(self.tmp.name, "p.txt")
        with open(path, "w") as f:
            f.write("0 0.1 0.2 0.3 0.2 0.2 0.5\n0 0.1 0.1 0.2 0.2 0.3\n1 0.1 0.2 0.3 0.2 0.2 0.5\n")
        w = {}
        lab = data.read_labels(path, 1, 100, 200, w)
        np.testing.assert_allclose(lab, [[0, 10, 40, 30, 100]])
        self.assertEqual(w, {"malformed": 1, "other_class": 1})
        self.assertEqual(len(data.read_labels(path, 2, 100, 200)), 2)


def tiny_yolov3_sections(classes=1):
    """A small YOLOv3-tiny layout: stride-1 max-pool at stride 32, heads at strides 32 and 16."""
    c = lambda f, k=3: {"type": "convolutional", "filters": f, "size": k, "stride": 1}
    mp = lambda st=2: {"type": "maxpool", "size": 2, "stride": st}
    a = [(4, 4), (8, 8), (12, 12), (20, 20), (30, 30), (50, 50)]
    out = {"type": "convolutional", "filters": 3 * (5 + classes), "size": 1, "stride": 1,
           "batch_normalize": 0, "activation": "linear"}
    return [c(8), mp(), c(8), mp(), c(8), mp(), c(16), mp(), c(16), mp(), c(16), mp(1), c(32),
            c(16, 1), c(16), dict(out), {"type": "yolo", "mask": [3, 4, 5], "anchors": a, "classes": classes},
            {"type": "route", "layers": [-4]}, c(8, 1), {"type": "upsample", "stride": 2},
            {"type": "route", "layers": [-1, 8]}, c(16), dict(out),
            {"type": "yolo", "mask": [0, 1, 2], "anchors": a, "classes": classes}]


class ReaderTest(unittest.TestCase):
    def test_stride1_maxpool_and_third_head_match_opencv(self):
        from detector import sources
        torch.manual_seed(5)
        m = dmodel.DarknetModel(tiny_yolov3_sections(), 128, 96).eval()
        self.assertEqual(m.strides[11], 32)  # maxpool size 2 stride 1 keeps the size
        m3 = sources.add_stride8_head(m, [(2, 2), (3, 3), (5, 5)]).eval()
        self.assertEqual([m3.strides[h] for h in m3.heads], [32, 16, 8])
        with tempfile.TemporaryDirectory() as tmp:
            for model in (m, m3):
                prefix = os.path.join(tmp, "t%d" % len(model.heads))
                darknet.export(model, prefix, ["boll"], yolo_thresh=0.0)
                back = darknet.load_model(prefix)  # the reader: cfg + weights -> torch
                img = np.random.default_rng(2).integers(0, 256, size=(96, 128, 3), dtype=np.uint8)
                x = torch.from_numpy(img[:, :, ::-1].astype(np.float32).transpose(2, 0, 1)[None].copy() / 255.0)
                with torch.no_grad():
                    ref = dmodel.decode_heads(model, model(x))[0].numpy()
                    again = dmodel.decode_heads(back, back(x))[0].numpy()
                got, _ = darknet.CvDetector(prefix).forward_image(img)
                self.assertEqual(got.shape, ref.shape)
                self.assertLess(np.abs(got - ref).max(), 1e-4)
                self.assertLess(np.abs(again - ref).max(), 1e-6)
            # The old heads are untouched by the added one.
            with torch.no_grad():
                a = dmodel.decode_heads(m, m(x))[0].numpy()
                b = dmodel.decode_heads(m3, m3(x))[0].numpy()
            np.testing.assert_allclose(b[:len(a), :4], a[:, :4], atol=1e-5)


if __name__ == "__main__":
    unittest.main()
