"""A small run directory for test_report.py, written with the rosbag Python API and the generated
cotton_rover messages, whose report figures are known by construction.

The taught path: row 1 along +x from (0, 0) to (10, 0), a box-shaped headland (10.5, 0) ->
(12, 0) -> (12, -2) -> (10.5, -2), row 2 back along -x from (10, -2) to (0, -2); 0.5 m point
spacing.  Segment labels follow eval::segmentTable (a segment [i, i+1] belongs to point i's
segment): row_1 is arc length [0, 10.5), turn_1 [10.5, 16), row_2 [16, 26].

Every pose lies on the path at arc length s = -0.45 + 0.25 k (never on a boundary) pushed to the
left of the path by a known offset, with the path's heading; samples within 0.35 m of the two
headland corners are left out (there the closest distance is not the offset).  So each sample's
path error is its offset, poses before the start (s < 0) and after the end (s > 26) are not
counted, and the Table 2 figures follow from the offsets (truth_offset() etc.).
"""

import math
import os

ROW1_END, TURN_END, LENGTH = 10.5, 16.0, 26.0
CORNERS = (12.0, 14.0)
T0 = 1000.0  # bag time of the first message [s]
RATE = 10.0  # pose messages per second (truth, fused); rtk at half the rate


def path_points():
    """[(x, y, segment, segment_index)]."""
    pts = [(0.5 * i, 0.0, "row", 0) for i in range(21)]
    pts += [(10.5, 0.0, "headland", 1), (11.0, 0.0, "headland", 1), (11.5, 0.0, "headland", 1),
            (12.0, 0.0, "headland", 1), (12.0, -0.5, "headland", 1), (12.0, -1.0, "headland", 1),
            (12.0, -1.5, "headland", 1), (12.0, -2.0, "headland", 1), (11.5, -2.0, "headland", 1),
            (11.0, -2.0, "headland", 1), (10.5, -2.0, "headland", 1)]
    pts += [(10.0 - 0.5 * i, -2.0, "row", 2) for i in range(21)]
    return pts


def path_text():
    lines = ["# cotton_rover path v1", "# frame: map", "# source: test/python/report_fixture.py",
             "index,x,y,lat,lon,alt,segment,segment_index"]
    for i, (x, y, seg, k) in enumerate(path_points()):
        lines.append("%d,%.4f,%.4f,,,,%s,%d" % (i, x, y, seg, k))
    return "\n".join(lines) + "\n"


def label(s):
    if s < 0.0 or s > LENGTH:
        return None
    return "row_1" if s < ROW1_END else ("turn_1" if s < TURN_END else "row_2")


def arc_values():
    out = []
    k = 0
    while True:
        s = -0.45 + 0.25 * k
        if s > LENGTH + 0.4:
            return out
        if all(abs(s - c) >= 0.35 for c in CORNERS):
            out.append(s)
        k += 1


def pose_at(s, offset):
    """(x, y, yaw) at arc length s (extended straight beyond the ends), `offset` to the left."""
    pts = path_points()
    acc = 0.0
    for i in range(len(pts) - 1):
        (ax, ay), (bx, by) = pts[i][:2], pts[i + 1][:2]
        ln = math.hypot(bx - ax, by - ay)
        if s <= acc + ln or i == len(pts) - 2:
            ux, uy = (bx - ax) / ln, (by - ay) / ln
            t = s - acc
            return ax + t * ux - offset * uy, ay + t * uy + offset * ux, math.atan2(uy, ux)
        acc += ln


def truth_offset(s, k):
    """Truth: row_1 alternates 0.01 / 0.03 m (an even count: median = mean of the middle two),
    turn_1 0.05 m, row_2 cycles 0.02 / 0.04 / 0.06 m."""
    lab = label(s) or "row_1"
    if lab == "row_1":
        return 0.01 if k % 2 == 0 else 0.03
    if lab == "turn_1":
        return 0.05
    return (0.02, 0.04, 0.06)[k % 3]


def fused_offset(s, k):
    return 0.10


def rtk_offset(s, k):
    return -0.07  # to the right (inside the turn): still 0.35 m clear of the corners


