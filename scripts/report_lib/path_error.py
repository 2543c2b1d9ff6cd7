"""The path error of the paper's Table 2, computed exactly as the C++ evaluation does.

This module mirrors, operation for operation, control::parsePath / control::Path (path.h, path.cpp),
control::closestPoint (pure_pursuit.cpp) and eval::computeStats / eval::segmentTable /
eval::distanceToPath / eval::PathErrorTracker / eval::formatTable2 (error_stats.h, error_stats.cpp).
test/python/test_report.py keeps the two equal (figures known by construction, and the lead's
lock-step integration test against scripts/evaluate harvest); change both together.
"""

import bisect
import math

import numpy as np

ROW, HEADLAND = 0, 1  # control::SegmentType, = cotton_rover/NavigationStatus SEGMENT_*
FORMAT_LINE = "# cotton_rover path v1"
COLUMNS = "index,x,y,lat,lon,alt,segment,segment_index"

# The paper's Table 2 (eval::paperTable2): label, mean, median, std, min, max [m].
PAPER_TABLE2 = [
    ("overall", 0.189, 0.172, 0.137, 0.001, 0.986),
    ("row_1", 0.141, 0.138, 0.082, 0.001, 0.419),
    ("turn_1", 0.233, 0.180, 0.215, 0.002, 0.986),
    ("row_2", 0.194, 0.193, 0.075, 0.002, 0.450),
]


class PathFileError(Exception):
    """A path file that cannot be read; the message names the file and line."""


class Path:
    """A polyline with cumulative arc length (control::Path without curvature)."""

    def __init__(self, points, metadata=None, source="", segments_known=True):
        # points: list of (x, y, segment_type, segment_index)
        self.points = list(points)
        self.segments_known = segments_known
        self.metadata = dict(metadata or {})
        self.source = source
        n = len(self.points)
        self.s = [0.0] * n
        if all(math.isfinite(p[0]) and math.isfinite(p[1]) for p in self.points):
            for i in range(1, n):
                dx = self.points[i][0] - self.points[i - 1][0]
                dy = self.points[i][1] - self.points[i - 1][1]
                self.s[i] = self.s[i - 1] + math.sqrt(dx * dx + dy * dy)
        self.xs = np.array([p[0] for p in self.points], dtype=float)
        self.ys = np.array([p[1] for p in self.points], dtype=float)

    def __len__(self):
        return len(self.points)

    def length(self):
        return self.s[-1] if self.s else 0.0

    def segment_at(self, s):
        """Index i of the segment [i, i+1] containing arc length s (clamped): Path::segmentAt."""
        n = len(self.points)
        if n < 2:
            return 0
        k = bisect.bisect_right(self.s, s)  # std::upper_bound
        i = 0 if k == 0 else k - 1
        return min(i, n - 2)

    def has_segments(self):
        """False for a path without segment labels (from /navigation/path)."""
        return self.segments_known

    def segment_labels(self):
        """Segment index -> "row_k" / "turn_k", numbered in path order (segmentLabels)."""
        labels = {}
        rows = turns = 0
        for p in self.points:
            if p[3] in labels:
                continue
            if p[2] == ROW:
                rows += 1
                labels[p[3]] = "row_%d" % rows
            else:
                turns += 1
                labels[p[3]] = "turn_%d" % turns
        return labels

    def segment_ranges(self):
        """[(label, segment_type, s_begin, s_end)] in path order, for shading the plots."""
        labels = self.segment_labels()
        out = []
        for i, p in enumerate(self.points):
            if not out or out[-1][0] != labels[p[3]]:
                out.append([labels[p[3]], p[2], self.s[i], self.s[i]])
            out[-1][3] = self.s[min(i + 1, len(self.points) - 1)]
        return [tuple(r) for r in out]


