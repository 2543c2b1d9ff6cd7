"""scripts/report: the command line, the run's inputs and the order of the work.

Exit statuses: 0 report written; 1 bad command line or input (missing file, bad path file or
counts.csv, output not writable); 2 a corrupt, truncated or unindexed bag (the message names the
file and byte offset); 3 an unexpected internal error (one line, no traceback)."""

import argparse
import os
import sys

from . import analysis, bag_io, collect, path_error

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEFAULT_ACQUIRE_HEADING = 1.5708  # control::PurePursuitParams::acquire_heading


class InputError(Exception):
    """Bad command line or input file (exit 1)."""


class Parser(argparse.ArgumentParser):
    def error(self, message):
        raise InputError("%s (see scripts/report --help)" % message)


def parse_args(argv):
    p = Parser(prog="scripts/report", description=(
        "A self-contained HTML report of a field or simulated run (bags or a run directory): "
        "the paper's Table 2 for each pose source, the picking table, pick attempts, plots and "
        "health. No roscore needed. See docs/report.md."))
    p.add_argument("inputs", nargs="+", metavar="BAG_OR_RUN_DIR",
                   help="a run directory (run.yaml, run_N.bag, path.path, counts.csv) or bags")
    p.add_argument("--truth", metavar="COUNTS.csv", help="hand counts (default: the run "
                   "directory's counts.csv)")
    p.add_argument("--path", metavar="PATHFILE", help="the taught path file (default: the run "
                   "directory's path file, else /navigation/path from the bag)")
    p.add_argument("--acquire-heading", type=float, metavar="RAD",
                   help="heading tolerance of the first closest point (default: pursuit/"
                   "acquire_heading of the run's config/navigation.yaml, else the repository's)")
    p.add_argument("--out", required=True, metavar="DIR", help="output directory")
    return p.parse_args(argv)


def load_yaml(file):
    import yaml
    with open(file, encoding="utf-8", errors="replace") as f:
        text = f.read()
    try:
        return yaml.safe_load(text), text
    except yaml.YAMLError as e:
        return {"error": "not valid YAML: %s" % str(e).splitlines()[0]}, text


def acquire_heading(args, run_dir):
    if args.acquire_heading is not None:
        return args.acquire_heading, "--acquire-heading"
    candidates = ([os.path.join(run_dir, "config", "navigation.yaml")] if run_dir else []) + \
        [os.path.join(REPO, "config", "navigation.yaml")]
    for f in candidates:
        if os.path.isfile(f):
            try:
                doc, _ = load_yaml(f)
                v = float(doc["pursuit"]["acquire_heading"])
                return v, f
            except (KeyError, TypeError, ValueError, OSError):
                continue
    return DEFAULT_ACQUIRE_HEADING, "default"


def inputs(args):
    """(run_dir or None, bag files, run.yaml dict or None, run.yaml text)."""
    run_dir, bags = None, []
    for k, x in enumerate(args.inputs):
        if os.path.isdir(x):
            if k > 0:
                raise InputError("%s: a run directory must come first" % x)
            run_dir = x
            bags += bag_io.run_bags(x)
        elif os.path.exists(x):
            bags.append(x)
        else:
            raise InputError("%s: no such file or directory" % x)
    if not bags:
        raise InputError("no bag files%s" % (" in " + run_dir if run_dir else ""))
    run_yaml, text = None, ""
    if run_dir and os.path.isfile(os.path.join(run_dir, "run.yaml")):
        run_yaml, text = load_yaml(os.path.join(run_dir, "run.yaml"))
    return run_dir, bags, run_yaml, text


def taught_path(args, run_dir, run_yaml, col):
    """(Path or None, description)."""
    file = args.path
    if file is None and run_dir:
        name = (run_yaml or {}).get("path_file") if isinstance(run_yaml, dict) else None
        for cand in ([str(name)] if name else []) + ["path.path"]:
            if os.path.isfile(os.path.join(run_dir, cand)):
                file = os.path.join(run_dir, cand)
                break
    if file is not None:
        return path_error.load_path(file), file
    if col.nav_paths and len(col.nav_paths[0][1]) >= 2:
        pts = [(x, y, path_error.ROW, 0) for x, y in col.nav_paths[0][1]]
        more = " (the first of %d different ones)" % len(col.nav_paths) \
            if len(col.nav_paths) > 1 else ""
        return path_error.Path(pts, source="/navigation/path", segments_known=False), "/navigation/path" + more
    return None, ""


def read_bags(bags, col):
    """Open every bag first (a bad split stops the report before the slow part), then read."""
    opened, times = [], {}
    for f in bags:
        opened.append((f, bag_io.open_bag(f)))
    infos = []
    for f, bag in opened:
        try:
            tt = bag_io.topic_times(bag)
        except Exception as e:
            raise bag_io.diagnose(f, e) from None
        for topic, (typ, ts) in tt.items():
            times.setdefault(topic, (typ, []))[1].extend(ts)
        n = sum(len(ts) for _, ts in tt.values())
        start = min((ts[0] for _, ts in tt.values() if ts), default=None)
        end = max((ts[-1] for _, ts in tt.values() if ts), default=None)
        infos.append({"file": f, "size": os.path.getsize(f), "messages": n, "start": start,
                      "end": end, "duration": None if start is None else end - start})
        wanted = [t for t in col.topics() if t in tt]
        if wanted:
            bag_io.read_topics(bag, f, wanted, col.handlers, col.warnings)
        bag.close()
    return infos, times


