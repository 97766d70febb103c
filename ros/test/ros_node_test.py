#!/usr/bin/env python3
"""ros.node: imd_ros_node labels a played ROS 1 bag as imd run labels the same recording.

A 1 s simulated recording (imd simulate, test-hand-130) and a model (imd train, 1 s of the
static-scene preset) are made with imd; a converter here, not imd, writes them as a ROS 1 bag
with python3-rosbag: dvs_msgs/EventArray packets of 1 ms (the type built by genpy from its
definition text) and sensor_msgs/JointState at 100 Hz, positions in radians, each joint
message recorded 5 ms after its time, so that events keep arriving before the motion that
covers them. A roscore on a free port, the node (roslaunch imd imd.launch), `rosbag play`; a
rospy subscriber collects the
node's PointCloud2 of independent events and its objects table. They must equal imd run's on
the recording whose joints.txt holds the angles the node reads from the bag (the radians times
180/pi, as imd converts them): every independent event (time, pixel, polarity, object id and
flow distance, bit for bit) and every row of objects.csv.

Fails, never skips, where ROS 1 is missing (scripts/install-deps.sh installs it).
"""

import argparse
import math
import os
import shutil
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "support"))
import dvs_msgs  # noqa: E402 (the tests' shared dvs_msgs definition)

JOINT_NAMES = ["neck_pitch", "neck_roll", "neck_yaw", "eyes_tilt", "eyes_version", "eyes_vergence"]
PACKET_US = 1000
JOINT_LAG_US = 5000
BAG_TIME_OFFSET_S = 1000  # bag times after the stamps: rosbag has no use for time 0


def fail(message):
    print("ros.node: FAIL: " + message, file=sys.stderr)
    sys.exit(1)


def run(command, **kwargs):
    r = subprocess.run(command, capture_output=True, text=True, **kwargs)
    if r.returncode != 0:
        fail("%s exited %d:\n%s%s" % (" ".join(command), r.returncode, r.stdout, r.stderr))
    return r


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def read_array(path, dtype):
    """A per-event array: a 24-byte header (magic, version, kind, count), then the elements."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89IMDARR\n":
        fail(path + ": not an imd per-event array")
    (count,) = struct.unpack_from("<Q", data, 16)
    a = np.frombuffer(data, dtype=dtype, offset=24)
    if len(a) != count:
        fail("%s: %d elements, the header says %d" % (path, len(a), count))
    return a


LABELLED = np.dtype([("t", "<i8"), ("x", "<u2"), ("y", "<u2"), ("p", "u1"), ("pad", "V3"), ("flow", "V40"),
                     ("distance", "<f4"), ("independent", "<u4")])


def expected_events(events, run_dir):
    """imd run's independent events: event_labels.imdarr's, with event_objects.imdarr's ids and,
    for flow events, labelled.imdlab's distance (NaN otherwise)."""
    labels = read_array(run_dir + "/event_labels.imdarr", np.uint8)
    objects = read_array(run_dir + "/event_objects.imdarr", "<u4")
    flow = read_array(run_dir + "/labelled.imdlab", LABELLED)
    if len(labels) != len(events):
        fail("event_labels.imdarr has %d labels for %d events" % (len(labels), len(events)))
    distance = np.full(len(events), np.nan, dtype=np.float32)
    f = 0
    for i in range(len(events)):  # flow events are a subsequence of the events
        if f < len(flow) and (flow["t"][f], flow["x"][f], flow["y"][f], flow["p"][f]) == (
                events["t"][i], events["x"][i], events["y"][i], events["p"][i]):
            distance[i] = flow["distance"][f]
            f += 1
    if f != len(flow):
        fail("only %d of labelled.imdlab's %d flow events found among the events" % (f, len(flow)))
    keep = labels == 1
    return {"t": events["t"][keep], "x": events["x"][keep], "y": events["y"][keep], "p": events["p"][keep],
            "object": objects[keep], "distance": distance[keep]}


def read_objects_csv(path):
    lines = open(path).read().split("\n")
    states = {"tentative": 0, "confirmed": 1, "lost": 2}
    rows = []
    for line in lines[1:]:
        if line:
            f = line.split(",")
            rows.append([float(f[0]), float(f[1]), float(states[f[2]])] + [float(v) for v in f[3:7]] +
                        [float(np.float32(v)) for v in f[7:11]] + [float(f[11]), float(np.float32(f[12]))])
    return rows


