#!/usr/bin/env python3
"""Where a run's flow errors come from, on a simulated recording.

For the background and the object: the median and 90th percentile of the relative velocity
error |v - v_true| / |v_true| (events slower than 1 px/s left out, as imd eval does); by true
speed (fifths), the median relative and absolute error and fit span; and by local purity, the
share of the flow events of the same cluster within the event's fit span that have its label
(a fit mixing the box's events with the background's has a low one); and the error against the
truth at the middle of the event's fit span (that of the same cluster's flow event nearest
t - span/2), which a line fit measures: what it loses against the truth at the event is the fit's
lag behind a changing velocity; the truth averaged over the same cluster's flow events within the
event's fit span, which splits the error into the velocity's own change over the span (that
average against the truth at the event) and the fit's noise (the fit against that average, beside
the fit's own standard deviation, from its covariance); and the object's by the part of the hand's swing each event falls
in (the swings found from the recording's labels: the box is labelled only while it turns).
docs/experiments.md, "Fit travel and a tighter outlier" and
"The object's lag", used it.

    PYTHONPATH=build/python python3 bench/flow_errors.py REC LABELLED.imdlab
"""
import argparse

import numpy as np

import imd
from false_positive_spans import recording_index


def local_purity(labelled, positive):
    # Per flow event: the share of its cluster's flow events in [t - span_s, t] with its label.
    order = np.lexsort((labelled["t"], labelled["cluster"]))
    cluster, t, label = labelled["cluster"][order], labelled["t"][order], positive[order]
    span = (labelled["span_s"][order].astype(np.float64) * 1e6).astype(np.int64)
    same = np.empty(len(order))
    start = 0
    for i in range(len(order)):
        if i == 0 or cluster[i] != cluster[i - 1]:
            start = i
        first = start + np.searchsorted(t[start:i + 1], t[i] - span[i])
        same[i] = (label[first:i + 1] == label[i]).mean()
    purity = np.empty(len(order))
    purity[order] = same
    return purity


def by_cluster(labelled):
    # The flow events in cluster then time order: that order, their times, and each cluster's run
    # of them as (start, end) in it.
    order = np.lexsort((labelled["t"], labelled["cluster"]))
    cluster = labelled["cluster"][order]
    starts = np.r_[0, np.flatnonzero(np.diff(cluster)) + 1]
    return order, labelled["t"][order].astype(np.int64), zip(starts, np.r_[starts[1:], len(order)])


def truth_at_mid_span(labelled, vx, vy):
    # Per flow event: the true velocity of its cluster's flow event nearest in time to t - span/2.
    order, t, runs = by_cluster(labelled)
    target = t - (labelled["span_s"][order].astype(np.float64) * 0.5e6).astype(np.int64)
    nearest = np.empty(len(order), dtype=np.int64)
    for a, b in runs:
        j = a + np.searchsorted(t[a:b], target[a:b])
        before = np.maximum(j - 1, a)
        after = np.minimum(j, b - 1)
        nearest[a:b] = np.where(np.abs(t[after] - target[a:b]) < np.abs(t[before] - target[a:b]), after, before)
    mid_vx, mid_vy = np.empty(len(order)), np.empty(len(order))
    mid_vx[order], mid_vy[order] = vx[order][nearest], vy[order][nearest]
    return mid_vx, mid_vy


def truth_over_span(labelled, vx, vy):
    # Per flow event: the mean true velocity of its cluster's flow events in [t - span_s, t].
    order, t, runs = by_cluster(labelled)
    span = (labelled["span_s"][order].astype(np.float64) * 1e6).astype(np.int64)
    sum_vx, sum_vy = np.r_[0, np.cumsum(vx[order])], np.r_[0, np.cumsum(vy[order])]
    first = np.empty(len(order), dtype=np.int64)
    for a, b in runs:
        first[a:b] = a + np.searchsorted(t[a:b], t[a:b] - span[a:b])
    last = np.arange(len(order)) + 1
    mean_vx, mean_vy = np.empty(len(order)), np.empty(len(order))
    mean_vx[order] = (sum_vx[last] - sum_vx[first]) / (last - first)
    mean_vy[order] = (sum_vy[last] - sum_vy[first]) / (last - first)
    return mean_vx, mean_vy


