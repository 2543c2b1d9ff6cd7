#!/usr/bin/python3
"""gps_node + the real gpsd (Debian 12 has no gpsfake): gpsd -N -n -b -S PORT /dev/pts/N reads a pty
into which this test writes NMEA (nmea_log.py).  Checks /gps/fix and the "gps" diagnostic per phase:
RTK fixed -> GBAS_FIX, float -> SBAS_FIX, outage -> NO_FIX and ERROR, silence -> stale, garbage
ignored (the node survives, the fix goes on)."""
import math
import os
import shutil
import socket
import subprocess
import sys
import threading
import time
import tty
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import NavSatFix, NavSatStatus

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import nmea_log  # noqa: E402


def free_port():
    s = socket.socket()
    s.bind(('127.0.0.1', 0))
    port = s.getsockname()[1]
    s.close()
    return port


class GpsdTest(unittest.TestCase):
    def setUp(self):
        self.procs = []
        self.fixes = []
        self.diags = []
        self.lock = threading.Lock()
        gpsd = shutil.which('gpsd') or ('/usr/sbin/gpsd' if os.path.exists('/usr/sbin/gpsd') else None)
        self.assertIsNotNone(gpsd, 'gpsd is not installed (apt-get install gpsd)')
        self.master, slave = os.openpty()
        tty.setraw(slave)
        self.slave = slave
        self.port = free_port()
        self.procs.append(subprocess.Popen([gpsd, '-N', '-n', '-b', '-S', str(self.port), os.ttyname(slave)],
                                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        rospy.set_param('/gps_node_test/port', self.port)
        self.procs.append(subprocess.Popen(['rosrun', 'cotton_rover', 'gps_node', '__name:=gps_node_test']))
        rospy.Subscriber('/gps/fix', NavSatFix, self.on_fix)
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_diag)

    def tearDown(self):
        for p in reversed(self.procs):
            if p.poll() is None:
                p.terminate()
                try:
                    p.wait(5)
                except subprocess.TimeoutExpired:
                    p.kill()
        os.close(self.master)
        os.close(self.slave)

    def on_fix(self, m):
        with self.lock:
            self.fixes.append((time.time(), m))

    def on_diag(self, m):
        with self.lock:
            for s in m.status:
                if s.name.endswith('gps'):
                    self.diags.append((time.time(), s))

    def feed(self, phases):
        """Write the phases' NMEA, one second of sentences per second; return {phase: (t0, t1)}."""
        spans = {}
        for name, lines in nmea_log.drive(phases):
            t = time.time()
            spans.setdefault(name, [t, t])
            for line in lines:
                os.write(self.master, line.encode('latin-1'))
            time.sleep(max(0.0, 1.0 - (time.time() - t)))
            spans[name][1] = time.time()
        return spans

    def between(self, items, t0, t1):
        with self.lock:
            return [m for (t, m) in items if t0 <= t <= t1]

    def test_phases(self):
        # gps_node up and connected before the drive starts (it reports "no report" meanwhile).
        deadline = time.time() + 20.0
        while time.time() < deadline and not self.between(self.diags, 0, 1e12):
            time.sleep(0.2)
        self.assertTrue(self.diags, 'gps_node published no diagnostic')
        self.assertIsNone(self.procs[0].poll(), 'gpsd exited')
        spans = self.feed([('rtk', 4, 5), ('garbage', 'garbage', 3), ('float', 5, 4), ('outage', 0, 4),
                           ('silence', -1, 5), ('back', 4, 4)])
        time.sleep(0.5)
        self.assertIsNone(self.procs[1].poll(), 'gps_node died')

        def fixes(phase, settle=1.5):
            t0, t1 = spans[phase]
            return self.between(self.fixes, t0 + settle, t1)  # the next phase's first fix comes just after t1

        def diags(phase, settle=1.5):
            t0, t1 = spans[phase]
            return self.between(self.diags, t0 + settle, t1 + 0.3)

        rtk = fixes('rtk')
        self.assertGreaterEqual(len(rtk), 2, 'no fixes during the RTK drive')
        for m in rtk:
            self.assertEqual(m.status.status, NavSatStatus.STATUS_GBAS_FIX)
            self.assertEqual(m.header.frame_id, 'gps_link')
            self.assertAlmostEqual(m.latitude, nmea_log.ORIGIN_LAT, delta=1e-6)
            self.assertLess(abs(m.longitude - nmea_log.ORIGIN_LON), 1e-4)
            self.assertTrue(math.isfinite(m.altitude))
            # the receiver's GST (0.012 m) or the RTK cap, never gpsd's DOP-based 13 m
            self.assertLessEqual(m.position_covariance[0], 0.05 ** 2 + 1e-9)
        # The rover moved east along the row: longitudes increase.
        self.assertGreater(rtk[-1].longitude, rtk[0].longitude)
        self.assertTrue(any(d.level == 0 for d in diags('rtk')), 'no OK diagnostic in RTK fixed')

        garbage = fixes('garbage', settle=0.5)
        self.assertGreaterEqual(len(garbage), 2, 'fixes stopped during garbage')
        self.assertTrue(all(m.status.status == NavSatStatus.STATUS_GBAS_FIX for m in garbage),
                        [m.status.status for m in garbage])

        flt = fixes('float')
        self.assertGreaterEqual(len(flt), 2)
        self.assertTrue(all(m.status.status == NavSatStatus.STATUS_SBAS_FIX for m in flt),
                        [m.status.status for m in flt])
        self.assertTrue(any(d.level == 1 and 'rtk_float' in d.message for d in diags('float')))

        out = fixes('outage')
        self.assertGreaterEqual(len(out), 1)
        self.assertTrue(all(m.status.status == NavSatStatus.STATUS_NO_FIX and math.isnan(m.latitude) for m in out))
        self.assertTrue(any(d.level == 2 and 'no fix' in d.message for d in diags('outage')))

        self.assertEqual(len(fixes('silence', settle=1.5)), 0)
        stale = diags('silence', settle=3.0)
        self.assertTrue(stale and all(d.level == 2 for d in stale))
        self.assertTrue(any('stale' in d.message for d in stale), [d.message for d in stale])

        back = fixes('back')
        self.assertTrue(back and back[-1].status.status == NavSatStatus.STATUS_GBAS_FIX)
        self.assertTrue(any(d.level == 0 for d in diags('back')))


if __name__ == '__main__':
    rospy.init_node('test_gps_gpsd')
    rostest.rosrun('cotton_rover', 'gps_gpsd', GpsdTest)
