#!/usr/bin/env python3
"""The detection rate at matched recall: is a configuration's lower detection rate a threshold effect?

imd eval's detection rate (10 ms windows whose box of events labelled independent has IoU >= 0.5
with the object's box) is taken at the run's T; a configuration whose distances run lower labels
fewer object events at the same T, and so finds fewer boxes, with the same precision-recall curve.
This scores each run again at the T that gives it 40, 60, 70 and 80 % recall: the precision and the
detection rate there (imd.evaluate's, as imd eval scores it), beside the recall, precision and
detection rate at the run's own labels.
Runs are laid out as RUNS/CONFIG/SEED/PRESET/labelled.imdlab over the recordings of one
bench/accuracy.sh run (its recordings/KEY folder: SEED/PRESET); docs/experiments.md,
"The detection rate at matched recall", used it.

    PYTHONPATH=build/python python3 bench/detection_at_recall.py --recordings ACC/recordings/KEY --runs RUNS CONFIG...
"""
import argparse
import os

import numpy as np

import imd
from false_positive_spans import recording_index

RECALLS = (0.4, 0.6, 0.7, 0.8)


def scores(recording, labelled_path):
    events, _ = imd.read(f"{recording}/events.imdev")
    labelled = imd.read_array(labelled_path)
    positive = imd.read_array(f"{recording}/labels.imdarr")[recording_index(events, labelled, recording, labelled_path)] == 1
    distance = labelled["distance"]
    finite = np.isfinite(distance)

    def at_selection(selected):
        # Recall and precision of these events labelled independent, and imd eval's detection
        # rate for them (imd.evaluate of the run with only them labelled so).
        relabelled = labelled.copy()
        relabelled["independent"] = selected
        true_positives = (selected & positive).sum()
        return (true_positives / max(1, (positive & finite).sum()), true_positives / max(1, selected.sum()),
                imd.evaluate(relabelled, recording)["windows"]["detection_rate"])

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