def parse_path(text, source="<path>"):
    """control::parsePath: the path file text -> Path; PathFileError names file:line."""
    have_header = False
    points = []
    metadata = {}
    line_no = 0

    def fail(msg):
        raise PathFileError("%s:%d: %s" % (source, line_no, msg))

    for raw in text.splitlines():
        line_no += 1
        line = raw.strip(" \t\r\n")
        if not line:
            continue
        if line[0] == "#":
            if line == FORMAT_LINE or line.startswith("##"):
                continue
            body = line[1:].strip(" \t\r\n")
            colon = body.find(":")
            if colon > 0 and " " not in body[:colon]:
                metadata[body[:colon]] = body[colon + 1:].strip(" \t\r\n")
            continue
        if not have_header:
            if line != COLUMNS:
                fail("expected the column header '%s'" % COLUMNS)
            have_header = True
            continue
        f = [x.strip(" \t\r\n") for x in line.split(",")]
        name = "point %d" % len(points)
        if len(f) != 8:
            fail("%s: %d fields, expected 8" % (name, len(f)))

        def number(k, key, optional):
            if not f[k]:
                if optional:
                    return float("nan")
                fail("%s: %s is empty" % (name, key))
            try:
                v = float(f[k])
            except ValueError:
                fail("%s: %s = '%s' is not a number" % (name, key, f[k]))
            if optional and not math.isfinite(v):
                fail("%s: %s = %s is not finite (leave it empty when unknown)" % (name, key, f[k]))
            return v

        if number(0, "index", False) != float(len(points)):
            fail("%s: index %s out of sequence (expected %d)" % (name, f[0], len(points)))
        x = number(1, "x", False)
        y = number(2, "y", False)
        for k, key in ((3, "lat"), (4, "lon"), (5, "alt")):
            number(k, key, True)
        if f[6] not in ("row", "headland"):
            fail("%s: segment '%s' is not 'row' or 'headland'" % (name, f[6]))
        seg = number(7, "segment_index", False)
        if not (0.0 <= seg < 1e9) or seg != math.floor(seg):
            fail("%s: segment_index '%s' is not a non-negative integer" % (name, f[7]))
        points.append((x, y, ROW if f[6] == "row" else HEADLAND, int(seg)))
    if not have_header:
        line_no = 0
        fail("no column header '%s' (not a path file?)" % COLUMNS)
    return Path(points, metadata, source)


def load_path(file):
    try:
        with open(file, encoding="utf-8", errors="replace") as f:
            text = f.read()
    except OSError as e:
        raise PathFileError("%s: cannot open path file (%s)" % (file, e.strerror or e))
    return parse_path(text, file)


def wrap_angle(a):
    """common::wrapAngle: to (-pi, pi]."""
    a = math.fmod(a + math.pi, 2.0 * math.pi)
    if a <= 0.0:
        a += 2.0 * math.pi
    return a - math.pi


def closest_point(path, px, py, s_from, s_to, heading=float("nan"), max_heading_error=math.pi):
    """control::closestPoint: (found, s, segment, cross_track, distance)."""
    best = [False, 0.0, 0, 0.0, math.inf]
    n = len(path)
    if n < 2 or not (math.isfinite(px) and math.isfinite(py)):
        return best
    first = 0 if s_from <= 0.0 else path.segment_at(s_from)
    last = n - 2 if s_to >= path.length() else path.segment_at(s_to)
    filt = math.isfinite(heading) and max_heading_error < math.pi
    pts = path.points
    for i in range(first, last + 1):
        ax, ay = pts[i][0], pts[i][1]
        abx, aby = pts[i + 1][0] - ax, pts[i + 1][1] - ay
        ln = math.sqrt(abx * abx + aby * aby)
        if ln < 1e-12:
            continue
        if filt and abs(wrap_angle(heading - math.atan2(aby, abx))) > max_heading_error:
            continue
        apx, apy = px - ax, py - ay
        t = (apx * abx + apy * aby) / (ln * ln)
        if i > 0:
            t = max(t, 0.0)  # the first segment extends backwards
        if i + 2 < n:
            t = min(t, 1.0)  # the last segment extends forwards
        qx, qy = px - (ax + t * abx), py - (ay + t * aby)
        dist = math.sqrt(qx * qx + qy * qy)
        if dist < best[4]:
            cross = (abx * apy - aby * apx) / ln
            best = [True, path.s[i] + t * ln, i, dist if cross >= 0.0 else -dist, dist]
    return best


def distance_to_path(path, px, py):
    """eval::distanceToPath: closest distance to the whole polyline (vectorised, same operations)."""
    n = len(path)
    if n == 0:
        return math.inf
    if n == 1:
        return math.sqrt((path.xs[0] - px) ** 2 + (path.ys[0] - py) ** 2)
    ax, ay = path.xs[:-1], path.ys[:-1]
    abx, aby = path.xs[1:] - ax, path.ys[1:] - ay
    len2 = abx * abx + aby * aby
    with np.errstate(divide="ignore", invalid="ignore"):
        t = ((px - ax) * abx + (py - ay) * aby) / len2
    t = np.where(len2 > 0.0, np.clip(t, 0.0, 1.0), 0.0)
    qx, qy = ax + t * abx - px, ay + t * aby - py
    return float(np.min(np.sqrt(qx * qx + qy * qy)))


