"""Inputs the package refuses, with messages that say what is wrong; and arrays that cross
into C++ without a copy when their layout is imd's."""

import numpy as np
import pytest

import imd


def events_of(n=10, width=64, height=48):
    e = np.zeros(n, imd.EVENT_DTYPE)
    e["t"] = np.arange(n) * 10
    e["x"] = np.arange(n) % width
    e["y"] = np.arange(n) % height
    e["p"] = np.arange(n) % 2
    return e


def test_an_array_of_imds_layout_is_not_copied():
    events = events_of(1000)
    assert imd._imd._event_address(imd.as_events(events)) == events.ctypes.data
    assert imd.as_events(events) is events


def test_other_integer_types_and_orders_are_converted():
    events = events_of(100)
    other = np.zeros(100, [("p", "?"), ("y", "<i4"), ("x", "<i8"), ("t", "<u8")])
    for f in ("t", "x", "y"):
        other[f] = events[f]
    other["p"] = events["p"].astype(bool)
    converted = imd.as_events(other)
    assert converted.dtype == imd.EVENT_DTYPE and converted.tobytes() == events.tobytes()
    assert imd._imd._event_address(converted) != other.ctypes.data
    s1, _ = imd.CornerDetector(64, 48).process(events)
    s2, _ = imd.CornerDetector(64, 48).process(other)
    assert np.array_equal(s1, s2)


@pytest.mark.parametrize("array,message", [
    (np.zeros(4, [("t", "<f8"), ("x", "<u2"), ("y", "<u2"), ("p", "u1")]), "field 't' is float64, expected an integer type"),
    (np.zeros(4, [("ts", "<i8"), ("x", "<u2"), ("y", "<u2"), ("p", "u1")]), "no field 't'"),
    (np.zeros((4, 4), np.int64), "structured array with fields t, x, y, p"),
    (np.array([(0, -1, 0, 0)], [("t", "<i8"), ("x", "<i4"), ("y", "<u2"), ("p", "u1")]), r"field 'x' has -1 at index 0"),
    (np.array([(0, 1, 1, 2)], [("t", "<i8"), ("x", "<u2"), ("y", "<u2"), ("p", "u1")]), r"field 'p' has 2 at index 0"),
])
def test_wrong_arrays_raise_valueerror_naming_the_field(array, message):
    with pytest.raises(ValueError, match=message):
        imd.CornerDetector(64, 48).process(array)


def test_unsorted_t_is_refused_within_and_across_calls():
    detector = imd.CornerDetector(64, 48)
    events = events_of(10)
    events["t"][5] = 1
    with pytest.raises(ValueError, match=r"t goes back in time at index 5 \(1 µs after 40 µs\)"):
        detector.process(events)
    detector = imd.CornerDetector(64, 48)
    detector.process(events_of(10)[5:])
    with pytest.raises(ValueError, match="t goes back in time at index 0"):
        detector.process(events_of(10)[:5])


def test_coordinates_outside_the_sensor_are_refused(cli_model):
    events = events_of(10)
    events["x"][3] = 64
    with pytest.raises(ValueError, match=r"event 3 at \(64, 3\) lies outside the 64x48 sensor"):
        imd.CornerDetector(64, 48).process(events)
    events["x"][3] = 304
    with pytest.raises(ValueError, match="outside the 304x240 sensor"):
        imd.Pipeline(imd.Model.load(cli_model), 304, 240).process(events)


def test_a_model_for_another_sensor_is_refused(cli_model):
    with pytest.raises(ValueError, match="the model was trained on a 304x240 sensor, these events are from a 64x48 one"):
        imd.Pipeline(imd.Model.load(cli_model), 64, 48)


def test_a_velocity_of_the_wrong_width_is_refused(cli_model):
    model = imd.Model.load(cli_model)
    pipeline = imd.Pipeline(model, 304, 240)
    with pytest.raises(ValueError, match="push_velocity: 3 velocity values, the model takes 6"):
        pipeline.push_velocity(0, [1, 2, 3])
    with pytest.raises(ValueError, match="push_velocities: 2 velocity values, the model takes 6"):
        pipeline.push_velocities([0, 1], np.zeros((2, 2)))
    with pytest.raises(ValueError, match=r"velocities: shape \(N, 6\) expected"):
        model.predict(np.zeros((3, 4)))


def test_impossible_parameters_and_unknown_keywords():
    with pytest.raises(ValueError, match="sobel=4: must be one of 3, 5, got 4"):
        imd.CornerDetector(64, 48, sobel=4)
    with pytest.raises(ValueError, match='preset "papr"'):
        imd.CornerDetector(64, 48, preset="papr")
    with pytest.raises(TypeError, match="unexpected keyword argument 'corner_treshold'"):
        imd.CornerDetector(64, 48, corner_treshold=3)
    with pytest.raises(ValueError, match="sensor 0x48"):
        imd.Tracker(0, 48)
    with pytest.raises(OSError, match="/nonexistent/model: not a model folder"):
        imd.Model.load("/nonexistent/model")


