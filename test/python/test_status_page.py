#!/usr/bin/python3
"""The operator's status page in headless Chromium, on a private roscore.

  export repo=$PWD; source scripts/env.sh; cotton_source_ws
  /usr/bin/python3 test/python/test_status_page.py

A fake rover (this process, rospy) publishes harvest/state, harvest/events, navigation/status,
/gps/fix, /odometry/global and /diagnostics with known figures, and offers /harvest/pause,
/harvest/resume and /harvest/stop (std_srvs/Trigger), counting the calls.  The status_page node
runs through launch/include/status_page.launch on 127.0.0.1 with a token file.  Chromium loads the
page (over the DevTools protocol on a pipe, no extra Python package) and:
  - the page's script fills in the figures (state, counts, speed, GPS fix, faults, events);
  - the software-stop note is on the page;
  - STOP pressed without the token: the page shows 401 and the harvest is not called;
  - with the token typed in: 200 and /harvest/stop called once.
Over plain HTTP: no token / a wrong token 401 (service not called), the right one 200, a 6th wrong
token 429 (then even the right one, no call); GET on a command 405.  A second node with
token_file none: read-only (403, buttons disabled).  A bind_address that is no IPv4 address and a
token shorter than min_token_length stop the node at start (exit 1, the key named, the token not
printed).  The token never appears in the node's output or its ROS log.  Then
launch/operator.launch rviz:=false: operator/markers carries the driven track (points 0.1 m apart
in map), the two bolls with a stereo position, the nozzle and the state text.  Waits on
conditions, never on fixed sleeps.  Exit 0 = pass (15 to 30 s).
"""

import json
import os
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.request

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
from test_record import Failure, check, free_port, wait_for  # noqa: E402

TOKEN = "field-token-" + os.urandom(8).hex()


def http(method, url, headers=None, data=None):
    """(status, body) of one request; HTTP errors are answers too; (None, reason) when nothing
    answers (not listening yet)."""
    req = urllib.request.Request(url, method=method, headers=headers or {}, data=data)
    try:
        with urllib.request.urlopen(req, timeout=10) as r:
            return r.status, r.read().decode()
    except urllib.error.HTTPError as e:
        return e.code, e.read().decode()
    except OSError as e:
        return None, str(e)


def harvest_age(url):
    """Age of harvest/state on the page's JSON, None while it has none."""
    status, body = http("GET", url + "/api/status")
    return json.loads(body)["harvest"]["age"] if status == 200 else None


