#!/usr/bin/python3
"""scripts/record_run on a private roscore: a killed recorder loses at most the open split.

  /usr/bin/python3 test/python/test_record.py

Publishes ~1 MB/s of incompressible messages, each carrying its sequence number, to a recorder
with 1 MB splits, then:
  crash: once two splits are closed, SIGKILL the rosbag recorder (no clean shutdown).  Every
    closed run_N.bag must open indexed with the rosbag API, together hold a contiguous prefix
    0..M-1 of what was published, and the rest must be the open split's (run_K.bag.active).
    `rosbag reindex` on a copy of that file shows how much of it comes back (printed figure).
  clean: SIGINT to record_run once the recorder has received everything: every split closed,
    nothing lost, run.yaml has `ended:`.
  disk full (root only: a 6 MB tmpfs): once a split is closed another writer fills the disk; the
    recorder ends at once (record_run exit 1), the closed splits hold everything before, in order.
Also the pairing rule of scripts/image_throttle, and run.yaml's keys.  Waits on conditions
(files, message counts), never on fixed sleeps.  Prints one summary line; exit 0 = pass.
"""

import glob
import importlib.machinery
import importlib.util
import os
import re
import shutil
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time
import xmlrpc.client

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
RECORD_RUN = os.path.join(REPO, "scripts", "record_run")
TOPIC = "/record_test/bytes"
PAYLOAD = 50 * 1024  # bytes per message; 20 Hz = ~1 MB/s
RATE = 20.0
RUN_KEYS = ("started", "git_revision", "git_dirty", "host", "launch", "scenario", "path_file",
            "configs", "notes", "topics", "images", "image_rate", "split_size_mb")


class Failure(Exception):
    pass


def check(cond, text):
    if not cond:
        raise Failure(text)


def wait_for(cond, timeout, what):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = cond()
        if value:
            return value
        time.sleep(0.05)
    raise Failure("timed out after %.0f s waiting for %s" % (timeout, what))


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def children(pid):
    """PIDs whose parent is pid (from /proc)."""
    out = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open("/proc/%s/stat" % entry) as f:
                    fields = f.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                out.append(int(entry))
    return out


class Publisher:
    """Publishes UInt8MultiArray messages: 8-byte sequence number + random bytes, at RATE."""

    def __init__(self):
        import rospy
        from std_msgs.msg import UInt8MultiArray
        self.rospy, self.msg_type = rospy, UInt8MultiArray
        self.pub = rospy.Publisher(TOPIC, UInt8MultiArray, queue_size=1000)
        self.sent = 0
        self.stop_flag = threading.Event()
        self.thread = None

    def start(self):
        self.sent = 0
        self.stop_flag.clear()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self):
        period = 1.0 / RATE
        next_t = time.monotonic()
        while not self.stop_flag.is_set():
            msg = self.msg_type()
            msg.data = struct.pack("<Q", self.sent) + os.urandom(PAYLOAD)
            self.pub.publish(msg)
            self.sent += 1
            next_t += period
            time.sleep(max(0.0, next_t - time.monotonic()))

    def stop(self):
        self.stop_flag.set()
        self.thread.join()
        return self.sent


def seqs(bag_path):
    import rosbag
    with rosbag.Bag(bag_path) as bag:  # raises on an unindexed bag
        return [struct.unpack_from("<Q", bytes(m.data))[0] for _, m, _ in bag.read_messages(topics=[TOPIC])]


def read_run_yaml(run):
    import yaml
    with open(os.path.join(run, "run.yaml")) as f:
        info = yaml.safe_load(f)
    check(isinstance(info, dict), "run.yaml is not a mapping")
    missing = [k for k in RUN_KEYS if k not in info]
    check(not missing, "run.yaml lacks %s" % ", ".join(missing))
    check(re.match(r"^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ$", str(info["started"])), "started is not ISO 8601 UTC")
    check(info["topics"] == [TOPIC], "run.yaml topics %s" % info["topics"])
    check(info["split_size_mb"] == 1 and info["images"] == "none", "run.yaml split_size_mb / images")
    check(info["notes"] == "test: it's \"quoted\"", "run.yaml notes %r" % info["notes"])
    check(info["launch"] == "test", "run.yaml launch")
    check(info["path_file"] == "path.path" and os.path.isfile(os.path.join(run, "path.path")), "path.path")
    for c in info["configs"]:
        check(c["file"] and os.path.isfile(os.path.join(run, c["file"])) and len(c["sha256"]) == 64,
              "config copy %s" % c)
    return info


