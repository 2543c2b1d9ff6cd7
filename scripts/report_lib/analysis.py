"""Harvest figures (state timeline, pick attempts, the paper's picking table, hand counts) and
health figures (topic rates and gaps, GPS fix quality, EKF rejections, link faults)."""

import csv
import io

PICK_STARTED, PICK_CONFIRMED, PICK_FAILED, BOLL_SKIPPED, FAULT, WARNING = 2, 3, 4, 5, 6, 8
LINK_STATES = {0: "DOWN", 1: "CONNECTING", 2: "UP", 3: "STALE"}
DRIVE_FAULTS = {1: "ESTOP", 2: "WATCHDOG", 4: "ARTICULATION_SENSOR", 8: "ARTICULATION_STALL",
                16: "ENCODER", 32: "LINK", 64: "BAD_COMMAND"}
MANIP_FAULTS = {1: "ESTOP", 2: "WATCHDOG", 4: "LIMIT", 8: "NOT_HOMED", 16: "HOMING_FAILED",
                32: "LINK", 64: "BAD_COMMAND"}
FIX_STATUS = {-1: "no fix", 0: "fix", 1: "SBAS / float", 2: "GBAS / RTK fixed"}


class CountsError(Exception):
    """A hand-count file that cannot be read; the message names the file and line."""


# ----------------------------------------------------------------------------------- harvest
def state_timeline(states, t_end):
    """[(start, end, state)] of each run of equal /harvest/state states."""
    spans = []
    for s in states:
        if not spans or spans[-1][2] != s["state"]:
            if spans:
                spans[-1][1] = s["t"]
            spans.append([s["t"], s["t"], s["state"]])
    if spans:
        spans[-1][1] = max(spans[-1][1], t_end)
    return [tuple(x) for x in spans]


def failure_kind(text):
    for key in ("retry", "given up", "dropped", "uncertain", "seen again"):
        if key in text:
            return key
    return "failed"


def pick_attempts(events):
    """Every PICK_STARTED with the next PICK_CONFIRMED / PICK_FAILED of the same boll_id."""
    attempts, open_by_id = [], {}
    for e in events:
        if e["type"] == PICK_STARTED:
            prev = open_by_id.pop(e["boll_id"], None)
            if prev is not None:
                prev["outcome"] = "no outcome (attempted again)"
            a = {"boll_id": e["boll_id"], "start": e["t"], "end": None, "duration": None,
                 "outcome": "no outcome", "detail": e["text"], "outcome_text": ""}
            attempts.append(a)
            open_by_id[e["boll_id"]] = a
        elif e["type"] in (PICK_CONFIRMED, PICK_FAILED) and e["boll_id"] in open_by_id:
            a = open_by_id.pop(e["boll_id"])
            a["end"] = e["t"]
            a["duration"] = e["t"] - a["start"]
            a["outcome"] = "picked" if e["type"] == PICK_CONFIRMED else failure_kind(e["text"])
            a["outcome_text"] = e["text"]
    for k, a in enumerate(attempts):
        a["attempt"] = k + 1
    return attempts


def other_events(events):
    """BOLL_SKIPPED, WARNING and FAULT events, and outcomes that belong to no attempt."""
    keep = (BOLL_SKIPPED, WARNING, FAULT)
    return [e for e in events if e["type"] in keep]


# BollTruth states (msg/BollTruth.msg)
TRUTH_OPEN, TRUTH_PICKED, TRUTH_REACHED, TRUTH_DROPPED = 1, 2, 3, 4


def counts_from_truth(truth_bolls):
    """The simulator's truth as a hand count (a simulated run without counts.csv): present = open
    in the first /ground_truth/bolls, picked / reached = of those, picked / touched (picked,
    reached or knocked off) in the last one, as eval::pickingTable counts them; None without it."""
    if not truth_bolls:
        return None
    first, last = truth_bolls[0][1], truth_bolls[-1][1]
    present = [i for i, st in first.items() if st == TRUTH_OPEN]
    picked = sum(1 for i in present if last.get(i) == TRUTH_PICKED)
    reached = sum(1 for i in present if last.get(i) in (TRUTH_PICKED, TRUTH_REACHED, TRUTH_DROPPED))
    n = len(present)
    return {"file": "simulator truth (/ground_truth/bolls)", "rows": [{"row": "all", "present": n,
            "picked": picked, "reached": reached}], "present": n, "picked": picked, "reached": reached,
            "asr": picked / n if n else None, "mrr": reached / n if n else None, "mrr_rows": "all"}