class FakeRover:
    """The topics the page shows and the harvest services it calls."""

    def __init__(self):
        import rospy
        from cotton_rover.msg import (BollDetection, BollDetectionArray, HarvestEvent, HarvestState,
                                      ManipulatorStatus, NavigationStatus)
        from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
        from nav_msgs.msg import Odometry
        from sensor_msgs.msg import NavSatFix
        from std_srvs.srv import Trigger, TriggerResponse
        self.rospy = rospy
        self.calls = {"pause": 0, "resume": 0, "stop": 0}
        self.lock = threading.Lock()
        for name in self.calls:
            rospy.Service("/harvest/" + name, Trigger, self._handler(name, TriggerResponse))
        self.pubs = {
            "state": rospy.Publisher("/harvest/state", HarvestState, queue_size=5),
            "events": rospy.Publisher("/harvest/events", HarvestEvent, queue_size=5, latch=True),
            "nav": rospy.Publisher("/navigation/status", NavigationStatus, queue_size=5),
            "gps": rospy.Publisher("/gps/fix", NavSatFix, queue_size=5),
            "odom": rospy.Publisher("/odometry/global", Odometry, queue_size=5),
            "diag": rospy.Publisher("/diagnostics", DiagnosticArray, queue_size=5),
            "bolls": rospy.Publisher("/bolls/detections", BollDetectionArray, queue_size=5),
            "arm": rospy.Publisher("/manipulator/status", ManipulatorStatus, queue_size=5),
        }
        s = HarvestState(state="HARVEST/FOLLOW", running=True, bolls_detected=11, bolls_attempted=9,
                         bolls_picked=7, bolls_failed=1, bolls_dropped=1, bolls_uncertain=0,
                         distance_travelled=12.34, elapsed=95.0)
        n = NavigationStatus(state=NavigationStatus.FOLLOWING, progress=12.34, path_length=40.0)
        g = NavSatFix(latitude=31.472985, longitude=-83.531228, altitude=110.0)
        g.status.status = 2  # GBAS_FIX = RTK fixed (gps_node)
        g.position_covariance = [1e-4, 0, 0, 0, 1e-4, 0, 0, 0, 4e-4]
        g.position_covariance_type = NavSatFix.COVARIANCE_TYPE_DIAGONAL_KNOWN
        o = Odometry()
        o.header.frame_id = "map"
        o.twist.twist.linear.x = 0.35
        d = DiagnosticArray(status=[DiagnosticStatus(level=DiagnosticStatus.WARN, name="imu2",
                                                     message="rate low: 41 Hz")])
        b = BollDetectionArray(detections=[
            BollDetection(id=1, position_valid=True), BollDetection(id=2, position_valid=True),
            BollDetection(id=3, position_valid=False)])  # no stereo: not drawn
        b.header.frame_id = "manipulator_link"
        b.detections[0].position.x, b.detections[0].position.y, b.detections[0].position.z = 0.1, -0.2, 0.6
        b.detections[1].position.x, b.detections[1].position.y, b.detections[1].position.z = 0.0, -0.4, 0.9
        a = ManipulatorStatus(horizontal_position=0.2, vertical_position=0.5, vacuum=True)
        self.msgs = {"state": s, "nav": n, "gps": g, "odom": o, "diag": d, "bolls": b, "arm": a}
        self.event = HarvestEvent(type=HarvestEvent.PICK_CONFIRMED, type_name="pick confirmed", boll_id=4,
                                  text="boll 4 in the hose")
        self.pubs["events"].publish(self.event)  # latched: the page's node gets it once
        self.stop_flag = threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _handler(self, name, response):
        def handle(_req):
            with self.lock:
                self.calls[name] += 1
            return response(success=True, message=name + " requested (takes effect at the next tick)")
        return handle

    def _run(self):
        while not self.stop_flag.is_set():
            now = self.rospy.Time.now()
            self.msgs["odom"].pose.pose.position.x += 0.07  # 0.35 m/s at 5 Hz, the twist's speed
            for key, msg in self.msgs.items():
                if hasattr(msg, "header"):
                    msg.header.stamp = now
                self.pubs[key].publish(msg)
            time.sleep(0.2)

    def count(self, name):
        with self.lock:
            return self.calls[name]


