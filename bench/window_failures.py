#!/usr/bin/env python3
"""Why the 10 ms windows with the object fail: reads an `imd eval` folder's event_windows.csv and
sorts each window holding object events into found (box IoU >= 0.5), no label, a box too small
(the labelled box lies mostly inside the object's), too large (the object's box lies mostly
inside the labelled one) or shifted (neither).

    bench/window_failures.py EVAL_DIR [--window-us 10000]
"""
import argparse
import csv
import json
import sys


def area(x0, y0, x1, y1):
    return max(0, x1 - x0 + 1) * max(0, y1 - y0 + 1)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("eval_dir")
    parser.add_argument("--window-us", type=int, default=10000)
    args = parser.parse_args()
    counts = {"windows": 0, "found": 0, "no_label": 0, "too_small": 0, "too_large": 0, "shifted": 0}
    try:
        rows = list(csv.DictReader(open(f"{args.eval_dir}/event_windows.csv")))
    except OSError as e:
        sys.exit(f"window_failures: {e}")
    for r in rows:
        if int(r["window_us"]) != args.window_us or int(r["object_events"]) == 0:
            continue
        counts["windows"] += 1
        if float(r["iou"]) >= 0.5:
            counts["found"] += 1
            continue
        if int(r["independent_events"]) == 0:
            counts["no_label"] += 1
            continue
        o = [int(r[k]) for k in ("object_x_min", "object_y_min", "object_x_max", "object_y_max")]
        d = [int(r[k]) for k in ("detection_x_min", "detection_y_min", "detection_x_max", "detection_y_max")]
        inter = area(max(o[0], d[0]), max(o[1], d[1]), min(o[2], d[2]), min(o[3], d[3]))
        if inter > 0.8 * area(*d):
            counts["too_small"] += 1
        elif inter > 0.8 * area(*o):
            counts["too_large"] += 1
        else:
            counts["shifted"] += 1
    print(json.dumps(counts))


if __name__ == "__main__":
    main()
