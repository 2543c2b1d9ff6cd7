"""scripts/report on bags written here with the rosbag Python API (report_fixture.py): the Table 2
figures known by construction for each pose source, the picking table and pick attempts, health,
missing topics, a truncated bag (exit 2, file and offset, no traceback), the page in headless
Chromium, and the Python path error equal to the C++ eval::PathErrorTracker on a lock-step run of
evaluate_navigation.  Needs the built workspace (generated cotton_rover messages).

  export repo=$PWD; source scripts/env.sh; cotton_source_ws
  /usr/bin/python3 test/python/test_report.py
"""

import base64
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
REPORT = os.path.join(REPO, "scripts", "report")
sys.path.insert(0, HERE)

import numpy as np  # noqa: E402

import report_fixture as fx  # noqa: E402

SECTIONS = ["conditions", "missing", "table2", "drive", "harvest", "picking", "attempts", "health"]


def report(*args):
    p = subprocess.run([REPORT] + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, timeout=120)
    return p.returncode, p.stdout, p.stderr


def stats(values):
    v = np.abs(np.array(values, dtype=float))
    return {"count": len(v), "mean": float(np.mean(v)), "median": float(np.median(v)),
            "std": float(np.std(v)), "min": float(np.min(v)), "max": float(np.max(v))}


class ReportTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="test_report_")
        cls.run_dir = os.path.join(cls.tmp, "run")
        cls.bag = fx.write_run(cls.run_dir)
        cls.out = os.path.join(cls.tmp, "out")
        cls.rc, cls.stdout, cls.stderr = report(cls.run_dir, "--out", cls.out)
        with open(os.path.join(cls.out, "report.json")) as f:
            cls.doc = json.load(f)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def assertFigures(self, entry, expected, tol=1e-9):
        self.assertEqual(entry["count"], expected["count"], entry["label"])
        for k in ("mean", "median", "std", "min", "max"):
            self.assertAlmostEqual(entry[k], expected[k], delta=tol, msg="%s %s" % (entry["label"], k))

    def test_table2_known_by_construction(self):
        self.assertEqual(self.rc, 0, self.stderr)
        t2 = self.doc["table2"]
        self.assertEqual(sorted(t2), ["fused", "rtk", "truth"])
        for source, fn, every in (("truth", fx.truth_offset, 1), ("fused", fx.fused_offset, 1),
                                  ("rtk", fx.rtk_offset, 2)):
            entries = {e["label"]: e for e in t2[source]}
            self.assertEqual([e["label"] for e in t2[source]], ["overall", "row_1", "turn_1", "row_2"])
            for label, values in fx.expected_table2(fn, every).items():
                self.assertFigures(entries[label], stats(values))
        # The literal figures: row_1 alternates 0.01 / 0.03 m over an even count.
        row1 = {e["label"]: e for e in t2["truth"]}["row_1"]
        self.assertFigures(row1, {"count": 42, "mean": 0.02, "median": 0.02, "std": 0.01,
                                  "min": 0.01, "max": 0.03})
        self.assertFigures(t2["fused"][0], {"count": 98, "mean": 0.1, "median": 0.1, "std": 0.0,
                                            "min": 0.1, "max": 0.1})
        self.assertEqual(t2["rtk"][0]["count"], 49)
        # The text table as the C++ tools print it.
        self.assertIn("Table 2, truth (/ground_truth/odom)", self.stdout)
        self.assertRegex(self.stdout, r"Mean\s+0\.033\s+0\.020\s+0\.050\s+0\.040")
        with open(os.path.join(self.out, "table2.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 12)
        self.assertEqual(rows[0]["source"], "truth")

    def test_picking_and_attempts(self):
        p = self.doc["picking"]
        self.assertEqual({k: p["machine"][k] for k in ("detected", "attempted", "picked", "failed",
                                                       "dropped", "uncertain")},
                         {"detected": 5, "attempted": 5, "picked": 3, "failed": 1, "dropped": 0,
                          "uncertain": 0})
        self.assertEqual(p["machine"]["bolls_picked"], 3)
        self.assertAlmostEqual(p["machine"]["distance"], fx.DISTANCE, places=4)
        self.assertAlmostEqual(p["machine"]["elapsed"], fx.ELAPSED, places=4)
        h = p["hand"]
        self.assertEqual((h["present"], h["picked"], h["reached"]), (5, 3, 3))
        self.assertAlmostEqual(h["asr"], 0.6)
        self.assertAlmostEqual(h["mrr"], 1.0)
        self.assertAlmostEqual(p["harvest_time"], 20.0, places=6)
        self.assertAlmostEqual(p["seconds_per_boll"], 20.0 / 3, places=6)
        self.assertAlmostEqual(p["seconds_per_boll_machine"], fx.ELAPSED / 3, places=4)
        self.assertEqual(p["count_error"], 0.0)
        attempts = self.doc["attempts"]
        self.assertEqual([(a["boll_id"], a["outcome"]) for a in attempts],
                         [(11, "picked"), (12, "retry"), (12, "picked"), (14, "given up"),
                          (15, "picked")])
        self.assertAlmostEqual(attempts[0]["duration"], 1.5, places=6)
        self.assertEqual([e["type"] for e in self.doc["other_events"]], [5, 8])
        states = [s["state"] for s in self.doc["timeline"]]
        self.assertEqual(states[0], "IDLE")
        self.assertEqual(states[-1], "FINISHED")
        self.assertEqual(len(states), len(fx.STATES))
        self.assertIn("ASR (picked / present) [%]", self.stdout)
        self.assertRegex(self.stdout, r"ASR \(picked / present\) \[%\]\s+-\s+60\.0")
        with open(os.path.join(self.out, "attempts.csv")) as f:
            self.assertEqual(len(list(csv.DictReader(f))), 5)

    def test_health_and_conditions(self):
        hl = self.doc["health"]
        n = len(fx.arc_values())
        ds = hl["topics"]["/drive/status"]
        self.assertEqual(ds["count"], n)
        self.assertAlmostEqual(ds["rate"], fx.RATE, places=6)
        self.assertAlmostEqual(ds["largest_gap"], 1.0 / fx.RATE, places=6)
        self.assertAlmostEqual(hl["topics"]["/harvest/state"]["largest_gap"], 7.0, places=6)
        self.assertEqual(set(hl["gps_fix"]), {"GBAS / RTK fixed", "SBAS / float"})
        ekf = hl["ekf"]["localization: localization gps"]
        self.assertEqual(ekf["rejected"], (10 * ((n - 1) // 10)) // 20)
        self.assertEqual(hl["drive_link"]["fault_bits"]["LINK"]["messages"], 5)
        self.assertEqual(hl["drive_link"]["link_not_up_messages"], 5)
        self.assertEqual(hl["drive_link"]["frame_errors"], 1)
        self.assertIn("not recorded", hl["cpu"])
        self.assertIn("/imu_link1/data", self.doc["missing_topics"])
        self.assertNotIn("/harvest/state", self.doc["missing_topics"])
        c = self.doc["conditions"]
        self.assertEqual(c["run_yaml"]["launch"], "sim")
        self.assertEqual(sorted(c["pose_sources"]), ["fused", "rtk", "truth"])
        self.assertEqual(len(c["bags"]), 1)
        for f in ("index.html", "table2.csv", "picking.csv", "attempts.csv", "health.csv",
                  "map.png", "cross_track.png", "drive.png", "harvest.png", "health.png"):
            self.assertTrue(os.path.isfile(os.path.join(self.out, f)), f)
        self.assertEqual(self.stdout.strip().splitlines()[-1],
                         os.path.abspath(os.path.join(self.out, "index.html")))

    def test_page_renders(self):
        import cv2
        with open(os.path.join(self.out, "index.html")) as f:
            page = f.read()
        for s in SECTIONS:
            self.assertIn('<section id="%s">' % s, page)
        imgs = re.findall(r"<img [^>]*>", page)
        self.assertEqual(len(imgs), 5)
        for tag in imgs:
            m = re.search(r'src="data:image/png;base64,([A-Za-z0-9+/=]+)"', tag)
            self.assertIsNotNone(m, tag[:80])
            data = base64.b64decode(m.group(1))
            self.assertTrue(data.startswith(b"\x89PNG\r\n\x1a\n"))
            im = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_COLOR)
            self.assertIsNotNone(im)
            self.assertGreater(im.shape[0] * im.shape[1], 100 * 100)
        chromium = shutil.which("chromium") or shutil.which("chromium-browser")
        self.assertIsNotNone(chromium, "no chromium: install Debian's chromium package "
                             "(apt-get install --no-install-recommends chromium)")
        shot = os.path.join(self.tmp, "shot.png")
        subprocess.run([chromium, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                        "--window-size=1280,6000", "--screenshot=" + shot,
                        "file://" + os.path.join(self.out, "index.html")],
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=90)
        im = cv2.imread(shot)
        self.assertIsNotNone(im, "chromium wrote no screenshot")
        self.assertGreater(float(im.std()), 15.0, "blank screenshot")
        # The plots are on the page: some rows of the lower half are not white either.
        self.assertLess(float(im[3000:].mean()), 250.0)

    def test_without_harvest_topics(self):
        run = os.path.join(self.tmp, "no_harvest")
        fx.write_run(run, harvest=False)
        out = os.path.join(self.tmp, "no_harvest_out")
        rc, stdout, stderr = report(run, "--out", out)
        self.assertEqual(rc, 0, stderr)
        with open(os.path.join(out, "report.json")) as f:
            doc = json.load(f)
        self.assertIn("/harvest/state", doc["missing_topics"])
        self.assertIn("/harvest/events", doc["missing_topics"])
        self.assertIsNone(doc["picking"])
        self.assertEqual(doc["attempts"], [])
        self.assertEqual(doc["table2"]["truth"], self.doc["table2"]["truth"])
        with open(os.path.join(out, "index.html")) as f:
            page = f.read()
        for s in SECTIONS:
            self.assertIn('<section id="%s">' % s, page)
        self.assertIn("/harvest/state is not in the bag", page)
        self.assertIn("state timeline, picking table", page)  # what the missing topic fills

    def test_bag_only_uses_navigation_path(self):
        out = os.path.join(self.tmp, "bag_only")
        rc, stdout, stderr = report(self.bag, "--out", out)
        self.assertEqual(rc, 0, stderr)
        with open(os.path.join(out, "report.json")) as f:
            doc = json.load(f)
        truth = doc["table2"]["truth"]
        self.assertEqual([e["label"] for e in truth], ["overall"])
        self.assertFigures(truth[0], {k: self.doc["table2"]["truth"][0][k] for k in
                                      ("count", "mean", "median", "std", "min", "max")})
        self.assertIsNone(doc["picking"]["hand"])
        with open(os.path.join(out, "index.html")) as f:
            self.assertIn("segments are unknown", f.read())
        # A path file of one row still has its row column (as eval::segmentTable).
        one_row = os.path.join(self.tmp, "one_row.path")
        with open(one_row, "w") as f:
            f.write("\n".join(fx.path_text().splitlines()[:4 + 21]) + "\n")
        out = os.path.join(self.tmp, "one_row_out")
        rc, stdout, stderr = report(self.bag, "--path", one_row, "--out", out)
        self.assertEqual(rc, 0, stderr)
        with open(os.path.join(out, "report.json")) as f:
            truth = json.load(f)["table2"]["truth"]
        self.assertEqual([e["label"] for e in truth], ["overall", "row_1"])
        self.assertEqual(truth[0]["count"], truth[1]["count"])

    def test_truncated_bag(self):
        cut = os.path.join(self.tmp, "cut.bag")
        with open(self.bag, "rb") as f:
            data = f.read()
        with open(cut, "wb") as f:
            f.write(data[:len(data) // 2])
        rc, stdout, stderr = report(cut, "--out", os.path.join(self.tmp, "cut_out"))
        self.assertEqual(rc, 2, stderr)
        self.assertNotIn("Traceback", stderr + stdout)
        self.assertIn(cut, stderr)
        self.assertRegex(stderr, r"at byte offset \d+")
        self.assertIn("reindex", stderr)
        # The split left open by a stopped recorder, in a run directory.
        run = os.path.join(self.tmp, "active_run")
        os.makedirs(run)
        shutil.copy(cut, os.path.join(run, "run_0.bag.active"))
        rc, stdout, stderr = report(run, "--out", os.path.join(self.tmp, "active_out"))
        self.assertEqual(rc, 2, stderr)
        self.assertIn("run_0.bag.active", stderr)
        self.assertNotIn("Traceback", stderr + stdout)

    def test_split_bags(self):
        """A run recorded in two splits reports as the one bag; splits are taken in number
        order (run_2 before run_10)."""
        import rosbag
        run = os.path.join(self.tmp, "split_run")
        os.makedirs(run)
        for f in ("path.path", "counts.csv", "run.yaml"):
            shutil.copy(os.path.join(self.run_dir, f), run)
        t_mid = fx.T0 + 5.0
        with rosbag.Bag(self.bag) as src, rosbag.Bag(os.path.join(run, "run_2.bag"), "w") as a, \
                rosbag.Bag(os.path.join(run, "run_10.bag"), "w") as b:
            for topic, msg, t in src.read_messages(raw=True):
                (a if t.to_sec() < t_mid else b).write(topic, msg, t, raw=True)
        out = os.path.join(self.tmp, "split_out")
        rc, stdout, stderr = report(run, "--out", out)
        self.assertEqual(rc, 0, stderr)
        with open(os.path.join(out, "report.json")) as f:
            doc = json.load(f)
        self.assertEqual([os.path.basename(b["file"]) for b in doc["conditions"]["bags"]],
                         ["run_2.bag", "run_10.bag"])
        for k in ("table2", "attempts", "timeline"):
            self.assertEqual(doc[k], self.doc[k], k)
        doc["picking"]["hand"].pop("file")
        self.assertEqual(doc["picking"]["hand"], {k: v for k, v in self.doc["picking"]["hand"].items()
                                                  if k != "file"})
        self.assertEqual(doc["picking"]["machine"], self.doc["picking"]["machine"])
        self.assertEqual(doc["health"]["topics"]["/drive/status"]["count"],
                         self.doc["health"]["topics"]["/drive/status"]["count"])

    def test_unexpected_message_layout(self):
        """A topic of another type than the recorded set's (an old definition) is skipped with a
        warning, not a traceback."""
        import genpy
        import rosbag
        from std_msgs.msg import String
        odd = os.path.join(self.tmp, "odd.bag")
        with rosbag.Bag(odd, "w") as bag:
            for k in range(3):
                bag.write("/harvest/state", String("x"), genpy.Time(10 + k))
        out = os.path.join(self.tmp, "odd_out")
        rc, stdout, stderr = report(odd, "--out", out)
        self.assertEqual(rc, 0, stderr)
        self.assertIn("/harvest/state (std_msgs/String) has an unexpected layout", stderr)
        with open(os.path.join(out, "report.json")) as f:
            self.assertEqual(len(json.load(f)["conditions"]["warnings"]), 1)

    def test_bad_counts(self):
        bad = os.path.join(self.tmp, "bad_counts.csv")
        with open(bad, "w") as f:
            f.write("row,present,picked,reached\n1,3,x,\n")
        rc, stdout, stderr = report(self.run_dir, "--truth", bad, "--out",
                                    os.path.join(self.tmp, "bad_out"))
        self.assertEqual(rc, 1)
        self.assertIn(bad + ":2:", stderr)
        self.assertNotIn("Traceback", stderr)

    def test_equals_cpp_tracker(self):
        """The truth Table 2 of a lock-step evaluate_navigation run, recorded into a bag, equals
        the C++ figures (its trace CSV has 6 significant digits: 2e-4 m tolerance)."""
        import genpy
        import rosbag
        from nav_msgs.msg import Odometry
        tool = os.path.join(os.environ.get("COTTON_WS", os.path.join(REPO, ".ws")),
                            "devel", "lib", "cotton_rover", "evaluate_navigation")
        self.assertTrue(os.access(tool, os.X_OK), "%s not built (catkin_make)" % tool)
        run = os.path.join(self.tmp, "nav_run")
        os.makedirs(run)
        trace, js = os.path.join(self.tmp, "trace.csv"), os.path.join(self.tmp, "nav.json")
        p = subprocess.run([tool, "--csv", trace, "--json", js, "--save-path",
                            os.path.join(run, "path.path")], cwd=REPO, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, universal_newlines=True, timeout=120)
        self.assertTrue(os.path.isfile(js) and os.path.isfile(trace),
                        "evaluate_navigation failed (%d):\n%s" % (p.returncode, p.stdout[-2000:]))
        with open(trace) as f:
            rows = list(csv.DictReader(f))
        with rosbag.Bag(os.path.join(run, "run_0.bag"), "w") as bag:
            for r in rows:
                t = genpy.Time.from_sec(100.0 + float(r["time"]))
                m = Odometry()
                m.header.stamp = t
                m.pose.pose.position.x, m.pose.pose.position.y = float(r["x"]), float(r["y"])
                yaw = float(r["yaw"])
                m.pose.pose.orientation.z, m.pose.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
                bag.write("/ground_truth/odom", m, t)
        out = os.path.join(self.tmp, "nav_out")
        rc, stdout, stderr = report(run, "--out", out)
        self.assertEqual(rc, 0, stderr)
        with open(os.path.join(out, "report.json")) as f:
            ours = {e["label"]: e for e in json.load(f)["table2"]["truth"]}
        with open(js) as f:
            cpp = json.load(f)["segments"]
        self.assertEqual(sorted(ours), sorted(cpp))
        for label, e in cpp.items():
            self.assertEqual(ours[label]["count"], e["count"], label)
            for k in ("mean", "median", "std", "min", "max"):
                self.assertAlmostEqual(ours[label][k], e[k], delta=2e-4, msg="%s %s" % (label, k))


if __name__ == "__main__":
    unittest.main(verbosity=2)