NOT_FOUND, BEFORE_START, ON_PATH, AFTER_END = range(4)


class PathErrorTracker:
    """eval::PathErrorTracker: follows the closest point along the path (searched from 1 m behind
    to 3 m ahead of the last one once acquired by heading) and turns poses into error samples."""

    def __init__(self, path, acquire_heading):
        self.path = path
        self.acquire_heading = acquire_heading
        self.acquired = False
        self.s_last = 0.0

    def add(self, time, x, y, yaw):
        """(where, sample) with sample a dict; only ON_PATH samples belong in the table."""
        if self.acquired:
            c = closest_point(self.path, x, y, self.s_last - 1.0, self.s_last + 3.0)
        else:
            c = closest_point(self.path, x, y, -1e12, 1e12, yaw, self.acquire_heading)
        if not c[0]:
            return NOT_FOUND, None
        self.acquired = True
        self.s_last = c[1]
        global_error = distance_to_path(self.path, x, y)
        error = max(global_error, abs(c[3]))
        point = self.path.points[self.path.segment_at(min(max(c[1], 0.0), self.path.length()))]
        sample = {"time": time, "x": x, "y": y, "along": c[1], "error": error,
                  "signed": error if c[3] >= 0.0 else -error, "global_error": global_error,
                  "segment_type": point[2], "segment_index": point[3]}
        if c[1] < 0.0:
            return BEFORE_START, sample
        if c[1] > self.path.length():
            return AFTER_END, sample
        return ON_PATH, sample


def compute_stats(values):
    """eval::computeStats: count, mean, median (even count: mean of the middle two), population
    std, min, max of |values| (0 for every figure when empty)."""
    v = sorted(abs(x) for x in values)
    n = len(v)
    if n == 0:
        return {"count": 0, "mean": 0.0, "median": 0.0, "std": 0.0, "min": 0.0, "max": 0.0}
    median = v[n // 2] if n % 2 == 1 else 0.5 * (v[n // 2 - 1] + v[n // 2])
    total = 0.0
    for x in v:
        total += x
    mean = total / n
    var = 0.0
    for x in v:
        var += (x - mean) * (x - mean)
    return {"count": n, "mean": mean, "median": median, "std": math.sqrt(var / n),
            "min": v[0], "max": v[-1]}


def segment_table(samples, path):
    """eval::segmentTable: "overall" then one entry per path segment in path order.  A path
    without segments (from /navigation/path) gives "overall" only."""
    table = [dict(label="overall", **compute_stats([s["error"] for s in samples]))]
    if not path.has_segments():
        return table
    by_segment = {}
    for s in samples:
        by_segment.setdefault(s["segment_index"], []).append(s["error"])
    for index, label in sorted(path.segment_labels().items()):
        table.append(dict(label=label, **compute_stats(by_segment.get(index, []))))
    return table


def table2_samples(path, poses, acquire_heading):
    """Every pose (time, x, y, yaw) through a fresh tracker, in order: (on-path samples, all)."""
    tracker = PathErrorTracker(path, acquire_heading)
    kept, everything = [], []
    for t, x, y, yaw in poses:
        where, sample = tracker.add(t, x, y, yaw)
        if sample is not None:
            everything.append(sample)
        if where == ON_PATH:
            kept.append(sample)
    return kept, everything


def column_title(label):
    return {"overall": "Overall", "row_1": "1st Row", "row_2": "2nd Row",
            "turn_1": "Turning"}.get(label, label)


def format_table2(table):
    """eval::formatTable2: the paper's layout with its figures beside ours."""
    out = "%-9s" % "(metres)"
    out += "".join(" %9s" % column_title(e["label"]) for e in table)
    out += "   | paper:" + "".join(" %9s" % column_title(p[0]) for p in PAPER_TABLE2) + "\n"
    for k, (name, key) in enumerate((("Mean", "mean"), ("Median", "median"), ("Std Dev", "std"),
                                     ("Minimum", "min"), ("Maximum", "max"))):
        out += "%-9s" % name + "".join(" %9.3f" % e[key] for e in table)
        out += "   |       " + "".join(" %9.3f" % p[k + 1] for p in PAPER_TABLE2) + "\n"
    out += "%-9s" % "Samples" + "".join(" %9d" % e["count"] for e in table) + "\n"
    return out
