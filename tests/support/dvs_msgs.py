"""dvs_msgs/EventArray for the tests' bag writers, which use ROS's own Python tools (Debian's
python3-rosbag and python3-genpy), not imd: the message's definition text as dvs_msgs ships it,
its md5 (DESIGN §3), and the classes genpy builds from the text. Plus the one reader the writers
share, of imd's native event file, which is simple enough to decode here independently.
"""

import numpy as np

DEFINITION = """Header header
uint32 height
uint32 width
Event[] events
================================================================================
MSG: std_msgs/Header
uint32 seq
time stamp
string frame_id
================================================================================
MSG: dvs_msgs/Event
uint16 x
uint16 y
time ts
bool polarity
"""
MD5 = "5e8beee5a6c107e504c2e78903c224b8"


def event_array_types():
    """(EventArray, Event), built by genpy from DEFINITION; refuses a build whose md5 is not dvs_msgs'."""
    import genpy.dynamic

    types = genpy.dynamic.generate_dynamic("dvs_msgs/EventArray", DEFINITION)
    event_array, event = types["dvs_msgs/EventArray"], types["dvs_msgs/Event"]
    if event_array._md5sum != MD5:
        raise RuntimeError("genpy's dvs_msgs/EventArray md5 %s, dvs_msgs' is %s" % (event_array._md5sum, MD5))
    return event_array, event


def read_native_events(path):
    """events.imdev: a 32-byte header (magic, version, record size, width, height, count), then
    int64 t, uint16 x, uint16 y, uint8 p and 3 zero bytes per event. Returns (events, (width, height))."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89IMDEVT\n":
        raise RuntimeError(path + ": not a native event file")
    width, height = np.frombuffer(data[16:24], dtype="<u4")
    events = np.frombuffer(data, dtype=np.dtype([("t", "<i8"), ("x", "<u2"), ("y", "<u2"), ("p", "u1"), ("pad", "V3")]), offset=32)
    return events, (int(width), int(height))


def stamp(t_us):
    """µs as a ROS time."""
    import genpy

    return genpy.Time(int(t_us // 1000000), int(t_us % 1000000) * 1000)


def event_array_messages(events, width, height, packet_us=1000):
    """`events` (fields t, x, y, p) as dvs_msgs/EventArray messages of `packet_us` each, counted from
    the first event: a list of (its last event's time in µs, message), each event at its own ts and
    the header stamped with the packet's last event."""
    EventArray, Event = event_array_types()
    t, x, y, p = events["t"], events["x"], events["y"], events["p"]
    ends = list(np.searchsorted(t, np.arange(t[0] + packet_us, t[-1] + packet_us + 1, packet_us), side="left")) + [len(t)]
    messages, first = [], 0
    for seq, end in enumerate(ends):
        if end == first:
            continue
        m = EventArray()
        m.header.seq = seq
        m.header.stamp = stamp(int(t[end - 1]))
        m.header.frame_id = "dvs"
        m.height, m.width = height, width
        m.events = [Event(int(x[i]), int(y[i]), stamp(int(t[i])), bool(p[i])) for i in range(first, end)]
        messages.append((int(t[end - 1]), m))
        first = end
    return messages
