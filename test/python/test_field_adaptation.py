"""The field-adaptation chain of docs/detection_training.md on a few real photographs
(test/data/real_bolls_mini, CC BY 4.0): the frames are recorded into a bag, scripts/extract_frames
takes them out with pre-labels from the shipped model, a person's corrections replace the
pre-labels (here: the set's own polygon labels, two classes, "cluster" among them), and
train_detector.py --data --init fine-tunes the shipped fast model with a few field scenes mixed
in (--real-fraction), chooses the confidence on the user's validation split, checks the export
against OpenCV and prints the before / after figures.  Also: the field scenes are deterministic
and their boxes hold lint.

  /usr/bin/python3 test/python/test_field_adaptation.py
"""

import os
import re
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
MINI = os.path.join(REPO, "test", "data", "real_bolls_mini")
sys.path.insert(0, os.path.join(REPO, "scripts"))

import cv2  # noqa: E402
import numpy as np  # noqa: E402

from detector import darknet, scene  # noqa: E402


class TrainRealTest(unittest.TestCase):
    def test_bag_to_fine_tuned_model(self):
        import rosbag
        import rospy
        from sensor_msgs.msg import Image
        with tempfile.TemporaryDirectory() as tmp:
            # 1. A "field run": the training photographs as left-camera frames in a bag.
            bag_path = os.path.join(tmp, "field.bag")
            stems = sorted(os.path.splitext(f)[0] for f in os.listdir(os.path.join(MINI, "train", "images")))
            with rosbag.Bag(bag_path, "w") as bag:
                for i, stem in enumerate(stems):
                    img = cv2.imread(os.path.join(MINI, "train", "images", stem + ".jpg"))
                    m = Image()
                    m.header.stamp = rospy.Time(100 + i)
                    m.height, m.width = img.shape[:2]
                    m.encoding, m.step = "bgr8", img.shape[1] * 3
                    m.data = img.tobytes()
                    bag.write("/camera/left/image_raw", m, m.header.stamp)
            # 2. Frames out, pre-labelled by the shipped fast model.
            mine = os.path.join(tmp, "mine")
            res = subprocess.run([sys.executable, os.path.join(REPO, "scripts", "extract_frames"), bag_path,
                                  "--out", mine, "--prelabel", os.path.join(REPO, "config", "boll_detector.yaml")],
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, timeout=300)
            self.assertEqual(res.returncode, 0, res.stdout[-2000:])
            frames = sorted(os.listdir(os.path.join(mine, "images")))
            self.assertEqual(len(frames), len(stems))
            self.assertTrue(os.path.exists(os.path.join(mine, "classes.txt")))
            # 3. The person's corrections (frames are named by stamp, in bag order).
            for frame, stem in zip(frames, stems):
                lab = os.path.join(mine, "labels", os.path.splitext(frame)[0] + ".txt")
                self.assertTrue(os.path.exists(lab))
                with open(os.path.join(MINI, "train", "labels", stem + ".txt")) as src, open(lab, "w") as dst:
                    dst.write(src.read())
            # 4. Fine-tune the shipped model on them.
            out = os.path.join(tmp, "mine_model")
            cmd = [sys.executable, os.path.join(REPO, "scripts", "train_detector.py"),
                   "--data", mine, "--val-data", os.path.join(MINI, "valid"),
                   "--eval-data", os.path.join(MINI, "valid"), "--eval-render", "0",
                   "--init", os.path.join(REPO, "config", "models", "boll_tiny"),
                   "--scenes", "6", "--boll-crops", os.path.join(MINI, "train"), "--real-fraction", "0.5",
                   "--epochs", "1", "--batch", "4", "--crops-per-image", "2",
                   "--work", os.path.join(tmp, "work"), "--out", out]
            res = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True,
                                 timeout=600)
            self.assertEqual(res.returncode, 0, res.stdout[-3000:])
            text = res.stdout
            # Cluster boxes (class 1) are not bolls of a one-class model.
            self.assertIn("'other_class'", text)
            self.assertIn("crops: 50 % from the real sets", text)
            self.assertRegex(text, r"confidence threshold \d\.\d\d: .* on the validation set")
            before = re.search(r"before \(.*boll_tiny at 640x352\): precision ([\d.]+) recall ([\d.]+)", text)
            after = re.search(r"after: precision ([\d.]+) recall ([\d.]+)", text)
            self.assertIsNotNone(before, text[-2000:])
            self.assertIsNotNone(after, text[-2000:])
            # The exported model loads in OpenCV and keeps the fast model's architecture.
            det = darknet.CvDetector(out)
            self.assertEqual((det.width, det.height), (640, 352))
            with open(out + ".cfg") as f:
                self.assertRegex(f.read(), r"recommended confidence \d\.\d\d")

    def test_scenes_are_deterministic_and_labelled(self):
        crops = scene.load_real_bolls([os.path.join(MINI, "train")])
        self.assertGreater(len(crops), 20)
        gen = scene.SceneGenerator(crops)
        a = gen.generate(np.random.default_rng([3, 1]))
        b = gen.generate(np.random.default_rng([3, 1]))
        np.testing.assert_array_equal(a[0], b[0])
        np.testing.assert_array_equal(a[1], b[1])
        total = 0
        for i in range(6):
            img, boxes, diff = gen.generate(np.random.default_rng([4, i]))
            h, w = img.shape[:2]
            total += len(boxes)
            if len(boxes):
                self.assertTrue(np.all(boxes[:, 2] > boxes[:, 0]) and np.all(boxes[:, 3] > boxes[:, 1]))
                self.assertTrue(np.all(boxes >= 0) and np.all(boxes[:, [0, 2]] <= w) and np.all(boxes[:, [1, 3]] <= h))
                # A labelled box holds lint: brighter than the scene around it on average.
                x0, y0, x1, y1 = boxes[np.argmax((boxes[:, 2] - boxes[:, 0]) * (boxes[:, 3] - boxes[:, 1]))].astype(int)
                self.assertGreater(img[y0:y1, x0:x1].mean(), 0.8 * img.mean())
        self.assertGreater(total, 10)


if __name__ == "__main__":
    unittest.main()
