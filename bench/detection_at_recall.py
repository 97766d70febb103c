#!/usr/bin/env python3
"""The detection rate at matched recall: is a configuration's lower detection rate a threshold effect?

imd eval's detection rate (10 ms windows whose box of events labelled independent has IoU >= 0.5
with the object's box) is taken at the run's T; a configuration whose distances run lower labels
fewer object events at the same T, and so finds fewer boxes, with the same precision-recall curve.
This scores each run again at the T that gives it 60, 70 and 80 % recall: the precision and the
detection rate there, beside the recall, precision and detection rate at the run's own labels.
Runs are laid out as RUNS/CONFIG/SEED/PRESET/labelled.imdlab over the recordings of one
bench/accuracy.sh run (its recordings/KEY folder: SEED/PRESET); docs/accuracy-tuning.md,
"The detection rate at matched recall", used it.

    PYTHONPATH=build/python python3 bench/detection_at_recall.py --recordings ACC/recordings/KEY --runs RUNS CONFIG...
"""
import argparse
import os

import numpy as np

import imd
from false_positive_spans import recording_index

RECALLS = (0.6, 0.7, 0.8)


def boxes(window, x, y, windows):
    # Per window: the bounding box (x_min, y_min, x_max, y_max) of the given events; empty: x_max < 0.
    b = [np.full(windows, 1 << 30), np.full(windows, 1 << 30), np.full(windows, -1), np.full(windows, -1)]
    np.minimum.at(b[0], window, x)
    np.minimum.at(b[1], window, y)
    np.maximum.at(b[2], window, x)
    np.maximum.at(b[3], window, y)
    return b


def area(b):
    return np.where(b[2] >= 0, (b[2] - b[0] + 1) * (b[3] - b[1] + 1), 0)


def scores(recording, labelled_path, window_us=10000):
    events, _ = imd.read(f"{recording}/events.imdev")
    object_event = imd.read_array(f"{recording}/labels.imdarr") == 1
    labelled = imd.read_array(labelled_path)
    at = recording_index(events, labelled, recording, labelled_path)
    # Windows as imd eval cuts them: from the first event's time rounded down to the window.
    t = events["t"].astype(np.int64)
    window = (t - (t[0] - t[0] % window_us)) // window_us
    windows = int(window.max()) + 1
    truth_box = boxes(window[object_event], events["x"][object_event].astype(int), events["y"][object_event].astype(int), windows)
    scored = truth_box[2] >= 0
    positive = object_event[at]
    distance = labelled["distance"]
    finite = np.isfinite(distance)

    def at_selection(selected):
        found = boxes(window[at][selected], labelled["x"][selected].astype(int), labelled["y"][selected].astype(int), windows)
        overlap = (np.maximum(0, np.minimum(truth_box[2], found[2]) - np.maximum(truth_box[0], found[0]) + 1) *
                   np.maximum(0, np.minimum(truth_box[3], found[3]) - np.maximum(truth_box[1], found[1]) + 1))
        overlap = np.where(found[2] >= 0, overlap, 0)
        iou = overlap / np.maximum(1, area(truth_box) + area(found) - overlap)
        true_positives = (selected & positive).sum()
        return true_positives / max(1, (positive & finite).sum()), true_positives / max(1, selected.sum()), (iou[scored] >= 0.5).mean()

    row = list(at_selection(labelled["independent"].astype(bool)))
    ranked = np.argsort(-np.where(finite, distance, -np.inf), kind="stable")
    found = np.cumsum(positive[ranked])
    for recall in RECALLS:
        # The highest T whose events at or above it hold this share of the object's.
        k = min(int(np.searchsorted(found, recall * (positive & finite).sum())), len(ranked) - 1)
        threshold = distance[ranked[k]]
        _, precision, rate = at_selection(finite & (distance >= threshold))
        row += [threshold, precision, rate]
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--recordings", required=True, help="an accuracy.sh run's recordings/KEY folder (SEED/PRESET inside)")
    parser.add_argument("--runs", required=True, help="CONFIG/SEED/PRESET/labelled.imdlab inside")
    parser.add_argument("configs", nargs="+")
    a = parser.parse_args()
    names = ["recall", "precision", "detection"] + [f"{k}@{int(r * 100)}" for r in RECALLS for k in ("T", "precision", "detection")]
    print("configuration | runs | " + " | ".join(names))
    for config in a.configs:
        rows = []
        for seed in sorted(os.listdir(f"{a.runs}/{config}")):
            for preset in sorted(os.listdir(f"{a.runs}/{config}/{seed}")):
                rows.append(scores(f"{a.recordings}/{seed}/{preset}", f"{a.runs}/{config}/{seed}/{preset}/labelled.imdlab"))
        mean = np.mean(rows, axis=0)
        print(f"{config} | {len(rows)} | " + " | ".join(f"{v:.3f}" for v in mean))


if __name__ == "__main__":
    main()
