"""Fine-tuning on real photographs, as a user adapting the detector to their own field does:
train_detector.py --data (YOLO polygons, two classes in the labels) --init the shipped fast
model, a few field scenes mixed in (--real-fraction), the confidence chosen on the user's
validation split, the export checked against OpenCV, and the before / after figures printed.

  /usr/bin/python3 test/python/test_train_real.py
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

import numpy as np  # noqa: E402

from detector import darknet, scene  # noqa: E402


class TrainRealTest(unittest.TestCase):
    def test_fine_tune_on_real_images(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "mine")
            cmd = [sys.executable, os.path.join(REPO, "scripts", "train_detector.py"),
                   "--data", os.path.join(MINI, "train"), "--val-data", os.path.join(MINI, "valid"),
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
            before = re.search(r"before \(.*boll_tiny\): precision ([\d.]+) recall ([\d.]+)", text)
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