@pytest.mark.parametrize("make,message", [
    (lambda: imd.CornerDetector(64, 48, sigma=float("nan")), r"sigma=nan: must be a number within \[0.05, 100\] px, got nan"),
    (lambda: imd.CornerDetector(64, 48, corner_threshold=1e300), r"corner_threshold=1e\+300: must be a number within"),
    (lambda: imd.Tracker(64, 48, distance=1e-300), r"distance=1e-300: must be a number within \[0.5, 1000\] px"),
    (lambda: imd.Tracker(64, 48, fifo=99999999999), r"fifo=99999999999: must be a whole number within \[2, 100000\]"),
    (lambda: imd.Tracker(64, 48, fit_span=float("inf")), r"fit_span=inf: must be a number within \[0, 3600\] s"),
])
def test_keywords_take_the_command_lines_ranges(make, message):
    """The same checks as the option of the same name on the command line (src/cli/option_values.hpp)."""
    with pytest.raises(ValueError, match=message):
        make()


def test_training_and_pipeline_keywords_are_checked_like_their_options(cli_model, train_recording):
    model = imd.Model.load(cli_model)
    with pytest.raises(ValueError, match=r"prediction_step=1e-300: must be a number within \[1e-06, 1\] s"):
        imd.Pipeline(model, 304, 240, backend="cpu", prediction_step=1e-300)
    with pytest.raises(ValueError, match=r"min_clusters=-1: must be a whole number within"):
        imd.Model.train([train_recording], min_clusters=-1)
    with pytest.raises(ValueError, match=r"c_grid=\[1.0, nan\]: must be a number within"):
        imd.Model.train([train_recording], kind="svr", c_grid=[1.0, float("nan")])
    with pytest.raises(ValueError, match=r"noise_bound=nan: must be a number within"):
        imd.Model.train([train_recording], noise_bound=float("nan"))


def test_help_reads_well():
    text = imd.Pipeline.__doc__
    assert "push_velocity" in text and "LABELLED_DTYPE" in text
    assert "process" in imd.CornerDetector.__doc__


def test_concatenate_keeps_the_layout_byte_for_byte():
    a, b = events_of(5), events_of(7)
    joined = imd.concatenate([a, b])
    assert joined.dtype == imd.EVENT_DTYPE and joined.tobytes() == a.tobytes() + b.tobytes()


def test_the_gil_is_released_while_cpp_works(test_recording):
    # Held, the main thread could not run a single bytecode until process() returned.
    import threading

    events, info = imd.read(test_recording / "events.imdev")
    events = imd.concatenate([events] * 3)
    events["t"] = np.arange(len(events))
    detector = imd.CornerDetector(info["width"], info["height"], backend="cpu", threads=1)
    started = threading.Event()

    def work():
        started.set()
        detector.process(events)

    worker = threading.Thread(target=work)
    worker.start()
    started.wait()
    spins = 0
    while worker.is_alive():
        spins += 1
    worker.join()
    assert spins > 1000


def test_velocities_that_are_not_finite_or_go_back_in_time_are_refused(cli_model):
    pipeline = imd.Pipeline(imd.Model.load(cli_model), 304, 240)
    with pytest.raises(ValueError, match="push_velocity: row 0, value 2 is nan, not a finite number"):
        pipeline.push_velocity(0, [0, 0, float("nan"), 0, 0, 0])
    with pytest.raises(ValueError, match="push_velocity: row 0, value 0 is inf"):
        pipeline.push_velocity(0, [float("inf"), 0, 0, 0, 0, 0])
    pipeline.push_velocity(1000, np.zeros(6))
    with pytest.raises(ValueError, match="push_velocity: row 0: time goes back from 1000 to 999 us"):
        pipeline.push_velocity(999, np.zeros(6))
    with pytest.raises(ValueError, match="push_velocities: row 2: time goes back from 3000 to 2500 us"):
        pipeline.push_velocities([2000, 3000, 2500], np.zeros((3, 6)))
    v = np.zeros((2, 6))
    v[1, 4] = np.nan
    with pytest.raises(ValueError, match="push_velocities: row 1, value 4 is nan"):
        pipeline.push_velocities([2000, 3000], v)
    # A refused call pushed nothing: 2000 still follows the 1000 pushed before.
    pipeline.push_velocities([2000, 2000, 3000], np.zeros((3, 6)))


def test_a_fifo_is_refused_at_once(tmp_path):
    # In a child with a timeout: a reader that opened the FIFO would wait for a writer forever.
    import os
    import subprocess
    import sys
    fifo = tmp_path / "events.fifo"
    os.mkfifo(fifo)
    script = ("import imd, sys\ntry:\n    imd.read(sys.argv[1])\nexcept OSError as e:\n    print(e)\n")
    r = subprocess.run([sys.executable, "-c", script, str(fifo)], capture_output=True, text=True, timeout=20)
    assert r.stdout.strip() == f"{fifo}: not a regular file (a FIFO)", r.stdout + r.stderr
    with pytest.raises(OSError, match="not a regular file \\(a folder\\)"):
        imd.read(str(tmp_path))


def test_a_bad_lines_control_bytes_are_escaped(tmp_path):
    path = tmp_path / "events.txt"
    path.write_bytes(b"# t x y p\n1 2 3 1\n5 6\r\x1b[2J 7 \xff1\n")
    with pytest.raises(OSError) as e:
        imd.read(str(path))
    message = str(e.value)
    assert message == f'{path}: line 3: expected `t x y p`, got "5 6\\r\\x1b[2J 7 \\xff1"', message
    assert not any(ord(c) < 0x20 for c in message)
