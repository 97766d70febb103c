#!/usr/bin/env bash
# The fuzz targets' seed corpora: small files of every format, made by the imd command line (and
# h5py for HDF5), plus the real recordings of IMD_DATA_DIR when it is set. One folder per target.
#   scripts/fuzz-corpus.sh IMD_BINARY OUT
set -euo pipefail
imd=$1
out=$2
rm -rf "$out"
mkdir -p "$out"/{native,text,evt2,evt3,dat,aedat4,hdf5,yarp,motion_log,object_logs,event_array,bag_reader,bag_messages,model_folder,simulation_config}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$imd" simulate --quiet --preset test-hand-130 --duration 0.05 --out "$work/rec"
"$imd" simulate --quiet --preset train --duration 0.6 --out "$work/train"
"$imd" convert --quiet --end 2ms "$work/rec/events.imdev" "$out/native/small.imdev"
"$imd" convert --quiet --end 2ms "$work/rec/events.imdev" "$out/text/small.txt"
"$imd" convert --quiet --end 2ms "$work/rec/events.imdev" "$out/evt2/small.raw"
printf '0 1000.0 AE (100 2050 200 3075 4000000 1)\n1 1000.1 AE (16777215 5 3 7)\n' > "$out/yarp/data.log"
/usr/bin/python3 - "$out/hdf5/small.h5" <<'PY'
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "w") as f:
    g = f.create_group("events")
    g["x"] = np.array([1, 5, 600], np.uint16); g["y"] = np.array([2, 3, 400], np.uint16)
    g["t"] = np.array([0, 10, 20], np.uint32); g["p"] = np.array([1, 0, 1], np.uint8)
    f["t_offset"] = np.int64(1000)
PY
# ROS message payloads: ROS 1 as genpy serialises them, CDR built by hand (encapsulation
# 00 01, then each field aligned to its size).
/usr/bin/python3 - "$out/bag_messages" <<'PY'
import io, struct, sys, genpy, genpy.dynamic
from sensor_msgs.msg import Imu, JointState
out = sys.argv[1]
def ros1(name, msg):
    b = io.BytesIO(); msg.serialize(b); open(out + "/" + name, "wb").write(b.getvalue())
defs = "Header header\nuint32 height\nuint32 width\nEvent[] events\n" + "=" * 80 + "\nMSG: std_msgs/Header\nuint32 seq\ntime stamp\nstring frame_id\n" + "=" * 80 + "\nMSG: dvs_msgs/Event\nuint16 x\nuint16 y\ntime ts\nbool polarity\n"
T = genpy.dynamic.generate_dynamic("dvs_msgs/EventArray", defs)
a = T["dvs_msgs/EventArray"](); a.width, a.height = 240, 180
for i in range(3):
    e = T["dvs_msgs/Event"](); e.x, e.y, e.ts, e.polarity = i, 2 * i, genpy.Time(1, 1000 * i), i % 2; a.events.append(e)
ros1("dvs_event_array.ros1", a)
m = Imu(); m.angular_velocity.x = 0.5; m.linear_acceleration.z = 9.8; ros1("imu.ros1", m)
j = JointState(); j.name = ["a", "bb"]; j.position = [0.1, 0.2]; ros1("joint_state.ros1", j)
class Cdr:
    def __init__(s): s.b = bytearray(b"\x00\x01\x00\x00")
    def put(s, fmt, v):
        n = struct.calcsize(fmt)
        while (len(s.b) - 4) % n: s.b.append(0)
        s.b += struct.pack("<" + fmt, v); return s
    def str(s, t): s.put("I", len(t) + 1); s.b += t.encode() + b"\0"; return s
