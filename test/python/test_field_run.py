#!/usr/bin/python3
"""The field-day loop on a short simulated run (issue 14): record, replay, report.

1. `scripts/evaluate harvest --record DIR` harvests 1.5 m of the picking row in lock-step
   (renderer truth boxes for speed, the rover started 6 cm off the path so that Table 2 is not
   all zeros) and writes it as a field run directory;
2. `scripts/replay DIR --stack localization` re-runs the dual EKF on the recorded sensors, twice:
   the two output bags must be identical byte for byte;
3. `scripts/report DIR` must give the evaluation's own Table 2 (true pose) and picking table
   (hand counts = the simulator's truth) to the printed precision, and the report of the
   replayed bag must have a fused-pose Table 2;
4. a truncated copy of the bag must give the clear error (file and offset), no traceback.
Prints one line per step; exit 0 = pass.
"""
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
failures = []


def check(ok, what):
    print(("ok    " if ok else "FAIL  ") + what)
    if not ok:
        failures.append(what)


def run(args, **kw):
    p = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kw)
    return p.returncode, p.stdout


def sha(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def main():
    tmp = tempfile.mkdtemp(prefix="field_run_")
    try:
        run_dir = os.path.join(tmp, "run")
        eval_json = os.path.join(tmp, "evaluate.json")
        rc, out = run([os.path.join(REPO, "scripts/evaluate"), "harvest", "--truth-detections",
                       "--set", "scenario/field/row_length=1.5",
                       "--set", "scenario/start_pose=[-1.0, 0.06, 0.02]",
                       "--record", run_dir, "--json", eval_json])
        check(rc == 0, "evaluate harvest --record finished (rc %d)" % rc)
        if rc != 0:
            print(out[-3000:])
            return
        ev = json.load(open(eval_json))
        bag = os.path.join(run_dir, "run_0.bag")
        check(os.path.isfile(bag) and os.path.isfile(os.path.join(run_dir, "run.yaml")),
              "run directory has run.yaml and run_0.bag")

        # --- replay, twice: identical output
        outs = []
        for k in range(2):
            o = os.path.join(tmp, "replayed_%d.bag" % k)
            rc, text = run([os.path.join(REPO, "scripts/replay"), bag, "--stack", "localization", "--out", o])
            check(rc == 0, "replay %d (rc %d)" % (k, rc))
            if rc != 0:
                print(text[-2000:])
                return
            outs.append(o)
        check(sha(outs[0]) == sha(outs[1]), "two replays give byte-identical bags")

        # --- report of the recorded run against the evaluation's figures
        rep = os.path.join(tmp, "report")
        rc, text = run([os.path.join(REPO, "scripts/report"), run_dir, "--out", rep])
        check(rc == 0, "report of the run directory (rc %d)" % rc)
        if rc != 0:
            print(text[-3000:])
            return
        rj = json.load(open(os.path.join(rep, "report.json")))
        truth = {r["label"]: r for r in rj["table2"].get("truth", [])}
        for seg in ev["navigation"]:
            got = truth.get(seg["label"])
            if got is None:
                check(False, "report has the truth Table 2 column %s" % seg["label"])
                continue
            same = all(round(got[k], 3) == round(seg[k], 3) for k in ("mean", "median", "std", "min", "max"))
            check(same and got["count"] == seg["count"],
                  "Table 2 %s: report mean %.3f max %.3f n %d, evaluation mean %.3f max %.3f n %d"
                  % (seg["label"], got["mean"], got["max"], got["count"], seg["mean"], seg["max"], seg["count"]))
        pk = rj["picking"]
        hand = pk.get("hand") or {}
        check(hand.get("present") == ev["bolls_present"] and hand.get("picked") == ev["bolls_picked"],
              "hand counts: present %s picked %s (evaluation %d / %d)"
              % (hand.get("present"), hand.get("picked"), ev["bolls_present"], ev["bolls_picked"]))
        check(round(100 * hand.get("asr", -1), 1) == round(100 * ev["asr"], 1)
              and round(100 * hand.get("mrr", -1), 1) == round(100 * ev["mrr"], 1),
              "ASR %.1f %% MRR %.1f %% (evaluation %.1f %% / %.1f %%)"
              % (100 * hand.get("asr", -1), 100 * hand.get("mrr", -1), 100 * ev["asr"], 100 * ev["mrr"]))
        check(pk["machine"].get("bolls_picked") == ev["machine_picked"],
              "machine count %s (evaluation %d)" % (pk["machine"].get("bolls_picked"), ev["machine_picked"]))
        spb = pk.get("seconds_per_boll")
        check(spb is not None and round(spb, 2) == round(ev["seconds_per_boll"], 2),
              "s per picked boll %s (evaluation %.2f)" % (spb, ev["seconds_per_boll"]))

        # --- without counts.csv a simulated run's truth (/ground_truth/bolls) is the hand count
        os.remove(os.path.join(run_dir, "counts.csv"))
        rep3 = os.path.join(tmp, "report_truth")
        rc, text = run([os.path.join(REPO, "scripts/report"), run_dir, "--out", rep3])
        h3 = (json.load(open(os.path.join(rep3, "report.json")))["picking"].get("hand") or {}) if rc == 0 else {}
        check(rc == 0 and h3.get("present") == ev["bolls_present"] and h3.get("picked") == ev["bolls_picked"]
              and round(100 * h3.get("mrr", -1), 1) == round(100 * ev["mrr"], 1),
              "no counts.csv: the simulator's truth as the hand count (present %s, picked %s)"
              % (h3.get("present"), h3.get("picked")))

        # --- the replayed bag has the fused pose: its report has a fused Table 2
        rep2 = os.path.join(tmp, "report_replayed")
        rc, text = run([os.path.join(REPO, "scripts/report"), outs[0], "--path",
                        os.path.join(run_dir, "path.path"), "--out", rep2])
        fused = json.load(open(os.path.join(rep2, "report.json")))["table2"].get("fused", []) if rc == 0 else []
        check(rc == 0 and len(fused) > 0 and fused[0]["count"] > 0,
              "report of the replayed bag has a fused-pose Table 2 (%s)"
              % (("overall mean %.3f m, max %.3f m" % (fused[0]["mean"], fused[0]["max"])) if fused else text[-500:]))

        # --- a truncated copy gives the clear error
        cut_dir = os.path.join(tmp, "cut")
        os.makedirs(cut_dir)
        cut = os.path.join(cut_dir, "run_0.bag")
        with open(bag, "rb") as f:
            data = f.read()
        with open(cut, "wb") as f:
            f.write(data[: len(data) // 2])
        shutil.copy(os.path.join(run_dir, "run.yaml"), cut_dir)
        rc, text = run([os.path.join(REPO, "scripts/report"), cut, "--out", os.path.join(tmp, "report_cut")])
        check(rc == 2 and "run_0.bag" in text and "offset" in text and "Traceback" not in text,
              "truncated bag: exit %d, %s" % (rc, text.strip().splitlines()[-1] if text.strip() else "no output"))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
    print("field run: %s" % ("PASS" if not failures else "FAIL (%d)" % len(failures)))
    sys.exit(1 if failures else 0)