def read_counts(file):
    """counts.csv -> {"rows": [...], present, picked, reached, asr, mrr}; CountsError on bad input."""
    try:
        with open(file, encoding="utf-8", errors="replace") as f:
            text = f.read()
    except OSError as e:
        raise CountsError("%s: cannot open hand-count file (%s)" % (file, e.strerror or e))
    rows, header = [], None
    for line_no, line in enumerate(text.splitlines(), 1):
        s = line.strip()
        if not s or s.startswith("#"):
            continue
        fields = [x.strip() for x in next(csv.reader(io.StringIO(s)))]
        if header is None:
            if [x.lower() for x in fields] != ["row", "present", "picked", "reached"]:
                raise CountsError("%s:%d: expected the header 'row,present,picked,reached'"
                                  % (file, line_no))
            header = fields
            continue
        if len(fields) != 4:
            raise CountsError("%s:%d: %d fields, expected 4 (row,present,picked,reached)"
                              % (file, line_no, len(fields)))
        row = fields[0]
        if row != "all" and not (row.isdigit() and int(row) >= 1):
            raise CountsError("%s:%d: row '%s' is not a row number from 1 or 'all'"
                              % (file, line_no, row))
        values = []
        for name, v, optional in (("present", fields[1], False), ("picked", fields[2], False),
                                  ("reached", fields[3], True)):
            if v == "" and optional:
                values.append(None)
                continue
            if not v.isdigit():
                raise CountsError("%s:%d: %s '%s' is not a count (a non-negative integer)"
                                  % (file, line_no, name, v))
            values.append(int(v))
        present, picked, reached = values
        if picked > present or (reached is not None and reached > present):
            raise CountsError("%s:%d: picked and reached cannot exceed present (%d)"
                              % (file, line_no, present))
        rows.append({"row": row, "present": present, "picked": picked, "reached": reached})
    if header is None:
        raise CountsError("%s: no header 'row,present,picked,reached'" % file)
    if not rows:
        raise CountsError("%s: no count lines" % file)
    if any(r["row"] == "all" for r in rows) and len(rows) > 1:
        raise CountsError("%s: a row 'all' line with other lines: give either per-row lines or "
                          "one 'all' line" % file)
    present = sum(r["present"] for r in rows)
    picked = sum(r["picked"] for r in rows)
    with_reached = [r for r in rows if r["reached"] is not None]
    reached = sum(r["reached"] for r in with_reached) if with_reached else None
    reached_present = sum(r["present"] for r in with_reached)
    return {"file": file, "rows": rows, "present": present, "picked": picked, "reached": reached,
            "asr": picked / present if present else None,
            "mrr": reached / reached_present if with_reached and reached_present else None,
            "mrr_rows": "all" if len(with_reached) == len(rows) else
                        ",".join(r["row"] for r in with_reached)}


def harvest_time(states):
    """Harvest time [s] in bag time: from the start command (the last /harvest/state before
    `running` first turned true) to the end (the first state with `running` false after it was
    last true; else the last state).  In lock-step this is scripts/evaluate harvest's harvest time
    (HarvestState.elapsed starts one update later and stops one update earlier)."""
    runs = [k for k, s in enumerate(states) if s["running"]]
    if not runs:
        return None
    start = states[max(runs[0] - 1, 0)]["t"]
    end = states[min(runs[-1] + 1, len(states) - 1)]["t"]
    return end - start


def picking(states, hand):
    """The picking table: the machine's counts from the last /harvest/state, the hand count."""
    if not states:
        return None
    last = states[-1]
    machine = {k: last[k] for k in ("detected", "attempted", "picked", "failed", "dropped",
                                    "uncertain", "distance", "elapsed")}
    for k in ("detected", "attempted", "picked", "failed", "dropped", "uncertain"):
        machine["bolls_" + k] = last[k]  # the same, by the HarvestState field names
    machine["final_state"] = last["state"]
    machine["fault"] = last["fault"]
    out = {"machine": machine, "hand": None, "count_error": None, "count_error_percent": None}
    out["seconds_per_boll_machine"] = (last["elapsed"] / last["picked"] if last["picked"]
                                       else None)
    duration = harvest_time(states)
    out["harvest_time"] = duration
    basis = machine["picked"]
    if hand is not None:
        out["hand"] = {k: hand[k] for k in ("present", "picked", "reached", "asr", "mrr",
                                            "mrr_rows", "rows", "file")}
        basis = hand["picked"]
        diff = abs(machine["picked"] - hand["picked"])
        # as scripts/evaluate harvest: |machine - picked| / picked (1 when nothing was picked)
        out["count_error"] = (diff / hand["picked"] if hand["picked"] > 0
                              else (1.0 if diff > 0 else 0.0))
        out["count_error_percent"] = 100.0 * out["count_error"]
    out["seconds_per_boll"] = duration / basis if basis and duration is not None else None
    out["seconds_per_boll_basis"] = "hand" if hand is not None else "machine"
    return out


