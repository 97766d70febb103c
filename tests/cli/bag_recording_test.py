"""A ROS 1 bag is a recording: imd on a bag gives what it gives on the folder the bag was made from.

A simulated gyro recording (events.imdev, imu.txt) is written as a bag by ROS's own Python tools
(Debian's python3-rosbag and python3-sensor-msgs, dvs_msgs built by genpy from its definition
text), not by imd: 1 ms dvs_msgs/EventArray packets on /dvs/events and sensor_msgs/Imu on /imu
(rad/s), stamped with the recording's own microseconds. Then each subcommand that takes a
recording or an event file runs on both, and their outputs must be equal byte for byte: train,
run (flow events, every event's label and object, objects.csv), convert, corners, render, align,
info's counts, a folder whose events are the bag, and Python's imd.read / imd.read_imu.

    /usr/bin/python3 bag_recording_test.py --imd BUILD/bin/imd --work DIR
(PYTHONPATH must hold the imd package for the Python part.)
"""

import argparse
import filecmp
import json
import math
import os
import shutil
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
import dvs_msgs  # noqa: E402 (the tests' shared dvs_msgs definition, beside this folder)
from dvs_msgs import read_native_events  # noqa: E402

PACKET_US = 1000
RECORD_TIME_OFFSET_S = 1000  # the bag's record times after the stamps: rosbag has no use for time 0


def fail(message):
    print("FAIL: " + message, file=sys.stderr)
    sys.exit(1)


def run(imd, *args):
    result = subprocess.run([imd, *args], capture_output=True, text=True)
    if result.returncode != 0:
        fail("imd %s exited %d:\n%s" % (" ".join(args), result.returncode, result.stderr))
    return result.stdout


def read_imu_text(path):
    rows = [line.split() for line in open(path) if line.strip() and not line.startswith("#")]
    return [(int(r[0]), [float(v) for v in r[1:4]]) for r in rows]


def write_bag(recording, bag_path, compression):
    import rosbag
    import rospy
    from sensor_msgs.msg import Imu

    stamp = dvs_msgs.stamp
    events, (width, height) = read_native_events(recording + "/events.imdev")
    messages = [(t_us, "/dvs/events", m) for t_us, m in dvs_msgs.event_array_messages(events, width, height, PACKET_US)]
    imu = read_imu_text(recording + "/imu.txt")
    for seq, (t_us, gyro_deg) in enumerate(imu):
        m = Imu()
        m.header.seq = seq
        m.header.stamp = stamp(t_us)
        m.header.frame_id = "imu"
        m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z = (math.radians(g) for g in gyro_deg)
        m.linear_acceleration.z = 9.80665
        messages.append((t_us, "/imu", m))
    messages.sort(key=lambda m: m[0])
    with rosbag.Bag(bag_path, "w", compression=compression) as bag:
        for t_us, topic, m in messages:
            bag.write(topic, m, rospy.Time(RECORD_TIME_OFFSET_S) + rospy.Duration.from_sec(t_us * 1e-6))
    return len(events), sum(1 for m in messages if m[1] == "/dvs/events"), len(imu)