class Chromium:
    """Headless Chromium driven over the DevTools protocol on a pipe (fds 3 and 4)."""

    def __init__(self, profile):
        exe = shutil.which("chromium") or shutil.which("chromium-browser")
        check(exe, "no chromium: install Debian's chromium package")
        to_r, self.to_w = os.pipe()
        self.from_r, from_w = os.pipe()
        # Park the child's ends on high descriptors, then put them on 3 and 4 in the child.
        os.dup2(to_r, 200)
        os.dup2(from_w, 201)
        os.close(to_r)
        os.close(from_w)
        os.set_inheritable(200, True)
        os.set_inheritable(201, True)

        def child_fds():
            os.dup2(200, 3)
            os.dup2(201, 4)

        os.makedirs(profile, exist_ok=True)
        self.log = open(os.path.join(profile, "chromium.log"), "w")
        self.proc = subprocess.Popen(
            [exe, "--headless", "--no-sandbox", "--disable-gpu", "--remote-debugging-pipe",
             "--user-data-dir=" + profile, "about:blank"],
            preexec_fn=child_fds, close_fds=False, stdout=subprocess.DEVNULL, stderr=self.log)
        os.close(200)
        os.close(201)
        self.buf = b""
        self.next_id = 0
        targets = self.call("Target.getTargets")["targetInfos"]
        page = [t for t in targets if t["type"] == "page"]
        check(page, "chromium has no page target")
        self.session = self.call("Target.attachToTarget", targetId=page[0]["targetId"], flatten=True)["sessionId"]

    def call(self, method, session=None, **params):
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params}
        if session:
            msg["sessionId"] = session
        os.write(self.to_w, json.dumps(msg).encode() + b"\0")
        end = time.monotonic() + 30
        while True:
            while b"\0" in self.buf:
                raw, self.buf = self.buf.split(b"\0", 1)
                reply = json.loads(raw)
                if reply.get("id") == self.next_id:
                    check("error" not in reply, "%s: %s" % (method, reply.get("error")))
                    return reply["result"]
            ready, _, _ = select.select([self.from_r], [], [], max(0.0, end - time.monotonic()))
            check(ready, "chromium did not answer " + method)
            chunk = os.read(self.from_r, 1 << 16)
            check(chunk, "chromium closed the pipe")
            self.buf += chunk

    def navigate(self, url):
        self.call("Page.navigate", session=self.session, url=url)

    def eval(self, expression):
        r = self.call("Runtime.evaluate", session=self.session, expression=expression, returnByValue=True,
                      awaitPromise=True)
        check("exceptionDetails" not in r, "page script error in %s: %s" % (expression, r.get("exceptionDetails")))
        return r["result"].get("value")

    def text(self, element_id):
        return self.eval("(document.getElementById(%s) || {}).textContent" % json.dumps(element_id))

    def close(self):
        try:
            self.call("Browser.close")
            self.proc.wait(timeout=10)
        except Exception:  # noqa: BLE001
            self.proc.kill()
            self.proc.wait()
        self.log.close()


def start_node(tmp, name, args, procs):
    log = open(os.path.join(tmp, name + ".log"), "w")
    proc = subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT)
    procs.append((proc, log))
    return proc


def main():
    tmp = tempfile.mkdtemp(prefix="test_status_page_")
    try:
        run(tmp)
    except Failure as e:
        raise Failure("%s (logs in %s)" % (e, tmp))
    shutil.rmtree(tmp, ignore_errors=True)
    print("status page: figures shown in headless Chromium, STOP without token 401 (not called), with token 200 "
          "(called once), 5 wrong tokens 401 then 429, read-only 403; token in no log; operator.launch markers: track, "
          "bolls, arm, state text")


