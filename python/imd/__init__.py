"""imd: independently moving objects in the events of a camera on a moving robot.

The method of Vasco et al., ICAR 2017, as numpy in, numpy out:

    events, info = imd.read("recording/events.imdev")          # any format imd reads
    model = imd.Model.load("model")                              # or imd.Model.train([...])
    pipe = imd.Pipeline(model, info["width"], info["height"])
    t, v, _ = imd.recording_velocities("recording")
    pipe.push_velocities(t, v)
    labelled = pipe.process(events)                              # vx, vy, cluster, distance, independent

Events are structured arrays of EVENT_DTYPE (t int64 µs, x, y uint16, p uint8); arrays with
those fields in other integer types are converted, others refused with a ValueError. Every
stage keeps its state across calls, so a recording may be fed whole or chunk by chunk with the
same result, exactly as the C++ library and `imd run` give it. Keyword arguments are the
command line's options without dashes (corner_threshold=, fit_span=, ...), and preset="paper"
is `--preset paper`. The GIL is released while C++ works. Errors carry the C++ message: OSError
for files (naming the file and byte or line), ValueError for bad arrays or parameters.
"""


import collections

import numpy as np

from . import _imd
from ._events import EVENT_DTYPE, FLOW_DTYPE, LABELLED_DTYPE, TRACK_DTYPE, as_events, concatenate, empty_events
from ._reader import Reader, duration_us, open, read, write

__version__ = _imd.__version__

__all__ = [
    "EVENT_DTYPE", "FLOW_DTYPE", "LABELLED_DTYPE", "TRACK_DTYPE", "CornerDetector", "Model", "Output", "Pipeline", "Reader",
    "Tracker",
    "as_events", "concatenate", "duration_us", "empty_events", "evaluate", "open", "read", "read_array", "read_imu",
    "read_joints", "recording_velocities", "simulate", "simulation_presets", "write",
]


class CornerDetector:
    """The event-based Harris corner stage (exact: the same integer scores as `imd corners`).

    CornerDetector(width, height, backend="auto", threads=None, preset="imd", **harris)
    backend: "auto" (Vulkan on a GPU, else the CPU path), "vulkan" or "cpu"; threads: the CPU
    path's (default all cores). harris: radius, window_events, sobel, sigma, k,
    corner_threshold, split_polarity (the `imd corners` options).

    process(events) -> (scores int64, corner bool), one of each per event; the local surfaces
    persist across calls, so chunks give what one call on all of them gives.
    """

    def __init__(self, width, height, backend="auto", threads=None, preset="imd", **harris):
        self._stage = _imd._CornerDetector(int(width), int(height), backend, threads, preset, **harris)

    def process(self, events):
        """Scores and corner flags of the events (sorted by t, inside the sensor)."""
        return self._stage.process(as_events(events))

    @property
    def backend(self):
        """dict: name ("vulkan", "avx-512", "portable"), device, threads, reason, fallback_reason."""
        return self._stage.backend


class Tracker:
    """Corner clustering and tracking (Algorithm 1 and imd's flow that tracks).

    Tracker(width, height, preset="imd", **tracker) with the `imd track` options: distance,
    fifo, refresh, informative, centroid, join_window, max_span, border, time_scale,
    predict_position, fit_span, fit_travel, fit_span_max, fit_agreement, fit_min, span_events, outlier,
    break_events, drift, drift_weight.

    process(events, corner) -> flow events (FLOW_DTYPE: t, x, y, p, vx, vy px/s, cluster,
    cluster_events, span_s, var_vx, cov_vxvy, var_vy, fit_events), one per corner event of an
    informative cluster.
    """

    def __init__(self, width, height, preset="imd", **tracker):
        self._stage = _imd._Tracker(int(width), int(height), preset, **tracker)

    def process(self, events, corner):
        """Flow events of the events flagged as corners (CornerDetector.process's mask)."""
        return self._stage.process(as_events(events), np.asarray(corner, dtype=bool))

    @property
    def active_clusters(self):
        return self._stage.active_clusters


