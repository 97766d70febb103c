"""Reading and writing recordings of any format imd reads, whole or streamed in chunks."""

import re

import numpy as np

from . import _imd
from ._events import as_events

_DURATION = re.compile(r"\s*([0-9]+(?:\.[0-9]*)?)\s*(us|ms|s)?\s*")


def duration_us(duration):
    """'10ms', '1.5s', '250us', or a number of µs, as integer microseconds (as the command line reads them)."""
    if isinstance(duration, (int, np.integer)):
        return int(duration)
    if isinstance(duration, float):
        return int(round(duration))
    match = _DURATION.fullmatch(str(duration))
    if not match:
        raise ValueError(f'duration "{duration}": a number with an optional unit (us, ms, s) expected')
    scale = {"s": 1e6, "ms": 1e3}.get(match.group(2), 1.0)
    return int(round(float(match.group(1)) * scale))


def _geometry(geometry):
    return None if geometry is None else (int(geometry[0]), int(geometry[1]))


def read(path, format=None, geometry=None, **options):
    """Every event of a file, and what the file says of itself.

    path: any format imd reads (native .imdev, text, EVT 2.0/3.0 .raw, .dat, AEDAT 4, DSEC HDF5,
    YARP logs, ROS 1 and ROS 2 bags), detected by its magic bytes, else its extension. format: a
    name to skip the detection ("native", "text", "evt2", "evt3", "dat", "aedat4", "hdf5",
    "yarp", "bag"). geometry: (width, height) for files that lack or misstate it. options: the
    command line's reader options, text_time ("auto", "us", "s"), yarp_layout ("2017", "24bit"),
    yarp_channel, yarp_tick_ns, yarp_timestamp_bits, events_topic (a bag's topic of events;
    default its only one), and reorder_window (int µs, default 500: events up to that far behind
    the latest time so far are put back in time order and counted, further back is refused;
    0: strict order).

    Returns (events, info): an array of EVENT_DTYPE, and a dict with path, format, width, height,
    reordered_events and max_reorder_us (how many events were put back in order, the largest
    step back in µs).
    Raises OSError naming the file and the byte or line for a missing, truncated or corrupt file.
    """
    return _imd._read(str(path), format, _geometry(geometry), **options)


class Reader:
    """A recording opened for streaming; made by imd.open(). Iterating gives chunks of 65,536 events."""

    def __init__(self, path, format=None, geometry=None, **options):
        self._reader = _imd._EventReader(str(path), format, _geometry(geometry), **options)

    @property
    def info(self):
        """dict: path, format, width, height."""
        return self._reader.info

    @property
    def reordered(self):
        """(events, max_us): events put back in time order so far, and the largest step back in µs."""
        return self._reader.reordered

    @property
    def width(self):
        return self._reader.info["width"]

    @property
    def height(self):
        return self._reader.info["height"]

    @property
    def fraction_done(self):
        """How much of the file has been read, in [0, 1]."""
        return self._reader.fraction_done

    def read(self, count=None):
        """The next `count` events (fewer at the end; an empty array once it has ended), or all the rest."""
        if count is None:
            return self._reader.read_all()
        chunk = self._reader.next_by_count(int(count))
        return chunk if chunk is not None else np.zeros(0, _imd.EVENT_DTYPE)

    def chunks(self, count=None, duration=None):
        """Consecutive chunks by event count, or by time windows back to back from the first event.

        chunks(count=100000) gives 100,000 events at a time; chunks(duration="10ms") the events
        of each 10 ms window, an empty array for a window without events, so time keeps its pace.
        """
        if (count is None) == (duration is None):
            raise ValueError("chunks: give count or duration, not both")
        if count is not None:
            count = int(count)
            while (chunk := self._reader.next_by_count(count)) is not None:
                yield chunk
        else:
            window = duration_us(duration)
            while (chunk := self._reader.next_by_time(window)) is not None:
                yield chunk

    def __iter__(self):
        return self.chunks(count=1 << 16)

    def close(self):
        self._reader = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def open(path, format=None, geometry=None, **options):  # noqa: A001 (the name the API promises)
    """A recording opened for streaming: `for chunk in imd.open(path).chunks(duration="10ms")`.

    Arguments as imd.read(); memory stays bounded whatever the file's size.
    """
    return Reader(path, format, geometry, **options)


def write(path, events, format=None, geometry=None):
    """Writes events to a file: native (.imdev, the default), text (.txt, .csv), EVT 2.0 (.raw)
    or EVT 3.0 (format="evt3", under .raw too: the header names the encoding).

    format: a name instead of the extension's choice. geometry: the sensor's (width, height),
    by default the smallest that holds the events. Nothing appears under `path` unless the
    whole file was written. Raises ValueError for events out of time order or outside the
    sensor, OSError when the file cannot be written.
    """
    events = as_events(events)
    if geometry is None:
        geometry = (int(events["x"].max()) + 1, int(events["y"].max()) + 1) if len(events) else (1, 1)
    _imd._write(str(path), events, _geometry(geometry), format)
