"""Event arrays: numpy structured arrays with fields t (int64 µs), x, y (uint16), p (uint8).

The names are tonic's and expelliarmus'; the layout is imd's 16-byte Event, so an array of
EVENT_DTYPE reaches the C++ stages without a copy. Arrays with the same fields in other
integer types or another order are converted; anything else is refused with a ValueError
naming the field.
"""

import numpy as np

from . import _imd

EVENT_DTYPE = _imd.EVENT_DTYPE
FLOW_DTYPE = _imd.FLOW_DTYPE
LABELLED_DTYPE = _imd.LABELLED_DTYPE
TRACK_DTYPE = _imd.TRACK_DTYPE

_LIMITS = {"t": (-(2**63), 2**63 - 1), "x": (0, 65535), "y": (0, 65535), "p": (0, 1)}


def as_events(events, what="events"):
    """The events as a contiguous array of EVENT_DTYPE: the array itself when it already is one."""
    if not isinstance(events, np.ndarray) or events.dtype.names is None:
        raise ValueError(f"{what}: a numpy structured array with fields t, x, y, p expected, got "
                         f"{type(events).__name__}{'' if not isinstance(events, np.ndarray) else ' of dtype ' + str(events.dtype)}")
    if events.ndim != 1:
        raise ValueError(f"{what}: a 1-D array expected, got shape {events.shape}")
    if events.dtype == EVENT_DTYPE and events.flags.c_contiguous and events.ctypes.data % 8 == 0:
        return events
    for field in ("t", "x", "y", "p"):
        if field not in events.dtype.names:
            raise ValueError(f"{what}: no field '{field}' (fields: {', '.join(events.dtype.names)}); "
                             "expected t (µs), x, y, p")
        kind = events.dtype[field]
        if not (np.issubdtype(kind, np.integer) or (field == "p" and kind == np.bool_)):
            raise ValueError(f"{what}: field '{field}' is {kind}, expected an integer type"
                             + (" (microseconds)" if field == "t" else ""))
    converted = np.zeros(len(events), EVENT_DTYPE)
    for field, (low, high) in _LIMITS.items():
        column = events[field]
        if len(column) and column.dtype != np.bool_:
            lowest, highest = int(column.min()), int(column.max())
            if lowest < low or highest > high:
                bad = int(np.argmax((column < low) | (column > high)))
                raise ValueError(f"{what}: field '{field}' has {int(column[bad])} at index {bad}, outside [{low}, {high}]")
        converted[field] = column
    return converted


def empty_events(n=0):
    """An array of n zeroed events of EVENT_DTYPE."""
    return np.zeros(n, EVENT_DTYPE)


def concatenate(arrays):
    """Arrays of one of imd's dtypes joined into one of the same dtype, padding bytes zero.

    np.concatenate packs the fields of structured arrays (and with dtype= leaves the padding
    undefined), so its result is no longer imd's layout; this keeps it, byte for byte.
    """
    arrays = list(arrays)
    if not arrays:
        return np.zeros(0, EVENT_DTYPE)
    dtype = arrays[0].dtype
    if any(a.dtype != dtype for a in arrays):
        raise ValueError("concatenate: the arrays' dtypes differ")
    out = np.zeros(sum(len(a) for a in arrays), dtype)
    raw = out.view(np.uint8).reshape(len(out), dtype.itemsize) if len(out) else None
    start = 0
    for a in arrays:
        if len(a):
            raw[start:start + len(a)] = np.ascontiguousarray(a).view(np.uint8).reshape(len(a), dtype.itemsize)
        start += len(a)
    return out