def swing_times(events, labels, t):
    # Seconds since the start of the swing each time t falls in, and until its end. A swing: the
    # 5 ms bins holding events labelled object, gaps up to 20 ms bridged.
    bins = np.unique(events["t"][labels == 1].astype(np.int64) // 5000)
    gaps = np.flatnonzero(np.diff(bins) > 4)
    starts = bins[np.r_[0, gaps + 1]] * 5000
    ends = (bins[np.r_[gaps, len(bins) - 1]] + 1) * 5000
    k = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(starts) - 1)
    return (t - starts[k]) * 1e-6, (ends[k] - t) * 1e-6


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("recording")
    parser.add_argument("labelled")
    args = parser.parse_args()

    events, _ = imd.read(f"{args.recording}/events.imdev")
    labels = imd.read_array(f"{args.recording}/labels.imdarr")
    truth = imd.read_array(f"{args.recording}/velocity.imdarr")
    labelled = imd.read_array(args.labelled)
    index = recording_index(events, labelled, args.recording, args.labelled)
    positive = labels[index] == 1
    vx, vy = truth["vx"][index], truth["vy"][index]
    speed = np.hypot(vx, vy)
    absolute = np.hypot(labelled["vx"] - vx, labelled["vy"] - vy)
    relative = absolute / np.maximum(speed, 1e-9)
    counted = speed >= 1.0
    purity = local_purity(labelled, positive)
    mid_vx, mid_vy = truth_at_mid_span(labelled, vx.astype(np.float64), vy.astype(np.float64))
    mid_relative = np.hypot(labelled["vx"] - mid_vx, labelled["vy"] - mid_vy) / np.maximum(speed, 1e-9)
    span_vx, span_vy = truth_over_span(labelled, vx.astype(np.float64), vy.astype(np.float64))
    change = np.hypot(span_vx - vx, span_vy - vy) / np.maximum(speed, 1e-9)
    noise = np.hypot(labelled["vx"] - span_vx, labelled["vy"] - span_vy) / np.maximum(speed, 1e-9)
    fit_sd = np.sqrt(np.maximum(labelled["var_vx"].astype(np.float64) + labelled["var_vy"], 0))

    for name, part in [("background", ~positive & counted), ("object", positive & counted)]:
        if not part.any():
            continue
        print(f"{name}: {part.sum()} flow events, relative error median {np.median(relative[part]):.3f}, "
              f"p90 {np.quantile(relative[part], 0.9):.3f}; true speed median {np.median(speed[part]):.1f} px/s")
        edges = np.quantile(speed[part], np.linspace(0, 1, 6))
        for low, high in zip(edges[:-1], edges[1:]):
            m = part & (speed >= low) & (speed <= high)
            print(f"  true speed {low:6.1f}-{high:6.1f} px/s: relative {np.median(relative[m]):.3f}, "
                  f"absolute {np.median(absolute[m]):.2f} px/s, fit span {np.median(labelled['span_s'][m]):.3f} s")
        print(f"  against the truth at the middle of the fit span: relative median {np.median(mid_relative[part]):.3f}, "
              f"p90 {np.quantile(mid_relative[part], 0.9):.3f}")
        print(f"  the truth averaged over the fit span: against the truth at the event (the velocity's change) "
              f"median {np.median(change[part]):.3f}; the fit against it (its noise) median {np.median(noise[part]):.3f}; "
              f"the fit's own sd median {np.median(fit_sd[part]):.2f} px/s against its error {np.median(absolute[part]):.2f} px/s")
        if name == "object":
            since, until = swing_times(events, labels, labelled["t"].astype(np.int64))
            for what, m in [("the first 50 ms of a swing", since < 0.05), ("50-150 ms into it", (since >= 0.05) & (since < 0.15)),
                            ("later, but not its last 50 ms", (since >= 0.15) & (until >= 0.05)), ("its last 50 ms", (since >= 0.15) & (until < 0.05))]:
                m = m & part
                if m.any():
                    print(f"  {what}: {m.sum() / part.sum():.0%} of them, relative median {np.median(relative[m]):.3f} "
                          f"(the velocity's change {np.median(change[m]):.3f}, the fit's noise {np.median(noise[m]):.3f})")
        for low, high in [(0.95, 1.01), (0.7, 0.95), (0.0, 0.7)]:
            m = part & (purity >= low) & (purity < high)
            if m.any():
                print(f"  local purity {low:.2f}-{min(high, 1):.2f}: {m.sum() / part.sum():.0%} of them, "
                      f"relative median {np.median(relative[m]):.3f}, p90 {np.quantile(relative[m], 0.9):.3f}")


if __name__ == "__main__":
    main()
