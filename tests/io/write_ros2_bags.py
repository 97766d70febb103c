#!/usr/bin/env python3
"""Writes ROS 2 bags without imd, and beside each a manifest of what imd must read from it, for
tests/io/bag_reader_test.cpp:

- MCAP files, by the small writer below (from the MCAP specification; no Debian package writes
  MCAP): OUT/unchunked.mcap (messages outside chunks), OUT/plain.mcap (uncompressed chunks),
  OUT/zstd.mcap and OUT/lz4.mcap (compressed chunks, message and chunk indexes), OUT/lz4_nostats.mcap
  (a summary without Statistics: counted from the message indexes), OUT/zstd_nosummary.mcap (no
  summary at all: schemas and channels inside the first chunk, counted by decompressing);
- OUT/split/: a ROS 2 sqlite3 bag in two .db3 files (Python's sqlite3, rosbag2's tables) with its
  metadata.yaml; OUT/mcap_split/: two MCAP files, metadata.yaml listing them in flow style.

OUT/NAME.manifest: one line a message, in the order a reader must give them:
topic type encoding log_time_ns hex(data).

    write_ros2_bags.py OUT
"""
import io
import os
import sqlite3
import struct
import sys

import lz4.frame
import zstandard
from sensor_msgs.msg import Imu

MAGIC = b"\x89MCAP0\r\n"


def cdr_string(text):
    """std_msgs/msg/String in CDR, little-endian: the encapsulation header, then the string."""
    raw = text.encode() + b"\0"
    return b"\x00\x01\x00\x00" + struct.pack("<I", len(raw)) + raw


def ros1_imu(i):
    imu = Imu()
    imu.header.seq = i
    imu.header.frame_id = "imu"
    imu.angular_velocity.x, imu.angular_velocity.z = 0.25 * i, -1.5
    buf = io.BytesIO()
    imu.serialize(buf)
    return buf.getvalue()


# (channel id, schema id, topic, schema name, message encoding, schema encoding, schema text).
# Channels 1 and 3 are one topic (two publishers, as a recorder sees them): one topic to imd.
CHANNELS = [
    (1, 1, "/chatter", "std_msgs/msg/String", "cdr", "ros2msg", "string data\n"),
    (2, 2, "/imu", "sensor_msgs/Imu", "ros1", "ros1msg", Imu._full_text),
    (3, 1, "/chatter", "std_msgs/msg/String", "cdr", "ros2msg", "string data\n"),
]


def messages(count=40, t0=1_744_000_000_000_000_000):
    """(channel, log_time_ns, data): one log time out of order (file order is the order)."""
    out = []
    for i in range(count):
        t = t0 + i * 12_345_678
        if i == 17:
            t = t0 - 5
        if i % 4 == 3:
            out.append((2, t, ros1_imu(i)))
        else:
            out.append((3 if i % 5 == 0 else 1, t, cdr_string("hello %d " % i + "y" * (i * 7))))
    return out


def s(text):
    raw = text.encode()
    return struct.pack("<I", len(raw)) + raw


def b(raw):
    return struct.pack("<I", len(raw)) + raw


def record(opcode, body):
    return struct.pack("<BQ", opcode, len(body)) + body


def schema_record(ch):
    _, sid, _, name, _, enc, text = ch
    return record(0x03, struct.pack("<H", sid) + s(name) + s(enc) + b(text.encode()))


def channel_record(ch):
    cid, sid, topic, _, msg_enc, _, _ = ch
    return record(0x04, struct.pack("<HH", cid, sid) + s(topic) + s(msg_enc) + struct.pack("<I", 0))


def definitions():
    """Each schema once, then the channels."""
    schemas = {ch[1]: schema_record(ch) for ch in CHANNELS}
    return b"".join(schemas.values()) + b"".join(channel_record(ch) for ch in CHANNELS)


def message_record(channel, t, data, seq):
    return record(0x05, struct.pack("<HIQQ", channel, seq, t, t) + data)