def test_config(runs, min_free=None):
    """The shipped config/record.yaml with 64 KB chunks (1 MB splits hold ~16 of them, as a
    1024 MB split holds ~1300 of 768 KB), so that reindex has chunks to recover."""
    import yaml
    with open(os.path.join(REPO, "config", "record.yaml")) as f:
        cfg = yaml.safe_load(f)
    cfg["chunksize_kb"] = 64
    if min_free:
        cfg["min_free_space"] = min_free
    path = os.path.join(runs, "record_test.yaml")
    with open(path, "w") as f:
        yaml.safe_dump(cfg, f)
    return path


STARTED = []  # record_run processes, stopped at the end whatever happened


def stop_all():
    """SIGINT to every record_run still running (it stops its recorder); SIGKILL if it hangs
    (the kernel then sends its recorder SIGINT: PR_SET_PDEATHSIG)."""
    for proc in STARTED:
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
            try:
                proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()


def start_recorder(runs, name, min_free=None, runs_dir=None):
    """record_run with its log and config in runs, its run directories in runs_dir (default
    runs/name)."""
    runs_dir = runs_dir or os.path.join(runs, name)
    log = open(os.path.join(runs, name + ".log"), "w")
    proc = subprocess.Popen(
        [RECORD_RUN, "--runs-dir", runs_dir, "--images", "none", "--split-size", "1",
         "--config", test_config(runs, min_free),
         "--topics", TOPIC, "--launch", "test", "--notes", "test: it's \"quoted\"",
         "--configs", os.path.join(REPO, "config", "navigation.yaml"), "__name:=record_" + name],
        stdout=log, stderr=subprocess.STDOUT)
    STARTED.append(proc)
    latest = os.path.join(runs_dir, "latest")
    wait_for(lambda: os.path.isfile(os.path.join(latest, "run.yaml")), 20, "run.yaml of " + name)
    run = os.path.realpath(latest)
    recorder = wait_for(lambda: children(proc.pid), 20, "the rosbag recorder process")[0]
    return proc, run, recorder


def received_count(node):
    """Messages of TOPIC the recorder node has received (its getBusStats), or None."""
    import rosgraph
    try:
        uri = rosgraph.Master("/record_test").lookupNode(node)
        reply = xmlrpc.client.ServerProxy(uri).getBusStats("/record_test")
        # roscpp answers [publications, subscriptions, ...]; the slave API says [code, text, stats]
        stats = reply[2] if isinstance(reply[0], int) else reply
        return sum(c[2] for topic, conns in stats[1] if topic == TOPIC for c in conns)
    except Exception:
        return None


def connected(pub, node):
    """Our publisher has an established connection to the recorder node."""
    return node in [c.endpoint_id for c in list(pub.pub.impl.connections)]


def crash_case(runs, pub):
    name = "crash"
    proc, run, recorder = start_recorder(runs, name)
    wait_for(lambda: connected(pub, "/record_" + name), 20, "the recorder's subscription")
    pub.start()
    # two closed splits and a third (open) one half full (chunks of 64 KB, splits of ~1.1 MB)
    wait_for(lambda: os.path.isfile(os.path.join(run, "run_1.bag")) and
             os.path.isfile(os.path.join(run, "run_2.bag.active")) and
             os.path.getsize(os.path.join(run, "run_2.bag.active")) > 500000, 40,
             "two closed splits and a half-full third")
    os.kill(recorder, signal.SIGKILL)
    sent = pub.stop()
    rc = proc.wait(timeout=20)
    check(rc == 1, "record_run exit %s after its recorder was killed (expected 1)" % rc)
    closed = sorted(glob.glob(os.path.join(run, "run_*.bag")),
                    key=lambda p: int(re.search(r"run_(\d+)\.bag$", p).group(1)))
    active = glob.glob(os.path.join(run, "*.active"))
    check(len(closed) >= 2, "closed splits: %d" % len(closed))
    # the open split (none if the kill met a split boundary)
    check(active in ([], [os.path.join(run, "run_%d.bag.active" % len(closed))]),
          "open splits: %s" % active)
    got = []
    for bag in closed:
        try:
            got += seqs(bag)
        except Exception as e:
            raise Failure("closed split %s does not open: %s" % (os.path.basename(bag), e))
    check(got == list(range(len(got))), "the closed splits are not a contiguous prefix 0..M-1")
    check(0 < len(got) < sent, "closed splits hold %d of %d sent" % (len(got), sent))
    info = read_run_yaml(run)
    check("ended" in info and info.get("recorder_exit") == "SIGKILL", "run.yaml ended / recorder_exit SIGKILL")
    # what the open split still holds, after `rosbag reindex` on a copy
    copy = os.path.join(runs, "lost.bag")
    recovered = []
    if active:
        shutil.copyfile(active[0], copy)
        r = subprocess.run(["rosbag", "reindex", copy], stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL)
    if active and r.returncode == 0:
        try:
            recovered = seqs(copy)
        except Exception:
            recovered = []
    lost = sent - len(got)
    contiguous = recovered == list(range(len(got), len(got) + len(recovered)))
    print("crash: the %d closed splits hold messages 0..%d of %d sent (contiguous); the %d after "
          "them were in the open split or unsent to the recorder, of which rosbag reindex of the "
          "open split recovers %d (%.0f%%%s: all but its unfinished 64 KB chunk)"
          % (len(closed), len(got) - 1, sent, lost, len(recovered), 100.0 * len(recovered) / lost,
             "" if contiguous else ", NOT contiguous"))
    return len(closed), lost, len(recovered)