def samples(offset_fn, every=1):
    """[(bag time, s, offset, label)] of one pose source."""
    out = []
    for k, s in enumerate(arc_values()):
        if k % every == 0:
            out.append((T0 + k / RATE, s, offset_fn(s, k), label(s)))
    return out


def expected_table2(offset_fn, every=1):
    """{label: [|offsets|]} of the counted samples."""
    by = {"overall": [], "row_1": [], "turn_1": [], "row_2": []}
    for _, s, e, lab in samples(offset_fn, every):
        if lab is not None:
            by["overall"].append(abs(e))
            by[lab].append(abs(e))
    return by


# The harvest: 5 pick attempts on 4 bolls; the machine counts 3 picked, 1 failed (given up).
EVENTS = [  # (t from T0, type, boll_id, text)
    (2.0, 1, 11, "boll 11 detected"), (3.0, 2, 11, "picking boll 11"),
    (4.5, 3, 11, "boll 11 picked: passed the hose sensor"),
    (5.0, 2, 12, "picking boll 12"), (6.0, 4, 12, "boll 12 not picked: retry"),
    (6.5, 2, 12, "picking boll 12"), (8.0, 3, 12, "boll 12 picked: passed the hose sensor"),
    (8.5, 5, 13, "boll 13 out of reach (h 0.7, v 0.5 m)"),
    (9.0, 2, 14, "picking boll 14"), (10.0, 4, 14, "boll 14 still there: given up"),
    (11.0, 8, 0, "3 bolls in a row left their place without a hose count: check the hose sensor"),
    (12.0, 2, 15, "picking boll 15"), (13.0, 3, 15, "boll 15 picked: passed the hose sensor"),
]
STATES = [  # (t from T0, state, detected, attempted, picked, failed)
    (0.0, "IDLE", 0, 0, 0, 0), (1.0, "HARVEST/SCAN", 0, 0, 0, 0),
    (3.0, "HARVEST/PICK/EXTEND", 2, 1, 0, 0), (4.5, "HARVEST/SCAN", 2, 1, 1, 0),
    (5.0, "HARVEST/PICK/EXTEND", 3, 2, 1, 0), (8.0, "HARVEST/SCAN", 3, 3, 2, 0),
    (9.0, "HARVEST/PICK/EXTEND", 4, 4, 2, 0), (10.0, "HARVEST/SCAN", 4, 4, 2, 1),
    (12.0, "HARVEST/PICK/EXTEND", 5, 5, 2, 1), (13.0, "HARVEST/SCAN", 5, 5, 3, 1),
    (20.0, "FINISHED", 5, 5, 3, 1),
]
ELAPSED, DISTANCE = 19.0, 25.5
COUNTS = "# hand count of the fixture\nrow,present,picked,reached\n1,3,2,3\n2,2,1,\n"
# ASR = (2 + 1) / (3 + 2) = 0.6; MRR over the rows with `reached`: 3 / 3 = 1.0;
# count error = |3 - 3| / 3 = 0; harvest time 20 s (IDLE at 0 s, the last state before running, to
# FINISHED at 20 s); seconds per boll = 20 / 3 (hand picked), the machine's own 19.0 / 3.


