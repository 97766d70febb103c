"""Readers and writers: every format's events as the C++ readers decode them (`imd convert` to the
native format, decoded here by its layout), the reference decodings beside the real files, and
write -> read round trips."""

import h5py
import numpy as np
import pytest

import imd
from conftest import read_native

REAL_FILES = [
    ("aedat4_davis346_handheld/davis.aedat4", "aedat4", "aedat4_davis346_handheld/davis_events.txt"),
    ("aedat4_dvxplorer_static/sample.aedat4", "aedat4", "aedat4_dvxplorer_static/tonic_sample_events.txt"),
    ("aedat4_dvxplorer_static/sample_ncars.dat", "dat", None),
    ("prophesee_raw/expelliarmus_evt2_sample.raw", "evt2", None),
    ("prophesee_raw/expelliarmus_evt3_sample.raw", "evt3", "prophesee_raw/expelliarmus_evt3_sample_reference.txt"),
    ("jstr_davis346_rotation_ball/events.txt", "text", None),
    ("uzh_event_camera_dataset/shapes_rotation/events.txt", "text", None),
]


def same_events(a, b):
    return len(a) == len(b) and all(np.array_equal(a[f], b[f]) for f in ("t", "x", "y", "p"))


@pytest.mark.parametrize("name,format,reference", REAL_FILES)
def test_reader_equals_the_cpp_reader(name, format, reference, data_dir, imd_cli, tmp_path):
    path = data_dir / name
    events, info = imd.read(path)
    assert info["format"].split(" ")[0] == format
    assert events.dtype == imd.EVENT_DTYPE
    imd_cli("convert", path, tmp_path / "cpp.imdev")
    expected, geometry = read_native(tmp_path / "cpp.imdev")
    assert same_events(events, expected)
    assert (info["width"], info["height"]) == geometry
    if reference:
        text = np.loadtxt(data_dir / reference, dtype=np.int64, comments="#", usecols=(0, 1, 2, 3), ndmin=2)
        assert len(text) == len(events)
        for column, field in enumerate("txyp"):
            # expelliarmus' EVT 3.0 reference has 11 spurious 4096 µs steps in t (tests/io/prophesee_test.cpp).
            if not (field == "t" and format == "evt3"):
                assert np.array_equal(text[:, column], events[field]), field


def test_native_reader_equals_the_cpp_reader(test_recording):
    events, info = imd.read(test_recording / "events.imdev")
    expected, geometry = read_native(test_recording / "events.imdev")
    assert info["format"] == "native" and (info["width"], info["height"]) == geometry
    assert same_events(events, expected)


def test_yarp_reader_equals_the_cpp_reader(imd_cli, tmp_path):
    # The 2017 codec: address (channel << 20) | (y << 10) | (x << 1) | p, raw p 0 = ON; 24-bit ticks of 80 ns.
    lines, t = [], 0
    for bottle in range(20):
        words = []
        for i in range(50):
            t = (t + 997) % (1 << 24)
            x, y, p = (bottle * 7 + i) % 304, (bottle + i * 3) % 240, i % 2
            words += [str(t), str((y << 10) | (x << 1) | p)]
        lines.append(f"{bottle} {1000 + bottle * 0.001:.6f} AE ({' '.join(words)})")
    path = tmp_path / "data.log"
    path.write_text("\n".join(lines) + "\n")
    events, info = imd.read(path, format="yarp", geometry=(304, 240))
    imd_cli("convert", path, tmp_path / "cpp.imdev", "--from", "yarp", "--geometry", "304x240")
    expected, _ = read_native(tmp_path / "cpp.imdev")
    assert info["format"].startswith("yarp") and len(events) == 1000
    assert same_events(events, expected)
    assert np.all(np.diff(events["t"]) >= 0)  # the wraps unwrapped


def test_hdf5_reader_equals_the_cpp_reader(imd_cli, tmp_path):
    rng = np.random.default_rng(5)
    n = 5000
    t = np.sort(rng.integers(0, 2_000_000, n)).astype(np.uint32)
    path = tmp_path / "events.h5"
    with h5py.File(path, "w") as f:
        g = f.create_group("events")
        g["x"] = rng.integers(0, 640, n).astype(np.uint16)
        g["y"] = rng.integers(0, 480, n).astype(np.uint16)
        g["t"] = t
        g["p"] = rng.integers(0, 2, n).astype(np.uint8)
        f["t_offset"] = np.int64(1_000_000)
    events, info = imd.read(path)
    imd_cli("convert", path, tmp_path / "cpp.imdev")
    expected, _ = read_native(tmp_path / "cpp.imdev")
    assert info["format"].startswith("hdf5")
    assert same_events(events, expected)
    assert np.array_equal(events["t"], t.astype(np.int64) + 1_000_000)


@pytest.mark.parametrize("suffix,format", [(".imdev", "native"), (".txt", "text"), (".raw", "evt2")])
def test_write_then_read_gives_the_events_back(suffix, format, tmp_path):
    rng = np.random.default_rng(7)
    n = 20000
    events = np.zeros(n, imd.EVENT_DTYPE)
    events["t"] = np.sort(rng.integers(0, 5_000_000, n))
    events["x"] = rng.integers(0, 640, n)
    events["y"] = rng.integers(0, 480, n)
    events["p"] = rng.integers(0, 2, n)
    path = tmp_path / f"out{suffix}"
    imd.write(path, events, geometry=(640, 480))
    back, info = imd.read(path)
    assert info["format"].split(" ")[0] == format
    assert same_events(back, events)