def run(args):
    run_dir, bags, run_yaml, run_yaml_text = inputs(args)
    counts_file = args.truth or (os.path.join(run_dir, "counts.csv")
                                 if run_dir and os.path.isfile(os.path.join(run_dir, "counts.csv"))
                                 else None)
    hand = analysis.read_counts(counts_file) if counts_file else None
    heading, heading_from = acquire_heading(args, run_dir)
    try:
        os.makedirs(args.out, exist_ok=True)
    except OSError as e:
        raise InputError("%s: cannot create the output directory (%s)" % (args.out, e.strerror))

    col = collect.Collector()
    bag_infos, times = read_bags(bags, col)
    starts = [b["start"] for b in bag_infos if b["start"] is not None]
    t0 = min(starts) if starts else 0.0
    t_end = max([b["end"] for b in bag_infos if b["end"] is not None] + [t0])
    path, path_source = taught_path(args, run_dir, run_yaml, col)

    # Table 2 for each pose source present (every message a sample, in bag order).
    sources = {name: topic for name, topic in collect.POSE_SOURCES if col.poses[name]}
    table2, tracks = {}, {}
    note = ""
    if path is None:
        note = "no taught path (no path file and no /navigation/path in the bag)"
    elif not sources:
        note = "no pose source (/ground_truth/odom, /odometry/global, /odometry/gps) in the bag"
    else:
        for name in sources:
            kept, _ = path_error.table2_samples(path, col.poses[name], heading)
            table2[name] = path_error.segment_table(kept, path)
            tracks[name] = kept

    if hand is None:  # a simulated run: its truth is the hand count
        hand = analysis.counts_from_truth(col.truth_bolls)
        if hand is not None:
            counts_file = hand["file"]
    attempts = analysis.pick_attempts(col.events)
    picking = analysis.picking(col.harvest_state, hand)
    present = set(times)
    missing = []
    for topic in collect.RECORDED + sorted(collect.OPTIONAL) + sorted(collect.SECTIONS):
        if topic not in present and topic not in [m["topic"] for m in missing]:
            missing.append({"topic": topic, "sections": collect.SECTIONS.get(topic, "health only"),
                            "note": collect.OPTIONAL.get(topic, "")})
    r = {
        "t0": t0, "sources": sources, "table2": table2, "table2_note": note,
        "path": {"source": path_source, "segments": None if path is None else path.has_segments(),
                 "length": None if path is None else path.length(),
                 "points": 0 if path is None else len(path)},
        "picking": picking, "attempts": attempts, "events_present": "/harvest/events" in present,
        "other_events": analysis.other_events(col.events),
        "timeline": [{"start": a - t0, "end": b - t0, "state": s}
                     for a, b, s in analysis.state_timeline(col.harvest_state, t_end)],
        "health": {"topics": analysis.topic_health(times),
                   "gps_fix": analysis.gps_quality(col.gps_fix),
                   "ekf": analysis.ekf_rejections(col.diagnostics),
                   "drive_link": analysis.link_faults(col.drive_status, analysis.DRIVE_FAULTS),
                   "manipulator_link": analysis.link_faults(col.manip_status,
                                                            analysis.MANIP_FAULTS),
                   "cpu": "not recorded (no topic of the recorded set carries node CPU load)"},
        "missing_topics": [m["topic"] for m in missing], "missing_detail": missing,
        "conditions": {"bags": bag_infos, "run_dir": run_dir, "run_yaml": run_yaml,
                       "run_yaml_text": run_yaml_text, "pose_sources": sources,
                       "path": path_source, "acquire_heading": heading,
                       "acquire_heading_from": heading_from, "counts_file": counts_file,
                       "warnings": col.warnings},
    }
    for a in r["attempts"]:
        a["start_rel"] = a["start"] - t0

    from . import page, plots  # matplotlib only once the inputs are good
    spans = analysis.state_timeline(col.harvest_state, t_end)
    pngs = {"map": plots.track_map(path, tracks, {s: col.poses[s] for s in sources}),
            "cross_track": plots.cross_track(path, tracks),
            "drive": plots.drive(t0, col.drive_status, col.drive_command, col.nav_status),
            "harvest": plots.harvest_timeline(t0, spans, attempts),
            "health": plots.health(t0, col.gps_fix, col.diagnostics, col.drive_status,
                                   col.manip_status)}
    try:
        index = page.write_all(args.out, r, pngs)
    except OSError as e:
        raise InputError("%s: cannot write the report (%s)" % (args.out, e.strerror or e))

    for name, entries in table2.items():
        print("Table 2, %s (%s): absolute path error [m] of base_link against the taught path (%s)"
              % (name, sources[name], path_source))
        print(path_error.format_table2(entries))
    if note:
        print("Table 2: " + note)
    print(analysis.format_picking(picking))
    for w in col.warnings:
        print("report: warning: " + w, file=sys.stderr)
    if missing:
        print("missing topics: " + ", ".join(m["topic"] for m in missing))
    print(os.path.abspath(index))
    return 0


def main(argv=None):
    try:
        return run(parse_args(sys.argv[1:] if argv is None else argv))
    except bag_io.BagError as e:
        print("report: %s" % e, file=sys.stderr)
        if not e.reason.startswith(("not a rosbag", "no such file", "cannot read")):
            print("report: " + bag_io.HINT, file=sys.stderr)
        return 2
    except (InputError, path_error.PathFileError, analysis.CountsError) as e:
        print("report: %s" % e, file=sys.stderr)
        return 1
    except ImportError as e:
        print("report: cannot import %s: install Debian's python3-rosbag, python3-numpy, "
              "python3-yaml and python3-matplotlib (scripts/setup)" % (e.name or e),
              file=sys.stderr)
        return 1
    except BrokenPipeError:  # the output piped into head: nothing more to say
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    except KeyboardInterrupt:
        print("report: interrupted", file=sys.stderr)
        return 130
    except Exception as e:  # never a traceback
        print("report: internal error: %s: %s" % (type(e).__name__, e), file=sys.stderr)
        return 3