def same_files(a, b, names, what):
    for name in names:
        if not filecmp.cmp(os.path.join(a, name), os.path.join(b, name), shallow=False):
            fail("%s: %s differs between the folder (%s) and the bag (%s)" % (what, name, a, b))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--imd", required=True)
    parser.add_argument("--work", required=True)
    a = parser.parse_args()
    imd, work = a.imd, a.work
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    train, test = work + "/train", work + "/test"
    run(imd, "simulate", "--quiet", "--preset", "train-gyro", "--duration", "2", "--out", train)
    run(imd, "simulate", "--quiet", "--preset", "test-gyro", "--duration", "1", "--out", test)
    train_bag, test_bag = work + "/train.bag", work + "/test.bag"
    write_bag(train, train_bag, "bz2")
    events, packets, imu_samples = write_bag(test, test_bag, "lz4")

    # info: the topics, their counts, the events.
    info = json.loads(run(imd, "info", "--json", test_bag))
    topics = {t["name"]: t for t in info["topics"]}
    if topics.get("/dvs/events", {}).get("messages") != packets or topics.get("/imu", {}).get("messages") != imu_samples:
        fail("imd info: topics %s, expected %d event packets and %d IMU messages" % (info["topics"], packets, imu_samples))
    if info["events"] != events:
        fail("imd info: %d events in the bag, the recording has %d" % (info["events"], events))

    # train: the same model from the bag as from the folder.
    run(imd, "train", "--quiet", train, "--out", work + "/model")
    run(imd, "train", "--quiet", train_bag, "--out", work + "/model-bag")
    model = json.load(open(work + "/model/model.json"))
    model_bag = json.load(open(work + "/model-bag/model.json"))
    for m in (model, model_bag):
        m.pop("training", None)  # what was read and when: the recordings' names differ
    if model != model_bag:
        fail("imd train: the model from the bag differs from the folder's")

    # run: every output, byte for byte; and a folder whose events are the bag, without text logs.
    outputs = ["labelled.imdlab", "event_labels.imdarr", "event_objects.imdarr", "objects.csv"]
    run(imd, "run", "--quiet", test, "--model", work + "/model", "--out", work + "/run")
    run(imd, "run", "--quiet", test_bag, "--model", work + "/model", "--out", work + "/run-bag")
    same_files(work + "/run", work + "/run-bag", outputs, "imd run")
    folder = work + "/folder-with-bag"
    os.makedirs(folder)
    shutil.copy(test_bag, folder + "/events.bag")
    run(imd, "run", "--quiet", folder, "--model", work + "/model", "--out", work + "/run-folder-bag")
    same_files(work + "/run", work + "/run-folder-bag", outputs, "imd run on events.bag")
    if not np.any(np.fromfile(work + "/run/event_labels.imdarr", dtype=np.uint8)[64:]):
        fail("imd run labelled nothing independent: the comparison would be empty")

    # convert, corners, render, align on the bag against the folder's event file.
    run(imd, "convert", test_bag, work + "/converted.imdev")
    if not filecmp.cmp(work + "/converted.imdev", test + "/events.imdev", shallow=False):
        fail("imd convert: the bag's events differ from events.imdev")
    for source, name in ((test + "/events.imdev", "corners"), (test_bag, "corners-bag")):
        run(imd, "corners", "--quiet", "--backend", "cpu", source, "--out", work + "/" + name + ".imdev", "--scores", work + "/" + name + ".imdarr")
    for ext in (".imdev", ".imdarr"):
        if not filecmp.cmp(work + "/corners" + ext, work + "/corners-bag" + ext, shallow=False):
            fail("imd corners: the bag's corners%s differ from events.imdev's" % ext)
    run(imd, "render", "--quiet", "--max-frames", "3", test + "/events.imdev", "--out", work + "/frames")
    run(imd, "render", "--quiet", "--max-frames", "3", test_bag, "--out", work + "/frames-bag")
    same_files(work + "/frames", work + "/frames-bag", ["frame_00000.png", "frame_00001.png", "frame_00002.png"], "imd render")
    align = json.loads(run(imd, "align", "--json", test))
    align_bag = json.loads(run(imd, "align", "--json", test_bag))
    if align["offset_us"] != align_bag["offset_us"]:
        fail("imd align: %s us from the folder, %s us from the bag" % (align["offset_us"], align_bag["offset_us"]))

    # Python: the same events and IMU samples.
    import imd as imd_py

    e_bag, info_bag = imd_py.read(test_bag)
    e_file, _ = imd_py.read(test + "/events.imdev")
    if info_bag["format"] != "bag" or not np.array_equal(e_bag, e_file):
        fail("imd.read: the bag's events differ from events.imdev's")
    t_bag, g_bag, _ = imd_py.read_imu(test_bag)
    t_txt, g_txt, _ = imd_py.read_imu(test + "/imu.txt")
    if not (np.array_equal(t_bag, t_txt) and np.array_equal(g_bag, g_txt)):
        fail("imd.read_imu: the bag's gyroscope differs from imu.txt's")
    print("bag recording: %d events in %d packets, %d IMU samples; train, run, convert, corners, render, align and "
          "Python equal on the bag and the folder" % (events, packets, imu_samples))


if __name__ == "__main__":
    main()