def write_mcap(path, msgs, compression=None, statistics=True, summary=True, per_chunk=7, definitions_in_chunk=False):
    """compression None: no chunks; "", "zstd", "lz4": chunks of per_chunk messages."""
    out = bytearray(MAGIC)
    out += record(0x01, s("ros2") + s("imd-test-writer"))
    if not definitions_in_chunk:
        out += definitions()
    chunk_indexes = []
    if compression is None:
        for seq, (c, t, d) in enumerate(msgs):
            out += message_record(c, t, d, seq)
    else:
        for first in range(0, len(msgs), per_chunk):
            group = msgs[first:first + per_chunk]
            records = bytearray()
            if definitions_in_chunk and first == 0:
                records += definitions()
            index = {}
            for seq, (c, t, d) in enumerate(group, first):
                index.setdefault(c, []).append((t, len(records)))
                records += message_record(c, t, d, seq)
            records = bytes(records)
            stored = {"": records, "zstd": zstandard.ZstdCompressor().compress(records) if compression == "zstd" else b"",
                      "lz4": lz4.frame.compress(records) if compression == "lz4" else b""}[compression]
            times = [t for _, t, _ in group]
            chunk_start = len(out)
            out += record(0x06, struct.pack("<QQQI", min(times), max(times), len(records), 0) + s(compression)
                          + struct.pack("<Q", len(stored)) + stored)
            chunk_length = len(out) - chunk_start
            index_start = len(out)
            offsets = bytearray()
            for c, entries in sorted(index.items()):
                offsets += struct.pack("<HQ", c, len(out))
                out += record(0x07, struct.pack("<H", c) + b(b"".join(struct.pack("<QQ", t, o) for t, o in entries)))
            chunk_indexes.append(struct.pack("<QQQQ", min(times), max(times), chunk_start, chunk_length) + b(bytes(offsets))
                                 + struct.pack("<Q", len(out) - index_start) + s(compression)
                                 + struct.pack("<QQ", len(stored), len(records)))
    out += record(0x0F, struct.pack("<I", 0))
    summary_start = 0
    if summary:
        summary_start = len(out)
        out += definitions()
        if statistics:
            counts = {}
            for c, _, _ in msgs:
                counts[c] = counts.get(c, 0) + 1
            times = [t for _, t, _ in msgs]
            out += record(0x0B, struct.pack("<QHIIIIQQ", len(msgs), 2, len(CHANNELS), 0, 0, len(chunk_indexes),
                                            min(times), max(times))
                          + b(b"".join(struct.pack("<HQ", c, n) for c, n in sorted(counts.items()))))
        for ci in chunk_indexes:
            out += record(0x08, ci)
    out += record(0x02, struct.pack("<QQI", summary_start, 0, 0))
    out += MAGIC
    with open(path, "wb") as f:
        f.write(out)


def manifest_line(channel, t, data):
    _, _, topic, schema, enc, _, _ = CHANNELS[channel - 1]
    return f"{topic} {schema.replace('/msg/', '/')} {enc} {t} {data.hex()}\n"


def write_manifest(path, msgs):
    with open(path, "w") as f:
        for c, t, d in msgs:
            f.write(manifest_line(c, t, d))


def write_db3(path, msgs):
    """rosbag2's sqlite3 tables; rows inserted in the order given (ids ascending)."""
    db = sqlite3.connect(path)
    db.executescript("""
        CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);
        CREATE TABLE metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL, metadata TEXT NOT NULL);
        CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,
                            serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL,
                            type_description_hash TEXT NOT NULL);
        CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp INTEGER NOT NULL, data BLOB NOT NULL);
        CREATE INDEX timestamp_idx ON messages (timestamp ASC);
    """)
    db.execute("INSERT INTO topics VALUES (7, '/chatter', 'std_msgs/msg/String', 'cdr', '', '')")
    db.execute("INSERT INTO topics VALUES (3, '/odd', 'pkg/msg/Odd', 'cdr', '', '')")
    for c, t, d in msgs:
        db.execute("INSERT INTO messages (topic_id, timestamp, data) VALUES (?, ?, ?)", (7 if c == 1 else 3, t, d))
    db.commit()
    db.close()


def main():
    out = sys.argv[1]
    msgs = messages()
    for name, kwargs in [("unchunked", dict(compression=None)), ("plain", dict(compression="")),
                         ("zstd", dict(compression="zstd")), ("lz4", dict(compression="lz4")),
                         ("lz4_nostats", dict(compression="lz4", statistics=False)),
                         ("zstd_nosummary", dict(compression="zstd", summary=False, definitions_in_chunk=True))]:
        write_mcap(f"{out}/{name}.mcap", msgs, **kwargs)
        write_manifest(f"{out}/{name}.manifest", msgs)

    # A split sqlite3 bag: CDR strings on /chatter and on /odd (type pkg/msg/Odd), with equal and
    # decreasing timestamps, so that the order is by timestamp, then row id, file after file.
    os.makedirs(f"{out}/split")
    first = [(1, 50, cdr_string("b")), (2, 10, cdr_string("a-odd")), (1, 50, cdr_string("c")), (1, 20, cdr_string("a"))]
    second = [(1, 60, cdr_string("d")), (2, 60, cdr_string("e-odd"))]
    write_db3(f"{out}/split/split_0.db3", first)
    write_db3(f"{out}/split/split_1.db3", second)
    with open(f"{out}/split/metadata.yaml", "w") as f:
        f.write("rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n"
                "  relative_file_paths:\n    - split_0.db3\n    - 'split_1.db3'\n  compression_format: \"\"\n")
    with open(f"{out}/split.manifest", "w") as f:
        for group in (first, second):
            for seq, (c, t, d) in sorted(enumerate(group), key=lambda e: (e[1][1], e[0])):
                topic, typ = ("/chatter", "std_msgs/String") if c == 1 else ("/odd", "pkg/Odd")
                f.write(f"{topic} {typ} cdr {t} {d.hex()}\n")

    os.makedirs(f"{out}/mcap_split")
    write_mcap(f"{out}/mcap_split/part_0.mcap", msgs[:25], compression="zstd")
    write_mcap(f"{out}/mcap_split/part_1.mcap", msgs[25:], compression="lz4")
    with open(f"{out}/mcap_split/metadata.yaml", "w") as f:
        f.write("rosbag2_bagfile_information:\n  version: 8\n  storage_identifier: mcap\n"
                "  relative_file_paths: [part_0.mcap, \"part_1.mcap\"]\n  compression_format: ''\n")
    write_manifest(f"{out}/mcap_split.manifest", msgs)


if __name__ == "__main__":
    main()
