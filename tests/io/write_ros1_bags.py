#!/usr/bin/env python3
"""Writes ROS 1 bags with Debian's python3-rosbag (not imd), one per chunk compression, and beside
each a manifest of what it holds, for tests/io/bag_reader_test.cpp to compare imd's reading with:

    OUT/none.bag, OUT/bz2.bag, OUT/lz4.bag
    OUT/NAME.manifest: one line a message, in write order: topic type time_ns hex(serialised bytes)

    write_ros1_bags.py OUT
"""
import io
import sys

import genpy
import rosbag
from sensor_msgs.msg import Imu
from std_msgs.msg import String


def messages():
    """(topic, message, time) in write order: two topics, texts of growing length, one message
    whose time is earlier than the one before it (a bag is read in file order, not time order)."""
    out = []
    for i in range(30):
        t = genpy.Time(1_700_000_000 + i // 10, (i % 10) * 100_000_000 + 7)
        if i % 3 == 0:
            imu = Imu()
            imu.header.seq = i
            imu.header.stamp = t
            imu.header.frame_id = "imu_link"
            imu.angular_velocity.x, imu.angular_velocity.y, imu.angular_velocity.z = 0.01 * i, -0.5, 1.25 + i
            imu.linear_acceleration.z = 9.81
            out.append(("/imu", imu, t))
        else:
            out.append(("/chatter", String(data="message %d " % i + "x" * (i * 11)), t))
    out.append(("/chatter", String(data="late"), genpy.Time(1_699_999_999, 5)))
    return out


def main():
    folder = sys.argv[1]
    for compression in ("none", "bz2", "lz4"):
        # Small chunks, so that each bag has several.
        with rosbag.Bag(f"{folder}/{compression}.bag", "w", compression=compression, chunk_threshold=1024) as bag, \
                open(f"{folder}/{compression}.manifest", "w") as manifest:
            for topic, msg, t in messages():
                bag.write(topic, msg, t)
                buf = io.BytesIO()
                msg.serialize(buf)
                manifest.write(f"{topic} {msg._type} {t.to_nsec()} {buf.getvalue().hex()}\n")


if __name__ == "__main__":
    main()