def clean_case(runs, pub):
    name = "clean"
    proc, run, recorder = start_recorder(runs, name)
    wait_for(lambda: connected(pub, "/record_" + name), 20, "the recorder's subscription")
    pub.start()
    wait_for(lambda: os.path.isfile(os.path.join(run, "run_1.bag")), 40, "two splits")
    sent = pub.stop()
    wait_for(lambda: received_count("/record_" + name) == sent, 20, "the recorder to receive all %d messages" % sent)
    proc.send_signal(signal.SIGINT)
    rc = proc.wait(timeout=30)
    check(rc == 0, "record_run exit %s after SIGINT (expected 0)" % rc)
    check(not glob.glob(os.path.join(run, "*.active")), "an open split after SIGINT")
    closed = sorted(glob.glob(os.path.join(run, "run_*.bag")),
                    key=lambda p: int(re.search(r"run_(\d+)\.bag$", p).group(1)))
    got = []
    for bag in closed:
        got += seqs(bag)
    check(got == list(range(sent)), "clean stop: %d of %d messages, in order: %s"
          % (len(got), sent, got == sorted(got)))
    info = read_run_yaml(run)
    check("ended" in info and info.get("recorder_exit") == 0, "run.yaml ended / recorder_exit 0")
    print("clean: SIGINT closed all %d splits, %d of %d messages, ended %s"
          % (len(closed), len(got), sent, info["ended"]))
    return len(closed)


