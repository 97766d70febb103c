#!/usr/bin/env python3
"""Where a run's false positives come from, by the fit span of their flow events.

On a simulated recording and an `imd run` of it: T at the given recall, the mean fit span of the
background's flow events and of those labelled independent at that T (the false positives), and
the precision at that recall if events whose fit spans more than each --cap seconds were scored
as background (an offline what-if; docs/experiments.md, "Dense fits only", used it).

    PYTHONPATH=build/python python3 bench/false_positive_spans.py REC LABELLED.imdlab [--recall 0.4] [--cap 0.21 0.3]
"""
import argparse

import numpy as np

import imd


def event_keys(a):
    # (t, x, y, p) packed into one int64: unique per event in these recordings.
    return (a["t"].astype(np.int64) << 24) ^ (a["x"].astype(np.int64) << 12) ^ a["y"].astype(np.int64) ^ (a["p"].astype(np.int64) << 40)


def recording_index(events, labelled, recording, labelled_path):
    # Each flow event's index among the recording's events; exits naming both if one is not there.
    keys, wanted = event_keys(events), event_keys(labelled)
    order = np.argsort(keys, kind="stable")
    at = np.searchsorted(keys[order], wanted)
    if (at >= len(keys)).any() or (keys[order][np.minimum(at, len(keys) - 1)] != wanted).any():
        raise SystemExit(f"{labelled_path}: not a run on {recording} (a flow event is not among its events)")
    return order[at]


def precision_at(distance, positive, recall):
    finite = np.isfinite(distance)
    ranked = np.sort(distance[positive & finite])[::-1]
    threshold = ranked[int(recall * len(ranked))]
    selected = finite & (distance > threshold)
    return threshold, (positive & selected).sum() / selected.sum()


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("recording")
    parser.add_argument("labelled")
    parser.add_argument("--recall", type=float, default=0.4)
    parser.add_argument("--cap", type=float, nargs="*", default=[0.21, 0.25, 0.3, 0.4])
    args = parser.parse_args()

    events, _ = imd.read(f"{args.recording}/events.imdev")
    labels = imd.read_array(f"{args.recording}/labels.imdarr")
    labelled = imd.read_array(args.labelled)
    positive = labels[recording_index(events, labelled, args.recording, args.labelled)] == 1
    distance = labelled["distance"]
    span = labelled["span_s"]

    threshold, precision = precision_at(distance, positive, args.recall)
    background = ~positive & np.isfinite(distance)
    false_positive = background & (distance > threshold)
    print(f"{len(labelled)} flow events, {positive.sum()} of the object; T at {args.recall:.0%} recall {threshold:.2f}: "
          f"precision {precision:.3f}, {false_positive.sum()} false positives")
    print(f"mean fit span: background {span[background].mean():.3f} s, false positives {span[false_positive].mean():.3f} s, "
          f"object {span[positive].mean():.3f} s")
    for cap in args.cap:
        capped = np.where(span > cap, 0, distance)
        print(f"spans over {cap} s scored as background: precision at {args.recall:.0%} recall {precision_at(capped, positive, args.recall)[1]:.3f}")


if __name__ == "__main__":
    main()