p = Cdr().put("i", 5).put("I", 0).str("cam").put("I", 480).put("I", 640).put("Q", 1).put("Q", 0).str("evt3").put("B", 0)
words = struct.pack("<8H", 0x8001, 0x6002, 0x0007, 0x2809, 0x3064, 0x4801, 0x5002, 0xA201)
p.put("I", len(words)); p.b += words
open(out + "/event_packet_evt3.cdr", "wb").write(p.b)
PY
head -c 2000 "$work/rec/joints.txt" > "$out/motion_log/joints.txt"
printf '# t_us gx gy gz\n0 1.5 2.5 3.5\n1000 1.0 2.0 3.0\n' > "$out/motion_log/imu.txt"
head -c 4000 "$work/rec/labels.imdarr" > "$out/event_array/labels.imdarr"
head -c 4000 "$work/rec/velocity.imdarr" > "$out/event_array/velocity.imdarr"
cp "$work/rec/meta.json" "$out/simulation_config/meta.json"
# Model folders as the target reads them: a byte saying whether to reseal model.json ('s') or
# not ('r'), then model.json NUL inputs.range NUL the five libsvm models; a real trained model.
"$imd" train --quiet "$work/train" --out "$work/field" --min-clusters 3
{ printf 'r'; cat "$work/field/model.json"; } > "$out/model_folder/flow-field"
"$imd" train --quiet "$work/train" --out "$work/svr" --model svr --cv 2 --c-grid 1 --gamma-grid 1 --nu-grid 0.5 --max-samples 40 --min-clusters 3
for mode in s r; do
  { printf "$mode"; cat "$work/svr/model.json"
    for f in inputs.range mu_vx.svm mu_vy.svm chol_a.svm chol_b.svm chol_c.svm; do printf '\0'; cat "$work/svr/$f"; done
  } > "$out/model_folder/svr-$mode"
done
"$imd" run --quiet "$work/rec" --model "$work/field" --out "$work/run"
head -c 4000 "$work/run/labelled.imdlab" > "$out/event_array/labelled.imdlab"
head -c 4000 "$work/run/event_objects.imdarr" > "$out/event_array/event_objects.imdarr"
cp "$work/rec/objects.txt" "$out/object_logs/objects.txt"
printf 't_us,id,state,x_min,y_min,x_max,y_max,cx,cy,vx,vy,events,confidence\n10000,1,confirmed,3,4,20,30,11.5,17,120.25,-3,42,0.5\n20000,1,lost,5,4,22,30,13.5,17,120.25,-3,0,0.25\n' > "$out/object_logs/objects.csv"

# Bags as ROS's own python3-rosbag writes them (three chunk compressions) and as the tests' MCAP
# and sqlite3 writers do; the first byte tells the target which kind of file it is.
tests=$(cd "$(dirname "$0")/../tests/io" && pwd)
mkdir -p "$work/ros1" "$work/ros2"
/usr/bin/python3 "$tests/write_ros1_bags.py" "$work/ros1"
/usr/bin/python3 "$tests/write_ros2_bags.py" "$work/ros2"
seed() { { printf "$1"; cat "$2"; } > "$out/bag_reader/$3"; }
for c in none bz2 lz4; do seed '\0' "$work/ros1/$c.bag" "ros1-$c"; done
for m in unchunked zstd lz4_nostats zstd_nosummary; do seed '\1' "$work/ros2/$m.mcap" "mcap-$m"; done
seed '\2' "$work/ros2/split/split_0.db3" sqlite3

# The real recordings, cut to their first 64 KiB (the fuzzer mutates small inputs best).
data=${IMD_DATA_DIR:-}
if [ -n "$data" ] && [ -d "$data" ]; then
  cut() { head -c 65536 "$data/$1" > "$out/$2/$(basename "$1")"; }
  cut prophesee_raw/expelliarmus_evt2_sample.raw evt2
  cut prophesee_raw/expelliarmus_evt3_sample.raw evt3
  cut aedat4_dvxplorer_static/sample_ncars.dat dat
  cut aedat4_davis346_handheld/davis.aedat4 aedat4
  cut aedat4_dvxplorer_static/sample.aedat4 aedat4
  cut uzh_event_camera_dataset/shapes_rotation/events.txt text
  cut jstr_davis346_rotation_ball/gyro.txt motion_log
  cut aedat4_davis346_handheld/davis_imu.txt motion_log
  /usr/bin/python3 -c 'import sqlite3, sys; sys.stdout.buffer.write(sqlite3.connect(sys.argv[1]).execute("select data from messages order by id limit 1").fetchone()[0])' \
    "$data/rosbag_event_camera_evt3/test_events_1/test_events_1.db3" > "$out/bag_messages/test_events_1_first.cdr"
fi
echo "fuzz-corpus: $(find "$out" -type f | wc -l) seeds in $out"