def write_run(run_dir, harvest=True):
    """The run directory: run.yaml, run_0.bag, path.path, counts.csv; returns the bag file."""
    import genpy
    import rosbag
    from cotton_rover.msg import (DriveCommand, DriveStatus, HarvestEvent, HarvestState,
                                  ManipulatorStatus, NavigationStatus)
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
    from nav_msgs.msg import Odometry, Path as PathMsg
    from geometry_msgs.msg import PoseStamped
    from sensor_msgs.msg import NavSatFix

    os.makedirs(run_dir, exist_ok=True)
    with open(os.path.join(run_dir, "path.path"), "w") as f:
        f.write(path_text())
    with open(os.path.join(run_dir, "counts.csv"), "w") as f:
        f.write(COUNTS)
    with open(os.path.join(run_dir, "run.yaml"), "w") as f:
        f.write("started: '2026-01-01T00:00:00Z'\ngit_revision: test\ngit_dirty: false\n"
                "host: test\nlaunch: sim\nscenario: fixture\npath_file: path.path\nconfigs: []\n"
                "notes: report fixture\nimages: none\n")
    bag_file = os.path.join(run_dir, "run_0.bag")

    def stamp(t):
        return genpy.Time.from_sec(t)

    def odom(x, y, yaw):
        m = Odometry()
        m.header.frame_id = "map"
        m.child_frame_id = "base_link"
        m.pose.pose.position.x, m.pose.pose.position.y = x, y
        m.pose.pose.orientation.z, m.pose.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
        return m

    with rosbag.Bag(bag_file, "w") as bag:
        path_msg = PathMsg()
        path_msg.header.frame_id = "map"
        for x, y, _, _ in path_points():
            p = PoseStamped()
            p.pose.position.x, p.pose.position.y = x, y
            path_msg.poses.append(p)
        bag.write("/navigation/path", path_msg, stamp(T0))
        for topic, fn, every in (("/ground_truth/odom", truth_offset, 1),
                                 ("/odometry/global", fused_offset, 1),
                                 ("/odometry/gps", rtk_offset, 2)):
            for t, s, e, _ in samples(fn, every):
                m = odom(*pose_at(s, e))
                m.header.stamp = stamp(t)
                bag.write(topic, m, stamp(t))
        n = len(arc_values())
        for k in range(n):
            t = T0 + k / RATE
            ds = DriveStatus()
            ds.header.stamp = stamp(t)
            ds.link.state = 2 if not 50 <= k < 55 else 3  # stale for 0.5 s
            ds.link.frame_errors = 1 if k >= 50 else 0
            ds.faults = 32 if 50 <= k < 55 else 0
            ds.speed, ds.articulation, ds.articulation_target = 0.25, 0.1 * math.sin(k / 10), 0.1
            ds.throttle, ds.swashplate = 0.5, 0.3
            bag.write("/drive/status", ds, stamp(t))
            dc = DriveCommand(enable=True, throttle=0.5, swashplate=0.3, articulation=0.1,
                              speed_setpoint=0.25)
            dc.header.stamp = stamp(t)
            bag.write("/drive/command", dc, stamp(t))
            ns = NavigationStatus(state=1, speed_command=0.25)
            ns.header.stamp = stamp(t)
            bag.write("/navigation/status", ns, stamp(t))
            if k % 2 == 0:
                ms = ManipulatorStatus()
                ms.header.stamp = stamp(t)
                ms.link.state = 2
                bag.write("/manipulator/status", ms, stamp(t))
            if k % 5 == 0:
                fix = NavSatFix()
                fix.header.stamp = stamp(t)
                fix.status.status = 2 if k < 60 else 1
                bag.write("/gps/fix", fix, stamp(t))
            if k % 10 == 0:
                d = DiagnosticArray()
                d.header.stamp = stamp(t)
                d.status.append(DiagnosticStatus(name="localization: localization gps", values=[
                    KeyValue("accepted", str(k)), KeyValue("rejected", str(k // 20)),
                    KeyValue("rejected: outlier", str(k // 20)), KeyValue("last reason", "outlier")]))
                bag.write("/diagnostics", d, stamp(t))
        if harvest:
            for dt, state, det, att, picked, failed in STATES:
                m = HarvestState(state=state, running=state not in ("IDLE", "FINISHED"), bolls_detected=det,
                                 bolls_attempted=att, bolls_picked=picked, bolls_failed=failed,
                                 elapsed=min(dt, ELAPSED), distance_travelled=DISTANCE * dt / 20.0)
                m.header.stamp = stamp(T0 + dt)
                bag.write("/harvest/state", m, stamp(T0 + dt))
            for dt, typ, boll, text in EVENTS:
                m = HarvestEvent(type=typ, type_name="event %d" % typ, boll_id=boll, text=text)
                m.header.stamp = stamp(T0 + dt)
                bag.write("/harvest/events", m, stamp(T0 + dt))
    return bag_file
