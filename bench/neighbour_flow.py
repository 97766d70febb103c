#!/usr/bin/env python3
"""What a flow event's neighbours could add to its velocity, on simulated recordings (an offline what-if).

Each flow event's velocity is replaced by one fitted to it and to the latest velocities of the
other clusters that gave flow within --window ms and --radius px of it: their precision-weighted
mean (--field mean), or a similarity motion field v0 + [[a, -b], [b, a]] d fitted to them by
weighted least squares and read at the event (--field similarity: a rotation and scaling of the
image, as a box turning on its pivot makes). Neighbours farther than --gate standard deviations
(their fit variance plus the event's) from the fit are dropped and the fit made again; an event
with fewer than two agreeing neighbours keeps its own velocity. Prints, per run and their mean,
the background's and the object's median relative errors before and after, and how far apart
the true velocities of two of the object's clusters lie at one time (within 3 ms), which bounds
what neighbours can tell a cluster. docs/experiments.md, "Where the object's error is
left", used it.

    PYTHONPATH=build/python python3 bench/neighbour_flow.py REC LABELLED.imdlab [REC LABELLED.imdlab ...]
        [--radius 25] [--window 20] [--gate 3] [--field similarity]
"""
import argparse

import numpy as np

import imd
from false_positive_spans import recording_index


def field_fit(dx, dy, vx, vy, weight, field):
    # The field's parameters (v0x, v0y, a, b) by weighted least squares; a = b = 0 for the mean.
    if field == "mean":
        return np.array([(weight * vx).sum() / weight.sum(), (weight * vy).sum() / weight.sum(), 0.0, 0.0])
    n = len(dx)
    design = np.zeros((2 * n, 4))
    design[:n, 0], design[:n, 2], design[:n, 3] = 1, dx, -dy
    design[n:, 1], design[n:, 2], design[n:, 3] = 1, dy, dx
    root = np.sqrt(np.r_[weight, weight])
    return np.linalg.lstsq(design * root[:, None], np.r_[vx, vy] * root, rcond=None)[0]


def from_neighbours(labelled, radius, window_us, gate, field):
    # Each flow event's velocity fitted to its own and its agreeing neighbours' (in time order).
    t = labelled["t"].astype(np.int64)
    x, y = labelled["x"].astype(np.float64), labelled["y"].astype(np.float64)
    vx, vy = labelled["vx"].astype(np.float64), labelled["vy"].astype(np.float64)
    variance = np.maximum((labelled["var_vx"] + labelled["var_vy"]).astype(np.float64) / 2, 1e-3)
    _, cluster = np.unique(labelled["cluster"], return_inverse=True)
    latest_t = np.full(cluster.max() + 1, np.iinfo(np.int64).min // 2)
    latest = np.zeros((cluster.max() + 1, 5))  # each cluster's latest flow event: x, y, vx, vy, variance
    out_vx, out_vy = vx.copy(), vy.copy()
    for i in np.argsort(t, kind="stable"):
        c = cluster[i]
        near = np.flatnonzero(latest_t > t[i] - window_us)
        near = near[near != c]
        near = near[(latest[near, 0] - x[i]) ** 2 + (latest[near, 1] - y[i]) ** 2 <= radius * radius]
        if len(near) >= 2:
            dx, dy = np.r_[0, latest[near, 0] - x[i]], np.r_[0, latest[near, 1] - y[i]]
            nvx, nvy, nvar = np.r_[vx[i], latest[near, 2]], np.r_[vy[i], latest[near, 3]], np.r_[variance[i], latest[near, 4]]
            v0x, v0y, a, b = field_fit(dx, dy, nvx, nvy, 1 / nvar, field)
            misfit = ((nvx - (v0x + a * dx - b * dy)) ** 2 + (nvy - (v0y + b * dx + a * dy)) ** 2) / (nvar + variance[i])
            keep = misfit <= gate * gate
            keep[0] = True
            if keep.sum() >= 3:
                out_vx[i], out_vy[i] = field_fit(dx[keep], dy[keep], nvx[keep], nvy[keep], 1 / nvar[keep], field)[:2]
        latest_t[c] = t[i]
        latest[c] = x[i], y[i], vx[i], vy[i], variance[i]
    return out_vx, out_vy


def truth_apart(labelled, positive, vx, vy, rng):
    # Median distance between the true velocities of two of the object's clusters' flow events
    # within 3 ms of each other (up to 4000 random pairs).
    i = np.flatnonzero(positive)
    i = i[np.argsort(labelled["t"][i], kind="stable")]
    t, cluster = labelled["t"][i].astype(np.int64), labelled["cluster"][i]
    apart = []
    for k in rng.choice(len(i), size=min(4000, len(i)), replace=False):
        low, high = np.searchsorted(t, [t[k] - 3000, t[k] + 3000])
        other = np.arange(low, high)
        other = other[cluster[other] != cluster[k]]
        if len(other):
            j = other[rng.integers(len(other))]
            apart.append(np.hypot(vx[i[k]] - vx[i[j]], vy[i[k]] - vy[i[j]]))
    return np.median(apart) if apart else np.nan


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("pairs", nargs="+", help="REC LABELLED.imdlab, one pair per run")
    parser.add_argument("--radius", type=float, default=25, help="px")
    parser.add_argument("--window", type=float, default=20, help="ms")
    parser.add_argument("--gate", type=float, default=3, help="standard deviations")
    parser.add_argument("--field", choices=["mean", "similarity"], default="similarity")
    args = parser.parse_args()
    if len(args.pairs) % 2:
        parser.error("give a recording and a labelled file for each run")
    rng = np.random.default_rng(0)
    rows = []
    for recording, labelled_path in zip(args.pairs[::2], args.pairs[1::2]):
        events, _ = imd.read(f"{recording}/events.imdev")
        labelled = imd.read_array(labelled_path)
        index = recording_index(events, labelled, recording, labelled_path)
        positive = imd.read_array(f"{recording}/labels.imdarr")[index] == 1
        truth = imd.read_array(f"{recording}/velocity.imdarr")
        vx, vy = truth["vx"][index].astype(np.float64), truth["vy"][index].astype(np.float64)
        speed = np.hypot(vx, vy)
        counted = speed >= 1.0
        new_vx, new_vy = from_neighbours(labelled, args.radius, args.window * 1e3, args.gate, args.field)
        before = np.hypot(labelled["vx"] - vx, labelled["vy"] - vy) / np.maximum(speed, 1e-9)
        after = np.hypot(new_vx - vx, new_vy - vy) / np.maximum(speed, 1e-9)
        row = [np.median(before[~positive & counted]), np.median(after[~positive & counted]),
               np.median(before[positive & counted]), np.median(after[positive & counted]),
               truth_apart(labelled, positive & counted, vx, vy, rng), np.median(speed[positive & counted])]
        rows.append(row)
        print(f"{labelled_path}: background {row[0]:.3f} -> {row[1]:.3f}, object {row[2]:.3f} -> {row[3]:.3f}; "
              f"two object clusters' true velocities {row[4]:.1f} px/s apart (its speed {row[5]:.1f} px/s)")
    mean = np.nanmean(np.array(rows), axis=0)
    print(f"mean of {len(rows)} runs: background {mean[0]:.4f} -> {mean[1]:.4f}, object {mean[2]:.4f} -> {mean[3]:.4f}; "
          f"object clusters' true velocities {mean[4]:.1f} px/s apart (speed {mean[5]:.1f} px/s)")


if __name__ == "__main__":
    main()