def run(tmp):
    ros_port, page_port, ro_port = free_port(), free_port(), free_port()
    os.environ["ROS_MASTER_URI"] = "http://localhost:%d" % ros_port
    os.environ["ROS_LOG_DIR"] = os.path.join(tmp, "ros_log")
    token_file = os.path.join(tmp, "token")
    with open(os.open(token_file, os.O_WRONLY | os.O_CREAT, 0o600), "w") as f:
        f.write(TOKEN + "\n")
    procs = []
    core = subprocess.Popen(["roscore", "-p", str(ros_port)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    browser = None
    base = "http://127.0.0.1:%d" % page_port
    try:
        import rosgraph
        import rospy
        wait_for(lambda: rosgraph.is_master_online(), 30, "roscore")
        rospy.init_node("status_page_test", disable_signals=True)
        rover = FakeRover()
        start_node(tmp, "roslaunch", ["roslaunch", os.path.join(REPO, "launch", "include", "status_page.launch"),
                                      "bind:=127.0.0.1", "port:=%d" % page_port, "token_file:=" + token_file], procs)
        # A read-only page (no token) beside it.
        import yaml
        with open(os.path.join(REPO, "config", "status_page.yaml")) as f:
            params = yaml.safe_load(f)
        params.update(port=ro_port, token_file="none")
        rospy.set_param("/status_page_ro", params)
        exe = os.path.join(os.environ.get("COTTON_WS", os.path.join(REPO, ".ws")), "devel", "lib", "cotton_rover",
                           "status_page")
        start_node(tmp, "status_page_ro", [exe, "__name:=status_page_ro"], procs)

        wait_for(lambda: http("GET", base + "/")[0] == 200, 30, "the status page")
        wait_for(lambda: harvest_age(base) is not None, 20, "harvest/state on the page")

        # ---------------------------------------------------------------- the page in Chromium
        browser = Chromium(os.path.join(tmp, "chromium"))
        browser.navigate(base + "/")
        wait_for(lambda: browser.text("picked") == "7", 30, "the page's script to show the figures")
        expected = {
            "state": "HARVEST/FOLLOW", "task": "running", "picked": "7", "attempted": "9",
            "failed": "1 / 1 / 0", "detected": "11", "speed": "0.35 m/s", "navigation": "FOLLOWING",
            "progress": "12.3 m of 40.0 m", "distance": "12.3 m / 95 s", "gps": "RTK fixed \u00b10.010 m",
            "position": "31.4729850, -83.5312280", "preflight": "no result",
        }
        shown = {k: browser.text(k) for k in expected}
        check(shown == expected, "figures on the page: %s, expected %s" % (shown, expected))
        problems = browser.text("problems")
        check("WARN imu2: rate low: 41 Hz" in problems, "problems list: %r" % problems)
        events = browser.text("events")
        check("pick confirmed: boll 4 in the hose" in events, "events list: %r" % events)
        note = " ".join(browser.text("estop-note").split())
        check("software stop, beside the rover's physical emergency stop, never instead of it" in note,
              "the software-stop note: %r" % note)
        check(browser.eval("document.getElementById('readonly').hidden") is True, "read-only note shown")
        # STOP pressed without the token: refused, nothing called.
        browser.eval("document.getElementById('stop').click()")
        wait_for(lambda: browser.text("result").startswith("401"), 20, "the page's answer to STOP without token")
        check(rover.count("stop") == 0, "/harvest/stop called without the token")
        # With the token typed in: the harvest's stop is called once.
        browser.eval("document.getElementById('token').value = %s" % json.dumps(TOKEN))
        browser.eval("document.getElementById('stop').click()")
        wait_for(lambda: browser.text("result").startswith("200"), 20, "the page's answer to STOP with the token")
        check(rover.count("stop") == 1, "/harvest/stop calls: %d" % rover.count("stop"))
        check("stop requested" in browser.text("result"), "result line: %r" % browser.text("result"))

        # ---------------------------------------------------------------- plain HTTP
        check(http("POST", base + "/api/command/pause")[0] == 401, "pause without a token")
        form = {"Content-Type": "application/x-www-form-urlencoded"}
        check(http("POST", base + "/api/command/pause", form, b"token=wrong")[0] == 401, "pause, wrong token")
        check(rover.count("pause") == 0, "/harvest/pause called without the right token")
        check(http("POST", base + "/api/command/pause", form, ("token=" + TOKEN).encode())[0] == 200, "form token")
        check(http("POST", base + "/api/command/resume", {"Authorization": "Bearer " + TOKEN})[0] == 200, "resume")
        check(rover.count("pause") == 1 and rover.count("resume") == 1, "calls %s" % rover.calls)
        check(http("GET", base + "/api/command/stop", {"Authorization": "Bearer " + TOKEN})[0] == 405, "GET stop")
        codes = [http("POST", base + "/api/command/stop", {"Authorization": "Bearer guess%d" % i})[0]
                 for i in range(6)]
        check(codes == [401] * 5 + [429], "wrong tokens: %s, expected 5 x 401 then 429" % codes)
        status, body = http("POST", base + "/api/command/stop", {"Authorization": "Bearer " + TOKEN})
        check(status == 429, "right token while locked out: %d %s" % (status, body))
        check(rover.count("stop") == 1, "/harvest/stop called while locked out")

        # ---------------------------------------------------------------- read-only page
        ro = "http://127.0.0.1:%d" % ro_port
        wait_for(lambda: http("GET", ro + "/")[0] == 200, 20, "the read-only page")
        check(json.loads(http("GET", ro + "/api/status")[1])["control"] is False, "read-only control flag")
        check(http("POST", ro + "/api/command/stop", {"Authorization": "Bearer " + TOKEN})[0] == 403, "read-only 403")
        browser.navigate(ro + "/")
        wait_for(lambda: browser.text("picked") == "7", 30, "the read-only page's figures")
        check(browser.eval("document.getElementById('readonly').hidden") is False, "read-only note hidden")
        check(browser.eval("document.getElementById('stop').disabled") is True, "STOP enabled on a read-only page")
        check(rover.count("stop") == 1, "a read-only page called the harvest")

        # ---------------------------------------------------------------- refused at start
        short_file = os.path.join(tmp, "short_token")
        with open(os.open(short_file, os.O_WRONLY | os.O_CREAT, 0o600), "w") as f:
            f.write("shortsecret\n")
        for name, override, expect in (
                ("status_page_wlan", {"bind_address": "wlan0"}, "bind_address = 'wlan0' is not an IPv4 address"),
                ("status_page_short", {"token_file": short_file, "port": free_port()},
                 "fewer than min_token_length 16")):
            bad = dict(params, **override)
            rospy.set_param("/" + name, bad)
            p = subprocess.run([exe, "__name:=" + name], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               universal_newlines=True, timeout=30)
            check(p.returncode == 1 and expect in p.stdout, "%s: exit %d, %r" % (name, p.returncode, p.stdout))
            check("shortsecret" not in p.stdout, "the short token printed: %r" % p.stdout)

        # ---------------------------------------------------------------- operator.launch (no rviz)
        from visualization_msgs.msg import MarkerArray
        latest = {}
        rospy.Subscriber("/operator/markers", MarkerArray,
                         lambda m: latest.update({k.ns + "/%d" % k.id: k for k in m.markers}))
        start_node(tmp, "operator", ["roslaunch", os.path.join(REPO, "launch", "operator.launch"), "rviz:=false"],
                   procs)
        wait_for(lambda: len(getattr(latest.get("driven_track/0"), "points", [])) >= 3, 30,
                 "a driven track of 3 points on operator/markers")
        track = latest["driven_track/0"]
        check(track.header.frame_id == "map", "track frame %s" % track.header.frame_id)
        xs = [p.x for p in track.points]
        check(all(b - a >= 0.1 - 1e-9 for a, b in zip(xs, xs[1:])), "track spacing: %s" % xs)
        bolls = [(p.x, p.y, p.z) for p in latest["bolls/0"].points]
        check(bolls == [(0.1, -0.2, 0.6), (0.0, -0.4, 0.9)], "bolls drawn (the one without stereo not): %s" % bolls)
        nozzle = latest["arm/1"].pose.position
        check((abs(nozzle.y + 0.2) < 1e-6, abs(nozzle.z - 0.5) < 1e-6, latest["arm/1"].color.g) == (True, True, 1.0),
              "nozzle at %s" % nozzle)
        text = latest["harvest_state/0"].text
        check(text == "HARVEST/FOLLOW\nrunning  picked 7 of 9 attempted (1 failed, 1 dropped, 0 uncertain)",
              "state text %r" % text)
    finally:
        if browser:
            browser.close()
        for proc, _ in procs:
            if proc.poll() is None:
                proc.send_signal(signal.SIGINT)
        for proc, log in procs:
            try:
                proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
            log.close()
        os.killpg(core.pid, signal.SIGINT)
        try:
            core.wait(timeout=15)
        except subprocess.TimeoutExpired:
            os.killpg(core.pid, signal.SIGKILL)
    # The token is never logged: not in the nodes' output, not in the ROS logs.
    leaked = []
    for root, _, files in os.walk(tmp):
        for name in files:
            if name == "token" or "chromium" in root:
                continue
            with open(os.path.join(root, name), errors="replace") as f:
                if TOKEN in f.read():
                    leaked.append(os.path.join(root, name))
    check(not leaked, "the token appears in %s" % leaked)


if __name__ == "__main__":
    try:
        main()
    except Failure as e:
        print("FAILED:", e)
        sys.exit(1)