class Model:
    """The ego-motion model: from the robot's velocity, the mean and covariance of the scene's flow.

    Model.train(recordings, kind=None, preset="imd", **options) trains as `imd train` does
    (the same options give the same model folder); Model.load(folder) reads one; save(folder)
    writes it whole or not at all. kind: "flow-field" (default), "svr" (the paper's five
    nu-SVR regressors; the default with preset="paper") or "svr-position".
    """

    def __init__(self, model):
        self._model = model

    @staticmethod
    def train(recordings, kind=None, preset="imd", **options):
        """A model from recording folders of a static scene (events plus joints.txt or imu.txt).

        options: the `imd train` options without dashes: velocity ("auto", "encoders",
        "gyro"), window, noise_bound, velocity_fit, cv, c_grid, gamma_grid, nu_grid (lists),
        max_samples, min_clusters, recent, time_aligned, threads, and every corner and
        tracking option.
        """
        if isinstance(recordings, (str, bytes)) or not hasattr(recordings, "__iter__"):
            recordings = [recordings]
        return Model(_imd._Model.train([str(r) for r in recordings], kind or "", preset, **options))

    @staticmethod
    def load(folder):
        """A model folder written by `imd train` or Model.save (OSError naming the file that is wrong)."""
        return Model(_imd._Model.load(str(folder)))

    def save(self, folder):
        """Writes the model folder (under a temporary name, then renamed over any old one)."""
        self._model.save(str(folder))

    @property
    def kind(self):
        return self._model.kind

    @property
    def input_dimensions(self):
        """Velocity values per sample the model takes (6 joints, 3 gyro axes, ...)."""
        return self._model.input_dimensions

    @property
    def report(self):
        """dict: what training chose and measured (model.json, plus the training run's summary)."""
        return self._model.report

    def predict(self, velocities, x=None, y=None):
        """(means (N, 2) px/s, covariances (N, 2, 2)) for velocities of shape (N, input_dimensions).

        Position-aware kinds predict at pixels x, y (arrays of N); without them, at the centre.
        """
        velocities = np.atleast_2d(np.asarray(velocities, dtype=np.float64))
        return self._model.predict(velocities, None if x is None else np.asarray(x, np.float64),
                                   None if y is None else np.asarray(y, np.float64))

    def __repr__(self):
        return f"imd.Model(kind={self.kind!r}, input_dimensions={self.input_dimensions})"


Output = collections.namedtuple("Output", ["flow", "labels", "objects", "tracks"])
Output.__doc__ = "What Pipeline(objects=True) gives per call: flow labels, every event's label and object, the tracks' rows."


class Pipeline:
    """The whole method, streaming: events -> corners -> tracked flow -> labelled flow events.

    Pipeline(model, width, height, backend="auto", threshold=4.0, threads=None, overlap=None,
             deferred=False, preset="imd", **options)
    threshold: T on the Mahalanobis distance. options: every `imd run` option without dashes
    (corner, tracking and classification: time_aligned, fit_covariance, prediction_step).
    overlap: find the next chunk's corners while this one is tracked (None: on, as `imd run`);
    the labels are the same either way. deferred: the overlap runs on across calls, as in
    `imd run`: a call of at least 32768 events holds its last 16384-event chunk back, and that
    chunk's labels come with the next process() or with finish(); concatenated, the same labels.

    push_velocity(t, v) / push_velocities(t, v): the robot's velocity from time t on, in time
    order (as many values as model.input_dimensions). process(events) -> labelled flow events
    (LABELLED_DTYPE: the flow event's fields plus distance and independent). finish() at the
    end of a recording hands out the velocity samples after the last event and returns the
    labels still held back (none unless deferred).

    objects=True runs the object stage as `imd run` does: process() and finish() then return
    an Output of four arrays: flow (the labelled flow events), labels (uint8, one per event of
    the call in order: 1 independent motion), objects (uint32, the event's track id, 0 none) and
    tracks (objects.csv's rows, TRACK_DTYPE; state 0 tentative, 1 confirmed, 2 lost). With
    deferred, the held-back chunk's events come with the next call, as its flow labels do.
    """

    def __init__(self, model, width, height, backend="auto", threshold=4.0, threads=None, overlap=None, deferred=False,
                 preset="imd", objects=False, **options):
        if not isinstance(model, Model):
            raise ValueError(f"model: an imd.Model expected, got {type(model).__name__}")
        self.model = model
        self.objects = bool(objects)
        self._stage = _imd._Pipeline(model._model, int(width), int(height), backend, threads, overlap, bool(deferred), preset,
                                     self.objects, threshold=float(threshold), **options)

    def push_velocity(self, t, v):
        """The robot's velocity v (one value per model input) from time t (µs, the events' clock) on."""
        self._stage.push_velocity(int(t), [float(x) for x in np.ravel(v)])

    def push_velocities(self, t, v):
        """Many velocity samples at once: t of shape (N,), v of shape (N, input_dimensions)."""
        self._stage.push_velocities(np.asarray(t, np.int64), np.atleast_2d(np.asarray(v, np.float64)))

    def process(self, events):
        """The labelled flow events of these events (sorted by t, after those of earlier calls);
        with objects=True, an Output (flow, labels, objects, tracks)."""
        if self.objects:
            return Output(*self._stage.process_objects(as_events(events)))
        return self._stage.process(as_events(events))

    def finish(self):
        """At the end of a recording: hands out the velocity samples after its last event, and
        returns the labelled flow events still held back (deferred; else an empty array); with
        objects=True an Output, with the last period's tracks."""
        if self.objects:
            return Output(*self._stage.finish_objects())
        return self._stage.finish()

    @property
    def statistics(self):
        """dict: events, corner_events, flow_events, independent_events, velocity_samples and seconds per stage."""
        return self._stage.statistics

    @property
    def backend(self):
        """dict: the corner stage's name, device, threads, reason, fallback_reason."""
        return self._stage.backend


