"""ROS 1 bags written by ROS's own Python tools (Debian's python3-rosbag, python3-genpy and
python3-sensor-msgs), not by imd, with plain-text references of what they hold:

  OUT/motion.bag   /dvs/events (dvs_msgs/EventArray, its types built by genpy from the
                   definition text), /imu (sensor_msgs/Imu), /joint_states (sensor_msgs/JointState,
                   the names in another order in some messages); chunks of 4 KiB, so several.
  OUT/events.txt   t_us x y p per event, in the bag's order
  OUT/imu.txt      t_us gx gy gz (deg/s) ax ay az (g) per sample, sorted by time (one message is
                   stamped before the one recorded ahead of it)
  OUT/joints.txt   t_us q... (degrees, in the first message's order), sorted by time
  OUT/two_event_topics.bag   /left/events and /right/events, both dvs_msgs/EventArray
  OUT/no_size.bag  events whose messages give width and height 0
  OUT/outside.bag  an 8x8 sensor, the second message's event at x 8

    /usr/bin/python3 write_test_bags.py OUT
"""

import math
import os
import random
import sys

import genpy
import rosbag
from sensor_msgs.msg import Imu, JointState

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
import dvs_msgs  # noqa: E402 (the tests' shared dvs_msgs definition)

DEG = 180.0 / math.pi
G = 9.80665


def main(out):
    EventArray, Event = dvs_msgs.event_array_types()
    rng = random.Random(7)
    t0 = 1675956550 * 10**9 + 318678998  # ns

    events_ref, imu_ref, joints_ref = [], [], []
    with rosbag.Bag(out + "/motion.bag", "w", chunk_threshold=4096) as bag:
        t = t0
        for m in range(40):
            msg = EventArray()
            msg.header.seq = m
            msg.header.frame_id = "dvs" if m % 2 else "camera_left"  # odd and even lengths
            msg.width, msg.height = 346, 260
            for _ in range(rng.randint(0, 60)):
                t += rng.randint(0, 900)  # ns: several events share a µs, some cross one
                e = Event()
                e.x, e.y, e.polarity = rng.randrange(346), rng.randrange(260), rng.random() < 0.5
                e.ts = genpy.Time(t // 10**9, t % 10**9)
                msg.events.append(e)
                events_ref.append((t // 1000, e.x, e.y, int(e.polarity)))
            msg.header.stamp = genpy.Time(t // 10**9, t % 10**9)
            bag.write("/dvs/events", msg, msg.header.stamp)

        names = ["neck_pitch", "neck_roll", "neck_yaw", "eyes_tilt"]
        for k in range(25):
            stamp = t0 + k * 10**7 - (15 * 10**6 if k == 12 else 0)  # message 12 stamped early
            imu = Imu()
            imu.header.seq, imu.header.frame_id = k, "imu_link"
            imu.header.stamp = genpy.Time(stamp // 10**9, stamp % 10**9)
            w = [rng.uniform(-3, 3) for _ in range(3)]
            a = [rng.uniform(-20, 20) for _ in range(3)]
            imu.angular_velocity.x, imu.angular_velocity.y, imu.angular_velocity.z = w
            imu.linear_acceleration.x, imu.linear_acceleration.y, imu.linear_acceleration.z = a
            imu.orientation.w = 1.0
            bag.write("/imu", imu, genpy.Time(stamp // 10**9, stamp % 10**9))
            imu_ref.append((stamp // 1000, [v * DEG for v in w], [v / G for v in a]))

            js = JointState()
            js.header.stamp = imu.header.stamp
            q = [rng.uniform(-1.5, 1.5) for _ in names]
            order = list(range(len(names)))
            if k % 3 == 1:
                order.reverse()  # the same joints listed in another order
            js.name = [names[i] for i in order]
            js.position = [q[i] for i in order]
            js.velocity = [0.0 for _ in names]
            bag.write("/joint_states", js, imu.header.stamp)
            joints_ref.append((stamp // 1000, [v * DEG for v in q]))

    with rosbag.Bag(out + "/two_event_topics.bag", "w") as bag:
        for topic in ("/left/events", "/right/events"):
            msg = EventArray()
            msg.width, msg.height = 8, 8
            msg.header.stamp = genpy.Time(1, 0)
            bag.write(topic, msg, msg.header.stamp)

    # Events with no sensor size (width and height 0), and an event outside an 8x8 sensor.
    for name, size, xs in (("no_size.bag", 0, (3, 20)), ("outside.bag", 8, (3, 8))):
        with rosbag.Bag(out + "/" + name, "w") as bag:
            for k, x in enumerate(xs):
                msg = EventArray()
                msg.width = msg.height = size
                e = Event()
                e.x, e.y, e.polarity, e.ts = x, 1, True, genpy.Time(2, 1000 * k)
                msg.events.append(e)
                msg.header.stamp = e.ts
                bag.write("/dvs/events", msg, e.ts)

    with open(out + "/events.txt", "w") as f:
        for e in events_ref:
            f.write("%d %d %d %d\n" % e)
    imu_ref.sort(key=lambda s: s[0])
    with open(out + "/imu.txt", "w") as f:
        for t, g, a in imu_ref:
            f.write(" ".join([str(t)] + [repr(v) for v in g + a]) + "\n")
    joints_ref.sort(key=lambda s: s[0])
    with open(out + "/joints.txt", "w") as f:
        for t, q in joints_ref:
            f.write(" ".join([str(t)] + [repr(v) for v in q]) + "\n")


if __name__ == "__main__":
    main(sys.argv[1])
