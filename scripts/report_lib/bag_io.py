"""Reading the run's bags with the rosbag Python API (the message definitions stored in the bag;
no roscore, no generated message modules needed), and naming the file and byte offset when a bag
is corrupt or cut short."""

import os
import struct

MAGIC = b"#ROSBAG V2.0\n"
HINT = ("hint: a .bag.active file is the split open when the recorder stopped: rosbag reindex it "
        "(then report the .bag); a bag cut short is readable up to its last good record after "
        "rosbag reindex")


class BagError(Exception):
    """A bag that cannot be read: file, byte offset and reason."""

    def __init__(self, file, offset, reason):
        Exception.__init__(self, "%s: unreadable bag at byte offset %s: %s" % (file, offset, reason))
        self.file = file
        self.offset = offset
        self.reason = reason


def _header_fields(data):
    """Fields of a record header (4-byte length, "name=value" each); None when malformed."""
    fields, pos = {}, 0
    while pos < len(data):
        if len(data) - pos < 4:
            return None
        (n,) = struct.unpack_from("<I", data, pos)
        pos += 4
        if n > len(data) - pos:
            return None
        field = data[pos:pos + n]
        pos += n
        eq = field.find(b"=")
        if eq <= 0:
            return None
        fields[field[:eq]] = field[eq + 1:]
    return fields


def walk_records(file):
    """Walk the records of a bag file without the index: (offset, reason) of the first problem,
    or (None, None) when every record is whole and the index is where the header says."""
    size = os.path.getsize(file)
    with open(file, "rb") as f:
        if f.read(len(MAGIC)) != MAGIC:
            return 0, "not a rosbag 2.0 file (no '#ROSBAG V2.0' line)"
        pos = len(MAGIC)
        index_pos = None
        while pos < size:
            if size - pos < 4:
                return pos, "file ends inside a record header length (file size %d)" % size
            f.seek(pos)
            (hlen,) = struct.unpack("<I", f.read(4))
            if hlen > size - pos - 4:
                return pos, ("record header of %d bytes runs past the end of the file (size %d): "
                             "truncated" % (hlen, size))
            fields = _header_fields(f.read(hlen))
            if fields is None or b"op" not in fields:
                return pos, "malformed record header"
            if size - pos - 4 - hlen < 4:
                return pos, "file ends inside a record's data length (size %d): truncated" % size
            (dlen,) = struct.unpack("<I", f.read(4))
            if dlen > size - pos - 8 - hlen:
                return pos, ("record data of %d bytes runs past the end of the file (size %d): "
                             "truncated" % (dlen, size))
            if fields[b"op"] == b"\x03" and b"index_pos" in fields:
                (index_pos,) = struct.unpack("<Q", fields[b"index_pos"][:8].ljust(8, b"\0"))
            pos += 8 + hlen + dlen
        if index_pos == 0:
            return pos, ("unindexed: the recorder did not close this bag (last complete record "
                         "ends at byte %d)" % pos)
        if index_pos is not None and index_pos >= size:
            return size, ("the index (at byte %d) is beyond the end of the file (size %d): "
                          "truncated after the last complete record" % (index_pos, size))
    return None, None


def diagnose(file, error, offset_hint=None):
    """A BagError for an exception raised while opening or reading `file`."""
    try:
        offset, reason = walk_records(file)
    except OSError as e:
        return BagError(file, 0, "cannot read (%s)" % (e.strerror or e))
    if offset is None:
        offset = offset_hint if offset_hint is not None else "?"
        reason = "%s: %s" % (type(error).__name__, str(error).strip() or "read error")
    return BagError(file, offset, reason)


def open_bag(file):
    import rosbag
    if not os.path.exists(file):
        raise BagError(file, 0, "no such file")
    if file.endswith(".active"):
        offset, reason = walk_records(file)
        raise BagError(file, offset if offset is not None else 0,
                       reason or "a split still open when the recorder stopped")
    try:
        return rosbag.Bag(file, "r")
    except Exception as e:  # ROSBagException, ROSBagUnindexedException, struct.error, ...
        raise diagnose(file, e) from None


def topic_times(bag):
    """topic -> (type, [bag time of each message, in order]) from the index (no data read)."""
    info = bag.get_type_and_topic_info().topics
    out = {}
    for topic, ti in info.items():
        try:
            entries = bag._get_entries(bag._get_connections(topics=[topic]))
            times = [e.time.to_sec() for e in entries]
        except AttributeError:  # a rosbag without the private index API: read the raw data
            times = [t.to_sec() for _, _, t in bag.read_messages(topics=[topic], raw=True)]
        out[topic] = (ti.msg_type, times)
    return out


def read_topics(bag, file, topics, handlers, warnings):
    """Call handlers[topic](msg, bag_time) for every message of `topics`, in bag order.  A message
    whose layout the handler does not know (an older definition) skips that topic, with a
    warning; a read error is a BagError."""
    bad = set()
    messages = bag.read_messages(topics=topics)
    while True:
        try:
            topic, msg, t = next(messages)
        except StopIteration:
            return
        except Exception as e:
            pos = None
            try:
                pos = bag._file.tell()
            except Exception:
                pass
            raise diagnose(file, e, pos) from None
        if topic in bad:
            continue
        try:
            handlers[topic](msg, t.to_sec())
        except (AttributeError, TypeError, ValueError) as e:
            bad.add(topic)
            warnings.append("%s: %s (%s) has an unexpected layout, skipped: %s"
                            % (file, topic, getattr(msg, "_type", "?"), e))


def run_bags(run_dir):
    """The bag splits of a run directory in split order (run_0.bag, run_1.bag, ...; then any other
    *.bag and any open *.bag.active)."""
    def key(name):
        stem = name.split(".bag")[0]
        tail = stem.rsplit("_", 1)[-1]
        return (0, int(tail), name) if tail.isdigit() else (1, 0, name)
    names = [n for n in os.listdir(run_dir) if n.endswith(".bag") or n.endswith(".bag.active")]
    return [os.path.join(run_dir, n) for n in sorted(names, key=key)]