def format_picking(p):
    """The picking table as text (the paper's Table 3 rows), like scripts/evaluate harvest."""
    if p is None:
        return "Picking: no /harvest/state in the bag\n"
    m, h = p["machine"], p["hand"]
    lines = ["Picking (the paper's layout; paper tests: 22 Nov 2019 / 2 Dec 2019)",
             "  %-34s %10s %10s %10s %10s" % ("", "machine", "hand", "22 Nov", "2 Dec")]

    def row(name, machine, hand, a="-", b="-"):
        lines.append("  %-34s %10s %10s %10s %10s" % (name, machine, hand, a, b))

    def pct(v):
        return "-" if v is None else "%.1f" % (100.0 * v)

    def num(v, fmt="%d"):
        return "-" if v is None else fmt % v

    row("bolls present", "-", num(h and h["present"]), "84", "115")
    row("bolls picked", m["picked"], num(h and h["picked"]), "67", "89")
    row("bolls reached (attempted)", m["attempted"], num(h and h["reached"]))
    row("ASR (picked / present) [%]", "-", pct(h and h["asr"]), "80", "77")
    row("MRR (reached / present) [%]", "-", pct(h and h["mrr"]), "94", "96")
    row("machine count error [%]", "-", num(p["count_error_percent"], "%.1f"))
    row("bolls detected", m["detected"], "-")
    row("bolls failed (given up)", m["failed"], "-")
    row("bolls dropped", m["dropped"], "-")
    row("bolls uncertain", m["uncertain"], "-")
    row("distance travelled (machine) [m]", "%.2f" % m["distance"], "-", "5.3", "5.3")
    row("harvest time [s]", num(p["harvest_time"], "%.1f"), "-")
    row("elapsed (the machine's own) [s]", "%.1f" % m["elapsed"], "-")
    row("time per picked boll [s] (%s)" % p["seconds_per_boll_basis"],
        num(p["seconds_per_boll"], "%.2f"), "-")
    lines.append("  final state: %s%s" % (m["final_state"], ("  fault: " + m["fault"])
                                          if m["fault"] else ""))
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------------------------ health
def topic_health(topic_times):
    """topic -> {type, count, rate, largest_gap, gap_at, first, last} (bag time)."""
    out = {}
    for topic, (msg_type, times) in sorted(topic_times.items()):
        times = sorted(times)
        n = len(times)
        span = times[-1] - times[0] if n > 1 else 0.0
        gap, gap_at = 0.0, None
        for a, b in zip(times, times[1:]):
            if b - a > gap:
                gap, gap_at = b - a, a
        out[topic] = {"type": msg_type, "count": n, "rate": (n - 1) / span if span > 0 else None,
                      "largest_gap": gap if n > 1 else None, "gap_at": gap_at,
                      "first": times[0] if n else None, "last": times[-1] if n else None}
    return out


def gps_quality(fixes):
    """Share of /gps/fix messages of each status."""
    if not fixes:
        return None
    counts = {}
    for _, s in fixes:
        counts[s] = counts.get(s, 0) + 1
    return {FIX_STATUS.get(s, str(s)): {"status": s, "count": c, "share": c / len(fixes)}
            for s, c in sorted(counts.items())}


def ekf_rejections(diags):
    """Last figures of each localization sensor status (accepted, rejected, by reason)."""
    last = {}
    for d in diags:
        last[d["name"]] = d
    out = {}
    for name, d in sorted(last.items()):
        v = d["values"]
        out[name] = {"accepted": _int(v.get("accepted")), "rejected": _int(v.get("rejected")),
                     "reasons": {k[len("rejected: "):]: _int(x) for k, x in v.items()
                                 if k.startswith("rejected: ") and _int(x)},
                     "last_reason": v.get("last reason", ""), "timed_out": v.get("timed out", "")}
    return out


def _int(text):
    try:
        return int(float(text))
    except (TypeError, ValueError):
        return None


def link_faults(statuses, names):
    """Fault bits and link state of a bridge's status stream."""
    if not statuses:
        return None
    bits = {}
    for s in statuses:
        for bit, name in names.items():
            if s["faults"] & bit:
                b = bits.setdefault(name, {"messages": 0, "first": s["t"], "last": s["t"]})
                b["messages"] += 1
                b["last"] = s["t"]
    not_up = sum(1 for s in statuses if s["link"]["state"] != 2)
    last = statuses[-1]["link"]
    return {"messages": len(statuses), "fault_bits": bits, "link_not_up_messages": not_up,
            "frame_errors": last["frame_errors"], "reconnects": last["reconnects"],
            "last_link_state": LINK_STATES.get(last["state"], str(last["state"]))}
