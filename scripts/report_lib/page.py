"""The report's files: index.html (self-contained, PNGs as data URIs), the CSV tables and
report.json."""

import base64
import csv
import html
import json
import math
import os

from .path_error import PAPER_TABLE2, column_title

CSS = """
body{font-family:sans-serif;margin:24px;max-width:1240px;color:#222;background:#fff}
h1{font-size:22px}h2{font-size:18px;border-bottom:1px solid #ccc;padding-bottom:3px;margin-top:28px}
h3{font-size:15px}table{border-collapse:collapse;margin:8px 0;font-size:13px}
td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}th{background:#eef}
td.l,th.l{text-align:left}.note{color:#7a4b00;background:#fff6e0;padding:6px 10px;margin:6px 0}
img{max-width:100%;border:1px solid #ddd;margin:6px 0}pre{background:#f6f6f6;padding:8px;font-size:12px}
.ok{color:#176b17}.bad{color:#a01010}
"""


def clean(v):
    """JSON-safe: NaN / inf -> None, tuples -> lists."""
    if isinstance(v, float):
        return v if math.isfinite(v) else None
    if isinstance(v, dict):
        return {str(k): clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [clean(x) for x in v]
    return v


def fmt(v, spec="%.3f"):
    if v is None:
        return "-"
    if isinstance(v, float):
        return spec % v if math.isfinite(v) else "-"
    return str(v)


def esc(v):
    return html.escape(str(v))


def numeric(c):
    try:
        float(str(c).rstrip("%"))
        return True
    except ValueError:
        return str(c) in ("-", "")


def table(header, rows, left=1):
    """An HTML table; the first `left` columns and every text cell are left-aligned."""
    out = ["<table><tr>"]
    out += ['<th class="l">%s</th>' % esc(h) if i < left else "<th>%s</th>" % esc(h)
            for i, h in enumerate(header)]
    out.append("</tr>")
    for r in rows:
        out.append("<tr>" + "".join(('<td class="l">%s</td>' if i < left or not numeric(c)
                                     else "<td>%s</td>") % esc(c) for i, c in enumerate(r))
                   + "</tr>")
    out.append("</table>")
    return "".join(out)


def image(png, alt):
    if png is None:
        return ""
    return '<img alt="%s" src="data:image/png;base64,%s">' % (
        esc(alt), base64.b64encode(png).decode("ascii"))


def note(text):
    return '<p class="note">%s</p>' % esc(text)


def write_csv(file, header, rows):
    with open(file, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(header)
        for r in rows:
            w.writerow(["" if c is None else c for c in r])


def table2_html(r):
    parts = []
    if not r["table2"]:
        return note("no Table 2: " + r["table2_note"])
    if r["path"]["segments"] is False:
        parts.append(note("segments are unknown (the path came from /navigation/path, not from a "
                          "path file): overall only; give --path for rows and turns"))
    names = ["Mean", "Median", "Std Dev", "Minimum", "Maximum", "Samples"]
    keys = ["mean", "median", "std", "min", "max", "count"]
    for source, entries in r["table2"].items():
        parts.append("<h3>%s (%s)</h3>" % (esc(source), esc(r["sources"][source])))
        header = ["(metres)"] + [column_title(e["label"]) for e in entries] + \
            ["paper: " + column_title(p[0]) for p in PAPER_TABLE2]
        rows = []
        for k, (name, key) in enumerate(zip(names, keys)):
            paper = [fmt(p[k + 1]) for p in PAPER_TABLE2] if k < 5 else [""] * len(PAPER_TABLE2)
            rows.append([name] + [fmt(e[key]) for e in entries] + paper)
        parts.append(table(header, rows))
    return "".join(parts)


def picking_html(r):
    p = r["picking"]
    if p is None:
        return note("no picking table: /harvest/state is not in the bag")
    m, h = p["machine"], p["hand"]
    rows = [["bolls present (hand)", "-", fmt(h and h["present"])],
            ["bolls picked", m["picked"], fmt(h and h["picked"])],
            ["bolls reached / attempted", m["attempted"], fmt(h and h["reached"])],
            ["ASR = picked / present [%]", "-", fmt(100 * h["asr"], "%.1f")
             if h and h["asr"] is not None else "-"],
            ["MRR = reached / present [%]", "-", fmt(100 * h["mrr"], "%.1f")
             if h and h["mrr"] is not None else "-"],
            ["machine count error against the hand count [%]", "-",
             fmt(p["count_error_percent"], "%.1f")],
            ["bolls detected", m["detected"], "-"], ["bolls failed (given up)", m["failed"], "-"],
            ["bolls dropped", m["dropped"], "-"], ["bolls uncertain", m["uncertain"], "-"],
            ["distance travelled [m]", fmt(m["distance"], "%.2f"), "-"],
            ["harvest time: start command to end (bag time) [s]", fmt(p["harvest_time"], "%.1f"),
             "-"],
            ["elapsed, the machine's own (from its first running update) [s]",
             fmt(m["elapsed"], "%.1f"), "-"],
            ["seconds per picked boll (%s count)" % p["seconds_per_boll_basis"],
             fmt(p["seconds_per_boll"], "%.2f"), ""],
            ["final state", m["final_state"] + (" (fault: %s)" % m["fault"] if m["fault"] else ""),
             ""]]
    out = table(["", "machine (last /harvest/state)", "hand count"], rows)
    if h is None:
        out += note("no hand count (give --truth COUNTS.csv or put counts.csv in the run "
                    "directory): ASR, MRR and the count error need it")
    else:
        out += "<p>hand count: %s</p>" % esc(h["file"])
        out += table(["row", "present", "picked", "reached"],
                     [[x["row"], x["present"], x["picked"], fmt(x["reached"])] for x in h["rows"]])
    return out


def health_html(r):
    hl = r["health"]
    out = ["<h3>Topics (bag time)</h3>"]
    rows = [[t, v["type"], v["count"], fmt(v["rate"], "%.2f"), fmt(v["largest_gap"], "%.3f"),
             fmt(None if v["gap_at"] is None else v["gap_at"] - r["t0"], "%.2f")]
            for t, v in hl["topics"].items()]
    out.append(table(["topic", "type", "messages", "rate [Hz]", "largest gap [s]",
                      "gap starts at [s]"], rows, left=2))
    out.append("<h3>GPS fix quality</h3>")
    if hl["gps_fix"]:
        out.append(table(["status", "messages", "share [%]"],
                         [[k, v["count"], fmt(100 * v["share"], "%.1f")]
                          for k, v in hl["gps_fix"].items()]))
    else:
        out.append(note("/gps/fix is not in the bag"))
    out.append("<h3>EKF rejected messages (localization diagnostics)</h3>")
    if hl["ekf"]:
        out.append(table(["sensor status", "accepted", "rejected", "by reason", "last reason"],
                         [[k, fmt(v["accepted"]), fmt(v["rejected"]),
                           ", ".join("%s %d" % x for x in v["reasons"].items()) or "-",
                           v["last_reason"]] for k, v in hl["ekf"].items()], left=1))
    else:
        out.append(note("no localization status in /diagnostics (topic missing or the "
                        "localization node did not run)"))
    out.append("<h3>Link faults</h3>")
    for key, name in (("drive_link", "/drive/status"), ("manipulator_link", "/manipulator/status")):
        v = hl[key]
        if v is None:
            out.append(note("%s is not in the bag" % name))
            continue
        bits = ", ".join("%s (%d msgs, %.1f..%.1f s)" % (b, x["messages"], x["first"] - r["t0"],
                                                         x["last"] - r["t0"])
                         for b, x in v["fault_bits"].items()) or "none"
        out.append(table(["", "value"], [
            ["status messages", v["messages"]], ["fault bits seen", bits],
            ["messages with the link not UP", v["link_not_up_messages"]],
            ["frame errors (last)", v["frame_errors"]], ["reconnects (last)", v["reconnects"]],
            ["link state (last)", v["last_link_state"]]]))
        out[-1] = "<p>%s</p>" % esc(name) + out[-1]
    out.append("<h3>CPU of each node</h3><p>%s</p>" % esc(hl["cpu"]))
    return "".join(out)


def write_html(file, r, pngs):
    c = r["conditions"]
    parts = ["<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>cotton_rover run report"
             "</title><style>%s</style></head><body>" % CSS,
             "<h1>cotton_rover run report</h1>"]
    parts.append('<section id="conditions"><h2>Conditions</h2>')
    parts.append(table(["bag", "size [bytes]", "start (bag time)", "duration [s]", "messages"],
                       [[b["file"], b["size"], fmt(b["start"], "%.3f"), fmt(b["duration"], "%.1f"),
                         b["messages"]] for b in c["bags"]]))
    parts.append(table(["", ""], [["pose sources", ", ".join(
        "%s = %s" % (k, v) for k, v in r["sources"].items()) or "none"],
        ["taught path", r["path"]["source"] or "none"],
        ["acquire_heading [rad]", "%s (%s)" % (c["acquire_heading"], c["acquire_heading_from"])],
        ["hand count", c["counts_file"] or "none"]]))
    for w in c["warnings"]:
        parts.append(note("warning: " + w))
    if c["run_yaml"] is not None:
        parts.append("<details><summary>run.yaml (%d lines)</summary><pre>%s</pre></details>"
                     % (len(c["run_yaml_text"].splitlines()), esc(c["run_yaml_text"])))
    parts.append("</section>")
    parts.append('<section id="missing"><h2>Missing topics</h2>')
    if r["missing_detail"]:
        parts.append(table(["topic", "would have filled", "note"],
                           [[m["topic"], m["sections"], m["note"]] for m in r["missing_detail"]],
                           left=3))
    else:
        parts.append("<p class=\"ok\">every topic of the recorded set is present</p>")
    parts.append("</section>")
    parts.append('<section id="table2"><h2>Path error: the paper\'s Table 2</h2>'
                 "<p>Absolute path error [m] of base_link against the taught path (the closest "
                 "distance near the rover's progress, as eval::PathErrorTracker), only samples "
                 "between the path's start and end.</p>")
    parts.append(table2_html(r))
    parts.append(image(pngs.get("map"), "map of the taught path and the driven tracks"))
    parts.append(image(pngs.get("cross_track"), "path error along the path"))
    parts.append("</section>")
    parts.append('<section id="drive"><h2>Speed, articulation and commands</h2>')
    parts.append(image(pngs.get("drive"), "speed, articulation and commands") or
                 note("no /drive/status, /drive/command or /navigation/status in the bag"))
    parts.append("</section>")
    parts.append('<section id="harvest"><h2>Harvest</h2><h3>State timeline</h3>')
    parts.append(image(pngs.get("harvest"), "harvest state timeline") or
                 note("no /harvest/state in the bag"))
    parts.append('</section><section id="picking"><h2>Picking table</h2>')
    parts.append(picking_html(r))
    parts.append('</section><section id="attempts"><h2>Pick attempts</h2>')
    if r["events_present"]:
        parts.append(table(["#", "boll", "start [s]", "duration [s]", "outcome", "detail"],
                           [[a["attempt"], a["boll_id"], fmt(a["start"] - r["t0"], "%.2f"),
                             fmt(a["duration"], "%.2f"), a["outcome"], a["outcome_text"]]
                            for a in r["attempts"]], left=0))
        parts.append("<h3>Skipped bolls, warnings and faults</h3>")
        parts.append(table(["time [s]", "event", "boll", "text"],
                           [[fmt(e["t"] - r["t0"], "%.2f"), e["type_name"], e["boll_id"],
                             e["text"]] for e in r["other_events"]], left=0))
    else:
        parts.append(note("no /harvest/events in the bag"))
    parts.append('</section><section id="health"><h2>Health</h2>')
    parts.append(image(pngs.get("health"), "GPS fix, EKF rejections and link states"))
    parts.append(health_html(r))
    parts.append("</section></body></html>\n")
    with open(file, "w", encoding="utf-8") as f:
        f.write("".join(parts))


def write_all(out_dir, r, pngs):
    """Every output file; returns the path of index.html."""
    for name, png in pngs.items():
        if png is not None:
            with open(os.path.join(out_dir, name + ".png"), "wb") as f:
                f.write(png)
    write_csv(os.path.join(out_dir, "table2.csv"),
              ["source", "label", "count", "mean", "median", "std", "min", "max"],
              [[s, e["label"], e["count"], e["mean"], e["median"], e["std"], e["min"], e["max"]]
               for s, entries in r["table2"].items() for e in entries])
    p = r["picking"]
    rows = []
    if p is not None:
        m, h = p["machine"], p["hand"] or {}
        for k in ("detected", "attempted", "picked", "failed", "dropped", "uncertain",
                  "distance", "elapsed"):
            rows.append(["machine_" + k, m[k]])
        for k in ("present", "picked", "reached", "asr", "mrr"):
            rows.append(["hand_" + k, h.get(k)])
        for k in ("harvest_time", "seconds_per_boll", "seconds_per_boll_machine", "count_error",
                  "count_error_percent"):
            rows.append([k, p[k]])
    write_csv(os.path.join(out_dir, "picking.csv"), ["figure", "value"], rows)
    write_csv(os.path.join(out_dir, "attempts.csv"),
              ["attempt", "boll_id", "start_s", "end_s", "duration_s", "outcome", "text"],
              [[a["attempt"], a["boll_id"], a["start"] - r["t0"],
                None if a["end"] is None else a["end"] - r["t0"], a["duration"], a["outcome"],
                a["outcome_text"]] for a in r["attempts"]])
    write_csv(os.path.join(out_dir, "health.csv"),
              ["topic", "type", "count", "rate_hz", "largest_gap_s", "gap_at_s"],
              [[t, v["type"], v["count"], v["rate"], v["largest_gap"],
                None if v["gap_at"] is None else v["gap_at"] - r["t0"]]
               for t, v in r["health"]["topics"].items()])
    doc = {k: r[k] for k in ("table2", "picking", "attempts", "health", "missing_topics",
                             "missing_detail", "conditions", "timeline", "other_events", "path")}
    doc["conditions"] = {k: v for k, v in doc["conditions"].items() if k != "run_yaml_text"}
    with open(os.path.join(out_dir, "report.json"), "w", encoding="utf-8") as f:
        json.dump(clean(doc), f, indent=1, allow_nan=False, default=str)
    index = os.path.join(out_dir, "index.html")
    write_html(index, r, pngs)
    return index