def read_array(path):
    """An imd per-event array as numpy: labels.imdarr (uint8), velocity.imdarr (vx, vy px/s),
    corner scores (int64), flow events (.imdflow, FLOW_DTYPE) or labelled flow events
    (labelled.imdlab, what `imd run` writes, LABELLED_DTYPE)."""
    return _imd.read_array(str(path))


def read_joints(path, topic=None):
    """A joint encoder log (joints.txt) as (t int64 µs, q float64 (N, joints) degrees).

    path may be a ROS bag: its sensor_msgs/JointState topic (topic, or the bag's only one), the
    positions in degrees in the first message's joint order, on ROS time.
    """
    return _imd.read_joints(str(path), topic or "")


def read_imu(path, topic=None):
    """An IMU log (imu.txt) as (t int64 µs, gyroscope float32 (N, 3) °/s, accelerometer float32 (N, 3) g).

    path may be a ROS bag: its sensor_msgs/Imu topic (topic, or the bag's only one), on ROS time.
    """
    return _imd.read_imu(str(path), topic or "")


def recording_velocities(recording, source="auto", window=20, noise_bound=0.02, velocity_fit=2, time_offset_us=0):
    """The robot's velocity over a recording folder, as `imd train` and `imd run` see it.

    Returns (t int64 µs, v float64 (N, dims), source): joints.txt differentiated by the
    adaptive-window estimator (°/s; window, noise_bound, velocity_fit are its options), or
    imu.txt / gyro.txt's gyroscope. source: "auto" (encoders where the folder has them),
    "encoders" or "gyro". time_offset_us: the log's clock against the events' (log time + it =
    event time, as `imd align` finds it and --time-offset takes it).
    """
    return _imd.recording_velocities(str(recording), source, int(window), float(noise_bound), int(velocity_fit), int(time_offset_us))


def simulation_presets():
    """The simulator's presets (the paper's protocol)."""
    return list(_imd._simulation_presets())


def simulate(preset, seed=1, duration=None, out=None, geometry=None, config=None):
    """Writes a simulated recording folder, as `imd simulate` does, and returns its summary.

    preset: one of simulation_presets(); seed: the same seed gives the same bytes; duration:
    simulated seconds (default the preset's); geometry: (width, height); config: a dict of
    simulation parameters (the keys of any recording's meta.json). The folder holds
    events.imdev, joints.txt, labels.imdarr, velocity.imdarr, roi.txt and meta.json.
    """
    if out is None:
        raise ValueError("simulate: out= (the recording folder to write) is required")
    return _imd._simulate(preset, int(seed), None if duration is None else float(duration), str(out),
                          None if geometry is None else (int(geometry[0]), int(geometry[1])), config)


def evaluate(labelled, truth, roi=False, window="10ms", bin="50ms"):
    """Scores labelled flow events against a recording's ground truth, as `imd eval` does.

    labelled: Pipeline.process's array (all of a run on the recording) or a labelled.imdlab
    path; truth: the recording folder (labels.imdarr, or roi.txt with roi=True). Returns the
    figures of eval.json: flow_events, positives, average_precision, precision_at_recall,
    interpolated_precision and windows (mean_iou, detection_rate, ...).
    """
    if not isinstance(labelled, str) and hasattr(labelled, "__fspath__"):
        labelled = str(labelled)
    return _imd._evaluate(labelled, str(truth), bool(roi), duration_us(window), duration_us(bin))