def test_write_refuses_unsorted_events_and_leaves_no_file(tmp_path):
    events = np.zeros(3, imd.EVENT_DTYPE)
    events["t"] = [5, 3, 9]
    with pytest.raises(ValueError, match="t goes back in time at index 1"):
        imd.write(tmp_path / "bad.imdev", events, geometry=(10, 10))
    assert not (tmp_path / "bad.imdev").exists()


def test_chunks_by_count_and_by_time_cover_the_file(test_recording):
    events, _ = imd.read(test_recording / "events.imdev")
    by_count = list(imd.open(test_recording / "events.imdev").chunks(count=100_000))
    assert [len(c) for c in by_count[:-1]] == [100_000] * (len(by_count) - 1)
    assert same_events(imd.concatenate(by_count), events)
    windows = list(imd.open(test_recording / "events.imdev").chunks(duration="10ms"))
    assert same_events(imd.concatenate(windows), events)
    start = events["t"][0]
    for i, w in enumerate(windows):
        if len(w):
            assert np.all((w["t"] >= start + i * 10_000) & (w["t"] < start + (i + 1) * 10_000))


def test_events_slightly_out_of_order_come_back_sorted_and_counted(data_dir, tmp_path):
    # A real recording with neighbours a few µs apart swapped, every 97th line, rewritten here.
    lines = (data_dir / "uzh_event_camera_dataset/shapes_rotation/events.txt").read_text().splitlines()
    swapped = 0
    for i in range(1, len(lines) - 1, 97):
        a, b = float(lines[i].split()[0]), float(lines[i + 1].split()[0])
        if lines[i][0] != "#" and a < b <= a + 100e-6:
            lines[i], lines[i + 1] = lines[i + 1], lines[i]
            swapped += 1
    assert swapped > 100
    damaged = tmp_path / "events.txt"
    damaged.write_text("\n".join(lines) + "\n")
    text = np.loadtxt(damaged, comments="#", ndmin=2)
    order = np.argsort(np.round(text[:, 0] * 1e6), kind="stable")
    events, info = imd.read(damaged, geometry=(240, 180))
    assert np.array_equal(events["t"], np.round(text[order, 0] * 1e6).astype(np.int64))
    assert np.array_equal(events["x"], text[order, 1].astype(np.uint16))
    assert info["reordered_events"] == swapped
    assert 0 < info["max_reorder_us"] <= 100
    reader = imd.open(damaged, geometry=(240, 180), reorder_window=info["max_reorder_us"])
    assert same_events(imd.concatenate(list(reader.chunks(count=1000))), events)
    assert reader.reordered == (swapped, info["max_reorder_us"])
    with pytest.raises(OSError, match=r"events.txt: line \d+: time goes back .* beyond the reorder window of %d us" % (info["max_reorder_us"] - 1)):
        imd.read(damaged, geometry=(240, 180), reorder_window=info["max_reorder_us"] - 1)
    with pytest.raises(ValueError, match=r"reorder[_ ]window"):
        imd.read(damaged, reorder_window=-1)


def test_missing_and_corrupt_files_raise_oserror_naming_them(tmp_path, test_recording):
    with pytest.raises(OSError, match="nothing.imdev"):
        imd.read(tmp_path / "nothing.imdev")
    cut = tmp_path / "cut.imdev"
    cut.write_bytes((test_recording / "events.imdev").read_bytes()[:1000])
    with pytest.raises(OSError, match=r"cut.imdev: byte \d+"):
        imd.read(cut)


def test_motion_logs_as_arrays(test_recording, data_dir):
    t, q = imd.read_joints(test_recording / "joints.txt")
    text = np.loadtxt(test_recording / "joints.txt", comments="#")
    assert np.array_equal(t, text[:, 0].astype(np.int64)) and np.allclose(q, text[:, 1:])
    t, v, source = imd.recording_velocities(data_dir / "jstr_davis346_rotation_ball")
    gyro = np.loadtxt(data_dir / "jstr_davis346_rotation_ball/gyro.txt", comments="#")
    assert source == "gyro" and v.shape == (len(gyro), 3)
    assert np.array_equal(t, gyro[:, 1].astype(np.int64)) and np.allclose(v, gyro[:, 2:5], atol=1e-4)


# The event_camera bags, with the counts event_camera_py's own tests assert (the data's README).
@pytest.mark.parametrize("name, off, on", [
    ("rosbag_event_camera_evt3/test_events_1.bag", 218_291, 125_183),
    ("rosbag_event_camera_evt3/test_events_1", 218_291, 125_183),  # the ROS 2 folder (.db3)
    ("rosbag_event_camera_evt3/test_events_2/test_events_2_0.mcap", 360_223, 211_043),
])
def test_bags_read_as_upstream_counts_them(name, off, on, data_dir):
    events, info = imd.read(data_dir / name, events_topic="/event_camera/events")
    assert info["format"] == "bag"
    assert (np.count_nonzero(events["p"] == 0), np.count_nonzero(events["p"] == 1)) == (off, on)
    assert same_events(imd.concatenate(list(imd.open(data_dir / name).chunks(count=50_000))), events)
    with pytest.raises(OSError, match="no_such_topic"):
        imd.read(data_dir / name, events_topic="/no_such_topic")
