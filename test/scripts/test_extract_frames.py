#!/usr/bin/python3
"""scripts/extract_frames on bags made here with the rosbag API: raw bgr8 / rgb8 / mono8 frames,
a CompressedImage, a non-image topic; --every, --max, the topic fallback to .../compressed, and
--prelabel with the shipped fast model (config/boll_detector.yaml): YOLO box lines, classes.txt,
CVAT YOLO 1.1 files, and the pre-labels equal to the C++ Detector's detections.

  /usr/bin/python3 test/scripts/test_extract_frames.py      (scripts/test runs it)
"""

import glob
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import cv2
import numpy as np
import rosbag
import rospy
from sensor_msgs.msg import CompressedImage, Image
from std_msgs.msg import String

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TOOL = os.path.join(REPO, "scripts", "extract_frames")
BIN = os.path.join(REPO, ".ws", "devel", "lib", "cotton_rover")
TOPIC = "/camera/left/image_raw"


def raw(img, encoding, stamp):
    m = Image()
    m.header.stamp = stamp
    m.header.frame_id = "camera_left_optical_frame"
    m.height, m.width = img.shape[:2]
    m.encoding = encoding
    m.step = m.width * (img.shape[2] if img.ndim == 3 else 1)
    m.data = np.ascontiguousarray(img).tobytes()
    return m


def frames():
    """Three 1280x720 BGR frames with bolls: the simulator's renderer when built, else discs."""
    tool = os.path.join(BIN, "render_dataset")
    if os.access(tool, os.X_OK):
        out = tempfile.mkdtemp(prefix="extract_frames_render_")
        try:
            subprocess.run([tool, "--out", out, "--count", "3", "--seed", "4242", "--scenario",
                            os.path.join(REPO, "config/scenarios/paper_picking.yaml")],
                           check=True, stdout=subprocess.DEVNULL)
            return [cv2.imread(p) for p in sorted(glob.glob(os.path.join(out, "images", "*.png")))], True
        finally:
            shutil.rmtree(out, ignore_errors=True)
    rng = np.random.default_rng(3)
    imgs = []
    for _ in range(3):
        img = np.clip(rng.normal((72, 98, 128), 20, (720, 1280, 3)), 0, 255).astype(np.uint8)
        for _ in range(12):
            cv2.circle(img, (int(rng.integers(40, 1240)), int(rng.integers(40, 680))), int(rng.integers(12, 30)),
                       (230, 238, 242), -1, cv2.LINE_AA)
        imgs.append(img)
    return imgs, False