def disk_full_case(tmp, pub):
    """The disk fills under the recorder (a 6 MB tmpfs, another writer takes the rest once the
    first split is closed): the closed splits open with everything up to the fault, in order;
    record_run ends with exit 1 (the recorder died or stopped writing) and nothing hangs.
    Needs root (mount); skipped otherwise."""
    name = "full"
    mnt = os.path.join(tmp, "full_disk")
    os.makedirs(mnt)
    if os.geteuid() != 0 or subprocess.run(["mount", "-t", "tmpfs", "-o", "size=6m", "tmpfs", mnt],
                                           stderr=subprocess.DEVNULL).returncode != 0:
        print("disk full: SKIPPED (no tmpfs mount: needs root)")
        return None
    try:
        proc, run, recorder = start_recorder(tmp, name, min_free="64k", runs_dir=mnt)
        wait_for(lambda: connected(pub, "/record_" + name), 20, "the recorder's subscription")
        pub.start()
        wait_for(lambda: os.path.isfile(os.path.join(run, "run_1.bag")), 40, "the first closed split")
        # another writer fills the disk (an RLIMIT-free dd: ENOSPC ends it)
        subprocess.run(["dd", "if=/dev/zero", "of=" + os.path.join(mnt, "filler"), "bs=64k"],
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        t_full = time.monotonic()
        sent_at_full = pub.sent
        ended = None
        try:
            proc.wait(timeout=30)
            ended = time.monotonic() - t_full
        except subprocess.TimeoutExpired:
            pass
        sent = pub.stop()
        if ended is None:  # still running 30 s after the disk filled: stop it (it must obey)
            proc.send_signal(signal.SIGINT)
            proc.wait(timeout=30)
        rc = proc.returncode
        check(ended is not None and rc == 1, "record_run %s after the disk filled (expected: exit 1 at once)"
              % ("exit %s" % rc if ended is not None else "still running 30 s"))
        closed = sorted(glob.glob(os.path.join(run, "run_*.bag")),
                        key=lambda p: int(re.search(r"run_(\d+)\.bag$", p).group(1)))
        check(closed, "no closed split survived the full disk")
        got = []
        for bag in closed:
            try:
                got += seqs(bag)
            except Exception as e:
                raise Failure("closed split %s does not open after the disk filled: %s" % (os.path.basename(bag), e))
        check(got == list(range(len(got))), "the closed splits are not a contiguous prefix 0..M-1")
        active = glob.glob(os.path.join(run, "*.active"))
        print("disk full: recorder %s %s after the disk filled (record_run exit %s); %d closed split(s) "
              "hold messages 0..%d in order (%d sent before the disk filled, %d in all); open split: %s"
              % ("ended" if ended is not None else "still running, stopped by SIGINT",
                 "%.1f s" % ended if ended is not None else "30 s", rc, len(closed), len(got) - 1,
                 sent_at_full, sent, os.path.basename(active[0]) if active else "none"))
        return len(closed), len(got), sent_at_full
    finally:
        stop_all()
        subprocess.run(["umount", "-l", mnt])


def throttle_case():
    """scripts/image_throttle's rule: one pair per period, the same stamps on both sides."""
    sys.dont_write_bytecode = True  # no scripts/__pycache__
    loader = importlib.machinery.SourceFileLoader("image_throttle", os.path.join(REPO, "scripts", "image_throttle"))
    spec = importlib.util.spec_from_loader("image_throttle", loader)
    mod = importlib.util.module_from_spec(spec)
    loader.exec_module(mod)
    t = mod.PairThrottle(2.0)
    stamps = [1000000000 * 100 + i * 100000000 for i in range(40)]  # 10 Hz for 4 s
    kept = {"left": [], "right": []}
    for i, s in enumerate(stamps):
        # right lags left by 3 frames and loses the frame at 101.0 s (a period's first)
        if t.keep("left", s):
            kept["left"].append(s)
        if i >= 3 and stamps[i - 3] != 101000000000 and t.keep("right", stamps[i - 3]):
            kept["right"].append(stamps[i - 3])
    expected = [s for s in stamps if (s // 100000000) % 5 == 0]  # 100.0, 100.5, ...
    check(kept["left"] == expected, "throttle left kept %s" % kept["left"])
    check(kept["right"] == [s for s in expected if s != 101000000000],
          "throttle right kept %s" % kept["right"])
    raw = struct.pack("<3I", 7, 100, 500000000) + b"frame"
    check(mod.stamp_ns(raw) == 100500000000, "stamp of a serialised header")


def main():
    env_ok = os.path.isfile(RECORD_RUN) and os.access(RECORD_RUN, os.X_OK)
    if not env_ok:
        print("test_record: FAILED (%s is not executable)" % RECORD_RUN)
        return 1
    started = time.monotonic()
    tmp = tempfile.mkdtemp(prefix="test_record_")
    port = free_port()
    os.environ["ROS_MASTER_URI"] = "http://localhost:%d" % port
    os.environ["ROS_HOME"] = os.path.join(tmp, "ros_home")
    core = subprocess.Popen(["roscore", "-p", str(port)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        import rosgraph
        wait_for(lambda: rosgraph.is_master_online(), 30, "roscore")
        throttle_case()
        import rospy
        rospy.init_node("record_test", disable_signals=True)
        pub = Publisher()
        splits, lost, recovered = crash_case(tmp, pub)
        clean_splits = clean_case(tmp, pub)
        full = disk_full_case(tmp, pub)
        print("test_record: PASS (crash: %d closed splits intact, only the open split lost (%d msgs, "
              "%d recovered by reindex); clean stop: %d splits, nothing lost; disk full: %s; %.0f s)"
              % (splits, lost, recovered, clean_splits,
                 "skipped (not root)" if full is None else "%d closed splits intact" % full[0],
                 time.monotonic() - started))
        return 0
    except Failure as e:
        print("test_record: FAILED: %s (logs in %s)" % (e, tmp))
        tmp = None
        return 1
    finally:
        stop_all()
        try:
            import rospy
            rospy.signal_shutdown("test done")
        except Exception:
            pass
        os.killpg(core.pid, signal.SIGINT)
        try:
            core.wait(timeout=15)
        except subprocess.TimeoutExpired:
            os.killpg(core.pid, signal.SIGKILL)
        if tmp:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