def write_bag(bag_path, events, joints, geometry):
    import rosbag
    import rospy
    from sensor_msgs.msg import JointState

    stamp = dvs_msgs.stamp
    messages = [(t_us, "/dvs/events", m) for t_us, m in dvs_msgs.event_array_messages(events, geometry[0], geometry[1], PACKET_US)]
    for seq, (t_us, radians) in enumerate(joints):
        m = JointState()
        m.header.seq = seq
        m.header.stamp = stamp(t_us)
        m.name = JOINT_NAMES
        m.position = radians
        messages.append((t_us + JOINT_LAG_US, "/joint_states", m))
    messages.sort(key=lambda m: m[0])
    with rosbag.Bag(bag_path, "w") as bag:
        for t_us, topic, m in messages:
            bag.write(topic, m, rospy.Time(BAG_TIME_OFFSET_S) + rospy.Duration.from_sec(t_us * 1e-6))
    return sum(1 for m in messages if m[1] == "/dvs/events")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--imd", required=True)
    parser.add_argument("--node", required=True)
    parser.add_argument("--package-path", required=True, help="the folder holding the imd package (build/ros-package)")
    parser.add_argument("--missing", default="")
    a = parser.parse_args()
    if a.missing:
        fail("ROS 1 was not found when the build was configured (missing: %s); scripts/install-deps.sh installs it" % a.missing)
    if not os.path.exists(a.node):
        fail(a.node + " was not built")
    if os.path.realpath(a.package_path + "/imd/imd_ros_node") != os.path.realpath(a.node):
        fail(a.package_path + "/imd/imd_ros_node does not lead to " + a.node)
    for tool in ("roscore", "rosbag", "roslaunch"):
        if not shutil.which(tool):
            fail(tool + " is missing (scripts/install-deps.sh installs ROS 1)")
    try:
        import rospy  # noqa: F401
        import rosbag  # noqa: F401
        import genpy  # noqa: F401
        from sensor_msgs.msg import PointCloud2  # noqa: F401
        from diagnostic_msgs.msg import DiagnosticArray  # noqa: F401
    except ImportError as e:
        fail("a ROS 1 Python module is missing (%s); scripts/install-deps.sh installs them" % e)

    tmp = tempfile.mkdtemp(prefix="imd-ros-")
    processes = []
    try:
        started = time.time()
        imd = a.imd
        run([imd, "simulate", "--quiet", "--preset", "train", "--duration", "1", "--out", tmp + "/train"])
        run([imd, "simulate", "--quiet", "--preset", "test-hand-130", "--duration", "1", "--out", tmp + "/test"])
        run([imd, "train", "--quiet", tmp + "/train", "--out", tmp + "/model"])
        events, geometry = dvs_msgs.read_native_events(tmp + "/test/events.imdev")
        joints = []
        for line in open(tmp + "/test/joints.txt"):
            if line.strip() and not line.startswith("#"):
                f = line.split()
                joints.append((int(f[0]), [math.radians(float(v)) for v in f[1:]]))
        # The recording imd run reads: the same events, and the angles the node gets from the
        # bag (radians to degrees as imd's bag reader converts them).
        degrees_per_radian = 180.0 / math.pi
        os.makedirs(tmp + "/reference")
        os.symlink(tmp + "/test/events.imdev", tmp + "/reference/events.imdev")
        with open(tmp + "/reference/joints.txt", "w") as f:
            for t_us, radians in joints:
                f.write("%d %s\n" % (t_us, " ".join(repr(r * degrees_per_radian) for r in radians)))
        run([imd, "run", "--quiet", tmp + "/reference", "--model", tmp + "/model", "--out", tmp + "/run"])
        expected = expected_events(events, tmp + "/run")
        expected_rows = read_objects_csv(tmp + "/run/objects.csv")
        if len(expected["t"]) < 1000 or not expected_rows:
            fail("imd run found only %d independent events and %d object rows: nothing to compare" % (len(expected["t"]), len(expected_rows)))
        packets = write_bag(tmp + "/test.bag", events, joints, geometry)
        print("ros.node: %d events in %d packets, %d joint samples; imd run: %d independent events, %d object rows (%.1f s)"
              % (len(events), packets, len(joints), len(expected["t"]), len(expected_rows), time.time() - started))

        port = free_port()
        env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_HOME=tmp + "/ros_home", ROS_LOG_DIR=tmp + "/ros_log",
                   ROS_IP="127.0.0.1", ROS_PACKAGE_PATH=a.package_path + ":" + os.environ.get("ROS_PACKAGE_PATH", "/usr/share"))
        env.pop("ROS_HOSTNAME", None)
        os.environ.update({k: env[k] for k in ("ROS_MASTER_URI", "ROS_HOME", "ROS_LOG_DIR", "ROS_IP")})
        os.environ.pop("ROS_HOSTNAME", None)
        core_log = open(tmp + "/roscore.log", "w")
        processes.append(subprocess.Popen(["roscore", "-p", str(port)], env=env, stdout=core_log, stderr=subprocess.STDOUT))
        import rosgraph
        master = rosgraph.Master("/ros_node_test")
        deadline = time.time() + 30
        while not master.is_online():
            if time.time() > deadline or processes[0].poll() is not None:
                fail("roscore did not start:\n" + open(tmp + "/roscore.log").read())
            time.sleep(0.1)

        node_log_path = tmp + "/node.log"
        node_log = open(node_log_path, "w")
        node = subprocess.Popen(["roslaunch", "imd", "imd.launch", "model:=" + tmp + "/model", "events:=/dvs/events",
                                 "joints:=/joint_states", "velocity:=encoders", "flush_after:=1.0", "status_period:=0.2",
                                 "queue_size:=100000"],
                                env=env, stdout=node_log, stderr=subprocess.STDOUT)
        processes.append(node)

        import rospy
        from diagnostic_msgs.msg import DiagnosticArray
        from sensor_msgs.msg import PointCloud2
        from std_msgs.msg import Float64MultiArray
        rospy.init_node("ros_node_test", disable_signals=True, anonymous=True)
        clouds, tables, statuses = [], [], []
        subscribers = [rospy.Subscriber("/imd/independent_events", PointCloud2, clouds.append, queue_size=100000, tcp_nodelay=True),
                       rospy.Subscriber("/imd/objects", Float64MultiArray, tables.append, queue_size=100000, tcp_nodelay=True)]
        rospy.Subscriber("/imd/status", DiagnosticArray, statuses.append, queue_size=1000)

        def node_failed(what):
            node_log.flush()
            fail(what + "; the node's output:\n" + open(node_log_path).read())

        # The node subscribed to both inputs, and this process to the node's outputs.
        deadline = time.time() + 30
        while True:
            if node.poll() is not None:
                node_failed("roslaunch exited %d" % node.returncode)
            state = master.getSystemState()
            subscribed = {topic for topic, nodes in state[1] if "/imd" in nodes}
            if {"/dvs/events", "/joint_states"} <= subscribed and all(s.get_num_connections() > 0 for s in subscribers):
                break
            if time.time() > deadline:
                node_failed("the node and the collector did not connect within 30 s (the node subscribes to %s)" % sorted(subscribed))
            time.sleep(0.1)

        play = subprocess.run(["rosbag", "play", "-q", "--queue=100000", "--wait-for-subscribers", tmp + "/test.bag"], env=env,
                              capture_output=True, text=True, timeout=60)
        if play.returncode != 0:
            fail("rosbag play exited %d:\n%s%s" % (play.returncode, play.stdout, play.stderr))

        # Done: the node flushed (flush_after, 1 s without input), every event labelled, and every
        # point it published received here.
        def values(status):
            return {kv.key: float(kv.value) for kv in status.status[0].values}

        deadline = time.time() + 60
        while True:
            if node.poll() is not None:
                node_failed("roslaunch exited %d" % node.returncode)
            last = values(statuses[-1]) if statuses else {}
            received = sum(c.width for c in clouds)
            if (last.get("streams_finished", 0) >= 1 and last.get("events_labelled") == len(events)
                    and received == last.get("independent_events")):
                break
            if time.time() > deadline:
                node_failed("no complete result within 60 s: status %s, %d points received" % (last, received))
            time.sleep(0.1)
        print("ros.node: the node's status: " + ", ".join("%s %g" % kv for kv in sorted(last.items())))
        if last["messages"] != packets + len(joints) or last["messages_dropped"] != 0:
            fail("the node read %g messages and dropped %g; the bag holds %d" % (last["messages"], last["messages_dropped"], packets + len(joints)))
        if last["events_held"] != 0 or last["events_ahead_of_motion"] != 0:
            fail("events still held or run ahead of the motion log: %s" % last)

        # The points, decoded from the published layout (t: seconds after header.stamp).
        point = np.dtype([("t", "<f8"), ("x", "<u2"), ("y", "<u2"), ("distance", "<f4"), ("object_id", "<u4"), ("polarity", "u1"), ("pad", "V3")])
        got = {k: [] for k in ("t", "x", "y", "p", "object", "distance")}
        for c in clouds:
            names = [(f.name, f.offset, f.datatype) for f in c.fields]
            if names != [("t", 0, 8), ("x", 8, 4), ("y", 10, 4), ("distance", 12, 7), ("object_id", 16, 6), ("polarity", 20, 2)]:
                fail("unexpected PointCloud2 fields %s" % names)
            if c.point_step != 24 or c.height != 1 or c.row_step != 24 * c.width or c.is_bigendian:
                fail("unexpected PointCloud2 layout: point_step %d, height %d, row_step %d" % (c.point_step, c.height, c.row_step))
            pts = np.frombuffer(bytes(c.data), dtype=point)
            stamp_us = c.header.stamp.secs * 1000000 + c.header.stamp.nsecs // 1000
            got["t"].append(stamp_us + np.round(pts["t"] * 1e6).astype(np.int64))
            got["x"].append(pts["x"])
            got["y"].append(pts["y"])
            got["p"].append(pts["polarity"])
            got["object"].append(pts["object_id"])
            got["distance"].append(pts["distance"])
        got = {k: np.concatenate(v) for k, v in got.items()}
        if len(got["t"]) != len(expected["t"]):
            fail("the node published %d independent events, imd run labels %d" % (len(got["t"]), len(expected["t"])))
        for k in ("t", "x", "y", "p", "object"):
            differ = np.nonzero(got[k] != expected[k])[0]
            if len(differ):
                i = differ[0]
                fail("%d independent events differ from imd run's in %s; the first, #%d: %s against %s"
                     % (len(differ), k, i, got[k][i], expected[k][i]))
        differ = np.nonzero(got["distance"].view(np.uint32) != expected["distance"].view(np.uint32))[0]
        if len(differ):
            i = differ[0]
            fail("%d distances differ from imd run's; the first, #%d: %r against %r" % (len(differ), i, got["distance"][i], expected["distance"][i]))
        rows = [list(tab.data[r * 13:(r + 1) * 13]) for tab in tables for r in range(tab.layout.dim[0].size)]
        if tables and tables[0].layout.dim[1].label != "t_us,id,state,x_min,y_min,x_max,y_max,cx,cy,vx,vy,events,confidence":
            fail("unexpected objects columns " + tables[0].layout.dim[1].label)
        if rows != expected_rows:
            first = next((i for i, (r, e) in enumerate(zip(rows, expected_rows)) if r != e), min(len(rows), len(expected_rows)))
            fail("the node's %d object rows differ from objects.csv's %d; the first at row %d: %s against %s"
                 % (len(rows), len(expected_rows), first, rows[first] if first < len(rows) else None,
                    expected_rows[first] if first < len(expected_rows) else None))
        with_distance = int(np.count_nonzero(~np.isnan(expected["distance"])))
        # The latency while the bag played (the last status before the flush, whose own latency
        # is the flush_after wait).
        playing = [values(s) for s in statuses if values(s)["streams_finished"] == 0 and values(s)["latency_mean_s"] > 0]
        latency = "latency while playing: mean %.4f s, max %.4f s over the last second" % (
            playing[-1]["latency_mean_s"], playing[-1]["latency_max_s"]) if playing else "no status while playing"
        print("ros.node: OK: %d independent events (%d with a flow distance) and %d object rows equal imd run's; %s; %.1f s in all"
              % (len(got["t"]), with_distance, len(rows), latency, time.time() - started))
    finally:
        try:
            import rospy
            rospy.signal_shutdown("done")
        except Exception:
            pass
        for p in reversed(processes):
            if p.poll() is None:
                p.send_signal(signal.SIGINT)
                try:
                    p.wait(timeout=15)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()
        # roslaunch stops the node; a sanitizer's report or a death of the node is in its output.
        log = open(tmp + "/node.log").read() if os.path.exists(tmp + "/node.log") else ""
        if len(processes) > 1 and (processes[1].returncode not in (0, None, -signal.SIGINT) or "Sanitizer" in log
                                   or "runtime error:" in log or "process has died" in log):
            print("ros.node: FAIL: the node did not stop cleanly (roslaunch exited %s):\n%s" % (processes[1].returncode, log), file=sys.stderr)
            shutil.rmtree(tmp, ignore_errors=True)
            sys.exit(1)
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