class ExtractFrames(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="extract_frames_test_")
        cls.imgs, cls.rendered = frames()
        a, b, c = cls.imgs
        cls.stamps = [rospy.Time(1000, k * 100000000) for k in range(5)]
        cls.stamps[4] = rospy.Time(0)  # no header stamp: the record time names the frame
        cls.bag = os.path.join(cls.tmp, "field_run.bag")
        with rosbag.Bag(cls.bag, "w") as bag:
            msgs = [raw(a, "bgr8", cls.stamps[0]), raw(b, "bgr8", cls.stamps[1]),
                    raw(c[:, :, ::-1], "rgb8", cls.stamps[2]), raw(a, "bgr8", cls.stamps[3]),
                    raw(cv2.cvtColor(b, cv2.COLOR_BGR2GRAY), "mono8", cls.stamps[4])]
            for k, m in enumerate(msgs):
                t = rospy.Time(2000 + k)
                bag.write(TOPIC, m, t)
                bag.write("/rosout_text", String(data="frame %d" % k), t)
            jpeg = CompressedImage()
            jpeg.header.stamp = rospy.Time(1000, 50000000)
            jpeg.format = "bgr8; jpeg compressed bgr8"
            jpeg.data = cv2.imencode(".jpg", c, [cv2.IMWRITE_JPEG_QUALITY, 95])[1].tobytes()
            bag.write(TOPIC + "/compressed", jpeg, rospy.Time(2000))
        cls.jpeg_bag = os.path.join(cls.tmp, "compressed_only.bag")
        with rosbag.Bag(cls.jpeg_bag, "w") as bag:
            bag.write(TOPIC + "/compressed", jpeg, rospy.Time(2000))
            bag.write("/rosout_text", String(data="x"), rospy.Time(2000))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def run_tool(self, *args, ok=True):
        r = subprocess.run([sys.executable, TOOL] + [str(a) for a in args], stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, universal_newlines=True, cwd=REPO)
        if ok:
            self.assertEqual(r.returncode, 0, r.stdout)
        else:
            self.assertNotEqual(r.returncode, 0, r.stdout)
        return r.stdout

    def test_every_second_frame_prelabelled(self):
        out = os.path.join(self.tmp, "set")
        log = self.run_tool(self.bag, "--out", out, "--every", "2", "--prelabel", "config/boll_detector.yaml")
        self.assertIn("wrote 3 of 5 frames on %s (every 2)" % TOPIC, log)
        # Frames 0, 2 and 4: bgr8, rgb8 and mono8, named by stamp (frame 4 by its record time).
        stems = ["field_run_%d" % self.stamps[0].to_nsec(), "field_run_%d" % self.stamps[2].to_nsec(),
                 "field_run_%d" % rospy.Time(2004).to_nsec()]
        self.assertEqual(sorted(os.listdir(os.path.join(out, "images"))), sorted(s + ".png" for s in stems))
        got = [cv2.imread(os.path.join(out, "images", s + ".png"), cv2.IMREAD_UNCHANGED) for s in stems]
        np.testing.assert_array_equal(got[0], self.imgs[0])
        np.testing.assert_array_equal(got[1], self.imgs[2])  # rgb8 came back as BGR
        grey = cv2.cvtColor(self.imgs[1], cv2.COLOR_BGR2GRAY)
        self.assertEqual(got[2].shape, (720, 1280, 3))
        for ch in range(3):
            np.testing.assert_array_equal(got[2][:, :, ch], grey)

        # Label files: one per image, "class cx cy w h" normalised, the model's one class.
        total = 0
        for s in stems:
            with open(os.path.join(out, "labels", s + ".txt")) as f:
                lines = f.read().splitlines()
            for line in lines:
                v = line.split()
                self.assertEqual(len(v), 5, line)
                self.assertEqual(v[0], "0")
                cx, cy, w, h = map(float, v[1:])
                self.assertTrue(0 <= cx <= 1 and 0 <= cy <= 1 and 0 < w <= 1 and 0 < h <= 1, line)
                self.assertTrue(cx - w / 2 >= -1e-6 and cx + w / 2 <= 1 + 1e-6, line)
            total += len(lines)
        if self.rendered:
            self.assertGreater(total, 10, "the shipped model finds the rendered bolls")
        with open(os.path.join(out, "classes.txt")) as f:
            self.assertEqual(f.read(), "open_boll\n")

        # CVAT YOLO 1.1: obj.names, obj.data, train.txt, obj_train_data/ with images and labels.
        cvat = os.path.join(out, "cvat_yolo")
        with open(os.path.join(cvat, "obj.names")) as f:
            self.assertEqual(f.read(), "open_boll\n")
        with open(os.path.join(cvat, "obj.data")) as f:
            data = dict(line.split(" = ") for line in f.read().splitlines())
        self.assertEqual(data, {"classes": "1", "train": "data/train.txt", "names": "data/obj.names",
                                "backup": "backup/"})
        with open(os.path.join(cvat, "train.txt")) as f:
            self.assertEqual(f.read().splitlines(), sorted("data/obj_train_data/%s.png" % s for s in stems))
        for s in stems:
            self.assertTrue(os.path.samefile(os.path.join(cvat, "obj_train_data", s + ".png"),
                                             os.path.join(out, "images", s + ".png")))
            with open(os.path.join(cvat, "obj_train_data", s + ".txt")) as a, \
                    open(os.path.join(out, "labels", s + ".txt")) as b:
                self.assertEqual(a.read(), b.read())

        # The pre-labels are what the C++ Detector finds at the config's confidence.
        evaluate = os.path.join(BIN, "evaluate_detection")
        if self.rendered and os.access(evaluate, os.X_OK):
            js = os.path.join(self.tmp, "ev.json")
            dets = os.path.join(self.tmp, "dets")
            r = subprocess.run([evaluate, "--data", out, "--config", "config/boll_detector.yaml", "--json", js,
                                "--sweep", "0.5,0.15,0.95", "--detections", dets],
                               cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
            self.assertEqual(r.returncode, 0, r.stdout)
            with open(js) as f:
                ev = json.load(f)
            self.assertEqual(ev["truths"], total)
            self.assertGreaterEqual(ev["precision"], 0.97, r.stdout)
            self.assertGreaterEqual(ev["recall"], 0.97, r.stdout)
            # --sweep: the config's own confidence (0.15) gives the headline figures; a higher
            # confidence keeps a subset of the boxes.
            sweep = {round(x["threshold"], 2): x for x in ev["sweep"]}
            self.assertEqual(sorted(sweep), [0.15, 0.5, 0.95])
            self.assertAlmostEqual(ev["threshold"], 0.15)
            self.assertEqual(sweep[0.15]["true_positives"], ev["true_positives"])
            self.assertEqual(sweep[0.15]["false_positives"], ev["false_positives"])
            self.assertGreaterEqual(sweep[0.15]["true_positives"], sweep[0.5]["true_positives"])
            self.assertGreaterEqual(sweep[0.5]["true_positives"], sweep[0.95]["true_positives"])
            self.assertLess(sweep[0.95]["true_positives"] + sweep[0.95]["false_positives"],
                            ev["true_positives"] + ev["false_positives"], "0.95 keeps fewer boxes")
            # --detections: one YOLO line with its score per detection, down to confidence 0.005
            # (the mAP's floor), for every image; those at 0.15 are the evaluated ones.
            stems = sorted(os.path.splitext(n)[0] for n in os.listdir(os.path.join(out, "images")))
            self.assertEqual(sorted(os.path.splitext(n)[0] for n in os.listdir(dets)), stems)
            rows = []
            for n in os.listdir(dets):
                with open(os.path.join(dets, n)) as f:
                    rows += [[float(v) for v in line.split()] for line in f if line.strip()]
            self.assertEqual(sum(1 for row in rows if row[5] >= 0.15), ev["true_positives"] + ev["false_positives"])
            self.assertGreater(len(rows), ev["true_positives"] + ev["false_positives"], "weaker boxes too")
            for row in rows:
                self.assertEqual(len(row), 6, row)
                self.assertTrue(all(0.0 <= v <= 1.0 for v in row[1:5]), row)
                self.assertGreaterEqual(row[5], 0.005 - 1e-5, row)

        # A second run of the same bag overwrites its frames instead of adding copies.
        self.run_tool(self.bag, "--out", out, "--every", "2", "--prelabel", "config/boll_detector.yaml")
        self.assertEqual(len(os.listdir(os.path.join(out, "images"))), 3)

    def test_compressed_topic_and_fallback(self):
        out = os.path.join(self.tmp, "jpeg")
        log = self.run_tool(self.bag, "--out", out, "--topic", TOPIC + "/compressed")
        self.assertIn("wrote 1 of 1 frames", log)
        img = cv2.imread(os.path.join(out, "images", "field_run_%d.png" % rospy.Time(1000, 50000000).to_nsec()))
        self.assertEqual(img.shape, (720, 1280, 3))
        self.assertLess(np.abs(img.astype(int) - self.imgs[2].astype(int)).mean(), 6.0)
        self.assertFalse(os.path.exists(os.path.join(out, "labels")))
        # Default topic absent, its /compressed there: that one is read.
        out2 = os.path.join(self.tmp, "fallback")
        self.assertIn("on %s/compressed" % TOPIC, self.run_tool(self.jpeg_bag, "--out", out2))
        self.assertEqual(len(os.listdir(os.path.join(out2, "images"))), 1)

    def test_other_encodings(self):
        import importlib.util
        from importlib.machinery import SourceFileLoader
        sys.dont_write_bytecode = True  # no scripts/__pycache__
        loader = SourceFileLoader("extract_frames", TOOL)
        tool = importlib.util.module_from_spec(importlib.util.spec_from_loader("extract_frames", loader))
        loader.exec_module(tool)
        stamp = rospy.Time(1)
        # Row padding (step > width x 3) is dropped.
        a = self.imgs[0][:40, :50]
        m = raw(a, "bgr8", stamp)
        m.step = 50 * 3 + 6
        m.data = b"".join(row.tobytes() + b"\x07" * 6 for row in a)
        np.testing.assert_array_equal(tool.decode_image(m), a)
        # mono16, both byte orders: scaled so the brightest pixel is 255.
        v = np.array([[0, 1000], [2000, 4000]], np.uint16)
        for big in (False, True):
            m = raw(v.astype(">u2" if big else "<u2").view(np.uint8).reshape(2, 4), "mono16", stamp)
            m.is_bigendian = int(big)
            m.step, m.width = 4, 2
            np.testing.assert_array_equal(tool.decode_image(m)[:, :, 0], [[0, 63], [127, 255]])
        # Bayer RGGB of a uniform colour demosaics to that colour (BGR 10, 100, 200).
        mosaic = np.zeros((8, 8), np.uint8)
        mosaic[0::2, 0::2], mosaic[0::2, 1::2], mosaic[1::2, 0::2], mosaic[1::2, 1::2] = 200, 100, 100, 10
        np.testing.assert_allclose(tool.decode_image(raw(mosaic, "bayer_rggb8", stamp))[2:6, 2:6],
                                   np.broadcast_to([10, 100, 200], (4, 4, 3)), atol=2)
        # UYVY grey.
        uyvy = np.full((4, 8), 128, np.uint8)
        m = raw(uyvy, "yuv422", stamp)
        m.width = 4
        np.testing.assert_allclose(tool.decode_image(m), 128, atol=2)
        # Unsupported and truncated messages are errors, not crashes.
        m = raw(a, "32FC1", stamp)
        self.assertRaises(ValueError, tool.decode_image, m)
        m = raw(a, "bgr8", stamp)
        m.data = m.data[:100]
        self.assertRaises(ValueError, tool.decode_image, m)

    def test_max_and_errors(self):
        out = os.path.join(self.tmp, "max")
        self.assertIn("wrote 2 of 5 frames", self.run_tool(self.bag, "--out", out, "--max", "2"))
        self.assertEqual(len(os.listdir(os.path.join(out, "images"))), 2)
        self.assertIn("not sensor_msgs/Image", self.run_tool(self.bag, "--out", out, "--topic", "/rosout_text",
                                                             ok=False))
        self.assertIn("image topics there: %s" % TOPIC,
                      self.run_tool(self.bag, "--out", out, "--topic", "/nothing", ok=False))
        self.assertIn("no bag", self.run_tool(os.path.join(self.tmp, "missing.bag"), "--out", out, ok=False))
        self.run_tool(self.bag, "--out", out, "--every", "0", ok=False)


if __name__ == "__main__":
    unittest.main()
